// The MCAP core: what it writes reads back record for record, whatever the compression and
// chunking; its framing is the spec's; a truncated or corrupt file is an McapError.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "coflow/mcap/crc32.hpp"
#include "coflow/mcap/reader.hpp"
#include "coflow/mcap/writer.hpp"

namespace coflow::mcap {
namespace {

std::vector<std::uint8_t> payload(int i) {
  std::vector<std::uint8_t> p(24 + static_cast<std::size_t>(i % 7));
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = static_cast<std::uint8_t>(i * 31 + k);
  return p;
}

// Two channels of one schema, a third of another, `n` messages round robin, one metadata.
std::vector<std::uint8_t> sample_file(Compression c, std::size_t chunk_bytes, int n) {
  VectorSink sink;
  Writer w(sink, {"", "coflow test", c, chunk_bytes});
  const auto s1 = w.add_schema("coflow::msg::A", "omgidl", "module coflow { struct A {}; };");
  const auto s2 = w.add_schema("coflow::msg::B", "omgidl", "struct B {};");
  w.write_metadata("coflow", {{"scenario", "test"}, {"team_size", "3"}});
  const std::uint16_t ch[3] = {w.add_channel(s1, "coflow/a/1", "cdr", {{"qos", "x"}}),
                               w.add_channel(s1, "coflow/a/2", "cdr"),
                               w.add_channel(s2, "coflow/b", "cdr")};
  for (int i = 0; i < n; ++i) {
    const auto p = payload(i);
    EXPECT_TRUE(w.write_message(ch[i % 3], static_cast<std::uint32_t>(i), 1000 + 10ULL * i,
                                500 + 10ULL * i, p.data(), p.size()));
  }
  EXPECT_TRUE(w.close());
  EXPECT_EQ(w.stats().bytes_written, sink.bytes.size());
  return sink.bytes;
}

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, GivenMessagesInSeveralChunksWhenReadBackThenEveryRecordIsThere) {
  const int n = 300;
  const auto bytes = sample_file(GetParam(), 1024, n);
  const McapFile f = read_mcap(bytes);
  EXPECT_EQ(f.library, "coflow test");
  ASSERT_EQ(f.schemas.size(), 2U);
  EXPECT_EQ(f.schemas.at(1).name, "coflow::msg::A");
  EXPECT_EQ(f.schemas.at(2).encoding, "omgidl");
  ASSERT_EQ(f.channels.size(), 3U);
  EXPECT_EQ(f.channels.at(0).topic, "coflow/a/1");
  EXPECT_EQ(f.channels.at(0).metadata.at("qos"), "x");
  EXPECT_EQ(f.channels.at(2).schema_id, 2);
  ASSERT_EQ(f.messages.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const MessageRecord& m = f.messages[static_cast<std::size_t>(i)];
    EXPECT_EQ(m.channel_id, i % 3);
    EXPECT_EQ(m.sequence, static_cast<std::uint32_t>(i));
    EXPECT_EQ(m.log_time_ns, 1000 + 10ULL * i);
    EXPECT_EQ(m.publish_time_ns, 500 + 10ULL * i);
    EXPECT_EQ(m.data, payload(i));
  }
  ASSERT_EQ(f.metadata.size(), 1U);
  EXPECT_EQ(f.metadata[0].metadata.at("team_size"), "3");
  EXPECT_GT(f.chunk_count, 3U);
  ASSERT_TRUE(f.statistics.has_value());
  EXPECT_EQ(f.statistics->message_count, static_cast<std::uint64_t>(n));
  EXPECT_EQ(f.statistics->chunk_count, f.chunk_count);
  EXPECT_EQ(f.statistics->channel_message_counts.at(1), 100U);
  EXPECT_EQ(f.statistics->message_start_time_ns, 1000U);
  EXPECT_EQ(f.statistics->message_end_time_ns, 1000 + 10ULL * (n - 1));
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kLz4,
                                           Compression::kZstd));

TEST(McapFraming, GivenAFileThenItStartsAndEndsWithTheMagicAndTheFooterPointsAtTheSummary) {
  const auto bytes = sample_file(Compression::kNone, 1U << 20U, 10);
  ASSERT_GT(bytes.size(), 16U);
  EXPECT_EQ(0, std::memcmp(bytes.data(), kMagic.data(), 8));
  EXPECT_EQ(0, std::memcmp(bytes.data() + bytes.size() - 8, kMagic.data(), 8));
  const std::size_t footer = bytes.size() - 8 - 29;
  EXPECT_EQ(bytes[footer], static_cast<std::uint8_t>(Op::kFooter));
  std::uint64_t summary_start = 0;
  for (int i = 0; i < 8; ++i)
    summary_start |= static_cast<std::uint64_t>(bytes[footer + 9 + static_cast<std::size_t>(i)])
                     << (8 * i);
  ASSERT_LT(summary_start, bytes.size());
  EXPECT_EQ(bytes[summary_start], static_cast<std::uint8_t>(Op::kSchema));  // the copies first
  EXPECT_EQ(bytes[8], static_cast<std::uint8_t>(Op::kHeader));
}

