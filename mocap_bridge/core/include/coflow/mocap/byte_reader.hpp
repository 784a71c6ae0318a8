#pragma once
// Bounds-checked little-endian reader over a byte buffer. Every read either succeeds
// completely or leaves the reader in a failed state and returns false; nothing is ever
// read past `end`. NatNet is little-endian on the wire (x86 Motive hosts), and values are
// assembled from bytes, so the code is correct on any host byte order.

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace coflow::mocap {

class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size)
      : begin_(data), pos_(data), end_(data + size) {}

  std::size_t remaining() const { return static_cast<std::size_t>(end_ - pos_); }
  std::size_t offset() const { return static_cast<std::size_t>(pos_ - begin_); }
  bool ok() const { return ok_; }
  const std::uint8_t* position() const { return pos_; }

  bool skip(std::size_t n) {
    if (!require(n)) return false;
    pos_ += n;
    return true;
  }
  bool u8(std::uint8_t& v) {
    if (!require(1)) return false;
    v = *pos_++;
    return true;
  }
  bool u16(std::uint16_t& v) {
    if (!require(2)) return false;
    v = static_cast<std::uint16_t>(pos_[0] | (pos_[1] << 8));
    pos_ += 2;
    return true;
  }
  bool i16(std::int16_t& v) {
    std::uint16_t u = 0;
    if (!u16(u)) return false;
    v = static_cast<std::int16_t>(u);
    return true;
  }
  bool u32(std::uint32_t& v) {
    if (!require(4)) return false;
    v = static_cast<std::uint32_t>(pos_[0]) | (static_cast<std::uint32_t>(pos_[1]) << 8) |
        (static_cast<std::uint32_t>(pos_[2]) << 16) | (static_cast<std::uint32_t>(pos_[3]) << 24);
    pos_ += 4;
    return true;
  }
  bool i32(std::int32_t& v) {
    std::uint32_t u = 0;
    if (!u32(u)) return false;
    v = static_cast<std::int32_t>(u);
    return true;
  }
  bool u64(std::uint64_t& v) {
    std::uint32_t lo = 0;
    std::uint32_t hi = 0;
    if (remaining() < 8) return fail();
    u32(lo);
    u32(hi);
    v = (static_cast<std::uint64_t>(hi) << 32) | lo;
    return true;
  }
  bool f32(float& v) {
    std::uint32_t u = 0;
    if (!u32(u)) return false;
    std::memcpy(&v, &u, sizeof v);
    return true;
  }
  bool f64(double& v) {
    std::uint64_t u = 0;
    if (!u64(u)) return false;
    std::memcpy(&v, &u, sizeof v);
    return true;
  }
  // A NUL-terminated string of at most `max_len` bytes before the NUL. On success `str`
  // points into the buffer and `len` excludes the NUL; the reader moves past the NUL.
  bool cstring(const char*& str, std::size_t& len, std::size_t max_len) {
    if (!ok_) return false;
    const std::size_t limit = remaining() < max_len + 1 ? remaining() : max_len + 1;
    const void* nul = std::memchr(pos_, 0, limit);
    if (nul == nullptr) return fail();
    len = static_cast<std::size_t>(static_cast<const std::uint8_t*>(nul) - pos_);
    str = reinterpret_cast<const char*>(pos_);
    pos_ += len + 1;
    return true;
  }
  // A count that must be >= 0 and small enough that `count` elements of at least
  // `min_element_bytes` each fit in what is left (rejects inflated/negative counts
  // before any loop runs).
  bool count(std::int32_t& n, std::size_t min_element_bytes) {
    if (!i32(n)) return false;
    if (n < 0) return fail();
    if (min_element_bytes > 0 && static_cast<std::uint64_t>(n) * min_element_bytes > remaining()) {
      return fail();
    }
    return true;
  }

 private:
  bool require(std::size_t n) {
    if (!ok_ || remaining() < n) return fail();
    return true;
  }
  bool fail() {
    ok_ = false;
    return false;
  }

  const std::uint8_t* begin_;
  const std::uint8_t* pos_;
  const std::uint8_t* end_;
  bool ok_ = true;
};

}  // namespace coflow::mocap
