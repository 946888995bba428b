#include "gesim/exec/backend_choice.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/exec/mechanism_workload.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/mechanisms/mechanisms.h"

namespace gesim::exec {
namespace {

std::string UsageMessage(const std::vector<std::string>& texts) {
  try {
    BackendChoice::Parse(texts);
  } catch (const ArgumentError& e) {
    return e.what();
  }
  return "";
}

// The Stewart platform: one terminal group (the platform) and six structural ones (the legs),
// as a kinematics::System and as the executor's GroupNode list.
class BackendChoiceTest : public ::testing::Test {
 protected:
  BackendChoiceTest()
      : system_(kinematics::System::Compile(mechanisms::MakeMechanism("stewart"))),
        groups_(GroupNodes(system_)) {
    for (const auto& g : groups_) (g.terminal ? terminal_ : structural_).push_back(g.name);
  }
  const GroupNode& Group(const std::string& name) const {
    for (const auto& g : groups_) {
      if (g.name == name) return g;
    }
    throw std::logic_error("no group " + name);
  }
  const kinematics::GroupInfo& Info(const std::string& name) const {
    for (const auto& g : system_.groups()) {
      if (g.name == name) return g;
    }
    throw std::logic_error("no group " + name);
  }
  kinematics::System system_;
  std::vector<GroupNode> groups_;
  std::vector<std::string> terminal_, structural_;
};

TEST_F(BackendChoiceTest, TheStewartPlatformHasBothGroupClasses) {
  ASSERT_EQ(terminal_.size(), 1u);
  ASSERT_EQ(structural_.size(), 6u);
}

TEST_F(BackendChoiceTest, DefaultIsDenseSmallForEveryGroup) {
  const BackendChoice none = BackendChoice::Parse({});
  EXPECT_EQ(none.Assign(groups_), std::vector<std::string>(7, "dense-small"));
  EXPECT_EQ(none.Assign(system_), std::vector<std::string>(7, "dense-small"));
  EXPECT_EQ(none.ToString(), "dense-small");
}

// "auto" is a backend name like the others (found by the registry, not listed among its
// backends): per class or per group, and its solvers choose their backend when first factorised.
TEST_F(BackendChoiceTest, AutoIsChosenLikeAnyBackend) {
  const BackendChoice c = BackendChoice::Parse({"auto,terminal=dense-small"});
  EXPECT_EQ(c.ToString(), "auto,terminal=dense-small");
  std::vector<std::string> expected(7, "auto");
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    if (groups_[g].terminal) expected[g] = "dense-small";
  }
  EXPECT_EQ(c.Assign(groups_), expected);
  kinematics::Simulation sim(system_, c.Factory());
  ASSERT_TRUE(sim.Initialise().ok());
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    // Every group of this Stewart platform is small (12 or 15 unknowns): dense-small either way.
    EXPECT_EQ(sim.solver(static_cast<int>(g)).name(), "dense-small");
  }
}

// Any DAG, not only a mechanism's: a hand-made list (as a synthetic scenario gives).
TEST_F(BackendChoiceTest, WorksOnAnyGroupList) {
  std::vector<GroupNode> dag(3);
  dag[0].name = "T";
  dag[0].terminal = true;
  dag[1].name = "SG1";
  dag[1].predecessors = {0};
  dag[2].name = "SG2";
  dag[2].predecessors = {0};
  const BackendChoice c = BackendChoice::Parse({"terminal=dense-small"});
  c.Validate(dag);
  EXPECT_EQ(c.Assign(dag), std::vector<std::string>(3, "dense-small"));
  EXPECT_THROW(BackendChoice::Parse({"SG3=dense-small"}).Validate(dag), ArgumentError);
  BackendChoice::Parse({"SG2=dense-small"}).Validate(dag);
}

#ifdef GESIM_HAVE_KLU
TEST_F(BackendChoiceTest, OneNameForEveryGroup) {
  const BackendChoice all = BackendChoice::Parse({"sparse-klu"});
  EXPECT_EQ(all.Assign(groups_), std::vector<std::string>(7, "sparse-klu"));
}

