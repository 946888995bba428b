// A model compiled for solving: every coordinate numbered, every equation a short list of
// at-most-quadratic terms with time coefficients, every group with its unknowns, equations and
// Jacobian pattern, groups in topological order. Built once; read-only while solving.
#ifndef GESIM_KINEMATICS_SYSTEM_H_
#define GESIM_KINEMATICS_SYSTEM_H_

#include <memory>
#include <string>
#include <vector>

#include "gesim/model/group_resolution.h"
#include "gesim/model/model.h"

namespace gesim::kinematics {

// One scalar coordinate of a point or vector ("B.x"). Fixed coordinates are constants.
struct Coordinate {
  std::string name;     // ELEMENT.x / .y / .z
  std::string element;  // the point or vector
  int axis = 0;
  bool fixed = false;
  double initial = 0.0;
};

// One scalar equation ("crank", or "B_on_platform[1]" for the second of a vector equation).
struct Equation {
  std::string name;
  std::string element;  // constraint or driver name
  bool is_driver = false;
  int line = 0;  // where the element was written
};

// A compiled group: the resolved record (name, predecessors, level, ...) and what it solves.
struct GroupInfo : model::ResolvedGroup {
  std::vector<int> unknowns;   // coordinate indices this group solves for
  std::vector<int> equations;  // equation indices, as many as unknowns, or more when some are
                               // redundant (a least-squares group)
};

class SystemData;  // the compiled terms and patterns; private to kinematics

class System {
 public:
  // Compiles a model that passed CheckStructure. Throws ModelError naming `file`, the line and
  // the element when the model cannot be compiled.
  static System Compile(const model::Model& model, const std::string& file = "");

  System(System&&) noexcept;
  System& operator=(System&&) noexcept;
  ~System();

  const std::string& name() const;
  int dimension() const;  // 2 (planar) or 3 (spatial); coordinates().size() counts coordinates
  const std::vector<Coordinate>& coordinates() const;
  const std::vector<Equation>& equations() const;
  const std::vector<GroupInfo>& groups() const;       // in topological order
  std::vector<std::vector<int>> levels() const;       // group indices per level
  int FindCoordinate(const std::string& name) const;  // -1 when absent
  const model::Settings& settings() const;
  const model::Model& model() const;

  // Outputs of the model (the trajectory's extra columns).
  int output_count() const;
  const std::string& output_name(int i) const;

  const SystemData& data() const { return *data_; }

 private:
  System();
  std::unique_ptr<SystemData> data_;
};

}  // namespace gesim::kinematics

#endif  // GESIM_KINEMATICS_SYSTEM_H_
