#pragma once
// CRC-32 (IEEE 802.3, zlib's), the checksum of MCAP's chunks, data section and summary.

#include <cstddef>
#include <cstdint>

namespace coflow::mcap {

// Continues `crc` (0 to start) over `size` bytes.
std::uint32_t crc32_update(std::uint32_t crc, const std::uint8_t* data, std::size_t size);

}  // namespace coflow::mcap
