// The example files in models/ stay coherent, solvable, and equal to what their generators make.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "gesim/kinematics/model_check_numeric.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_check.h"
#include "gesim/model/model_reader.h"

namespace gesim {
namespace {

const std::string kModels = std::string(GESIM_SOURCE_DIR) + "/models";

std::vector<std::string> ExampleFiles() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(kModels)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ExampleModelsTest, EveryFileIsCoherentAndRunsWithinTolerance) {
  const auto files = ExampleFiles();
  ASSERT_GE(files.size(), 9u);
  for (const auto& file : files) {
    SCOPED_TRACE(file);
    const model::ReadResult read = model::ReadModelFile(file);
    ASSERT_TRUE(read.diagnostics.empty()) << read.diagnostics.front().Format(file);
    EXPECT_TRUE(model::CheckStructure(read.model).empty());
    EXPECT_TRUE(kinematics::CheckNumerics(read.model).empty());
    const kinematics::System system = kinematics::System::Compile(read.model, file);
    kinematics::Simulation simulation(system);
    ASSERT_TRUE(simulation.Initialise().ok());
    for (int step = 0; step < 50; ++step) {
      const kinematics::StepStatus status = simulation.Step();
      ASSERT_TRUE(status.ok()) << status.Describe(system);
      ASSERT_LE(simulation.ConstraintResidual(), 1e-10);
    }
  }
}

TEST(ExampleModelsTest, GeneratedFilesMatchTheirGenerators) {
  const std::map<std::string, std::pair<std::string, std::map<std::string, std::string>>> made = {
      {"stewart.yaml", {"stewart", {}}},
      {"stewart-legs.yaml", {"stewart", {{"drive", "legs"}}}},
      {"four-bar.yaml", {"four-bar", {}}},
      {"n-four-bar-40.yaml", {"n-four-bar", {{"n", "40"}}}},
      {"slider-crank.yaml", {"slider-crank", {}}},
      {"slider-crank-spatial.yaml", {"slider-crank", {{"spatial", "true"}}}},
      {"truck.yaml", {"truck", {}}},
  };
  for (const auto& [file, generator] : made) {
    SCOPED_TRACE(file);
    const model::Model on_disk = model::LoadModel(kModels + "/" + file);
    const model::Model generated = mechanisms::MakeMechanism(generator.first, generator.second);
    EXPECT_TRUE(model::SameModel(on_disk, generated))
        << "regenerate it: gesim new " << generator.first << " ... -o models/" << file;
  }
}

// The hand-written slider-crank against the closed form x = r cos(phi) + sqrt(l^2 - (r sin(phi)
// - e)^2), phi = omega t. Newton stops at |Phi| <= residualTolerance (1e-10, in m^2 for a
// distance equation), so positions agree to about 1e-10 / |dPhi/dx| (dPhi/dx ~ 2 l).
TEST(ExampleModelsTest, HandWrittenSliderCrankFollowsTheClosedForm) {
  const model::Model m = model::LoadModel(kModels + "/slider-crank-by-hand.yaml");
  const kinematics::System system = kinematics::System::Compile(m);
  kinematics::Simulation simulation(system);
  ASSERT_TRUE(simulation.Initialise().ok());
  const int cx = system.FindCoordinate("C.x");
  ASSERT_GE(cx, 0);
  const double r = 0.1, l = 0.35, e = 0.02, omega = 2 * M_PI;
  for (int step = 0; step < 500; ++step) {
    ASSERT_TRUE(simulation.Step().ok());
    const double phi = omega * simulation.time();
    const double x = r * std::cos(phi) + std::sqrt(l * l - std::pow(r * std::sin(phi) - e, 2));
    ASSERT_NEAR(simulation.positions()[cx], x, 1e-9) << "t = " << simulation.time();
  }
}

}  // namespace
}  // namespace gesim
