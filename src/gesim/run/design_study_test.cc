#include "gesim/run/design_study.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <system_error>

#include "gesim/core/argument_error.h"
#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"
#include "gesim/output/trajectory_csv.h"
#include "gesim/run/simple_run.h"
#include "gesim/run/study_testing.h"
#include "gesim/tuning/tuning_test_support.h"

namespace gesim::run {
namespace {

using tuning::FreshTestFolder;

constexpr const char* kSliderCrank = run::fixture::kCentredSliderCrank;  // study_testing.h

constexpr double kR = 0.1;
constexpr double kStep = 0.005;

StudySpec RodLengths() {
  StudySpec spec;
  spec.variations = {{"l", 0.055, 0.205, 16}};  // l = 0.055 + 0.01 k: r = 0.1 falls between
  return spec;
}

TEST(DesignStudy, TheRodStopsAssemblingWhereTheTriangleInequalitySays) {
  const DesignStudy study = DesignStudy::Prepare("centred.yaml", kSliderCrank, RodLengths());
  ASSERT_TRUE(study.base().coherent());
  ASSERT_EQ(study.variants().size(), 16u);
  StudyOptions options;
  options.out_dir = FreshTestFolder();
  const StudyOutcome outcome = RunStudy(study, options);
  ASSERT_FALSE(outcome.cancelled);
  ASSERT_EQ(outcome.table.rows.size(), 16u);
  for (const output::StudyRow& row : outcome.table.rows) {
    const double l = row.values[0];
    if (l < kR) {
      EXPECT_FALSE(row.assembled) << "l = " << l;
      EXPECT_EQ(row.group, "rod") << "l = " << l;
      const double t_star = std::asin(l / kR) / (2 * std::numbers::pi);
      // The first step past t* fails; Newton may give up a step or two early near the
      // singular position.
      EXPECT_GE(row.time, t_star - 2 * kStep) << "l = " << l;
      EXPECT_LE(row.time, t_star + kStep + 1e-12) << "l = " << l;
      EXPECT_TRUE(row.outputs.empty());
      EXPECT_FALSE(row.reason.empty());
    } else {
      EXPECT_TRUE(row.assembled) << "l = " << l << ": " << row.reason;
      ASSERT_EQ(row.outputs.size(), 1u);
      EXPECT_NEAR(row.outputs[0].max, l + kR, 1e-12);
      EXPECT_NEAR(row.outputs[0].min, l - kR, 1e-12);
      EXPECT_NEAR(row.outputs[0].final, l + kR, 1e-12);
      EXPECT_LT(row.max_residual, 1e-12);
    }
  }
  EXPECT_EQ(outcome.assembled, 11);
  EXPECT_EQ(outcome.failed, 5);
  EXPECT_TRUE(std::filesystem::is_regular_file(outcome.csv_path));
  EXPECT_TRUE(std::filesystem::is_regular_file(outcome.json_path));
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(options.out_dir) / ".running"));
}

TEST(DesignStudy, TheTableIsTheSameWhateverTheThreads) {
  const DesignStudy study = DesignStudy::Prepare("centred.yaml", kSliderCrank, RodLengths());
  const std::string dir = FreshTestFolder();
  StudyOptions one;
  one.out_dir = dir + "/one";
  StudyOptions three = one;
  three.out_dir = dir + "/three";
  three.threads = 3;
  RunStudy(study, one);
  RunStudy(study, three);
  EXPECT_EQ(ReadFile(one.out_dir + "/study.csv"), ReadFile(three.out_dir + "/study.csv"));
  EXPECT_EQ(ReadFile(one.out_dir + "/study.json"), ReadFile(three.out_dir + "/study.json"));
}

