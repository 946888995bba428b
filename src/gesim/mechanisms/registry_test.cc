#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/core/diagnostic.h"
#include "gesim/core/error.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/mechanisms/testing/trajectory.h"
#include "gesim/model/model_check.h"
#include "gesim/model/model_reader.h"
#include "gesim/model/model_writer.h"

namespace gesim::mechanisms {
namespace {

TEST(Registry, ListsTheFiveMechanismsWithDocumentedParameters) {
  std::vector<std::string> names;
  for (const MechanismInfo& info : BuiltInMechanisms()) {
    names.push_back(info.name);
    EXPECT_FALSE(info.description.empty()) << info.name;
    std::set<std::string> seen;
    for (const ParameterSpec& spec : info.parameters) {
      EXPECT_TRUE(seen.insert(spec.name).second) << info.name << ": duplicate " << spec.name;
      EXPECT_FALSE(spec.description.empty()) << info.name << " --" << spec.name;
      EXPECT_FALSE(spec.default_value.empty()) << info.name << " --" << spec.name;
    }
    EXPECT_EQ(seen.count("t-end"), 1u) << info.name;
    EXPECT_EQ(seen.count("t-incr"), 1u) << info.name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"stewart", "four-bar", "n-four-bar", "slider-crank",
                                             "truck"}));
}

// The help texts are shown by every front end (the CLI, the studio, the Python module), so they
// name a parameter as "drive = legs", never as one front end's flag ("--drive legs").
TEST(Registry, HelpTextsNameParametersWithoutCliFlags) {
  auto flag = [](const std::string& text) {
    for (size_t at = text.find("--"); at != std::string::npos; at = text.find("--", at + 1)) {
      if (at + 2 < text.size() && std::isalpha(static_cast<unsigned char>(text[at + 2]))) {
        return true;
      }
    }
    return false;
  };
  for (const MechanismInfo& info : BuiltInMechanisms()) {
    EXPECT_FALSE(flag(info.description)) << info.name << ": " << info.description;
    for (const ParameterSpec& spec : info.parameters) {
      EXPECT_FALSE(flag(spec.description))
          << info.name << " " << spec.name << ": " << spec.description;
    }
  }
  const MechanismInfo stewart = BuiltInMechanisms().front();
  ASSERT_EQ(stewart.name, "stewart");
  EXPECT_NE(stewart.description.find("(drive = legs, forward kinematics)"), std::string::npos)
      << stewart.description;
}

// docs/mechanisms.md documents every parameter of every mechanism with its default, in the
// mechanism's own section: a parameter added or changed in code must reach the manual.
TEST(Registry, TheManualListsEveryParameterWithItsDefault) {
  std::ifstream file(std::string(GESIM_SOURCE_DIR) + "/docs/mechanisms.md");
  ASSERT_TRUE(file) << "docs/mechanisms.md not found";
  std::stringstream buffer;
  buffer << file.rdbuf();
  const std::string doc = buffer.str();
  for (const MechanismInfo& info : BuiltInMechanisms()) {
    const size_t begin = doc.find("\n## " + info.name + " ");
    ASSERT_NE(begin, std::string::npos) << "no section for " << info.name;
    const size_t end = doc.find("\n## ", begin + 1);
    const std::string section = doc.substr(begin, end - begin);
    for (const ParameterSpec& spec : info.parameters) {
      const std::string row = "| `--" + spec.name + "` | `" + spec.default_value + "` |";
      EXPECT_NE(section.find(row), std::string::npos) << info.name << ": missing " << row;
    }
    EXPECT_NE(section.find("gesim new " + info.name), std::string::npos) << info.name;
  }
}

std::string UsageMessage(const std::string& name, const std::map<std::string, std::string>& p) {
  try {
    MakeMechanism(name, p);
  } catch (const ArgumentError& e) {
    return e.what();
  }
  return "(no ArgumentError)";
}

