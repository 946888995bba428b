#include "new_model.h"

#include <gtest/gtest.h>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_writer.h"

namespace gesim::studio {
namespace {

TEST(NewModel, ChoicesAreEmptyTheRegistryAndTheScenario) {
  const QStringList choices = NewModelChoices();
  ASSERT_EQ(choices.size(), static_cast<qsizetype>(mechanisms::BuiltInMechanisms().size() + 2));
  EXPECT_EQ(choices.front(), kEmptyChoice);
  EXPECT_EQ(choices.back(), kScenarioChoice);
  EXPECT_TRUE(choices.contains("stewart"));
}

TEST(NewModel, AMechanismIsWhatGesimNewMakes) {
  EXPECT_EQ(model::WriteModelText(MakeNewModel("stewart")),
            model::WriteModelText(mechanisms::MakeMechanism("stewart")));
  EXPECT_TRUE(MakeNewModel("scenario").is_synthetic());
  EXPECT_TRUE(MakeNewModel(kEmptyChoice).groups.empty());
  EXPECT_THROW(MakeNewModel("no-such-mechanism"), ArgumentError);
}

}  // namespace
}  // namespace gesim::studio