TEST_F(BackendChoiceTest, GroupBeatsClassBeatsAll) {
  const std::string leg = structural_.front();
  const BackendChoice c =
      BackendChoice::Parse({"structural=sparse-klu, dense-small", leg + "=dense-small"});
  c.Validate(groups_);
  EXPECT_EQ(c.BackendFor(Group(terminal_.front())), "dense-small");  // the bare name
  EXPECT_EQ(c.BackendFor(Group(leg)), "dense-small");                // its own entry
  for (std::size_t i = 1; i < structural_.size(); ++i) {
    EXPECT_EQ(c.BackendFor(Group(structural_[i])), "sparse-klu") << structural_[i];
  }
  const BackendChoice t = BackendChoice::Parse({"terminal=sparse-klu"});
  EXPECT_EQ(t.BackendFor(Group(terminal_.front())), "sparse-klu");
  EXPECT_EQ(t.BackendFor(Group(leg)), "dense-small");
  // The text round-trips.
  EXPECT_EQ(BackendChoice::Parse({c.ToString()}).Assign(groups_), c.Assign(groups_));
  // The kinematics helpers agree with the group-list forms.
  EXPECT_EQ(c.Assign(system_), c.Assign(groups_));
}

TEST_F(BackendChoiceTest, FactoryMakesTheChosenSolvers) {
  const BackendChoice c = BackendChoice::Parse({"terminal=sparse-klu"});
  const kinematics::SolverFactory factory = c.Factory();
  const linalg::SparsityPattern pattern;  // the factory does not look at it
  EXPECT_EQ(factory(Info(terminal_.front()), pattern)->name(), "sparse-klu");
  EXPECT_EQ(factory(Info(structural_.front()), pattern)->name(), "dense-small");
  // A bare NAME reaches every group through the factory, the last structural one included.
  EXPECT_EQ(
      BackendChoice::Parse({"sparse-klu"}).Factory()(Info(structural_.back()), pattern)->name(),
      "sparse-klu");
}
#endif

TEST_F(BackendChoiceTest, UnknownBackendIsAArgumentErrorListingTheRegisteredOnes) {
  const std::string message = UsageMessage({"terminal=no-such-lib"});
  EXPECT_NE(message.find("no-such-lib"), std::string::npos) << message;
  for (const auto& b : linalg::BackendRegistry::Instance().backends()) {
    EXPECT_NE(message.find(b.name), std::string::npos) << message;
  }
  // A known backend that is not built says why.
  for (const auto& m : linalg::BackendRegistry::Instance().missing()) {
    const std::string why = UsageMessage({m.name});
    EXPECT_NE(why.find(m.reason), std::string::npos) << why;
  }
}

TEST_F(BackendChoiceTest, BadSyntaxIsAArgumentError) {
  EXPECT_NE(UsageMessage({""}), "");
  EXPECT_NE(UsageMessage({"dense-small,"}), "");
  EXPECT_NE(UsageMessage({"=dense-small"}), "");
  EXPECT_NE(UsageMessage({"terminal="}), "");
  EXPECT_NE(UsageMessage({"terminal=dense-small,terminal=dense-small"}), "");
  EXPECT_NE(UsageMessage({"dense-small", "dense-small"}), "");
}

TEST_F(BackendChoiceTest, UnknownGroupIsAArgumentErrorListingTheGroups) {
  const BackendChoice c = BackendChoice::Parse({"nowhere=dense-small"});
  for (int form = 0; form < 2; ++form) {
    try {
      if (form == 0) {
        c.Validate(groups_);
      } else {
        c.Validate(system_);
      }
      FAIL() << "no error";
    } catch (const ArgumentError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("nowhere"), std::string::npos) << message;
      EXPECT_NE(message.find(structural_.front()), std::string::npos) << message;
    }
  }
}

}  // namespace
}  // namespace gesim::exec
