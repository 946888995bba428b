#include "gesim/distributed/sweep_report_message.h"

#include <cstdint>

#include "gesim/distributed/byte_codec.h"

namespace gesim::distributed {

namespace {

constexpr std::string_view kMagic = "GSW1";

void WriteMachine(ByteWriter& w, const store::MachineFingerprint& m) {
  w.Str(m.cpu_model);
  w.I32(m.logical_cores);
  w.Str(m.gpus);
  w.Str(m.libraries);
  w.Str(m.hostname);
}

store::MachineFingerprint ReadMachine(ByteReader& r) {
  store::MachineFingerprint m;
  m.cpu_model = r.Str();
  m.logical_cores = r.I32();
  m.gpus = r.Str();
  m.libraries = r.Str();
  m.hostname = r.Str();
  return m;
}

void WriteRun(ByteWriter& w, const store::RunRecord& run) {
  w.Str(run.key.model_hash);
  w.Str(run.key.mode);
  w.Str(run.key.configuration);
  w.I32(run.key.repetition);
  w.Str(run.key.sweep);
  w.Str(run.model_name);
  w.Str(run.scenario);
  w.I32(run.explicit_threads);
  w.I32(run.implicit_threads);
  w.I32(run.explicit_threads_used);
  w.I32(run.implicit_threads_used);
  w.Str(run.backend);
  w.I32(run.gpus);
  w.Str(run.gpu_interface);
  w.I32(run.steps);
  w.F64(run.wall_seconds);
  w.U8(run.ok ? 1 : 0);
  w.Str(run.failure);
  w.F64(run.predicted_seconds);
  w.U32(static_cast<std::uint32_t>(run.groups.size()));
  for (const auto& g : run.groups) {
    w.Str(g.group);
    w.I32(g.size);
    w.I32(g.sparsity);
    w.Str(g.backend);
    w.Str(g.routine);
    w.F64(g.seconds);
    w.I64(g.calls);
  }
}

store::RunRecord ReadRun(ByteReader& r) {
  store::RunRecord run;
  run.key.model_hash = r.Str();
  run.key.mode = r.Str();
  run.key.configuration = r.Str();
  run.key.repetition = r.I32();
  run.key.sweep = r.Str();
  run.model_name = r.Str();
  run.scenario = r.Str();
  run.explicit_threads = r.I32();
  run.implicit_threads = r.I32();
  run.explicit_threads_used = r.I32();
  run.implicit_threads_used = r.I32();
  run.backend = r.Str();
  run.gpus = r.I32();
  run.gpu_interface = r.Str();
  run.steps = r.I32();
  run.wall_seconds = r.F64();
  run.ok = r.Flag("ok");
  run.failure = r.Str();
  run.predicted_seconds = r.F64();
  // A group timing is at least 3 strings' lengths, 2 i32, f64 and i64: 36 bytes.
  run.groups.resize(r.Count(36));
  for (auto& g : run.groups) {
    g.group = r.Str();
    g.size = r.I32();
    g.sparsity = r.I32();
    g.backend = r.Str();
    g.routine = r.Str();
    g.seconds = r.F64();
    g.calls = static_cast<long>(r.I64());
  }
  return run;
}

}  // namespace

std::string EncodeSweepReport(const SweepReport& report) {
  ByteWriter w;
  w.Raw(kMagic);
  w.U8(static_cast<std::uint8_t>(report.kind));
  w.I32(report.job);
  WriteMachine(w, report.machine);
  w.Str(report.text);
  if (report.kind == SweepReport::Kind::kRun) WriteRun(w, report.run);
  if (report.kind == SweepReport::Kind::kSamples) {
    w.U32(static_cast<std::uint32_t>(report.samples.size()));
    for (const auto& s : report.samples) {
      w.Str(s.routine);
      w.I32(s.size);
      w.I32(s.sparsity);
      w.Str(s.pattern);
      w.Str(s.backend);
      w.I32(s.implicit_threads);
      w.I32(s.concurrent);
      w.F64(s.seconds);
      w.I32(s.calls);
    }
  }
  return w.Take();
}

SweepReport DecodeSweepReport(std::string_view bytes) {
  ByteReader r(bytes, "sweep report message", "report");
  if (r.Raw(kMagic.size()) != kMagic) r.Fail("not a sweep report (no GSW1 magic)");
  SweepReport report;
  const char kind = static_cast<char>(r.U8());
  switch (kind) {
    case 'R':
    case 'N':
    case 'T':
    case 'C':
    case 'E':
      report.kind = static_cast<SweepReport::Kind>(kind);
      break;
    default:
      r.Fail("unknown kind " + std::to_string(static_cast<int>(static_cast<unsigned char>(kind))));
  }
  report.job = r.I32();
  report.machine = ReadMachine(r);
  report.text = r.Str();
  if (report.kind == SweepReport::Kind::kRun) report.run = ReadRun(r);
  if (report.kind == SweepReport::Kind::kSamples) {
    // A sample is at least 3 strings' lengths, 5 i32 and an f64: 40 bytes.
    report.samples.resize(r.Count(40));
    for (auto& s : report.samples) {
      s.routine = r.Str();
      s.size = r.I32();
      s.sparsity = r.I32();
      s.pattern = r.Str();
      s.backend = r.Str();
      s.implicit_threads = r.I32();
      s.concurrent = r.I32();
      s.seconds = r.F64();
      s.calls = r.I32();
    }
  }
  r.End();
  return report;
}

}  // namespace gesim::distributed
