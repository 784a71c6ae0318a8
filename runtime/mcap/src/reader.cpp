#include "coflow/mcap/reader.hpp"

#include <algorithm>
#include <string>

#include "bytes.hpp"
#include "coflow/mcap/compression.hpp"
#include "coflow/mcap/crc32.hpp"

namespace coflow::mcap {

using detail::Cursor;

namespace {

class Parser {
 public:
  explicit Parser(McapFile& out) : out_(out) {}

  // One record's body; `in_chunk`: Schema, Channel and Message only.
  void record(Op op, Cursor& c, bool in_chunk) {
    switch (op) {
      case Op::kSchema:
        return schema(c);
      case Op::kChannel:
        return channel(c);
      case Op::kMessage:
        return message(c);
      default:
        break;
    }
    if (in_chunk) c.fail("record 0x" + hex(op) + " inside a chunk");
    switch (op) {
      case Op::kChunk:
        return chunk(c);
      case Op::kMetadata: {
        MetadataRecord m;
        m.name = c.str();
        m.metadata = c.string_map();
        out_.metadata.push_back(std::move(m));
        return;
      }
      case Op::kHeader:
        c.fail("a second Header");
      default:
        return;  // indexes, attachments, records of later minor versions: not needed here
    }
  }

 private:
  static std::string hex(Op op) {
    static const char* const kDigits = "0123456789abcdef";
    const auto v = static_cast<unsigned>(op);
    return {kDigits[(v >> 4U) & 0xFU], kDigits[v & 0xFU]};
  }
  void schema(Cursor& c) {
    SchemaRecord s;
    s.id = c.u16();
    s.name = c.str();
    s.encoding = c.str();
    s.data = c.str();
    if (s.id == 0) c.fail("schema id 0 is reserved");
    out_.schemas[s.id] = std::move(s);
  }
  void channel(Cursor& c) {
    ChannelRecord ch;
    ch.id = c.u16();
    ch.schema_id = c.u16();
    ch.topic = c.str();
    ch.message_encoding = c.str();
    ch.metadata = c.string_map();
    if (ch.schema_id != 0 && out_.schemas.count(ch.schema_id) == 0)
      c.fail("channel " + std::to_string(ch.id) + " of unknown schema " +
             std::to_string(ch.schema_id));
    out_.channels[ch.id] = std::move(ch);
  }
  void message(Cursor& c) {
    MessageRecord m;
    m.channel_id = c.u16();
    m.sequence = c.u32();
    m.log_time_ns = c.u64();
    m.publish_time_ns = c.u64();
    const std::size_t n = c.left();
    const std::uint8_t* p = c.take(n);
    m.data.assign(p, p + n);
    if (out_.channels.count(m.channel_id) == 0)
      c.fail("message of unknown channel " + std::to_string(m.channel_id));
    out_.messages.push_back(std::move(m));
  }
  void chunk(Cursor& c) {
    c.u64();  // message start time
    c.u64();  // message end time
    const std::uint64_t uncompressed_size = c.u64();
    const std::uint32_t crc = c.u32();
    const std::string compression = c.str();
    const std::uint64_t size = c.u64();
    const std::uint64_t at = c.offset();
    const std::uint8_t* p = c.take(size);
    std::vector<std::uint8_t> records;
    try {
      records = decompress(compression, p, static_cast<std::size_t>(size), uncompressed_size);
    } catch (const McapError& e) {
      c.fail(e.what());
    }
    if (crc != 0 && crc32_update(0, records.data(), records.size()) != crc)
      c.fail("chunk CRC mismatch");
    Cursor inner(records.data(), records.size(), at);  // offsets: of the compressed bytes
    records_of(inner, true);
    ++out_.chunk_count;
  }

