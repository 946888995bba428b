#include "gesim/distributed/study_row_message.h"

#include <bit>
#include <cstdint>

#include "gesim/core/error.h"

namespace gesim::distributed {

namespace {

constexpr std::string_view kMagic = "GSR1";

class Writer {
 public:
  void U32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_ += static_cast<char>((v >> (8 * i)) & 0xffu);
  }
  void U64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_ += static_cast<char>((v >> (8 * i)) & 0xffu);
  }
  void F64(double v) { U64(std::bit_cast<std::uint64_t>(v)); }
  void I32(std::int32_t v) { U32(static_cast<std::uint32_t>(v)); }
  void U8(std::uint8_t v) { out_ += static_cast<char>(v); }
  void Str(const std::string& s) {
    U32(static_cast<std::uint32_t>(s.size()));
    out_ += s;
  }
  void Raw(std::string_view s) { out_ += s; }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(std::string_view in) : in_(in) {}
  std::uint64_t Bytes(int n) {
    Need(static_cast<std::size_t>(n));
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) {
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in_[at_ + i])) << (8 * i);
    }
    at_ += static_cast<std::size_t>(n);
    return v;
  }
  std::uint32_t U32() { return static_cast<std::uint32_t>(Bytes(4)); }
  std::int32_t I32() { return static_cast<std::int32_t>(U32()); }
  double F64() { return std::bit_cast<double>(Bytes(8)); }
  std::uint8_t U8() { return static_cast<std::uint8_t>(Bytes(1)); }
  // A count of items of `item_size` bytes each, checked against what is left so that a corrupt
  // count cannot make the reader allocate gigabytes.
  std::size_t Count(std::size_t item_size) {
    const std::size_t n = U32();
    if (n > (in_.size() - at_) / item_size) Fail("a count of " + std::to_string(n) + " overruns");
    return n;
  }
  std::string Str() {
    const std::size_t n = Count(1);
    std::string s(in_.substr(at_, n));
    at_ += n;
    return s;
  }
  std::string_view Raw(std::size_t n) {
    Need(n);
    const std::string_view s = in_.substr(at_, n);
    at_ += n;
    return s;
  }
  void End() const {
    if (at_ != in_.size()) {
      Fail(std::to_string(in_.size() - at_) + " bytes after the end of the row");
    }
  }
  [[noreturn]] void Fail(const std::string& what) const {
    throw Error("study row message: " + what + " (at byte " + std::to_string(at_) + " of " +
                std::to_string(in_.size()) + ")");
  }

 private:
  void Need(std::size_t n) const {
    if (in_.size() - at_ < n) Fail("truncated");
  }
  std::string_view in_;
  std::size_t at_ = 0;
};

}  // namespace

std::string EncodeStudyRow(const output::StudyRow& row) {
  Writer w;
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
  Reader r(bytes);
  if (r.Raw(kMagic.size()) != kMagic) r.Fail("not a study row (no GSR1 magic)");
  output::StudyRow row;
  row.variant = static_cast<int>(r.U32());
  row.values.resize(r.Count(8));
  for (double& v : row.values) v = r.F64();
  const std::uint8_t assembled = r.U8();
  if (assembled > 1) r.Fail("the assembled flag is " + std::to_string(assembled));
  row.assembled = assembled == 1;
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
