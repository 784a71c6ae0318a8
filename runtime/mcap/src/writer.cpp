#include "coflow/mcap/writer.hpp"

#include <algorithm>

#include "bytes.hpp"
#include "coflow/mcap/compression.hpp"
#include "coflow/mcap/crc32.hpp"

namespace coflow::mcap {

using detail::begin_record;
using detail::end_record;
using detail::Out;

namespace {
void put_time_span(Out& o, std::uint64_t start_ns, std::uint64_t end_ns) {
  o.u64(start_ns);
  o.u64(end_ns);
}
void put_string_map(std::vector<std::uint8_t>& buf, const StringMap& m) {
  Out o(buf);
  const std::size_t at = o.size();
  o.u32(0);
  for (const auto& [k, v] : m) {
    o.str(k);
    o.str(v);
  }
  o.patch_u32(at);
}
}  // namespace

Writer::Writer(ByteSink& sink, WriterOptions options) : sink_(sink), options_(std::move(options)) {
  std::vector<std::uint8_t> b(kMagic.begin(), kMagic.end());
  const std::size_t at = begin_record(b, Op::kHeader);
  Out o(b);
  o.str(options_.profile);
  o.str(options_.library);
  end_record(b, at);
  emit(b);
}

void Writer::emit(const std::vector<std::uint8_t>& bytes) {
  if (in_data_section_) {
    data_crc_ = crc32_update(data_crc_, bytes.data(), bytes.size());
  } else {
    summary_crc_ = crc32_update(summary_crc_, bytes.data(), bytes.size());
  }
  offset_ += bytes.size();
  stats_.bytes_written += bytes.size();
  if (ok_ && !sink_.write(bytes.data(), bytes.size())) ok_ = false;
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                                 const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  Record r;
  const std::size_t at = begin_record(r.bytes, Op::kSchema);
  Out o(r.bytes);
  o.u16(id);
  o.str(name);
  o.str(encoding);
  o.str(data);  // uint32 length + bytes: the same encoding as a string
  end_record(r.bytes, at);
  chunk_.insert(chunk_.end(), r.bytes.begin(), r.bytes.end());
  schemas_.push_back(std::move(r));
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding, const StringMap& metadata) {
  const auto id = static_cast<std::uint16_t>(channels_.size());
  Record r;
  const std::size_t at = begin_record(r.bytes, Op::kChannel);
  Out o(r.bytes);
  o.u16(id);
  o.u16(schema_id);
  o.str(topic);
  o.str(message_encoding);
  put_string_map(r.bytes, metadata);
  end_record(r.bytes, at);
  chunk_.insert(chunk_.end(), r.bytes.begin(), r.bytes.end());
  channels_.push_back(std::move(r));
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  stats_.channel_message_counts[id] = 0;
  return id;
}

bool Writer::write_message(std::uint16_t channel_id, std::uint32_t sequence,
                           std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                           const std::uint8_t* data, std::size_t size) {
  if (!ok_ || closed_ || channel_id >= channels_.size()) return false;
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  const std::size_t at = begin_record(chunk_, Op::kMessage);
  Out o(chunk_);
  o.u16(channel_id);
  o.u32(sequence);
  o.u64(log_time_ns);
  o.u64(publish_time_ns);
  o.raw(data, size);
  end_record(chunk_, at);
  chunk_start_ns_ = chunk_has_messages_ ? std::min(chunk_start_ns_, log_time_ns) : log_time_ns;
  chunk_end_ns_ = chunk_has_messages_ ? std::max(chunk_end_ns_, log_time_ns) : log_time_ns;
  chunk_has_messages_ = true;
  stats_.message_start_time_ns =
      stats_.message_count == 0 ? log_time_ns : std::min(stats_.message_start_time_ns, log_time_ns);
  stats_.message_end_time_ns = std::max(stats_.message_end_time_ns, log_time_ns);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_.size() >= options_.chunk_size_bytes) flush_chunk();
  return ok_;
}

