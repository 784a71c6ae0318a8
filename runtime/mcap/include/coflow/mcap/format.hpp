#pragma once
// MCAP (mcap.dev/spec), major version 0: the record opcodes, the magic, the chunk compressions
// coflow writes and reads, and the one error type of this library. Pure: no I/O, no clock.

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string_view>

namespace coflow::mcap {

// A malformed or truncated file, or a compression this build cannot decode: what() is one
// line, naming the byte offset where it went wrong.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::array<std::uint8_t, 8> kMagic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

enum class Compression { kNone, kLz4, kZstd };

// "none", "lz4", "zstd" (the command line's names); nullopt for anything else.
std::optional<Compression> parse_compression(std::string_view name);
// The Chunk record's compression field: "" (none), "lz4" or "zstd".
std::string_view chunk_compression_name(Compression c);

}  // namespace coflow::mcap
