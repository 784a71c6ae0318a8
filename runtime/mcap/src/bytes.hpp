#pragma once
// MCAP's primitive encodings, little endian: integers, strings and byte arrays with a uint32
// length, maps with a uint32 byte length. A Cursor reads them and throws McapError instead of
// reading past its end.

#include <cstdint>
#include <string>
#include <vector>

#include "coflow/mcap/format.hpp"

namespace coflow::mcap::detail {

class Out {
 public:
  explicit Out(std::vector<std::uint8_t>& buf) : buf_(buf) {}
  void u8(std::uint8_t v) { buf_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void raw(const std::uint8_t* data, std::size_t size) {
    buf_.insert(buf_.end(), data, data + size);
  }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    raw(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  }
  std::size_t size() const { return buf_.size(); }
  // A uint32 (or uint64) placeholder at `at`, patched with the byte count after it.
  void patch_u32(std::size_t at) { patch(at, buf_.size() - at - 4, 4); }
  void patch_u64(std::size_t at) { patch(at, buf_.size() - at - 8, 8); }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) buf_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void patch(std::size_t at, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i)
      buf_[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  std::vector<std::uint8_t>& buf_;
};

// Starts a record of opcode `op` in `buf`; returns where its length goes (end_record).
inline std::size_t begin_record(std::vector<std::uint8_t>& buf, Op op) {
  Out o(buf);
  o.u8(static_cast<std::uint8_t>(op));
  const std::size_t at = o.size();
  o.u64(0);
  return at;
}
inline void end_record(std::vector<std::uint8_t>& buf, std::size_t at) { Out(buf).patch_u64(at); }

class Cursor {
 public:
  // `base`: the file offset of data[0], for the errors' offsets.
  Cursor(const std::uint8_t* data, std::size_t size, std::uint64_t base)
      : data_(data), size_(size), base_(base) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string str() {
    const std::uint32_t n = u32();
    const std::uint8_t* p = take(n);
    return {reinterpret_cast<const char*>(p), n};
  }
  const std::uint8_t* take(std::uint64_t n) {
    if (n > size_ - pos_)
      fail("needs " + std::to_string(n) + " bytes, " + std::to_string(size_ - pos_) + " left");
    const std::uint8_t* p = data_ + pos_;
    pos_ += static_cast<std::size_t>(n);
    return p;
  }
  // A uint32-length map of strings to strings.
  std::map<std::string, std::string> string_map() {
    const std::uint32_t n = u32();
    Cursor inner(take(n), n, offset() - n);
    std::map<std::string, std::string> m;
    while (!inner.done()) {
      std::string k = inner.str();
      m[k] = inner.str();
    }
    return m;
  }
  bool done() const { return pos_ == size_; }
  std::size_t left() const { return size_ - pos_; }
  std::uint64_t offset() const { return base_ + pos_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw McapError("offset " + std::to_string(offset()) + ": " + what);
  }

 private:
  std::uint64_t le(int n) {
    const std::uint8_t* p = take(static_cast<std::uint64_t>(n));
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
    return v;
  }
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_{0};
  std::uint64_t base_;
};

}  // namespace coflow::mcap::detail