TEST(DesignStudy, TheSeamGivesTheThreadedTable) {
  // What a distributed study does: run each variant by its index, anywhere, in any order, and
  // gather the rows; the table is RunStudy's.
  const DesignStudy study = DesignStudy::Prepare("centred.yaml", kSliderCrank, RodLengths());
  const std::string dir = FreshTestFolder();
  std::vector<output::StudyRow> rows;
  for (int k = static_cast<int>(study.variants().size()); k-- > 0;) {
    rows.push_back(study.RunVariant(k, {dir + "/v" + std::to_string(k), false, nullptr}).row);
  }
  StudyOptions options;
  options.out_dir = dir + "/threads";
  options.threads = 2;
  const StudyOutcome threaded = RunStudy(study, options);
  EXPECT_EQ(output::FormatStudyCsv(MakeStudyTable(study, rows)),
            output::FormatStudyCsv(threaded.table));
  WriteStudyTable(study, MakeStudyTable(study, rows), dir);
  EXPECT_EQ(ReadFile(dir + "/study.json"), ReadFile(threaded.json_path));
}

TEST(DesignStudy, PrepareAndFinishAreRunStudysTwoEnds) {
  // What a caller that hands variants out its own way does: prepare the folder (an earlier
  // table and DIR/variants gone), run each variant under the folder it names, finish.
  const DesignStudy study = DesignStudy::Prepare("centred.yaml", kSliderCrank, RodLengths());
  const std::string dir = FreshTestFolder();
  StudyOptions options;
  options.out_dir = dir + "/own";
  std::filesystem::create_directories(options.out_dir + "/variants/3");
  WriteFileAtomically(options.out_dir + "/study.csv", "stale");
  StudyOutcome outcome;
  const std::string work = PrepareStudyFolder(options, &outcome);
  EXPECT_EQ(work, options.out_dir + "/.running");
  EXPECT_EQ(outcome.csv_path, options.out_dir + "/study.csv");
  EXPECT_FALSE(std::filesystem::exists(outcome.csv_path));
  EXPECT_FALSE(std::filesystem::exists(options.out_dir + "/variants"));
  std::vector<output::StudyRow> rows;
  for (const auto& v : study.variants()) {
    rows.push_back(
        study.RunVariant(v.index, {work + "/" + std::to_string(v.index), false, nullptr}).row);
  }
  FinishStudy(study, options, rows, &outcome);
  EXPECT_FALSE(std::filesystem::exists(work));
  StudyOptions serial;
  serial.out_dir = dir + "/serial";
  const StudyOutcome reference = RunStudy(study, serial);
  EXPECT_EQ(outcome.assembled, reference.assembled);
  EXPECT_EQ(outcome.failed, reference.failed);
  EXPECT_EQ(ReadFile(outcome.csv_path), ReadFile(reference.csv_path));
  EXPECT_EQ(ReadFile(outcome.json_path), ReadFile(reference.json_path));
  StudyOptions kept = options;
  kept.trajectories = true;
  EXPECT_EQ(PrepareStudyFolder(kept, &outcome), options.out_dir + "/variants");
}

TEST(DesignStudy, AVariantsExtremesAreThoseOfItsTrajectory) {
  StudySpec spec;
  spec.variations = {{"l", 0.3, 0.4, 2}, {"tIncr", 0.01, 0.02, 2}};
  const DesignStudy study = DesignStudy::Prepare("centred.yaml", kSliderCrank, spec);
  StudyOptions options;
  options.out_dir = FreshTestFolder();
  options.trajectories = true;
  const StudyOutcome outcome = RunStudy(study, options);
  ASSERT_EQ(outcome.table.rows.size(), 4u);
  for (const auto& row : outcome.table.rows) {
    ASSERT_TRUE(row.assembled);
    const auto table = output::ReadTrajectoryCsv(options.out_dir + "/variants/" +
                                                 std::to_string(row.variant) + "/trajectory.csv");
    const auto& piston = table.columns[static_cast<std::size_t>(table.Find("q:piston"))];
    // tIncr, the second quantity, sets the rows: 1 / tIncr steps and the initial row.
    EXPECT_EQ(piston.size(), static_cast<std::size_t>(std::lround(1.0 / row.values[1])) + 1);
    EXPECT_EQ(row.outputs[0].min, *std::min_element(piston.begin(), piston.end()));
    EXPECT_EQ(row.outputs[0].max, *std::max_element(piston.begin(), piston.end()));
    EXPECT_EQ(row.outputs[0].final, piston.back());
  }
}

