// The compiled form of a model, private to the kinematics module: time slots, at-most-quadratic
// terms per equation and per group, Jacobian patterns. See system.h for the public view.
#ifndef GESIM_KINEMATICS_SYSTEM_DATA_H_
#define GESIM_KINEMATICS_SYSTEM_DATA_H_

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "gesim/kinematics/motion_law.h"
#include "gesim/kinematics/system.h"
#include "gesim/linalg/sparsity_pattern.h"
#include "gesim/model/group_resolution.h"

namespace gesim::kinematics {

// A time function every term coefficient is a constant multiple of; evaluated once per time.
struct TimeSlot {
  enum class Kind { kOne, kLaw, kLawSquared, kCosLaw, kSinLaw, kRotation };
  Kind kind = Kind::kOne;
  int law = -1;    // kLaw .. kSinLaw: index into SystemData::laws
  int frame = -1;  // kRotation: index into SystemData::frames
  int entry = 0;   // kRotation: row * 3 + column of R(t)
  bool operator==(const TimeSlot&) const = default;
};

// An orientation driver's R(t) = Rz(yaw) Ry(pitch) Rx(roll), by law indices.
struct Frame {
  int roll = -1, pitch = -1, yaw = -1;
};

// coef * slot(t) * q[a] * q[b], or with `square` coef * slot(t) * (q[a] - q[b])^2. The
// coordinate index `dimension` is the sentinel "1" (its position is 1, its velocity and
// acceleration 0), so constants and linear terms need no branch. In a product, fixed coordinates
// are folded into coef: a and b are unknowns or the sentinel, a <= b. A square keeps the
// difference unexpanded, so that it does not lose digits far from the origin: a and b are
// coordinates (fixed ones included, with q their fixed value), a < b.
struct RawTerm {
  double coef = 0.0;
  int slot = 0;
  int a = 0;
  int b = 0;
  bool square = false;
};

// The value of a raw term at positions q (with the sentinel) and slot value s.
inline double RawTermValue(const RawTerm& t, double s, const double* q) {
  if (t.square) {
    const double d = q[t.a] - q[t.b];
    return t.coef * s * d * d;
  }
  return t.coef * s * q[t.a] * q[t.b];
}

// A term of a group (a product or a square, as in RawTerm): `row` is the equation's row in the
// group, ja / jb the positions of d/dq_a and d/dq_b in the group's Jacobian values (CSC), or the
// dummy position nnz when that coordinate is not one of the group's unknowns.
struct Term {
  double coef;
  int slot;
  int row;
  int a;
  int b;
  int ja;
  int jb;
};

// A group's terms come in three ranges: [0, own2) with both coordinates the group's unknowns,
// [own2, own1) with only `a` one of them (ja real, jb the dummy), [own1, size) with none (both
// dummies; constant during the group's Newton iterations). Within a range consecutive terms
// go to different rows where possible, so that accumulations do not wait on each other. The
// squares (q[a] - q[b])^2 are kept apart in `squares`, with the same three ranges.
struct GroupData {
  linalg::SparsityPattern pattern;
  std::vector<Term> terms;
  int own2 = 0;
  int own1 = 0;
  std::vector<Term> squares;
  int square_own2 = 0;
  int square_own1 = 0;
};

// An operand vector: component k is q[to[k]] - q[from[k]] (from[k] = -1 for a vector).
struct OperandData {
  int to[3] = {-1, -1, -1};
  int from[3] = {-1, -1, -1};
};

struct OutputData {
  model::Output::Kind kind = model::Output::Kind::kDistance;
  int coordinate = -1;  // kCoordinate
  OperandData a, b;     // kDistance: b = points[1] - points[0]; kAngle: the two operands
};

class SystemData {
 public:
  std::string file;
  model::Model model;
  int space = 3;      // 2 (planar) or 3 (spatial)
  int dimension = 0;  // number of coordinates, fixed ones included; also the sentinel's index
  std::vector<Coordinate> coordinates;
  std::unordered_map<std::string, int> coordinate_index;
  std::vector<Equation> equations;
  std::vector<std::vector<RawTerm>> equation_terms;  // per equation, global coordinates
  std::vector<MotionLaw> laws;
  std::vector<Frame> frames;
  std::vector<TimeSlot> slots;  // slot 0 is the constant 1; a frame's 9 slots are consecutive
  std::vector<int> law_slot;    // the kLaw slot of each law (before any slot derived from it)
  std::vector<OutputData> outputs;
  std::vector<std::string> output_names;
  // Filled by CompileGroups:
  std::vector<GroupInfo> groups;      // topological order
  std::vector<GroupData> group_data;  // same order
  std::vector<int> coordinate_group;  // group of each coordinate; -1 when fixed

  // Value, rate and acceleration of every slot at time t (out has slots.size() entries).
  void EvaluateSlots(double t, Jet* out) const;
};

// What point coordinates are measured against: the diagonal of the box around every point
// (fixed ones and initial guesses); when that box is empty, the largest |coordinate| of a point;
// 1 without points. Used by the step test's scales and by the numerical check's warnings.
double MechanismSize(const SystemData& data);

// Coordinates, equations and their terms, outputs; throws ModelError.
std::unique_ptr<SystemData> CompileEquations(const model::Model& model, const std::string& file);
// Groups (the model's, or the automatic decomposition when it has none), topological order,
// levels, patterns and terms.
void CompileGroups(SystemData& data);
// The same with the given groups and connections instead of the model's (resolved with
// model::ResolveGroupList).
void CompileGroupList(SystemData& data, const model::GroupList& list);

}  // namespace gesim::kinematics

#endif  // GESIM_KINEMATICS_SYSTEM_DATA_H_
