#pragma once
// Chunk compression: LZ4 frames (liblz4) and Zstandard frames (libzstd), in memory.

#include <cstdint>
#include <vector>

#include "coflow/mcap/format.hpp"

namespace coflow::mcap {

// `in` compressed as `c` says (kNone: a copy).
std::vector<std::uint8_t> compress(Compression c, const std::vector<std::uint8_t>& in);
// Decompresses a chunk's records of the given compression field ("", "lz4", "zstd") that
// must come to exactly `uncompressed_size` bytes; McapError otherwise.
std::vector<std::uint8_t> decompress(std::string_view compression, const std::uint8_t* data,
                                     std::size_t size, std::uint64_t uncompressed_size);

}  // namespace coflow::mcap