TEST(Registry, RejectsUnknownMechanismsParametersAndBadValuesNamingThem) {
  const std::string unknown_mechanism = UsageMessage("hexapod", {});
  EXPECT_NE(unknown_mechanism.find("'hexapod'"), std::string::npos) << unknown_mechanism;
  EXPECT_NE(unknown_mechanism.find("stewart, four-bar"), std::string::npos) << unknown_mechanism;

  const std::string unknown_parameter = UsageMessage("four-bar", {{"wobble", "1"}});
  EXPECT_NE(unknown_parameter.find("'wobble'"), std::string::npos) << unknown_parameter;
  EXPECT_NE(unknown_parameter.find("coupler"), std::string::npos) << unknown_parameter;

  const std::string bad_number = UsageMessage("stewart", {{"base-radius", "1.0m"}});
  EXPECT_NE(bad_number.find("base-radius"), std::string::npos) << bad_number;
  EXPECT_NE(bad_number.find("'1.0m'"), std::string::npos) << bad_number;

  const std::string bad_choice = UsageMessage("stewart", {{"drive", "both"}});
  EXPECT_NE(bad_choice.find("drive"), std::string::npos) << bad_choice;
  EXPECT_NE(bad_choice.find("pose, legs"), std::string::npos) << bad_choice;
  for (const std::string& m : {unknown_mechanism, unknown_parameter, bad_number, bad_choice}) {
    EXPECT_EQ(m.find("--"), std::string::npos) << m;  // no command-line syntax in the library
  }

  for (const MechanismInfo& info : BuiltInMechanisms()) {
    EXPECT_THROW(MakeMechanism(info.name, {{"t-incr", "0"}}), ArgumentError) << info.name;
    EXPECT_THROW(MakeMechanism(info.name, {{"t-end", "-1"}}), ArgumentError) << info.name;
    EXPECT_THROW(MakeMechanism(info.name, {{"t-incr", "2"}}), ArgumentError) << info.name;
    EXPECT_THROW(MakeMechanism(info.name, {{"t-end", "inf"}}), ArgumentError) << info.name;
  }
}

struct Case {
  std::string label;
  std::string mechanism;
  std::map<std::string, std::string> parameters;
};

// ctest lists the case by its label, not as a byte dump.
void PrintTo(const Case& c, std::ostream* os) { *os << c.label; }

class EveryMechanism : public ::testing::TestWithParam<Case> {};

TEST_P(EveryMechanism, PassesTheStructuralCheckAndRoundTripsThroughYaml) {
  const model::Model m = MakeMechanism(GetParam().mechanism, GetParam().parameters);
  const Diagnostics diagnostics = model::CheckStructure(m);
  for (const Diagnostic& d : diagnostics) ADD_FAILURE() << d.Format("<generated>");
  const std::string text = model::WriteModelText(m);
  const model::ReadResult back = model::ReadModelText(text, "<generated>");
  for (const Diagnostic& d : back.diagnostics) ADD_FAILURE() << d.Format("<generated>");
  EXPECT_TRUE(model::SameModel(m, back.model));
}

TEST_P(EveryMechanism, StartsAssembledKeepsItsConstraintsAndHasConsistentDerivatives) {
  const model::Model m = MakeMechanism(GetParam().mechanism, GetParam().parameters);
  const kinematics::System system = kinematics::System::Compile(m);
  // The initial guesses are the closed-form assembly at t = 0: Newton has nothing to move.
  {
    kinematics::Simulation sim(system);
    ASSERT_TRUE(sim.Initialise().ok());
    for (size_t j = 0; j < system.coordinates().size(); ++j) {
      ASSERT_NEAR(sim.positions()[j], system.coordinates()[j].initial, 1e-12)
          << system.coordinates()[j].name;
    }
  }
  const testing::Trajectory tr = testing::Record(system);
  ASSERT_EQ(tr.q.size(), static_cast<size_t>(std::lround(system.settings().t_end.value /
                                                         system.settings().t_incr.value)) +
                             1);
  EXPECT_LE(tr.max_residual, 1e-10);
  testing::ExpectFiniteDifferencesAgree(system, tr);
}

INSTANTIATE_TEST_SUITE_P(
    BuiltIn, EveryMechanism,
    ::testing::Values(Case{"stewart", "stewart", {}},
                      Case{"stewart_legs", "stewart", {{"drive", "legs"}}},
                      Case{"four_bar_open", "four-bar", {}},
                      Case{"four_bar_crossed", "four-bar", {{"assembly", "crossed"}}},
                      Case{"n_four_bar", "n-four-bar", {}},
                      Case{"slider_crank", "slider-crank", {}},
                      Case{"slider_crank_spatial", "slider-crank", {{"spatial", "true"}}},
                      Case{"truck", "truck", {}}),
    [](const ::testing::TestParamInfo<Case>& c) { return c.param.label; });

}  // namespace
}  // namespace gesim::mechanisms