TEST(DesignStudy, AVariantOutsideAnOutputsLimitsFailsWhenItFirstLeavesThem) {
  // With l = 0.3 the piston x(t) = r cos + sqrt(l^2 - r^2 sin^2) falls from 0.4 at t = 0 to 0.2
  // at t = 0.5, so the limit piston >= 0.25 is first left where x(t) = 0.25.
  StudySpec spec;
  spec.variations = {{"l", 0.3, 0.3, 1}};
  spec.limits = {ParseOutputLimit("piston=0.25:1")};
  const DesignStudy study = DesignStudy::Prepare("centred.yaml", kSliderCrank, spec);
  const VariantOutcome v = study.RunVariant(0, {FreshTestFolder() + "/0", false, nullptr});
  EXPECT_FALSE(v.row.assembled);
  EXPECT_EQ(v.row.kind, "limit");
  EXPECT_EQ(v.row.group, "");
  ASSERT_EQ(v.row.outputs.size(), 1u);  // the extremes stay
  EXPECT_NEAR(v.row.outputs[0].min, 0.2, 1e-12);
  // The closed-form crossing, by bisection on x(t) - 0.25 over [0, 0.5] (x falls there).
  const auto x = [](double t) {
    const double a = 2 * std::numbers::pi * t;
    return kR * std::cos(a) + std::sqrt(0.09 - kR * kR * std::sin(a) * std::sin(a));
  };
  double lo = 0.0, hi = 0.5;
  for (int i = 0; i < 60; ++i) (x((lo + hi) / 2) > 0.25 ? lo : hi) = (lo + hi) / 2;
  EXPECT_GE(v.row.time, lo);  // the first recorded time past the crossing
  EXPECT_LT(v.row.time, lo + kStep + 1e-12);
  EXPECT_NE(v.row.reason.find("piston"), std::string::npos) << v.row.reason;

  spec.limits = {ParseOutputLimit("piston=0.1:0.5")};  // always inside: assembled
  const VariantOutcome inside = DesignStudy::Prepare("centred.yaml", kSliderCrank, spec)
                                    .RunVariant(0, {FreshTestFolder() + "/1", false, nullptr});
  EXPECT_TRUE(inside.row.assembled) << inside.row.reason;

  spec.limits = {{"valve", 0, 1}};
  EXPECT_THROW(DesignStudy::Prepare("centred.yaml", kSliderCrank, spec), ArgumentError);
  EXPECT_THROW(ParseOutputLimit("piston=1"), ArgumentError);
  EXPECT_THROW(ParseOutputLimit("piston=2:1"), ArgumentError);
  EXPECT_THROW(ParseOutputLimit("=0:1"), ArgumentError);
}

// The backends a variant's summary.json records, group by group ("choice" marks auto's).
std::vector<std::string> VariantBackends(const DesignStudy& study, const std::string& dir) {
  const VariantOutcome v = study.RunVariant(0, {dir, true, nullptr});
  EXPECT_TRUE(v.row.assembled) << v.row.reason;
  const auto summary = nlohmann::json::parse(ReadFile(dir + "/summary.json"));
  std::vector<std::string> out;
  for (const auto& b : summary["configuration"]["backends"]) {
    out.push_back(b["backend"].get<std::string>() + (b.contains("choice") ? " (auto)" : ""));
  }
  return out;
}

