#include "coflow/mcap/format.hpp"

#include "coflow/mcap/crc32.hpp"

namespace coflow::mcap {

std::optional<Compression> parse_compression(std::string_view name) {
  if (name == "none") return Compression::kNone;
  if (name == "lz4") return Compression::kLz4;
  if (name == "zstd") return Compression::kZstd;
  return std::nullopt;
}

std::string_view chunk_compression_name(Compression c) {
  switch (c) {
    case Compression::kLz4:
      return "lz4";
    case Compression::kZstd:
      return "zstd";
    case Compression::kNone:
      break;
  }
  return "";
}

namespace {
// The reflected polynomial 0xEDB88320, one entry per byte value.
struct Crc32Table {
  std::array<std::uint32_t, 256> t{};
  Crc32Table() {
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1U) : c >> 1U;
      t[i] = c;
    }
  }
};
}  // namespace

std::uint32_t crc32_update(std::uint32_t crc, const std::uint8_t* data, std::size_t size) {
  static const Crc32Table kTable;
  std::uint32_t c = ~crc;
  for (std::size_t i = 0; i < size; ++i) c = kTable.t[(c ^ data[i]) & 0xFFU] ^ (c >> 8U);
  return ~c;
}

}  // namespace coflow::mcap
