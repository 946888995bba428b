// What a rank tells rank 0 during a distributed normal or training sweep (distributed_sweep.h),
// as explicit bytes (byte_codec.h) that do not depend on the structs' layout or the compiler:
// the rank's machine fingerprint in every report (so that rank 0 stores each run or sample under
// the machine that timed it), and then what the report is about.
//
//   "GSW1"                   magic and version
//   u8  kind                 R ready | N run | T samples | C cancelled | E failed
//   i32 job                  the job's index in the plan (-1 for ready)
//   fingerprint              str cpu_model, i32 logical_cores, str gpus, str libraries, str
//   hostname str text                 ready: the plan's id; samples: a note; failed: the
//   exception's text run (N only)             the store::RunRecord without id, created and
//   machine_id u32 n, n x sample (T)    store::TrainingSample without machine_id
//
// Doubles travel bit for bit (a wall time of a run is stored exactly as it was measured).
#ifndef GESIM_DISTRIBUTED_SWEEP_REPORT_MESSAGE_H_
#define GESIM_DISTRIBUTED_SWEEP_REPORT_MESSAGE_H_

#include <string>
#include <string_view>
#include <vector>

#include "gesim/store/database.h"

namespace gesim::distributed {

struct SweepReport {
  enum class Kind : char {
    kReady = 'R',      // first report: give me a job (text: the plan's id on this rank)
    kRun = 'N',        // a normal sweep's run
    kSamples = 'T',    // a training job's samples (possibly none: then text says why)
    kCancelled = 'C',  // this rank's job was cancelled
    kFailed = 'E',     // the job threw (text: what)
  };
  Kind kind = Kind::kReady;
  int job = -1;
  store::MachineFingerprint machine;
  std::string text;
  store::RunRecord run;
  std::vector<store::TrainingSample> samples;
};

std::string EncodeSweepReport(const SweepReport& report);

// Throws gesim::Error ("sweep report message: ...") for a wrong magic, an unknown kind, a
// truncated message, a count larger than what is left, a flag other than 0 or 1, or bytes after
// the end.
SweepReport DecodeSweepReport(std::string_view bytes);

}  // namespace gesim::distributed

#endif  // GESIM_DISTRIBUTED_SWEEP_REPORT_MESSAGE_H_
