#pragma once
// An MCAP writer: chunked and indexed. The data section holds Schema, Channel and Message
// records inside Chunk records, each chunk followed by one MessageIndex per channel in it,
// Metadata records between chunks, and DataEnd; then the summary section (Schema and Channel
// copies, Statistics, ChunkIndex and MetadataIndex records), one SummaryOffset per group, the
// Footer and the magic. Pure: bytes go to a ByteSink; the caller gives every timestamp.

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "coflow/mcap/format.hpp"

namespace coflow::mcap {

// Where the file's bytes go, in order. A sink that fails once is not written to again.
class ByteSink {
 public:
  virtual ~ByteSink() = default;
  // False when the bytes could not be written (disk full, closed pipe).
  virtual bool write(const std::uint8_t* data, std::size_t size) = 0;
};

// A sink into memory (tests, and readers of what was just written).
class VectorSink : public ByteSink {
 public:
  bool write(const std::uint8_t* data, std::size_t size) override {
    bytes.insert(bytes.end(), data, data + size);
    return true;
  }
  std::vector<std::uint8_t> bytes;
};

struct WriterOptions {
  std::string profile;  // the Header's profile ("" : no well-known profile)
  std::string library;  // the Header's library: who wrote the file
  Compression compression{Compression::kNone};
  // A chunk is closed once its uncompressed records reach this size: what a reader must
  // decompress to get at one message, and what a crash can lose.
  std::size_t chunk_size_bytes{1U << 20U};
};

using StringMap = std::map<std::string, std::string>;

// What the writer wrote so far: the Statistics record's fields and the file's size.
struct WriterStats {
  std::uint64_t message_count{0};
  std::uint16_t schema_count{0};
  std::uint32_t channel_count{0};
  std::uint32_t metadata_count{0};
  std::uint32_t chunk_count{0};
  std::uint64_t message_start_time_ns{0};  // earliest log time; 0 before any message
  std::uint64_t message_end_time_ns{0};    // latest log time
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
  std::uint64_t bytes_written{0};  // handed to the sink, including what it refused
};

class Writer {
 public:
  // Writes the magic and the Header.
  Writer(ByteSink& sink, WriterOptions options);
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer() = default;  // an unclosed file stays unfinished: close() is the caller's

  // Schema ids are 1, 2, ... (0 means "no schema"); channel ids 0, 1, ...
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding, const StringMap& metadata = {});
  // False when the sink has failed (the message is then not counted) or the channel is unknown.
  bool write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                     std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size);
  void write_metadata(const std::string& name, const StringMap& metadata);
  // Closes the open chunk and writes DataEnd, the summary, the Footer and the magic. True
  // when every byte reached the sink. Once closed, nothing more is written.
  bool close();

  bool ok() const { return ok_; }
  bool closed() const { return closed_; }
  const WriterStats& stats() const { return stats_; }

 private:
  struct Record {  // a schema or channel, kept for the summary section
    std::vector<std::uint8_t> bytes;
  };
  struct ChunkIndexEntry {
    std::uint64_t start_time_ns, end_time_ns, chunk_offset, chunk_length;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length, compressed_size, uncompressed_size;
  };
  struct MetadataIndexEntry {
    std::uint64_t offset, length;
    std::string name;
  };

  void emit(const std::vector<std::uint8_t>& bytes);  // to the sink, through the data CRC
  void flush_chunk();
  void write_summary();

  ByteSink& sink_;
  WriterOptions options_;
  bool ok_{true};
  bool closed_{false};
  std::uint64_t offset_{0};  // the file position of the next byte
  std::uint32_t data_crc_{0};
  bool in_data_section_{true};
  std::uint32_t summary_crc_{0};
  WriterStats stats_;
  std::vector<Record> schemas_;
  std::vector<Record> channels_;
  // The open chunk: its records, its time span, and each channel's (log time, offset).
  std::vector<std::uint8_t> chunk_;
  std::uint64_t chunk_start_ns_{0};
  std::uint64_t chunk_end_ns_{0};
  bool chunk_has_messages_{false};
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndexEntry> chunk_indexes_;
  std::vector<MetadataIndexEntry> metadata_indexes_;
};

}  // namespace coflow::mcap