 public:
  // Every record until the cursor's end (a chunk) or until DataEnd (the file); the offset
  // just past DataEnd, or 0 inside a chunk.
  std::uint64_t records_of(Cursor& c, bool in_chunk) {
    while (!c.done()) {
      const auto op = static_cast<Op>(c.u8());
      const std::uint64_t length = c.u64();
      Cursor body(c.take(length), static_cast<std::size_t>(length), c.offset() - length);
      if (!in_chunk && op == Op::kDataEnd) return c.offset();
      if (!in_chunk && op == Op::kFooter) c.fail("Footer before DataEnd");
      record(op, body, in_chunk);
    }
    if (!in_chunk) c.fail("file ends before DataEnd (truncated: was the recorder stopped?)");
    return 0;
  }

 private:
  McapFile& out_;
};

// The Statistics record of the summary section, when there is one.
void read_statistics(const std::vector<std::uint8_t>& bytes, std::uint64_t summary_start,
                     std::uint64_t summary_end, McapFile& out) {
  if (summary_start == 0 || summary_start > summary_end) return;
  Cursor c(bytes.data() + summary_start, static_cast<std::size_t>(summary_end - summary_start),
           summary_start);
  while (!c.done()) {
    const auto op = static_cast<Op>(c.u8());
    const std::uint64_t length = c.u64();
    Cursor body(c.take(length), static_cast<std::size_t>(length), c.offset() - length);
    if (op != Op::kStatistics) continue;
    WriterStats s;
    s.message_count = body.u64();
    s.schema_count = body.u16();
    s.channel_count = body.u32();
    body.u32();  // attachments
    s.metadata_count = body.u32();
    s.chunk_count = body.u32();
    s.message_start_time_ns = body.u64();
    s.message_end_time_ns = body.u64();
    const std::uint32_t n = body.u32();
    Cursor m(body.take(n), n, body.offset() - n);
    while (!m.done()) {
      const std::uint16_t channel = m.u16();
      s.channel_message_counts[channel] = m.u64();
    }
    out.statistics = s;
  }
}

}  // namespace

McapFile read_mcap(const std::vector<std::uint8_t>& bytes) {
  McapFile out;
  Cursor c(bytes.data(), bytes.size(), 0);
  constexpr std::size_t kFooterBytes = 1 + 8 + 8 + 8 + 4;
  if (bytes.size() < 2 * kMagic.size() + kFooterBytes ||
      !std::equal(kMagic.begin(), kMagic.end(), bytes.begin()))
    throw McapError("not an MCAP file (no magic at its start)");
  if (!std::equal(kMagic.begin(), kMagic.end(), bytes.end() - kMagic.size()))
    throw McapError("no magic at the end (truncated: was the recorder stopped?)");
  c.take(kMagic.size());
  if (static_cast<Op>(c.u8()) != Op::kHeader) c.fail("the first record is not a Header");
  const std::uint64_t header_length = c.u64();
  Cursor header(c.take(header_length), static_cast<std::size_t>(header_length),
                c.offset() - header_length);
  out.profile = header.str();
  out.library = header.str();
  // The data section ends at DataEnd; the rest is summary, summary offsets and footer.
  const std::size_t footer_at = bytes.size() - kMagic.size() - kFooterBytes;
  Cursor data(bytes.data() + c.offset(), footer_at - static_cast<std::size_t>(c.offset()),
              c.offset());
  Parser parser(out);
  parser.records_of(data, false);
  Cursor footer(bytes.data() + footer_at, kFooterBytes, footer_at);
  if (static_cast<Op>(footer.u8()) != Op::kFooter || footer.u64() != kFooterBytes - 9)
    footer.fail("no Footer before the closing magic");
  const std::uint64_t summary_start = footer.u64();
  const std::uint64_t summary_offset_start = footer.u64();
  const std::uint32_t summary_crc = footer.u32();
  if (summary_start > footer_at || summary_offset_start > footer_at)
    footer.fail("Footer points past itself");
  if (summary_start != 0 && summary_crc != 0 &&
      crc32_update(0, bytes.data() + summary_start,
                   footer_at + kFooterBytes - 4 - static_cast<std::size_t>(summary_start)) !=
          summary_crc)
    footer.fail("summary CRC mismatch");
  read_statistics(bytes, summary_start,
                  summary_offset_start != 0 ? summary_offset_start : footer_at, out);
  return out;
}

}  // namespace coflow::mcap
