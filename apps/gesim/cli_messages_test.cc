#include "cli_messages.h"

#include <gtest/gtest.h>

#include <string>

#include "gesim/bench/tuning_benchmark.h"
#include "gesim/core/argument_error.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/output/progress.h"

namespace gesim::cli {
namespace {

std::string CliTextOf(const std::string& backend_text) {
  try {
    exec::BackendChoice::Parse({backend_text});
  } catch (const ArgumentError& e) {
    EXPECT_EQ(e.reason(), "backend-choice");
    // The library's own text names the choice, never the option.
    EXPECT_EQ(std::string(e.what()).find("--backend"), std::string::npos) << e.what();
    return InCliTerms(e);
  }
  ADD_FAILURE() << "'" << backend_text << "' parsed";
  return "";
}

TEST(CliMessagesTest, BackendChoiceErrorsReadAsTheOptionWithItsSyntax) {
  EXPECT_EQ(CliTextOf("terminal=dense-small,,structural=dense-small"),
            "--backend: empty entry in 'terminal=dense-small,,structural=dense-small'; write "
            "--backend NAME, --backend terminal=NAME,structural=NAME or --backend GROUP=NAME "
            "(see 'gesim backends' for the names)");
  const std::string unknown = CliTextOf("no-such-backend");
  EXPECT_EQ(unknown.rfind("--backend: ", 0), 0u) << unknown;
  EXPECT_NE(unknown.find("no-such-backend"), std::string::npos) << unknown;
}

TEST(CliMessagesTest, OtherReasonsKeepTheLibrarysText) {
  EXPECT_EQ(InCliTerms(ArgumentError("unknown mode 'x'", "unknown-mode")), "unknown mode 'x'");
  EXPECT_EQ(InCliTerms(ArgumentError("backend choice: odd", "")), "backend choice: odd");
}

// What `run` throws, in the CLI's words; the library's own text must name no flag.
template <typename F>
std::string CliTextOfCall(F run) {
  try {
    run();
  } catch (const ArgumentError& e) {
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
    return InCliTerms(e);
  }
  ADD_FAILURE() << "no ArgumentError";
  return "";
}

std::string BenchText(void (*change)(bench::TuningBenchmarkOptions*)) {
  bench::TuningBenchmarkOptions o;
  change(&o);
  return CliTextOfCall([&] { bench::CheckBenchmarkOptions(o); });
}

TEST(CliMessagesTest, TuningBenchmarkErrorsNameTheOptions) {
  EXPECT_EQ(BenchText([](bench::TuningBenchmarkOptions* o) { o->steps = 0; }),
            "gesim bench tuning: --steps must be at least 1");
  EXPECT_EQ(BenchText([](bench::TuningBenchmarkOptions* o) { o->repetitions = 0; }),
            "gesim bench tuning: --repetitions must be at least 1");
  EXPECT_EQ(BenchText([](bench::TuningBenchmarkOptions* o) { o->training_repetitions = 0; }),
            "gesim bench tuning: --training-repetitions must be at least 1");
  EXPECT_EQ(BenchText([](bench::TuningBenchmarkOptions* o) { o->training_passes = 0; }),
            "gesim bench tuning: --training-passes must be at least 1");
  EXPECT_EQ(BenchText([](bench::TuningBenchmarkOptions* o) { o->train_sizes = {}; }),
            "gesim bench tuning: --train-sizes needs a list");
  EXPECT_EQ(BenchText([](bench::TuningBenchmarkOptions* o) { o->validate_sparsities = {100}; }),
            "gesim bench tuning: --validate-sparsities values are 0 to 99, not 100");
  const std::string disjoint =
      BenchText([](bench::TuningBenchmarkOptions* o) { o->validate_groups = {4}; });
  EXPECT_EQ(disjoint.rfind("gesim bench tuning: the validation group count 4 is also", 0), 0u)
      << disjoint;
}

TEST(CliMessagesTest, ProgressStyleErrorsNameTheOption) {
  EXPECT_EQ(CliTextOfCall([] { output::ParseProgressStyle("json"); }),
            "unknown progress style 'json'; use --progress=bar, --progress=jsonl or "
            "--progress=none");
}

TEST(CliMessagesTest, MechanismParameterErrorsNameTheOptions) {
  const std::string unknown = CliTextOfCall([] {
    mechanisms::MakeMechanism("slider-crank", {{"wobble", "1"}});
  });
  EXPECT_EQ(unknown.rfind("slider-crank: unknown parameter --wobble; the parameters of "
                          "slider-crank are --",
                          0),
            0u)
      << unknown;
  EXPECT_NE(unknown.find(", --rod"), std::string::npos) << unknown;
  EXPECT_EQ(unknown.find("--, "), std::string::npos) << unknown;
  const std::string bad = CliTextOfCall([] {
    mechanisms::MakeMechanism("slider-crank", {{"rod", "1' for x"}});
  });
  EXPECT_EQ(bad.rfind("slider-crank: bad value '1' for x' for --rod (", 0), 0u) << bad;
  EXPECT_NE(bad.find("expected a number"), std::string::npos) << bad;
}

}  // namespace
}  // namespace gesim::cli
