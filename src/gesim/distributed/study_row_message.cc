#include "gesim/distributed/study_row_message.h"

#include <cstdint>

#include "gesim/distributed/byte_codec.h"

namespace gesim::distributed {

namespace {

constexpr std::string_view kMagic = "GSR1";

}  // namespace

std::string EncodeStudyRow(const output::StudyRow& row) {
  ByteWriter w;
  w.Raw(kMagic);
  w.U32(static_cast<std::uint32_t>(row.variant));
  w.U32(static_cast<std::uint32_t>(row.values.size()));
  for (double v : row.values) w.F64(v);
  w.U8(row.assembled ? 1 : 0);
  w.Str(row.group);
  w.F64(row.time);
  w.I32(row.step);
  w.Str(row.kind);
  w.Str(row.reason);
  w.F64(row.max_residual);
  w.U32(static_cast<std::uint32_t>(row.outputs.size()));
  for (const auto& o : row.outputs) {
    w.F64(o.min);
    w.F64(o.max);
    w.F64(o.final);
  }
  return w.Take();
}

output::StudyRow DecodeStudyRow(std::string_view bytes) {
  ByteReader r(bytes, "study row message", "row");
  if (r.Raw(kMagic.size()) != kMagic) r.Fail("not a study row (no GSR1 magic)");
  output::StudyRow row;
  row.variant = static_cast<int>(r.U32());
  row.values.resize(r.Count(8));
  for (double& v : row.values) v = r.F64();
  row.assembled = r.Flag("assembled");
  row.group = r.Str();
  row.time = r.F64();
  row.step = r.I32();
  row.kind = r.Str();
  row.reason = r.Str();
  row.max_residual = r.F64();
  row.outputs.resize(r.Count(24));
  for (auto& o : row.outputs) {
    o.min = r.F64();
    o.max = r.F64();
    o.final = r.F64();
  }
  r.End();
  return row;
}

}  // namespace gesim::distributed
