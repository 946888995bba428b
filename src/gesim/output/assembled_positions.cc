#include "gesim/output/assembled_positions.h"

#include <exception>
#include <map>
#include <sstream>

#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"

namespace gesim::output {

std::optional<model::MechanismPositions> AssembledPositions(const model::Model& model,
                                                            std::string* error) {
  try {
    const kinematics::System system = kinematics::System::Compile(model);
    kinematics::Simulation sim(system);
    const kinematics::StepStatus status = sim.Initialise();
    if (!status.ok()) {
      std::ostringstream out;
      out << "the assembly at t = 0 failed";
      if (status.group >= 0 && status.group < static_cast<int>(system.groups().size())) {
        out << " in group " << system.groups()[status.group].name;
      }
      out << " (residual " << status.residual << ")";
      if (error) *error = out.str();
      return std::nullopt;
    }
    model::MechanismPositions p = model::InitialPositions(model);
    std::map<std::string, int> point_index, vector_index;
    for (std::size_t i = 0; i < model.points.size(); ++i) {
      point_index.emplace(model.points[i].name, static_cast<int>(i));
    }
    for (std::size_t i = 0; i < model.vectors.size(); ++i) {
      vector_index.emplace(model.vectors[i].name, static_cast<int>(i));
    }
    const std::span<const double> q = sim.positions();
    const auto& coordinates = system.coordinates();
    for (std::size_t c = 0; c < coordinates.size() && c < q.size(); ++c) {
      const kinematics::Coordinate& coordinate = coordinates[c];
      if (coordinate.axis < 0 || coordinate.axis > 2) continue;
      if (const auto it = point_index.find(coordinate.element); it != point_index.end()) {
        p.points[it->second][coordinate.axis] = q[c];
      } else if (const auto v = vector_index.find(coordinate.element); v != vector_index.end()) {
        p.vectors[v->second][coordinate.axis] = q[c];
      }
    }
    return p;
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return std::nullopt;
  }
}

}  // namespace gesim::output