TEST(DesignStudy, AutoIsResolvedOnceOnTheBaseModelAndEveryVariantRunsItsChoice) {
  StudySpec spec;
  spec.variations = {{"l", 0.3, 0.3, 1}};
  // What a direct run of the base model with auto (gesim run's default) chooses, group by group.
  const tuning::RunnableModel base = tuning::RunnableModel::Compile(
      CheckModelText(kSliderCrank, "centred.yaml").model, "centred.yaml");
  SimpleRunOptions direct;
  direct.configuration = SimpleConfiguration(base, {});
  direct.write_files = false;
  const std::vector<std::string> chosen = RunSimple(base, direct).result.chosen_backends;
  ASSERT_EQ(chosen.size(), 2u);
  const std::string resolved = "crank=" + chosen[0] + ",rod=" + chosen[1];
  const DesignStudy none = DesignStudy::Prepare("centred.yaml", kSliderCrank, spec);
  EXPECT_EQ(none.backends(), std::vector<std::string>{resolved});
  // The variants run the resolved backends, not auto (summary.json marks auto's "choice").
  EXPECT_EQ(VariantBackends(none, FreshTestFolder() + "/none"), chosen);
  std::string configured = kSliderCrank;
  configured += "config: {backend: auto}\n";
  EXPECT_EQ(DesignStudy::Prepare("centred.yaml", configured, spec).backends(),
            std::vector<std::string>{resolved});
  spec.backends = {"auto"};
  EXPECT_EQ(DesignStudy::Prepare("centred.yaml", kSliderCrank, spec).backends(),
            std::vector<std::string>{resolved});
  // A named backend stays; auto for one group is resolved for that group only.
  spec.backends = {"sparse-klu"};
  const DesignStudy klu = DesignStudy::Prepare("centred.yaml", kSliderCrank, spec);
  EXPECT_EQ(klu.backends(), std::vector<std::string>{"crank=sparse-klu,rod=sparse-klu"});
  EXPECT_EQ(VariantBackends(klu, FreshTestFolder() + "/klu"),
            (std::vector<std::string>{"sparse-klu", "sparse-klu"}));
  spec.backends = {"crank=sparse-klu,rod=auto"};
  EXPECT_EQ(DesignStudy::Prepare("centred.yaml", kSliderCrank, spec).backends(),
            std::vector<std::string>{"crank=sparse-klu,rod=" + chosen[1]});
  spec.backends = {"valve=auto"};  // no such group: refused before any variant runs
  EXPECT_THROW(DesignStudy::Prepare("centred.yaml", kSliderCrank, spec), ArgumentError);
  spec.backends = {"no-such-backend"};
  EXPECT_THROW(DesignStudy::Prepare("centred.yaml", kSliderCrank, spec), ArgumentError);
}

TEST(DesignStudy, AnIncoherentVariantIsAFailedRow) {
  StudySpec spec;
  spec.variations = {{"tIncr", -0.01, 0.01, 2}};
  const DesignStudy study = DesignStudy::Prepare("centred.yaml", kSliderCrank, spec);
  const VariantOutcome bad = study.RunVariant(0, {FreshTestFolder() + "/0", false, nullptr});
  EXPECT_FALSE(bad.row.assembled);
  EXPECT_EQ(bad.row.kind, "incoherent");
  EXPECT_NE(bad.row.reason.find("centred.yaml"), std::string::npos) << bad.row.reason;
  const VariantOutcome good = study.RunVariant(1, {FreshTestFolder() + "/1", false, nullptr});
  EXPECT_TRUE(good.row.assembled) << good.row.reason;
  EXPECT_FALSE(std::filesystem::exists(FreshTestFolder() + "/1"));  // not kept
}

TEST(DesignStudy, ACancelledStudyWritesNoTableAndLeavesNoStaleOne) {
  const DesignStudy study = DesignStudy::Prepare("centred.yaml", kSliderCrank, RodLengths());
  const std::string dir = FreshTestFolder();
  WriteFileAtomically(dir + "/study.csv", "stale");
  std::atomic<bool> cancel{true};
  StudyOptions options;
  options.out_dir = dir;
  options.cancel = &cancel;
  const StudyOutcome outcome = RunStudy(study, options);
  EXPECT_TRUE(outcome.cancelled);
  EXPECT_FALSE(std::filesystem::exists(dir + "/study.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/study.json"));
}

