// Loads a four-bar model through the installed gesim library, simulates it and checks facts
// that hold in closed form: the crank turns at its driver's rate, the three link lengths hold,
// and the installed version header is the one built. Exit status 0 when they all hold.
//   four_bar_consumer MODEL.yaml VERSION
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <string>

#include "gesim/core/version.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/model/model_check.h"
#include "gesim/model/model_reader.h"

namespace {

int Fail(const std::string& what) {
  std::fprintf(stderr, "four_bar_consumer: %s\n", what.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return Fail("usage: four_bar_consumer MODEL.yaml VERSION");
  if (std::string(gesim::kVersion) != argv[2]) {
    return Fail(std::string("installed version.h says ") + gesim::kVersion + ", expected " +
                argv[2]);
  }
  try {
    const gesim::model::Model model = gesim::model::LoadModel(argv[1]);
    if (gesim::HasErrors(gesim::model::CheckStructure(model))) {
      return Fail("the model does not pass the coherence check");
    }
    const auto system = gesim::kinematics::System::Compile(model, argv[1]);
    gesim::kinematics::Simulation simulation(system);
    if (!simulation.Initialise().ok()) return Fail("no assembly at t = 0");
    // A quarter of a turn (models/four-bar.yaml: 1 turn per second, tIncr = 1 ms).
    for (int i = 0; i < 250; ++i) {
      const auto status = simulation.Step();
      if (!status.ok()) return Fail(status.Describe(system));
    }
    const auto q = simulation.positions();
    auto at = [&](const char* name) { return q[system.FindCoordinate(name)]; };
    const double t = simulation.time();
    const double angle = 2.0 * std::numbers::pi * t;
    const double bx = at("B.x"), by = at("B.y"), cx = at("C.x"), cy = at("C.y");
    const double errors[] = {
        std::abs(t - 0.25),
        std::abs(bx - 0.3 * std::cos(angle)),
        std::abs(by - 0.3 * std::sin(angle)),
        std::abs(std::hypot(cx - bx, cy - by) - 1.0),  // the coupler
        std::abs(std::hypot(cx - 0.9, cy) - 0.8),      // the rocker, pivoted at D = (0.9, 0)
    };
    for (const double e : errors) {
      if (!(e < 1e-9)) {
        return Fail("a closed-form fact fails at t = " + std::to_string(t) + ": error " +
                    std::to_string(e));
      }
    }
    std::printf("four-bar at t = %.3f: B = (%.6f, %.6f), C = (%.6f, %.6f): ok\n", t, bx, by, cx,
                cy);
  } catch (const std::exception& e) {
    return Fail(e.what());
  }
  return 0;
}
