#include "gesim/run/model_check_sequence.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "gesim/core/error.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_writer.h"

namespace gesim::run {
namespace {

std::string CrankText() { return model::WriteModelText(mechanisms::MakeMechanism("slider-crank")); }

TEST(ModelCheckSequenceTest, AWrittenMechanismChecksCoherentAndReadsBack) {
  const CheckedModel checked = CheckModelText(CrankText(), "crank.yaml");
  EXPECT_TRUE(checked.coherent());
  EXPECT_EQ(model::WriteModelText(checked.model), CrankText());
}

TEST(ModelCheckSequenceTest, AReaderErrorStopsBeforeTheCoherenceCheck) {
  bool adjusted = false;
  CheckOptions options;
  options.adjust = [&](model::Model&) { adjusted = true; };
  const CheckedModel checked = CheckModelText("name: [unclosed", "bad.yaml", options);
  EXPECT_FALSE(checked.coherent());
  EXPECT_FALSE(adjusted);
}

TEST(ModelCheckSequenceTest, SettingsApplyBeforeTheCheckAndItsFindingsCount) {
  CheckOptions options;
  options.adjust = [](model::Model& m) { m.settings.t_incr = -1.0; };
  const CheckedModel checked = CheckModelText(CrankText(), "crank.yaml", options);
  EXPECT_FALSE(checked.coherent());
  EXPECT_EQ(checked.model.settings.t_incr.value, -1.0);
}

TEST(ModelCheckSequenceTest, TheCallerRefusesParametersTheFileLacks) {
  CheckOptions options;
  options.parameters = {{"no_such_parameter", 1.0}};
  options.check_parameters = [](const model::Model& m) {
    for (const auto& p : m.parameters) {
      if (p.name == "no_such_parameter") return;
    }
    throw std::invalid_argument("no_such_parameter");
  };
  EXPECT_THROW(CheckModelText(CrankText(), "crank.yaml", options), std::invalid_argument);
}

TEST(ModelCheckSequenceTest, AMissingFileIsAnInputError) {
  EXPECT_THROW(CheckModelFile("/nonexistent/model.yaml"), InputError);
}

}  // namespace
}  // namespace gesim::run