TEST(DesignStudy, ACancelDuringTheStudyStopsItBetweenVariants) {
  const DesignStudy study = DesignStudy::Prepare("centred.yaml", kSliderCrank, RodLengths());
  std::atomic<bool> cancel{false};
  StudyOptions options;
  options.out_dir = FreshTestFolder();
  options.cancel = &cancel;
  int seen = 0;
  options.on_variant = [&](int done, int, const output::StudyRow&) {
    seen = done;
    if (done == 3) cancel = true;
  };
  const StudyOutcome outcome = RunStudy(study, options);
  EXPECT_TRUE(outcome.cancelled);
  EXPECT_EQ(seen, 3);  // one thread: nothing ran after the cancel
  EXPECT_FALSE(std::filesystem::exists(outcome.csv_path));
  EXPECT_FALSE(std::filesystem::exists(options.out_dir + "/.running"));
}

TEST(DesignStudy, AFolderWhereTheTableGoesIsRefusedBeforeAnyVariantRuns) {
  const DesignStudy study = DesignStudy::Prepare("centred.yaml", kSliderCrank, RodLengths());
  StudyOptions options;
  options.out_dir = FreshTestFolder();
  std::filesystem::create_directories(options.out_dir + "/study.json");
  int ran = 0;
  options.on_variant = [&](int, int, const output::StudyRow&) { ++ran; };
  EXPECT_THROW(RunStudy(study, options), InputError);
  EXPECT_EQ(ran, 0);
  EXPECT_TRUE(std::filesystem::is_directory(options.out_dir + "/study.json"));  // the user's
}

TEST(DesignStudy, RefusesNamesThatAreNeitherParametersNorNumericSettings) {
  StudySpec spec;
  spec.variations = {{"q", 0, 1, 2}};
  try {
    DesignStudy::Prepare("centred.yaml", kSliderCrank, spec);
    FAIL() << "q was accepted";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("(r, l)"), std::string::npos) << e.what();
  }
  spec.variations = {{"onFailure", 0, 1, 2}};
  EXPECT_THROW(DesignStudy::Prepare("centred.yaml", kSliderCrank, spec), ArgumentError);
  spec.variations = {};
  EXPECT_THROW(DesignStudy::Prepare("centred.yaml", kSliderCrank, spec), ArgumentError);
}

TEST(DesignStudy, AMaxIterationsVariationMustGiveWholeNumbers) {
  const auto refusal = [](const StudySpec& spec) -> std::string {
    try {
      DesignStudy::Prepare("centred.yaml", kSliderCrank, spec);
    } catch (const ArgumentError& e) {
      EXPECT_EQ(e.reason(), "variation");
      return e.what();
    }
    return "";
  };
  StudySpec spec;
  spec.variations = {{"maxIterations", 1, 10, 3}};  // 1, 5.5, 10
  EXPECT_EQ(refusal(spec).rfind("variation 'maxIterations': ", 0), 0u) << refusal(spec);
  EXPECT_NE(refusal(spec).find("5.5"), std::string::npos) << refusal(spec);
  spec.design = Design::kLatinHypercube;
  spec.samples = 4;
  spec.variations = {{"maxIterations", 1, 10, 0}};
  EXPECT_EQ(refusal(spec).rfind("variation 'maxIterations': ", 0), 0u) << refusal(spec);
  // Whole values are studied, every variant assembling.
  spec = {};
  spec.variations = {{"maxIterations", 4, 10, 3}};  // 4, 7, 10
  const DesignStudy study = DesignStudy::Prepare("centred.yaml", kSliderCrank, spec);
  ASSERT_EQ(study.variants().size(), 3u);
  const VariantOutcome v = study.RunVariant(1, {FreshTestFolder() + "/0", false, nullptr});
  EXPECT_TRUE(v.row.assembled) << v.row.reason;
}