void Writer::write_metadata(const std::string& name, const StringMap& metadata) {
  if (closed_) return;
  std::vector<std::uint8_t> b;
  const std::size_t at = begin_record(b, Op::kMetadata);
  Out(b).str(name);
  put_string_map(b, metadata);
  end_record(b, at);
  metadata_indexes_.push_back({offset_, b.size(), name});
  ++stats_.metadata_count;
  emit(b);
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndexEntry e{};
  e.start_time_ns = chunk_has_messages_ ? chunk_start_ns_ : 0;
  e.end_time_ns = chunk_has_messages_ ? chunk_end_ns_ : 0;
  e.chunk_offset = offset_;
  e.uncompressed_size = chunk_.size();
  const std::vector<std::uint8_t> packed = compress(options_.compression, chunk_);
  e.compressed_size = packed.size();
  std::vector<std::uint8_t> b;
  const std::size_t at = begin_record(b, Op::kChunk);
  Out o(b);
  put_time_span(o, e.start_time_ns, e.end_time_ns);
  o.u64(chunk_.size());
  o.u32(crc32_update(0, chunk_.data(), chunk_.size()));
  o.str(std::string(chunk_compression_name(options_.compression)));
  o.u64(packed.size());
  o.raw(packed.data(), packed.size());
  end_record(b, at);
  e.chunk_length = b.size();
  emit(b);
  // One MessageIndex per channel of the chunk, in channel order, entries by log time.
  const std::uint64_t index_start = offset_;
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& c) { return a.first < c.first; });
    std::vector<std::uint8_t> m;
    const std::size_t mat = begin_record(m, Op::kMessageIndex);
    Out mo(m);
    mo.u16(channel);
    mo.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time_ns, rel] : entries) {
      mo.u64(time_ns);
      mo.u64(rel);
    }
    end_record(m, mat);
    e.message_index_offsets[channel] = offset_;
    emit(m);
  }
  e.message_index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(e));
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void Writer::write_summary() {
  struct Group {
    Op op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Op op, const std::vector<std::uint8_t>& bytes) {
    if (bytes.empty()) return;
    groups.push_back({op, offset_, bytes.size()});
    emit(bytes);
  };
  const std::uint64_t summary_start = offset_;
  std::vector<std::uint8_t> b;
  for (const Record& r : schemas_) b.insert(b.end(), r.bytes.begin(), r.bytes.end());
  group(Op::kSchema, b);
  b.clear();
  for (const Record& r : channels_) b.insert(b.end(), r.bytes.begin(), r.bytes.end());
  group(Op::kChannel, b);
  b.clear();
  {
    const std::size_t at = begin_record(b, Op::kStatistics);
    Out o(b);
    o.u64(stats_.message_count);
    o.u16(stats_.schema_count);
    o.u32(stats_.channel_count);
    o.u32(0);  // attachments
    o.u32(stats_.metadata_count);
    o.u32(stats_.chunk_count);
    put_time_span(o, stats_.message_start_time_ns, stats_.message_end_time_ns);
    const std::size_t map_at = o.size();
    o.u32(0);
    for (const auto& [channel, n] : stats_.channel_message_counts) {
      o.u16(channel);
      o.u64(n);
    }
    o.patch_u32(map_at);
    end_record(b, at);
  }
  group(Op::kStatistics, b);
  b.clear();
  for (const ChunkIndexEntry& e : chunk_indexes_) {
    const std::size_t at = begin_record(b, Op::kChunkIndex);
    Out o(b);
    put_time_span(o, e.start_time_ns, e.end_time_ns);
    o.u64(e.chunk_offset);
    o.u64(e.chunk_length);
    o.u32(static_cast<std::uint32_t>(e.message_index_offsets.size() * 10));
    for (const auto& [channel, off] : e.message_index_offsets) {
      o.u16(channel);
      o.u64(off);
    }
    o.u64(e.message_index_length);
    o.str(std::string(chunk_compression_name(options_.compression)));
    o.u64(e.compressed_size);
    o.u64(e.uncompressed_size);
    end_record(b, at);
  }
  group(Op::kChunkIndex, b);
  b.clear();
  for (const MetadataIndexEntry& e : metadata_indexes_) {
    const std::size_t at = begin_record(b, Op::kMetadataIndex);
    Out o(b);
    o.u64(e.offset);
    o.u64(e.length);
    o.str(e.name);
    end_record(b, at);
  }
  group(Op::kMetadataIndex, b);
  b.clear();
  const std::uint64_t summary_offset_start = offset_;
  for (const Group& g : groups) {
    const std::size_t at = begin_record(b, Op::kSummaryOffset);
    Out o(b);
    o.u8(static_cast<std::uint8_t>(g.op));
    o.u64(g.start);
    o.u64(g.length);
    end_record(b, at);
  }
  // The Footer's CRC covers the summary up to and including its own summary_offset_start.
  // Its length is known up front: the CRC must see the length as written.
  Out o(b);
  o.u8(static_cast<std::uint8_t>(Op::kFooter));
  o.u64(8 + 8 + 4);
  o.u64(summary_start);
  o.u64(summary_offset_start);
  o.u32(crc32_update(summary_crc_, b.data(), b.size()));
  b.insert(b.end(), kMagic.begin(), kMagic.end());
  emit(b);
}

bool Writer::close() {
  if (closed_) return ok_;
  flush_chunk();
  std::vector<std::uint8_t> b;
  const std::size_t at = begin_record(b, Op::kDataEnd);
  Out o(b);
  o.u32(0);  // patched below: the CRC of everything before this record
  end_record(b, at);
  const std::uint32_t crc = data_crc_;
  for (int i = 0; i < 4; ++i)
    b[9 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
  emit(b);
  in_data_section_ = false;
  write_summary();
  closed_ = true;
  return ok_;
}

}  // namespace coflow::mcap
