#include "gesim/core/diagnostic.h"

#include <gtest/gtest.h>

#include "gesim/core/error.h"

namespace gesim {
namespace {

TEST(DiagnosticTest, FormatsLikeACompiler) {
  Diagnostic d;
  d.line = 12;
  d.element = "crank";
  d.message = "unknown point 'Q'";
  d.hint = "declare it under points";
  EXPECT_EQ(d.Format("m.yaml"), "m.yaml:12: error: 'crank': unknown point 'Q'; declare it under points");
}

TEST(DiagnosticTest, HasErrorsIgnoresWarnings) {
  Diagnostics ds(1);
  ds[0].severity = Diagnostic::Severity::kWarning;
  EXPECT_FALSE(HasErrors(ds));
  ds.emplace_back();
  EXPECT_TRUE(HasErrors(ds));
}

TEST(ModelErrorTest, MessageCarriesFileAndLine) {
  ModelError e("m.yaml", 7, "g1", "group is not square");
  EXPECT_STREQ(e.what(), "m.yaml:7: error: group is not square");
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.element(), "g1");
}

}  // namespace
}  // namespace gesim
