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
  ASSERT_GE(files.size(), 10u);
  for (const auto& file : files) {
    SCOPED_TRACE(file);
    const model::ReadResult read = model::ReadModelFile(file);
    ASSERT_TRUE(read.diagnostics.empty()) << read.diagnostics.front().Format(file);
    EXPECT_TRUE(model::CheckStructure(read.model).empty());
    const Diagnostics numerics = kinematics::CheckNumerics(read.model);
    // The over-constrained example is coherent; its redundant constraints are warnings.
    if (file.find("spatial-revolutes") != std::string::npos) {
      EXPECT_FALSE(HasErrors(numerics)) << numerics.front().Format(file);
      EXPECT_FALSE(numerics.empty());
    } else {
      EXPECT_TRUE(numerics.empty()) << numerics.front().Format(file);
    }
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
// - e)^2), phi = omega t, at the default (unit-free) tolerances: to rounding.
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
    ASSERT_NEAR(simulation.positions()[cx], x, 1e-15) << "t = " << simulation.time();
  }
}

// The planar four-bar written as a spatial mechanism with spatial revolute joints: 7 of its 27
// constraint equations are redundant (Grubler's count gives no mobility), yet it moves with one
// degree of freedom, exactly like the planar model, with every equation satisfied.
TEST(ExampleModelsTest, FourBarWithSpatialRevolutesMovesLikeThePlanarOne) {
  const model::Model spatial = model::LoadModel(kModels + "/four-bar-spatial-revolutes.yaml");
  const model::Model planar = model::LoadModel(kModels + "/four-bar.yaml");
  const Diagnostics found = kinematics::CheckNumerics(spatial);
  int redundant = 0;
  for (const Diagnostic& d : found) {
    EXPECT_EQ(d.severity, Diagnostic::Severity::kWarning) << d.Format("four-bar-spatial");
    if (d.message.find("redundant") != std::string::npos) ++redundant;
  }
  EXPECT_EQ(redundant, 4);  // joint_A, joint_B, joint_C, joint_D
  const kinematics::System s = kinematics::System::Compile(spatial);
  const kinematics::System p = kinematics::System::Compile(planar);
  ASSERT_EQ(s.groups().size(), 1u);
  EXPECT_EQ(s.groups()[0].equations.size(), 28u);  // 27 constraint equations and the driver
  EXPECT_EQ(s.groups()[0].unknowns.size(), 21u);
  kinematics::Simulation a(s), b(p);
  ASSERT_TRUE(a.Initialise().ok());
  ASSERT_TRUE(b.Initialise().ok());
  std::vector<double> va(2), ra(2), aa(2), vb(3), rb(3), ab(3);
  const int cz = s.FindCoordinate("C3.z");
  for (int step = 0; step <= a.step_count(); ++step) {
    if (step > 0) {
      const kinematics::StepStatus st = a.Step();
      ASSERT_TRUE(st.ok()) << st.Describe(s);
      ASSERT_TRUE(b.Step().ok());
    }
    ASSERT_LE(a.ConstraintResidual(), 1e-12) << "t = " << a.time();
    ASSERT_LE(std::abs(a.positions()[cz]), 1e-14);
    a.EvaluateOutputs(va, ra, aa);
    b.EvaluateOutputs(vb, rb, ab);
    // rocker_angle is the first output of both files.
    ASSERT_NEAR(va[0], vb[0], 1e-12) << "t = " << a.time();
    ASSERT_NEAR(ra[0], rb[0], 1e-10) << "t = " << a.time();
    ASSERT_NEAR(aa[0], ab[0], 1e-8) << "t = " << a.time();
  }
}

// The same structure with the last joint's ground axis tilted: the redundant equations now
// conflict (the axes of the first and the last joint cannot both be the rocker's), so the model
// cannot assemble; the check says so and names the equations left unsatisfied.
TEST(ExampleModelsTest, ConflictingRedundantJointsAreRefusedWithTheEquationsNamed) {
  model::Model m = model::LoadModel(kModels + "/four-bar-spatial-revolutes.yaml");
  model::Vector tilted;
  tilted.name = "ez_tilted";
  tilted.fixed = true;
  tilted.at = {model::Scalar(0.0), model::Scalar(std::sin(0.01)), model::Scalar(std::cos(0.01))};
  m.vectors.push_back(tilted);
  for (model::Constraint& c : m.constraints) {
    if (c.name == "joint_D") c.terms = {model::Operand{"ez_tilted", "", ""}};
  }
  const Diagnostics found = kinematics::CheckNumerics(m);
  ASSERT_TRUE(HasErrors(found));
  std::string errors;
  for (const Diagnostic& d : found) {
    if (d.severity == Diagnostic::Severity::kError) errors += d.Format("m.yaml") + "\n";
  }
  EXPECT_NE(errors.find("conflict"), std::string::npos) << errors;
  EXPECT_NE(errors.find("joint_D"), std::string::npos) << errors;
}

}  // namespace
}  // namespace gesim
