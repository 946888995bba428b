#include "gesim/distributed/distributed_study.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "gesim/distributed/mpi_launch.h"
#include "gesim/distributed/study_row_message.h"
#include "gesim/run/study_testing.h"

namespace gesim::distributed {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSliderCrank = run::fixture::kCentredSliderCrank;  // study_testing.h

run::StudySpec RodLengths() {
  run::StudySpec spec;
  spec.variations = {{"l", 0.055, 0.205, 16}};
  return spec;
}

std::string Fresh(const std::string& name) {
  const fs::path dir = fs::path(GESIM_TEST_TMP) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// What rank 0 gathers: every variant run on its own, its row sent as bytes and decoded, in an
// order no thread pool gives (odd variants first, then the even ones backwards). The written
// table is RunStudy's byte for byte, failures' texts and NaNs included.
TEST(DistributedStudyTest, RowsThroughTheMessageGiveTheSerialTableByteForByte) {
  const run::DesignStudy study =
      run::DesignStudy::Prepare("centred.yaml", kSliderCrank, RodLengths());
  const std::string dir = Fresh("message");
  const int total = static_cast<int>(study.variants().size());
  std::vector<int> order;
  for (int k = 1; k < total; k += 2) order.push_back(k);
  for (int k = total - 1 - (total % 2 == 0 ? 1 : 0); k >= 0; k -= 2) order.push_back(k);
  ASSERT_EQ(static_cast<int>(order.size()), total);
  std::vector<output::StudyRow> rows;
  int failed = 0;
  for (int k : order) {
    const output::StudyRow row =
        study.RunVariant(k, {dir + "/v" + std::to_string(k), false, nullptr}).row;
    failed += row.assembled ? 0 : 1;
    rows.push_back(DecodeStudyRow(EncodeStudyRow(row)));
  }
  EXPECT_GT(failed, 0);
  EXPECT_LT(failed, total);
  run::StudyOptions gathered;
  gathered.out_dir = dir + "/gathered";
  run::StudyOutcome outcome;
  run::PrepareStudyFolder(gathered, &outcome);
  run::FinishStudy(study, gathered, rows, &outcome);
  EXPECT_EQ(outcome.failed, failed);

  run::StudyOptions serial;
  serial.out_dir = dir + "/serial";
  run::RunStudy(study, serial);
  EXPECT_EQ(ReadFile(gathered.out_dir + "/study.csv"), ReadFile(serial.out_dir + "/study.csv"));
  EXPECT_EQ(ReadFile(gathered.out_dir + "/study.json"), ReadFile(serial.out_dir + "/study.json"));
}

// A process not started by mpirun is a session of one rank: the study is RunStudy's, with the
// progress callback called once per variant.
TEST(DistributedStudyTest, OneRankIsTheThreadedStudy) {
  int argc = 0;
  char** argv = nullptr;
  MpiSession session(&argc, &argv);
  ASSERT_FALSE(session.distributed());
  const run::DesignStudy study =
      run::DesignStudy::Prepare("centred.yaml", kSliderCrank, RodLengths());
  const std::string dir = Fresh("one-rank");
  run::StudyOptions options;
  options.out_dir = dir + "/ranks";
  options.threads = 2;
  int calls = 0;
  options.on_variant = [&](int, int, const output::StudyRow&) { ++calls; };
  const run::StudyOutcome outcome = RunStudyOverRanks(session, study, options);
  EXPECT_FALSE(outcome.cancelled);
  EXPECT_EQ(calls, static_cast<int>(study.variants().size()));
  run::StudyOptions serial;
  serial.out_dir = dir + "/serial";
  run::RunStudy(study, serial);
  EXPECT_EQ(ReadFile(options.out_dir + "/study.csv"), ReadFile(serial.out_dir + "/study.csv"));
}

// An exception in rank 0's dispatcher (here the progress callback, which it calls for the rows
// of the other ranks) while its local thread runs variants: rank 0 stops the study, still
// answers every rank "stop", joins its thread and rethrows; before, the joinable thread's
// destructor called std::terminate. The test runs itself under `mpirun -n 3`, where this same
// test is each rank's part.
TEST(DistributedStudyTest, AnExceptionInRankZerosDispatcherStopsTheRanksAndIsRethrown) {
  const char* name =
      "DistributedStudyTest.AnExceptionInRankZerosDispatcherStopsTheRanksAndIsRethrown";
  const std::string dir = fs::path(GESIM_TEST_TMP) / "dispatcher";
  if (!StartedByMpiLauncher()) {
    if (std::system("command -v mpirun >/dev/null 2>&1") != 0) {
      GTEST_SKIP() << "mpirun not found: install openmpi-bin (scripts/bootstrap)";
    }
    Fresh("dispatcher");
    const std::string command =
        "timeout -s KILL 60 mpirun -n 3 --oversubscribe "
        "--allow-run-as-root '" +
        fs::read_symlink("/proc/self/exe").string() + "' --gtest_filter=" + name + " >'" + dir +
        "/log.txt' 2>&1";
    const int status = std::system(command.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status << ":\n"
                                                               << ReadFile(dir + "/log.txt");
    return;
  }
  int argc = 0;
  char** argv = nullptr;
  MpiSession session(&argc, &argv);
  ASSERT_EQ(session.size(), 3);
  run::StudySpec spec;
  spec.variations = {{"l", 0.2, 0.35, 60}};  // enough for rows of ranks 1 and 2 to arrive
  const run::DesignStudy study = run::DesignStudy::Prepare("centred.yaml", kSliderCrank, spec);
  run::StudyOptions options;
  options.out_dir = dir + "/study";
  if (session.rank() != 0) {
    RunStudyOverRanks(session, study, options);
    EXPECT_TRUE(session.peers_released());
    return;
  }
  const std::thread::id dispatcher = std::this_thread::get_id();
  options.on_variant = [&](int, int, const output::StudyRow&) {
    if (std::this_thread::get_id() == dispatcher) throw std::runtime_error("callback failed");
  };
  try {
    RunStudyOverRanks(session, study, options);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "callback failed");
  }
  EXPECT_TRUE(session.peers_released());
  EXPECT_FALSE(fs::exists(options.out_dir + "/study.csv"));
}

}  // namespace
}  // namespace gesim::distributed
