#include "gesim/model/model_check_run_sections.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "gesim/model/model_check.h"

namespace gesim::model {
namespace {

// The messages of `d`, in order.
std::vector<std::string> Messages(const Diagnostics& d) {
  std::vector<std::string> out;
  for (const Diagnostic& x : d) out.push_back(x.message);
  return out;
}

TEST(CheckRunSections, DefaultSectionsAreClean) {
  const Model m;
  StructureReport report;
  CheckScripts(m, report);
  CheckConfig(m, report);
  EXPECT_TRUE(report.Finish().empty());
}

TEST(CheckRunSections, ScriptsThreadPairsAgainstMaxThreads) {
  Model m;
  m.scripts.max_threads = 2;
  m.scripts.threads = {{1, 1}, {0, 1}, {2, 2}};
  m.scripts.key_where["threads[2]"] = {9, 5};
  StructureReport report;
  CheckScripts(m, report);
  const Diagnostics d = report.Finish();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].message, "threads '0x1' needs at least 1 explicit and 1 implicit thread");
  EXPECT_EQ(d[1].message, "threads '2x2' uses 4 threads, more than maxThreads 2");
  EXPECT_EQ(d[1].line, 9);
}

TEST(CheckRunSections, ConfigGpusNeedExplicitThreads) {
  Model m;
  m.config.mode = "fast";
  m.config.gpus = 2;
  m.config.explicit_threads = 1;
  StructureReport report;
  CheckConfig(m, report);
  const std::vector<std::string> messages = Messages(report.Finish());
  ASSERT_EQ(messages.size(), 2u);
  EXPECT_EQ(messages[0], "unknown mode 'fast'");
  EXPECT_NE(messages[1].find("gpus: 2 needs as many explicit threads"), std::string::npos);
}

TEST(CheckRunSections, SyntheticSizesAgainstTheLimit) {
  Model m;
  Scenario& sc = m.scenario.emplace();
  sc.dim_t = kMaxSyntheticDimension + 1;
  StructureReport report;
  CheckScenario(m, report);
  const std::vector<std::string> messages = Messages(report.Finish());
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_EQ(messages[0], "dimT must be from 1 to 20000, not 20001");
  // CheckStructure runs the same check on a synthetic model.
  const std::vector<std::string> all = Messages(CheckStructure(m));
  EXPECT_NE(std::find(all.begin(), all.end(), messages[0]), all.end());
}

}  // namespace
}  // namespace gesim::model
