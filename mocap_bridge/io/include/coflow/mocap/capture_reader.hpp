#pragma once
// pcap / pcapng reader for UDP over IPv4, written from the file-format specifications
// (no libpcap). pcap: both byte orders, micro- and nanosecond magic. pcapng: section
// header (either byte order), interface description (link type, if_tsresol), enhanced,
// simple and obsolete packet blocks; other blocks are skipped. Link types: Ethernet
// (with 802.1Q tags), BSD loopback (NULL/LOOP), raw IPv4, Linux cooked (SLL, SLL2).
// Bounds-checked throughout. IPv4 fragments are reassembled (bounded: 16 datagrams in
// flight, 64 fragments each), so NatNet frames larger than the MTU replay too.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace coflow::mocap {

struct UdpDatagram {
  std::int64_t timestamp_ns = 0;  // [ns since the Unix epoch] capture time
  std::uint32_t src_ip = 0;       // host byte order
  std::uint32_t dst_ip = 0;
  std::uint16_t src_port = 0;
  std::uint16_t dst_port = 0;
  std::vector<std::uint8_t> payload;
};

enum class CaptureError {
  kOk = 0,
  kNotACapture,  // no pcap / pcapng magic
  kTruncated,    // a header or block runs past the end of the file
  kMalformed,    // a block length or field that cannot be right
};

const char* to_string(CaptureError e);

struct CaptureStats {
  std::uint64_t packets = 0;           // link-layer packets seen
  std::uint64_t udp = 0;               // UDP/IPv4 datagrams extracted
  std::uint64_t non_ipv4 = 0;          // other network protocols (ARP, IPv6, ...)
  std::uint64_t non_udp = 0;           // IPv4 but not UDP
  std::uint64_t fragments = 0;         // IPv4 fragments seen
  std::uint64_t reassembled = 0;       // datagrams completed from fragments
  std::uint64_t unsupported_link = 0;  // packets on an unknown link type
  std::uint64_t bad_packets = 0;       // truncated / inconsistent headers
  std::uint64_t skipped_blocks = 0;    // pcapng blocks of other types
};

// True when `data` starts with a pcap or pcapng magic number.
bool looks_like_capture(const std::uint8_t* data, std::size_t size);

// Parses a whole capture in memory. On an error after some packets, `out` keeps the
// datagrams read so far.
CaptureError parse_capture(const std::uint8_t* data, std::size_t size,
                           std::vector<UdpDatagram>& out, CaptureStats& stats);

class Ipv4Reassembler;

// Link-layer frame -> UDP datagram (exposed for tests). Returns false when the packet is
// not (yet) a whole UDP/IPv4 datagram (counted in `stats`). Without a reassembler,
// fragments are counted and skipped.
bool extract_udp(std::uint32_t link_type, const std::uint8_t* data, std::size_t size,
                 UdpDatagram& out, CaptureStats& stats, Ipv4Reassembler* reassembler = nullptr);

// Dotted-quad form of a host-order IPv4 address.
std::string ipv4_to_string(std::uint32_t ip);

}  // namespace coflow::mocap
