// pcap / pcapng reading on synthetic captures (every supported layout) built in the test.
#include <gtest/gtest.h>

#include "coflow/mocap/capture_reader.hpp"

namespace coflow::mocap {
namespace {

using Bytes = std::vector<std::uint8_t>;

void put16(Bytes& b, std::uint16_t v, bool big) {
  if (big) {
    b.push_back(static_cast<std::uint8_t>(v >> 8));
    b.push_back(static_cast<std::uint8_t>(v));
  } else {
    b.push_back(static_cast<std::uint8_t>(v));
    b.push_back(static_cast<std::uint8_t>(v >> 8));
  }
}
void put32(Bytes& b, std::uint32_t v, bool big) {
  if (big) {
    put16(b, static_cast<std::uint16_t>(v >> 16), true);
    put16(b, static_cast<std::uint16_t>(v), true);
  } else {
    put16(b, static_cast<std::uint16_t>(v), false);
    put16(b, static_cast<std::uint16_t>(v >> 16), false);
  }
}

// IPv4 + UDP around `payload`, 10.0.0.1:1510 -> 10.0.0.2:5000.
Bytes ipv4_udp(const Bytes& payload, std::uint16_t frag = 0, std::uint8_t proto = 17) {
  Bytes b;
  const auto total = static_cast<std::uint16_t>(20 + 8 + payload.size());
  b.push_back(0x45);
  b.push_back(0);
  put16(b, total, true);
  put16(b, 0x1234, true);
  put16(b, frag, true);
  b.push_back(64);
  b.push_back(proto);
  put16(b, 0, true);
  put32(b, 0x0A000001, true);
  put32(b, 0x0A000002, true);
  put16(b, 1510, true);
  put16(b, 5000, true);
  put16(b, static_cast<std::uint16_t>(8 + payload.size()), true);
  put16(b, 0, true);
  b.insert(b.end(), payload.begin(), payload.end());
  return b;
}

Bytes link_frame(std::uint32_t link, const Bytes& ip) {
  Bytes b;
  switch (link) {
    case 1:  // Ethernet with one 802.1Q tag, and padding after the IP packet
      b.assign(12, 0xAA);
      put16(b, 0x8100, true);
      put16(b, 0x0005, true);
      put16(b, 0x0800, true);
      b.insert(b.end(), ip.begin(), ip.end());
      b.insert(b.end(), 6, 0x00);
      return b;
    case 0:  // BSD loopback, host order
      put32(b, 2, false);
      break;
    case 113:  // Linux cooked
      b.assign(14, 0);
      put16(b, 0x0800, true);
      break;
    case 276:  // Linux cooked v2
      put16(b, 0x0800, true);
      b.insert(b.end(), 18, 0);
      break;
    default:  // raw IPv4
      break;
  }
  b.insert(b.end(), ip.begin(), ip.end());
  return b;
}

Bytes pcap(std::uint32_t link, const std::vector<Bytes>& frames, bool big, bool nanos) {
  Bytes b;
  put32(b, nanos ? 0xA1B23C4D : 0xA1B2C3D4, big);
  put16(b, 2, big);
  put16(b, 4, big);
  put32(b, 0, big);
  put32(b, 0, big);
  put32(b, 65535, big);
  put32(b, link, big);
  std::uint32_t t = 0;
  for (const Bytes& f : frames) {
    put32(b, 1000 + t, big);
    put32(b, 500 + t, big);
    put32(b, static_cast<std::uint32_t>(f.size()), big);
    put32(b, static_cast<std::uint32_t>(f.size()), big);
    b.insert(b.end(), f.begin(), f.end());
    ++t;
  }
  return b;
}

void block(Bytes& out, std::uint32_t type, const Bytes& body, bool big) {
  Bytes padded = body;
  while (padded.size() % 4 != 0) padded.push_back(0);
  const auto len = static_cast<std::uint32_t>(12 + padded.size());
  put32(out, type, big);
  put32(out, len, big);
  out.insert(out.end(), padded.begin(), padded.end());
  put32(out, len, big);
}

Bytes pcapng(std::uint32_t link, const std::vector<Bytes>& frames, bool big) {
  Bytes out;
  Bytes shb;
  put32(shb, 0x1A2B3C4D, big);
  put16(shb, 1, big);
  put16(shb, 0, big);
  put32(shb, 0xFFFFFFFF, big);
  put32(shb, 0xFFFFFFFF, big);
  block(out, 0x0A0D0D0A, shb, big);
  Bytes idb;
  put16(idb, static_cast<std::uint16_t>(link), big);
  put16(idb, 0, big);
  put32(idb, 65535, big);
  put16(idb, 9, big);  // if_tsresol = 10^-9
  put16(idb, 1, big);
  idb.push_back(9);
  idb.insert(idb.end(), 3, 0);
  put16(idb, 0, big);  // opt_endofopt
  put16(idb, 0, big);
  block(out, 1, idb, big);
  block(out, 0x00000BAD, Bytes(8, 1), big);  // a custom block to skip
  std::uint64_t ts = 1'509'244'025'141'882'000ull;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    Bytes epb;
    if (i + 1 == frames.size()) {
      // Last one as a simple packet block (no timestamp).
      put32(epb, static_cast<std::uint32_t>(frames[i].size()), big);
      epb.insert(epb.end(), frames[i].begin(), frames[i].end());
      block(out, 3, epb, big);
      break;
    }
    put32(epb, 0, big);
    put32(epb, static_cast<std::uint32_t>(ts >> 32), big);
    put32(epb, static_cast<std::uint32_t>(ts), big);
    put32(epb, static_cast<std::uint32_t>(frames[i].size()), big);
    put32(epb, static_cast<std::uint32_t>(frames[i].size()), big);
    epb.insert(epb.end(), frames[i].begin(), frames[i].end());
    block(out, 6, epb, big);
    ts += 8'333'333;
  }
  return out;
}

const Bytes kPayload = {7, 0, 4, 0, 1, 2, 3, 4};

TEST(CaptureReader, EveryLinkTypeAndByteOrderYieldsTheDatagram) {
  for (const std::uint32_t link : {0u, 1u, 101u, 113u, 228u, 276u}) {
    const Bytes frame = link_frame(link, ipv4_udp(kPayload));
    for (const bool big : {false, true}) {
      for (const bool ng : {false, true}) {
        SCOPED_TRACE("link " + std::to_string(link) + (big ? " big" : " little") +
                     (ng ? " pcapng" : " pcap"));
        const Bytes file =
            ng ? pcapng(link, {frame, frame, frame}, big) : pcap(link, {frame, frame}, big, !big);
        std::vector<UdpDatagram> out;
        CaptureStats st;
        ASSERT_EQ(parse_capture(file.data(), file.size(), out, st), CaptureError::kOk);
        ASSERT_EQ(out.size(), ng ? 3u : 2u);
        EXPECT_EQ(out[0].payload, kPayload);
        EXPECT_EQ(out[0].src_port, 1510);
        EXPECT_EQ(out[0].dst_port, 5000);
        EXPECT_EQ(ipv4_to_string(out[0].src_ip), "10.0.0.1");
        EXPECT_EQ(ipv4_to_string(out[0].dst_ip), "10.0.0.2");
        if (ng) {
          EXPECT_EQ(out[0].timestamp_ns, 1'509'244'025'141'882'000);
          EXPECT_EQ(out[1].timestamp_ns - out[0].timestamp_ns, 8'333'333);
          EXPECT_EQ(out[2].timestamp_ns, out[1].timestamp_ns);  // SPB: no stamp of its own
          EXPECT_EQ(st.skipped_blocks, 1u);
        } else {
          // little-endian files here use the nanosecond magic, big-endian microseconds
          EXPECT_EQ(out[0].timestamp_ns, 1'000'000'000'000LL + (big ? 500'000 : 500));
        }
      }
    }
  }
}

TEST(CaptureReader, FragmentsNonUdpAndCutFilesAreCounted) {
  const Bytes frag = link_frame(101, ipv4_udp(kPayload, 0x2000));   // more fragments
  const Bytes later = link_frame(101, ipv4_udp(kPayload, 0x0010));  // offset != 0
  const Bytes tcp = link_frame(101, ipv4_udp(kPayload, 0, 6));
  const Bytes good = link_frame(101, ipv4_udp(kPayload));
  Bytes file = pcap(101, {frag, later, tcp, good}, false, false);
  std::vector<UdpDatagram> out;
  CaptureStats st;
  ASSERT_EQ(parse_capture(file.data(), file.size(), out, st), CaptureError::kOk);
  EXPECT_EQ(out.size(), 1u);
  EXPECT_EQ(st.fragments, 2u);
  EXPECT_EQ(st.non_udp, 1u);
  EXPECT_EQ(st.packets, 4u);

  file.resize(file.size() - 3);
  out.clear();
  EXPECT_EQ(parse_capture(file.data(), file.size(), out, st), CaptureError::kTruncated);
  EXPECT_EQ(out.size(), 0u);  // the good packet was the cut one

  const Bytes junk = {1, 2, 3, 4, 5, 6, 7, 8};
  EXPECT_EQ(parse_capture(junk.data(), junk.size(), out, st), CaptureError::kNotACapture);

  Bytes ng = pcapng(1, {link_frame(1, ipv4_udp(kPayload)), good}, false);
  ng[ng.size() - 1] ^= 0xFF;  // trailing block length disagrees
  EXPECT_EQ(parse_capture(ng.data(), ng.size(), out, st), CaptureError::kMalformed);
}

// GIVEN a UDP datagram larger than the MTU, split into three IPv4 fragments that arrive
// out of order WHEN the capture is read THEN exactly one datagram with the whole payload
// comes out.
TEST(CaptureReader, FragmentedDatagramIsReassembled) {
  Bytes payload(3000);
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i * 7);
  const Bytes whole = ipv4_udp(payload);  // 20 IP + 8 UDP + 3000
  const Bytes ip_payload(whole.begin() + 20, whole.end());
  auto fragment = [&](std::size_t off, std::size_t len, bool more) {
    Bytes f(whole.begin(), whole.begin() + 20);
    const auto total = static_cast<std::uint16_t>(20 + len);
    f[2] = static_cast<std::uint8_t>(total >> 8);
    f[3] = static_cast<std::uint8_t>(total);
    const auto fl = static_cast<std::uint16_t>((more ? 0x2000 : 0) | (off / 8));
    f[6] = static_cast<std::uint8_t>(fl >> 8);
    f[7] = static_cast<std::uint8_t>(fl);
    f.insert(f.end(), ip_payload.begin() + static_cast<long>(off),
             ip_payload.begin() + static_cast<long>(off + len));
    return link_frame(1, f);
  };
  const Bytes a = fragment(0, 1480, true);
  const Bytes b = fragment(1480, 1480, true);
  const Bytes c = fragment(2960, ip_payload.size() - 2960, false);
  const Bytes file = pcap(1, {c, a, b}, false, false);
  std::vector<UdpDatagram> out;
  CaptureStats st;
  ASSERT_EQ(parse_capture(file.data(), file.size(), out, st), CaptureError::kOk);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].payload, payload);
  EXPECT_EQ(st.fragments, 3u);
  EXPECT_EQ(st.reassembled, 1u);
  // A missing middle fragment never completes.
  const Bytes gap = pcap(1, {a, c}, false, false);
  out.clear();
  ASSERT_EQ(parse_capture(gap.data(), gap.size(), out, st), CaptureError::kOk);
  EXPECT_TRUE(out.empty());
}

TEST(CaptureReader, UdpLengthBeyondIpPacketIsRejected) {
  Bytes ip = ipv4_udp(kPayload);
  ip[24] = 0xFF;  // UDP length
  UdpDatagram d;
  CaptureStats st;
  EXPECT_FALSE(extract_udp(101, ip.data(), ip.size(), d, st));
  EXPECT_EQ(st.bad_packets, 1u);
}

}  // namespace
}  // namespace coflow::mocap
