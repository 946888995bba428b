// The model document: what a model file says, element by element, with where each element was
// written. It is plain data (no solver state): the reader fills it, the writer saves it, the
// coherence check inspects it, the kinematics module compiles it, the studio edits it.
//
// Format and meaning of every field: docs/model-format.md.
#ifndef GESIM_MODEL_MODEL_H_
#define GESIM_MODEL_MODEL_H_

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gesim::model {

inline constexpr int kFormatVersion = 1;

// Where an element was written; line 0 when it was built in code.
struct Location {
  int line = 0;    // 1-based
  int column = 0;  // 1-based
};

// Where each key of a section was written, by its spelling in the file ("dimT"; the entries of
// a list as "threads[0]", "threads[1]"); empty for a section built in code. The coherence check
// points at the key it rejects, not at the section.
using KeyLocations = std::map<std::string, Location>;

// A number of the model: a literal or an expression over parameters ("2*L1", "pi/2").
// `text` is what was written (kept so that saving gives back the same file); `value` is its
// evaluation. A Scalar built in code has empty `text` and is saved as its value.
struct Scalar {
  double value = 0.0;
  std::string text;
  Location where;

  Scalar() = default;
  Scalar(double v) : value(v) {}  // NOLINT(google-explicit-constructor): numbers are scalars
  Scalar(double v, std::string t) : value(v), text(std::move(t)) {}
};

// A named number other fields may use.
struct Parameter {
  std::string name;
  Scalar value;
  Location where;
};

// A point or a vector of natural coordinates. A fixed one is a constant of the model; an unknown
// one contributes `dimension` coordinates named NAME.x, NAME.y (, NAME.z), starting from `at`.
struct Point {
  std::string name;
  std::vector<Scalar> at;  // dimension entries: the fixed position or the initial guess
  bool fixed = false;
  Location where;
};
using Vector = Point;  // a unit vector of natural coordinates; same fields

// An operand of dot products, angles and linear combinations: a vector, or the difference of two
// points (to - from).
struct Operand {
  std::string vector;  // set for a vector operand
  std::string from;    // set (with `to`) for a point difference
  std::string to;
  bool is_vector() const { return !vector.empty(); }
};

// A motion law f(t) of a driver, with exact first and second derivatives.
struct MotionLaw {
  enum class Type { kConstant, kLinear, kHarmonic, kPolynomial, kTable };
  Type type = Type::kConstant;
  // constant: value. linear: value + rate*t.
  // harmonic: offset + amplitude*sin(frequency*t + phase)   (frequency in rad/s)
  Scalar value, rate, offset, amplitude, frequency, phase;
  std::vector<Scalar> coefficients;  // polynomial: sum coefficients[k] * t^k
  std::vector<Scalar> times;         // table: knots (strictly increasing) ...
  std::vector<Scalar> values;        // ... and values; natural cubic spline, linear outside
  Location where;
};

// A constraint: rigid-body conditions and joints, each one or more scalar equations.
struct Constraint {
  enum class Kind {
    kDistance,     // |points[1] - points[0]| = length                                 (1)
    kUnit,         // |vectors[0]| = 1                                                 (1)
    kDot,          // a . b = value                                                     (1)
    kLinear,       // target = base + sum coefficients[k] * terms[k]; target and base are
                   // points (or both vectors; base may be empty for vectors)         (dim)
    kSpherical,    // points[0] = points[1] (two different points)                     (dim)
    kRevolute,     // points[0] = points[1]; in 3D also vectors[0] = vectors[1]        (2 or 6)
    kUniversal,    // points[0] = points[1], vectors[0] . vectors[1] = 0                (4, 3D)
    kCylindrical,  // vectors[0] = vectors[1] unless the same vector (dim equations, else 0);
                   // (points[1] - points[0]) . normals[k] = 0 for each normal (dim-1 of them)
                   // 3D: 5 (or 2 with one shared vector); 2D: 3 (or 1)
    kPrismatic,    // cylindrical, plus lock[0] . lock[1] = 0 (no rotation about the axis)  (+1)
  };
  std::string name;
  Kind kind = Kind::kDistance;
  std::vector<std::string> points;
  std::vector<std::string> vectors;
  std::vector<std::string> normals;  // cylindrical, prismatic
  std::vector<std::string> lock;     // prismatic: two vectors kept perpendicular
  Operand a, b;                      // dot
  std::string target, base;          // linear
  std::vector<Scalar> coefficients;  // linear
  std::vector<Operand> terms;        // linear
  Scalar length;                     // distance
  Scalar value;                      // dot
  Location where;
};

// A driver: an equation that prescribes a degree of freedom as a function of time.
struct Driver {
  enum class Kind {
    kCoordinate,   // component `axis` (0 x, 1 y, 2 z) of `point` (point or vector) = law(t)
    kDistance,     // |points[1] - points[0]| = law(t)
    kAngle,        // angle from operand a to operand b, about `rotation_axis` (3D; the z axis
                   // in 2D), = law(t), in radians
    kOrientation,  // the frame vectors[0..2] (orthonormal u, v, w) = R(t) = Rz(yaw) Ry(pitch)
                   // Rx(roll) applied to the axes: three equations        (3D only)
  };
  std::string name;
  Kind kind = Kind::kCoordinate;
  std::string point;
  int axis = 0;
  std::vector<std::string> points;
  std::vector<std::string> vectors;
  Operand a, b;
  std::string rotation_axis;   // a fixed vector (3D angle driver)
  MotionLaw law;               // coordinate, distance, angle
  MotionLaw roll, pitch, yaw;  // orientation
  Location where;
};

// A group of the Group Equations formulation: the unknowns it owns (points and vectors) and the
// equations it owns (constraint and driver names). Its equations may also use unknowns of the
// groups it depends on (connections).
//
// In a synthetic model (one with a `scenario`), a group owns no unknowns or equations: `size`
// is the dimension of its matrices (0: dimT for a terminal group, one without predecessors;
// dimSG for the others) and `sparsity` its percentage of zeros (-1: the scenario's).
struct Group {
  std::string name;
  std::vector<std::string> unknowns;
  std::vector<std::string> equations;
  int size = 0;
  int sparsity = -1;
  Location where;
  Location unknowns_where;
  Location equations_where;
};

// An edge of the DAG: `to` is solved after `from`.
struct Connection {
  std::string from;
  std::string to;
  Location where;
};

// A quantity written to the trajectory besides the coordinates.
struct Output {
  enum class Kind {
    kDistance,    // |points[1] - points[0]|
    kCoordinate,  // component `axis` of `point`
    kAngle,       // planar angle of operand b measured from operand a (2D), or the unsigned
                  // angle between them (3D)
  };
  std::string name;
  Kind kind = Kind::kDistance;
  std::vector<std::string> points;
  std::string point;
  int axis = 0;
  Operand a, b;
  Location where;
};

// The levels a trajectory keeps of each coordinate and output: q (position), v (its first time
// derivative), a (its second). Written "q,v,a" (any non-empty subset, in any order; the columns
// always come q, then v, then a).
struct TrajectoryLevels {
  bool q = true, v = true, a = true;
  bool operator==(const TrajectoryLevels&) const = default;
};

// "q,v" -> {q, v}; nullopt for an empty list, an unknown or repeated level.
std::optional<TrajectoryLevels> ParseTrajectoryLevels(std::string_view text);
// {q, a} -> "q,a".
std::string FormatTrajectoryLevels(const TrajectoryLevels& levels);

// How a run integrates and solves.
struct Settings {
  Scalar t_end = 1.0;    // tEnd
  Scalar t_incr = 1e-3;  // tIncr
  // Newton-Raphson stops when every coordinate's step |dq| <= relativeTolerance * its scale (the
  // mechanism's size for points, the vector's length for vectors) + absoluteTolerance, or when
  // ||Phi||_inf <= residualTolerance (absolute, in the equations' units; 0: an exact zero only).
  Scalar absolute_tolerance = 0.0;    // in the model's length unit
  Scalar relative_tolerance = 1e-13;  // relative to the coordinate's scale (unit-free)
  Scalar residual_tolerance = 0.0;    // on ||Phi||_inf
  int max_iterations = 25;            // Newton iterations per group and step
  bool stop_on_failure = true;        // onFailure: stop | continue
  bool write_coordinates = true;      // trajectory: every unknown coordinate (else outputs)
  // trajectoryEvery: keep every N-th step (the initial row and the last step always).
  int trajectory_every = 1;
  TrajectoryLevels trajectory_levels;     // trajectoryLevels
  std::string trajectory_format = "csv";  // trajectoryFormat: csv | hdf5
  Location where;
};

// The source paper's synthetic scenario (its Table 1). A model with a scenario is a synthetic
// workload: its groups run basic routines on generated matrices instead of solving a mechanism.
// tEnd and tIncr are the model's settings. Without `groups`, the DAG is a terminal group "T"
// (dimT) followed by numSG structural groups "SG1".."SGn" (dimSG), each depending on T.
struct Scenario {
  int num_sg = 6;      // numSG
  int dim_t = 12;      // dimT
  int dim_sg = 15;     // dimSG
  int sparsity = 70;   // percentage of zeros of every matrix (0..99)
  int n_int_iter = 1;  // nIntIter: internal iterations per group and time step
  enum class Pattern { kRandom, kBanded, kBlock };
  Pattern pattern = Pattern::kRandom;  // random (as the paper), banded, block
  // The basic routines each group runs per internal iteration, in this order:
  // "solve" (factorise + solve), "multiply" (C = A B), "add" (C = A + B).
  std::vector<std::string> routines = {"solve", "multiply", "add"};
  unsigned seed = 1;  // the matrices of a run depend on the seed only
  Location where;
  KeyLocations key_where;
};

// The most threads a configuration may use in all, E x I (so E and I each too), with or
// without oversubscription: OpenMP runtimes fail or crash creating tens of thousands of
// threads, and no machine gesim targets needs more. A limit of the format: the coherence check
// refuses more in config and scripts, the executor refuses more from any caller.
inline constexpr int kMaxThreads = 1024;

// The paper's Scripts editor: the parameter lists the normal and training modes sweep.
struct Scripts {
  int max_threads = 0;  // 0: the machine's logical cores. E * I never exceeds it.
  // Explicit x implicit thread pairs; empty: every pair with E * I <= max_threads.
  std::vector<std::pair<int, int>> threads;
  std::vector<int> gpus = {0};  // GPU counts to try
  // Backend choices to try, each in the --backend syntax ("dense-lapack",
  // "terminal=dense-blis,structural=dense-small"); empty: every registered CPU backend for
  // every group.
  std::vector<std::string> backends;
  Location where;
  KeyLocations key_where;
};

// The paper's Config: how `gesim run` runs this model unless the command line says otherwise.
struct RunConfig {
  std::string mode = "simple";           // simple | normal | training | autotuning
  int repetitions = 3;                   // normal / training: runs per combination
  std::string database;                  // "": gesim.db beside the model file
  int explicit_threads = 1;              // simple mode: E
  int implicit_threads = 1;              // simple mode: I
  std::string backend;                   // simple mode, --backend syntax; "": dense-small
  int gpus = 0;                          // simple mode
  std::string gpu_interface = "device";  // device (data kept on the GPU) | host-solve
  Location where;
  KeyLocations key_where;
};

struct Model {
  int format_version = kFormatVersion;
  std::string name;
  std::string description;
  int dimension = 3;         // 2 (planar) or 3 (spatial)
  Location dimension_where;  // where `dimension` was written (its range is checked later)
  std::vector<Parameter> parameters;
  std::vector<Point> points;
  std::vector<Vector> vectors;
  std::vector<Constraint> constraints;
  std::vector<Driver> drivers;
  // Empty: decomposed automatically into the finest DAG of square groups (kinematics'
  // automatic decomposition); `auto_groups` records that the file said so (`groups: auto`).
  std::vector<Group> groups;
  bool auto_groups = false;
  Location auto_groups_where;  // where `groups: auto` was written
  std::vector<Connection> connections;
  std::vector<Output> outputs;
  Settings settings;
  std::optional<Scenario> scenario;  // present: a synthetic workload model
  Scripts scripts;
  RunConfig config;
  bool has_scripts = false;  // written in the file (the writer saves only what was there or set)
  bool has_config = false;

  bool is_synthetic() const { return scenario.has_value(); }

  // Look-ups by name; nullptr when absent.
  const Point* FindPoint(const std::string& name) const;
  const Vector* FindVector(const std::string& name) const;
  const Constraint* FindConstraint(const std::string& name) const;
  const Driver* FindDriver(const std::string& name) const;
  const Group* FindGroup(const std::string& name) const;
};

// The kind as the model file spells it ("distance", "orientation").
const char* ToString(Constraint::Kind kind);
const char* ToString(Driver::Kind kind);

// Number of scalar equations an element contributes in a model of `dimension`.
int EquationCount(const Constraint& c, int dimension);
int EquationCount(const Driver& d, int dimension);

// Semantic equality: the same elements with the same values (locations and the spelling of
// numbers ignored). Used by round-trip tests and by the studio's "modified" flag.
bool SameModel(const Model& a, const Model& b);

// SameModel up to the order of the elements: the lists of parameters, points, vectors,
// constraints, drivers, groups, connections and outputs, and the members of each group, compare
// as sets. The order inside an element (a distance's two points, a linear term list) and the
// scripts' sweep lists still count. Used to compare a model built element by element (the
// studio's actions) with a generator's.
bool SameModelUpToOrder(const Model& a, const Model& b);

}  // namespace gesim::model

#endif  // GESIM_MODEL_MODEL_H_
