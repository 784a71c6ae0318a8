#pragma once
// An MCAP reader of whole files in memory: the data section read record by record (chunks
// checked against their CRC and decompressed), and the summary's Statistics when there is
// one. Every length is checked against what is left, so that a truncated or corrupt file is
// an McapError naming the offset, never a read past the end. Pure: bytes in, records out.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "coflow/mcap/writer.hpp"

namespace coflow::mcap {

struct SchemaRecord {
  std::uint16_t id{0};
  std::string name, encoding, data;
};
struct ChannelRecord {
  std::uint16_t id{0};
  std::uint16_t schema_id{0};
  std::string topic, message_encoding;
  StringMap metadata;
};
struct MessageRecord {
  std::uint16_t channel_id{0};
  std::uint32_t sequence{0};
  std::uint64_t log_time_ns{0};
  std::uint64_t publish_time_ns{0};
  std::vector<std::uint8_t> data;
};
struct MetadataRecord {
  std::string name;
  StringMap metadata;
};

struct McapFile {
  std::string profile, library;
  std::map<std::uint16_t, SchemaRecord> schemas;
  std::map<std::uint16_t, ChannelRecord> channels;
  std::vector<MessageRecord> messages;  // in file order
  std::vector<MetadataRecord> metadata;
  std::uint32_t chunk_count{0};
  std::optional<WriterStats> statistics;  // the summary's Statistics (bytes_written unset)
};

// Throws McapError on anything malformed: bad magic, a record running past the end, a CRC
// that does not match, a message of an unknown channel, a missing footer.
McapFile read_mcap(const std::vector<std::uint8_t>& bytes);

}  // namespace coflow::mcap
