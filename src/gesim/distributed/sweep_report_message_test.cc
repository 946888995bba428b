#include "gesim/distributed/sweep_report_message.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "gesim/core/error.h"

namespace gesim::distributed {
namespace {

store::MachineFingerprint Machine() {
  store::MachineFingerprint m;
  m.cpu_model = "AMD EPYC 9654 96-Core Processor";
  m.logical_cores = 192;
  m.gpus = "NVIDIA H100 80GB HBM3 x1";
  m.libraries = "dense-blis=BLIS 0.9.0; sparse-klu=KLU 1.3.9";
  m.hostname = "node-17";
  return m;
}

SweepReport RunReport() {
  SweepReport r;
  r.kind = SweepReport::Kind::kRun;
  r.job = 41;
  r.machine = Machine();
  r.run.key = {"ab12", "normal", "E=2 I=1 G=0 backend=auto", 2, "normal-0123456789abcdef"};
  r.run.model_name = "slider-crank";
  r.run.scenario = "";
  r.run.explicit_threads = 2;
  r.run.implicit_threads = 1;
  r.run.explicit_threads_used = 2;
  r.run.implicit_threads_used = 1;
  r.run.backend = "auto";
  r.run.gpus = 0;
  r.run.gpu_interface = "device";
  r.run.steps = 1000;
  r.run.wall_seconds = 0.1 + 0.2;  // not a short decimal: must come back bit for bit
  r.run.ok = false;
  r.run.failure = "group 'loop' at t = 0.5: residual 3e-3";
  r.run.predicted_seconds = std::numeric_limits<double>::quiet_NaN();
  r.run.groups = {{"loop", 3, 1, "dense-small", "factorisation", 1e-300, 9000000000L},
                  {"crank", 1, 0, "dense-small", "solve", -0.0, 0}};
  return r;
}

TEST(SweepReportMessageTest, ARunComesBackFieldForFieldAndBitForBit) {
  const SweepReport in = RunReport();
  const SweepReport out = DecodeSweepReport(EncodeSweepReport(in));
  EXPECT_EQ(out.kind, SweepReport::Kind::kRun);
  EXPECT_EQ(out.job, 41);
  EXPECT_EQ(out.machine.Key(), in.machine.Key());
  EXPECT_EQ(out.machine.hostname, "node-17");
  EXPECT_EQ(out.run.key.model_hash, "ab12");
  EXPECT_EQ(out.run.key.configuration, in.run.key.configuration);
  EXPECT_EQ(out.run.key.repetition, 2);
  EXPECT_EQ(out.run.key.sweep, in.run.key.sweep);
  EXPECT_EQ(out.run.model_name, "slider-crank");
  EXPECT_EQ(out.run.explicit_threads_used, 2);
  EXPECT_EQ(out.run.steps, 1000);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(out.run.wall_seconds),
            std::bit_cast<std::uint64_t>(in.run.wall_seconds));
  EXPECT_FALSE(out.run.ok);
  EXPECT_EQ(out.run.failure, in.run.failure);
  EXPECT_TRUE(std::isnan(out.run.predicted_seconds));
  ASSERT_EQ(out.run.groups.size(), 2u);
  EXPECT_EQ(out.run.groups[0].calls, 9000000000L);  // beyond 32 bits
  EXPECT_EQ(out.run.groups[0].seconds, 1e-300);
  EXPECT_TRUE(std::signbit(out.run.groups[1].seconds));
  EXPECT_EQ(out.run.groups[1].routine, "solve");
}

TEST(SweepReportMessageTest, SamplesAndTheirNoteComeBack) {
  SweepReport in;
  in.kind = SweepReport::Kind::kSamples;
  in.job = 3;
  in.machine = Machine();
  in.text = "kernel n=800 ...: singular";
  store::TrainingSample s;
  s.routine = "factorisation";
  s.size = 60;
  s.sparsity = 70;
  s.pattern = "random";
  s.backend = "sparse-klu";
  s.implicit_threads = 2;
  s.concurrent = 4;
  s.seconds = 1.0 / 3.0;
  s.calls = 17;
  in.samples = {s, s};
  in.samples[1].routine = "solve";
  const SweepReport out = DecodeSweepReport(EncodeSweepReport(in));
  EXPECT_EQ(out.kind, SweepReport::Kind::kSamples);
  EXPECT_EQ(out.text, in.text);
  ASSERT_EQ(out.samples.size(), 2u);
  EXPECT_EQ(out.samples[0].backend, "sparse-klu");
  EXPECT_EQ(out.samples[0].concurrent, 4);
  EXPECT_EQ(out.samples[0].seconds, 1.0 / 3.0);
  EXPECT_EQ(out.samples[1].routine, "solve");
  EXPECT_EQ(out.samples[1].calls, 17);
}

TEST(SweepReportMessageTest, ReadyCarriesThePlanAndNoRun) {
  SweepReport in;
  in.machine = Machine();
  in.text = "normal-0123 jobs=12";
  const std::string bytes = EncodeSweepReport(in);
  // A ready report is the header only: magic, kind, job, machine, text.
  EXPECT_LT(bytes.size(), EncodeSweepReport(RunReport()).size());
  const SweepReport out = DecodeSweepReport(bytes);
  EXPECT_EQ(out.kind, SweepReport::Kind::kReady);
  EXPECT_EQ(out.job, -1);
  EXPECT_EQ(out.text, in.text);
  EXPECT_EQ(out.machine.logical_cores, 192);
}

TEST(SweepReportMessageTest, CorruptReportsAreRefusedNotMisread) {
  const std::string good = EncodeSweepReport(RunReport());
  const auto refused = [](const std::string& bytes, const std::string& what) {
    try {
      DecodeSweepReport(bytes);
    } catch (const Error& e) {
      return std::string(e.what()).find("sweep report message: " + what) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(refused("GSR1" + good.substr(4), "not a sweep report"));
  std::string kind = good;
  kind[4] = 'X';
  EXPECT_TRUE(refused(kind, "unknown kind"));
  EXPECT_TRUE(refused(good.substr(0, good.size() - 1), "truncated"));
  EXPECT_TRUE(refused(good + "z", "1 bytes after the end of the report"));
  // The machine's cpu_model length (after magic 4, kind 1, job 4) made huge.
  std::string count = good;
  count[9 + 3] = static_cast<char>(0x7f);
  EXPECT_TRUE(refused(count, "a count of"));
}

}  // namespace
}  // namespace gesim::distributed