TEST(McapCrc, GivenTheCheckStringThenTheIeeeValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32_update(0, reinterpret_cast<const std::uint8_t*>(s.data()), s.size()),
            0xCBF43926U);
}

// The table-driven CRC (eight bytes at a time) against the definition, a bit at a time: every
// length up to 80 at every alignment, whole and split in two updates.
TEST(McapCrc, GivenAnyLengthAlignmentAndSplitThenTheBitwiseValue) {
  auto bitwise = [](const std::uint8_t* d, std::size_t n) {
    std::uint32_t c = 0xFFFFFFFFU;
    for (std::size_t i = 0; i < n; ++i) {
      c ^= d[i];
      for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1U) : c >> 1U;
    }
    return ~c;
  };
  std::vector<std::uint8_t> bytes(96);
  for (std::size_t i = 0; i < bytes.size(); ++i)
    bytes[i] = static_cast<std::uint8_t>(i * 37U + 11U);
  for (std::size_t at = 0; at < 8; ++at) {
    for (std::size_t n = 0; n <= 80; ++n) {
      const std::uint8_t* d = bytes.data() + at;
      const std::uint32_t want = bitwise(d, n);
      ASSERT_EQ(crc32_update(0, d, n), want) << "at " << at << ", " << n << " bytes";
      const std::size_t half = n / 3;
      ASSERT_EQ(crc32_update(crc32_update(0, d, half), d + half, n - half), want)
          << "at " << at << ", " << n << " bytes split at " << half;
    }
  }
}

TEST(McapReader, GivenEveryTruncationOfAFileThenEachIsAnErrorNeverACrash) {
  for (const Compression c : {Compression::kNone, Compression::kLz4, Compression::kZstd}) {
    const auto bytes = sample_file(c, 256, 12);
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      const std::vector<std::uint8_t> cut(bytes.begin(),
                                          bytes.begin() + static_cast<std::ptrdiff_t>(n));
      EXPECT_THROW(read_mcap(cut), McapError) << "cut at " << n;
    }
  }
}

TEST(McapReader, GivenEveryByteFlippedThenTheReaderEitherReadsOrSaysWhyNeverCrashes) {
  const auto bytes = sample_file(Compression::kLz4, 256, 20);
  int errors = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    auto bad = bytes;
    bad[i] ^= 0x5AU;
    try {
      (void)read_mcap(bad);
    } catch (const McapError& e) {
      ++errors;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  }
  // The CRCs catch most flips (a flipped message index or timestamp in the summary may not).
  EXPECT_GT(errors, static_cast<int>(bytes.size() / 2));
}

class FailingSink : public ByteSink {
 public:
  explicit FailingSink(std::size_t budget) : budget_(budget) {}
  bool write(const std::uint8_t*, std::size_t size) override {
    if (size > budget_) return false;
    budget_ -= size;
    return true;
  }

 private:
  std::size_t budget_;
};

TEST(McapWriter, GivenASinkThatFailsThenWritesReportFailureAndCloseSaysSo) {
  FailingSink sink(100);
  Writer w(sink, {"", "t", Compression::kNone, 64});
  const auto s = w.add_schema("S", "omgidl", "");
  const auto ch = w.add_channel(s, "t", "cdr");
  const std::vector<std::uint8_t> p(50, 1);
  bool refused = false;
  for (int i = 0; i < 10 && !refused; ++i)
    refused = !w.write_message(ch, 0, static_cast<std::uint64_t>(i), 0, p.data(), p.size());
  EXPECT_TRUE(refused);
  EXPECT_FALSE(w.ok());
  EXPECT_FALSE(w.close());
}

TEST(McapWriter, GivenAnUnknownChannelThenTheMessageIsRefused) {
  VectorSink sink;
  Writer w(sink, {});
  const std::uint8_t b = 0;
  EXPECT_FALSE(w.write_message(3, 0, 0, 0, &b, 1));
  EXPECT_TRUE(w.close());
  EXPECT_EQ(read_mcap(sink.bytes).messages.size(), 0U);
}

}  // namespace
}  // namespace coflow::mcap