// The process's current address space, in bytes (VmSize).
rlim_t AddressSpace() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmSize:") {
      rlim_t kib = 0;
      status >> kib;
      return kib * 1024;
    }
    status.ignore(1 << 20, '\n');
  }
  return 0;
}

// Threads that cannot all start (an address-space limit that leaves room for a few 8 MiB
// stacks): the study stops and joins those that did, then rethrows; before, the joinable ones
// were destroyed, which calls std::terminate. In a child process, whose limit stays there.
TEST(DesignStudy, AThreadThatCannotStartStopsTheStudyWithoutTerminate) {
  // GCC names its sanitizers by macros, clang (the tsan and fuzz presets) by __has_feature.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "a sanitizer's shadow memory does not run under an address-space limit";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
  GTEST_SKIP() << "a sanitizer's shadow memory does not run under an address-space limit";
#endif
#endif
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const DesignStudy study = DesignStudy::Prepare("centred.yaml", kSliderCrank, RodLengths());
  StudyOptions options;
  options.out_dir = FreshTestFolder();
  options.threads = 16;
  const auto run = [&] {
    rlimit limit;
    limit.rlim_cur = AddressSpace() + (48u << 20);
    limit.rlim_max = RLIM_INFINITY;
    setrlimit(RLIMIT_AS, &limit);
    try {
      RunStudy(study, options);
    } catch (const std::system_error&) {
      std::_Exit(3);  // a thread could not start: rethrown, nothing left running
    } catch (...) {
      std::_Exit(4);
    }
    std::_Exit(5);  // every thread started: the limit did not bite
  };
  EXPECT_EXIT(run(), ::testing::ExitedWithCode(3), "");
  EXPECT_FALSE(std::filesystem::exists(options.out_dir + "/study.csv"));
}

TEST(DesignStudy, AnIncoherentBaseModelIsReportedNotStudied) {
  const std::string broken = std::string(kSliderCrank) + "bogus: [\n";
  const DesignStudy study = DesignStudy::Prepare("broken.yaml", broken, RodLengths());
  EXPECT_FALSE(study.base().coherent());
  EXPECT_TRUE(study.variants().empty());
}

TEST(DesignStudy, JsonRecordsTheDesignAndEachRow) {
  StudySpec spec;
  spec.variations = {{"l", 0.05, 0.3, 0}};
  spec.design = Design::kLatinHypercube;
  spec.samples = 4;
  spec.seed = 9;
  const DesignStudy study = DesignStudy::Prepare("centred.yaml", kSliderCrank, spec);
  StudyOptions options;
  options.out_dir = FreshTestFolder();
  const StudyOutcome outcome = RunStudy(study, options);
  const auto json = nlohmann::json::parse(ReadFile(outcome.json_path));
  EXPECT_EQ(json["design"]["kind"], "lhs");
  EXPECT_EQ(json["design"]["seed"], 9);
  EXPECT_EQ(json["design"]["samples"], 4);
  EXPECT_EQ(json["outputs"], nlohmann::json::array({"piston"}));
  ASSERT_EQ(json["variants"].size(), 4u);
  EXPECT_EQ(outcome.assembled + outcome.failed, 4);
  // The same rows as the CSV's table, number for number.
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& v = json["variants"][k];
    const output::StudyRow& row = outcome.table.rows[k];
    EXPECT_EQ(v["variant"], row.variant);
    EXPECT_EQ(v["values"]["l"].get<double>(), row.values[0]);
    EXPECT_EQ(v["status"], row.assembled ? "assembled" : "failed");
    if (row.assembled) {
      EXPECT_TRUE(v["failure"].is_null());
      EXPECT_EQ(v["outputs"]["piston"]["max"].get<double>(), row.outputs[0].max);
    } else {
      EXPECT_EQ(v["failure"]["group"], row.group);
      EXPECT_EQ(v["failure"]["time"].get<double>(), row.time);
      EXPECT_TRUE(v["outputs"].is_null());
    }
  }
}

}  // namespace
}  // namespace gesim::run
