// One design-study row (output/study_table.h) as the bytes a rank sends to rank 0: a small,
// explicit format that does not depend on the struct's layout or the compiler, and keeps every
// double bit for bit (NaN payloads, -0, subnormals), so that a table gathered over ranks is the
// serial one byte for byte.
//
//   "GSR1"                 magic and version
//   u32 variant
//   u32 n, n x f64         values
//   u8  assembled (0|1)
//   str group, f64 time, i32 step, str kind, str reason, f64 max_residual
//   u32 m, m x 3 f64       outputs' min, max, final
//
// Little-endian throughout; u32/i32 are 4 bytes, f64 is the IEEE-754 bit pattern in 8 bytes,
// str is u32 length then the bytes (no terminator).
#ifndef GESIM_DISTRIBUTED_STUDY_ROW_MESSAGE_H_
#define GESIM_DISTRIBUTED_STUDY_ROW_MESSAGE_H_

#include <string>
#include <string_view>

#include "gesim/output/study_table.h"

namespace gesim::distributed {

std::string EncodeStudyRow(const output::StudyRow& row);

// Throws gesim::Error ("study row message: ...") for a wrong magic, a truncated message, a
// count larger than what is left, a flag other than 0 or 1, or bytes after the end.
output::StudyRow DecodeStudyRow(std::string_view bytes);

}  // namespace gesim::distributed

#endif  // GESIM_DISTRIBUTED_STUDY_ROW_MESSAGE_H_
