// The little-endian byte writer and checked reader behind the messages ranks send each other
// (study_row_message.h, sweep_report_message.h): u8, u32/i32 in 4 bytes, u64, f64 as its IEEE-754
// bit pattern in 8 bytes (bit for bit: NaN payloads, -0), str as u32 length then the bytes. The
// reader throws gesim::Error, prefixed with the message's name, for a truncated message, a count
// larger than what is left and bytes after the end.
#ifndef GESIM_DISTRIBUTED_BYTE_CODEC_H_
#define GESIM_DISTRIBUTED_BYTE_CODEC_H_

#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

#include "gesim/core/error.h"

namespace gesim::distributed {

class ByteWriter {
 public:
  void U32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_ += static_cast<char>((v >> (8 * i)) & 0xffu);
  }
  void U64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_ += static_cast<char>((v >> (8 * i)) & 0xffu);
  }
  void F64(double v) { U64(std::bit_cast<std::uint64_t>(v)); }
  void I32(std::int32_t v) { U32(static_cast<std::uint32_t>(v)); }
  void I64(std::int64_t v) { U64(static_cast<std::uint64_t>(v)); }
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

class ByteReader {
 public:
  // `message` names the message in errors ("study row message"); `unit` what it holds ("row").
  ByteReader(std::string_view in, std::string message, std::string unit)
      : in_(in), message_(std::move(message)), unit_(std::move(unit)) {}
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
  std::int64_t I64() { return static_cast<std::int64_t>(Bytes(8)); }
  double F64() { return std::bit_cast<double>(Bytes(8)); }
  std::uint8_t U8() { return static_cast<std::uint8_t>(Bytes(1)); }
  // A flag stored as 0 or 1; anything else is a corrupt message.
  bool Flag(const std::string& name) {
    const std::uint8_t v = U8();
    if (v > 1) Fail("the " + name + " flag is " + std::to_string(v));
    return v == 1;
  }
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
      Fail(std::to_string(in_.size() - at_) + " bytes after the end of the " + unit_);
    }
  }
  [[noreturn]] void Fail(const std::string& what) const {
    throw Error(message_ + ": " + what + " (at byte " + std::to_string(at_) + " of " +
                std::to_string(in_.size()) + ")");
  }

 private:
  void Need(std::size_t n) const {
    if (in_.size() - at_ < n) Fail("truncated");
  }
  std::string_view in_;
  std::string message_;
  std::string unit_;
  std::size_t at_ = 0;
};

}  // namespace gesim::distributed

#endif  // GESIM_DISTRIBUTED_BYTE_CODEC_H_
