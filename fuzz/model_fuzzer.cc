// libFuzzer target: arbitrary bytes as a model file, through what `gesim check` and the first
// step of `gesim run` do with it: read (YAML, format v1), structural check, numerical check,
// System::Compile, Simulation::Initialise and one Step.
//
// gesim's promise (docs/reliability.md) is that any file ends in diagnostics or a gesim::Error,
// never in a crash, a sanitizer report, an uncaught foreign exception or unbounded work. So only
// gesim::Error is caught here: anything else escapes and libFuzzer reports it with the input.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "gesim/core/diagnostic.h"
#include "gesim/core/error.h"
#include "gesim/kinematics/model_check_numeric.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/model/model_check.h"
#include "gesim/model/model_reader.h"

namespace {

// The fuzzer's own bounds, so that a valid but huge model cannot time out a run: the reader's
// limits (64 MiB, 100 000 elements) bound `check`, not a dense Newton solve. The largest example
// model (n-four-bar-40) has 160 coordinates.
constexpr std::size_t kMaxInputBytes = 1u << 20;
constexpr std::size_t kMaxCoordinates = 400;
// Initialise allows at least 50 Newton iterations per group whatever the file says; a file asking
// for a billion would make one input last minutes without being wrong.
constexpr int kMaxIterations = 50;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInputBytes) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  gesim::model::ReadResult read = gesim::model::ReadModelText(text, "fuzz.yaml");
  if (!read.ok()) return 0;
  gesim::model::Model& model = read.model;
  // A synthetic scenario's cost is its declared matrix sizes: `gesim check` estimates and bounds
  // it before allocating; it is not what this target explores.
  if (model.is_synthetic()) return 0;
  const std::size_t elements = model.points.size() + model.vectors.size();
  if (elements * static_cast<std::size_t>(std::max(model.dimension, 1)) > kMaxCoordinates) return 0;
  if (gesim::HasErrors(gesim::model::CheckStructure(model))) return 0;
  if (gesim::HasErrors(gesim::kinematics::CheckNumerics(model))) return 0;
  model.settings.max_iterations = std::min(model.settings.max_iterations, kMaxIterations);
  try {
    const gesim::kinematics::System system = gesim::kinematics::System::Compile(model, "fuzz.yaml");
    gesim::kinematics::Simulation simulation(system);
    if (simulation.Initialise().ok()) simulation.Step();
  } catch (const gesim::Error&) {
    // A located refusal: what gesim promises for a model it cannot compile or solve.
  }
  return 0;
}
