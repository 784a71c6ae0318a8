#include "coflow/mocap/capture_reader.hpp"

#include <algorithm>
#include <cstring>

namespace coflow::mocap {

const char* to_string(CaptureError e) {
  switch (e) {
    case CaptureError::kOk:
      return "ok";
    case CaptureError::kNotACapture:
      return "not a pcap or pcapng file";
    case CaptureError::kTruncated:
      return "capture truncated";
    case CaptureError::kMalformed:
      return "malformed capture";
  }
  return "?";
}

namespace {

constexpr std::uint32_t kPcapMagicUs = 0xA1B2C3D4u;
constexpr std::uint32_t kPcapMagicNs = 0xA1B23C4Du;
constexpr std::uint32_t kPcapngShb = 0x0A0D0D0Au;
constexpr std::uint32_t kPcapngByteOrder = 0x1A2B3C4Du;

// Link types (tcpdump.org/linktypes.html).
constexpr std::uint32_t kLinkNull = 0;
constexpr std::uint32_t kLinkEthernet = 1;
constexpr std::uint32_t kLinkRaw = 101;
constexpr std::uint32_t kLinkLoop = 108;
constexpr std::uint32_t kLinkLinuxSll = 113;
constexpr std::uint32_t kLinkIpv4 = 228;
constexpr std::uint32_t kLinkLinuxSll2 = 276;

std::uint16_t be16(const std::uint8_t* p) { return static_cast<std::uint16_t>((p[0] << 8) | p[1]); }
std::uint32_t be32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | p[3];
}
std::uint32_t le32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[3]) << 24) | (static_cast<std::uint32_t>(p[2]) << 16) |
         (static_cast<std::uint32_t>(p[1]) << 8) | p[0];
}

// Reads u16/u32 in a file's byte order.
struct Endian {
  bool big = false;
  std::uint16_t u16(const std::uint8_t* p) const {
    return big ? be16(p) : static_cast<std::uint16_t>(p[0] | (p[1] << 8));
  }
  std::uint32_t u32(const std::uint8_t* p) const { return big ? be32(p) : le32(p); }
};

// UDP header + payload (`u`, `avail` bytes of IP payload) -> datagram.
bool parse_udp(const std::uint8_t* ip, const std::uint8_t* u, std::size_t avail, UdpDatagram& out,
               CaptureStats& st) {
  if (avail < 8) {
    ++st.bad_packets;
    return false;
  }
  const std::size_t udp_len = be16(u + 4);
  if (udp_len < 8 || udp_len > avail) {
    ++st.bad_packets;
    return false;
  }
  out.src_ip = be32(ip + 12);
  out.dst_ip = be32(ip + 16);
  out.src_port = be16(u);
  out.dst_port = be16(u + 2);
  out.payload.assign(u + 8, u + udp_len);
  ++st.udp;
  return true;
}

}  // namespace

// Bounded IPv4 reassembly (~64 MB worst case): at most kMaxPending datagrams in flight,
// kMaxFragments each; the oldest is dropped when full (counted as fragments that never completed).
class Ipv4Reassembler {
 public:
  static constexpr std::size_t kMaxPending = 16;
  static constexpr std::size_t kMaxFragments = 64;

  // Adds one fragment; when it completes a datagram, `whole` receives the IP payload
  // (UDP header first) and true is returned.
  bool add(const std::uint8_t* ip, std::size_t offset, bool more, const std::uint8_t* data,
           std::size_t size, std::vector<std::uint8_t>& whole) {
    const Key key{be32(ip + 12), be32(ip + 16), be16(ip + 4), ip[9]};
    Entry* e = nullptr;
    for (Entry& c : pending_) {
      if (c.key == key) e = &c;
    }
    if (e == nullptr) {
      if (pending_.size() >= kMaxPending) pending_.erase(pending_.begin());
      pending_.push_back(Entry{key, {}, 0, false});
      e = &pending_.back();
    }
    if (e->fragments.size() >= kMaxFragments) return false;
    e->fragments.push_back({offset, std::vector<std::uint8_t>(data, data + size)});
    if (!more) {
      e->total = offset + size;
      e->have_last = true;
    }
    if (!e->have_last) return false;
    // Complete when the fragments cover [0, total) without a gap.
    std::vector<const Fragment*> order;
    for (const Fragment& f : e->fragments) order.push_back(&f);
    std::sort(order.begin(), order.end(),
              [](const Fragment* a, const Fragment* b) { return a->offset < b->offset; });
    std::size_t covered = 0;
    for (const Fragment* f : order) {
      if (f->offset > covered) return false;
      covered = std::max(covered, f->offset + f->bytes.size());
    }
    if (covered < e->total) return false;
    whole.assign(e->total, 0);
    for (const Fragment* f : order) {
      const std::size_t end = std::min(e->total, f->offset + f->bytes.size());
      if (f->offset < end) {
        std::copy(f->bytes.begin(), f->bytes.begin() + static_cast<long>(end - f->offset),
                  whole.begin() + static_cast<long>(f->offset));
      }
    }
    pending_.erase(pending_.begin() + (e - pending_.data()));
    return true;
  }

 private:
  struct Key {
    std::uint32_t src, dst;
    std::uint16_t id;
    std::uint8_t proto;
    bool operator==(const Key& o) const {
      return src == o.src && dst == o.dst && id == o.id && proto == o.proto;
    }
  };
  struct Fragment {
    std::size_t offset;
    std::vector<std::uint8_t> bytes;
  };
  struct Entry {
    Key key;
    std::vector<Fragment> fragments;
    std::size_t total;
    bool have_last;
  };
  std::vector<Entry> pending_;
};

namespace {

bool parse_ipv4_udp(const std::uint8_t* p, std::size_t n, UdpDatagram& out, CaptureStats& st,
                    Ipv4Reassembler* reasm) {
  if (n < 20) {
    ++st.bad_packets;
    return false;
  }
  if ((p[0] >> 4) != 4) {
    ++st.non_ipv4;
    return false;
  }
  const std::size_t ihl = static_cast<std::size_t>(p[0] & 0x0F) * 4;
  const std::size_t total = be16(p + 2);
  if (ihl < 20 || total < ihl || total > n) {
    ++st.bad_packets;
    return false;
  }
  if (p[9] != 17) {
    ++st.non_udp;
    return false;
  }
  const std::uint16_t frag = be16(p + 6);
  const bool more = (frag & 0x2000) != 0;
  const std::size_t offset = static_cast<std::size_t>(frag & 0x1FFF) * 8;
  if (more || offset != 0) {
    ++st.fragments;
    if (reasm == nullptr) return false;
    std::vector<std::uint8_t> whole;
    if (!reasm->add(p, offset, more, p + ihl, total - ihl, whole)) return false;
    ++st.reassembled;
    return parse_udp(p, whole.data(), whole.size(), out, st);
  }
  return parse_udp(p, p + ihl, total - ihl, out, st);
}

}  // namespace

std::string ipv4_to_string(std::uint32_t ip) {
  return std::to_string(ip >> 24) + "." + std::to_string((ip >> 16) & 0xFF) + "." +
         std::to_string((ip >> 8) & 0xFF) + "." + std::to_string(ip & 0xFF);
}

bool extract_udp(std::uint32_t link_type, const std::uint8_t* d, std::size_t n, UdpDatagram& out,
                 CaptureStats& st, Ipv4Reassembler* reasm) {
  switch (link_type) {
    case kLinkEthernet: {
      if (n < 14) break;
      std::size_t off = 12;
      std::uint16_t type = be16(d + off);
      // 802.1Q / 802.1ad tags (at most two).
      for (int tags = 0; tags < 2 && (type == 0x8100 || type == 0x88A8); ++tags) {
        off += 4;
        if (n < off + 2) {
          ++st.bad_packets;
          return false;
        }
        type = be16(d + off);
      }
      off += 2;
      if (type != 0x0800) {
        ++st.non_ipv4;
        return false;
      }
      return parse_ipv4_udp(d + off, n - off, out, st, reasm);
    }
    case kLinkNull:
    case kLinkLoop: {
      if (n < 4) break;
      // Address family in the capturing host's byte order (NULL) or network order (LOOP);
      // AF_INET is 2 everywhere.
      const std::uint32_t fam_le = le32(d);
      const std::uint32_t fam_be = be32(d);
      if (fam_le != 2 && fam_be != 2) {
        ++st.non_ipv4;
        return false;
      }
      return parse_ipv4_udp(d + 4, n - 4, out, st, reasm);
    }
    case kLinkRaw:
    case kLinkIpv4:
      return parse_ipv4_udp(d, n, out, st, reasm);
    case kLinkLinuxSll: {
      if (n < 16) break;
      if (be16(d + 14) != 0x0800) {
        ++st.non_ipv4;
        return false;
      }
      return parse_ipv4_udp(d + 16, n - 16, out, st, reasm);
    }
    case kLinkLinuxSll2: {
      if (n < 20) break;
      if (be16(d) != 0x0800) {
        ++st.non_ipv4;
        return false;
      }
      return parse_ipv4_udp(d + 20, n - 20, out, st, reasm);
    }
    default:
      ++st.unsupported_link;
      return false;
  }
  ++st.bad_packets;
  return false;
}

bool looks_like_capture(const std::uint8_t* d, std::size_t n) {
  if (n < 4) return false;
  const std::uint32_t m = le32(d);
  const std::uint32_t mb = be32(d);
  return m == kPcapMagicUs || m == kPcapMagicNs || mb == kPcapMagicUs || mb == kPcapMagicNs ||
         m == kPcapngShb;
}

namespace {

CaptureError parse_pcap(const std::uint8_t* d, std::size_t n, std::vector<UdpDatagram>& out,
                        CaptureStats& st) {
  Ipv4Reassembler reasm;
  if (n < 24) return CaptureError::kTruncated;
  Endian e;
  const std::uint32_t m = le32(d);
  e.big = !(m == kPcapMagicUs || m == kPcapMagicNs);
  const std::uint32_t magic = e.u32(d);
  const bool nanos = magic == kPcapMagicNs;
  const std::uint32_t link = e.u32(d + 20) & 0x0FFFFFFFu;  // upper bits: FCS info
  std::size_t off = 24;
  while (off < n) {
    if (n - off < 16) return CaptureError::kTruncated;
    const std::uint32_t sec = e.u32(d + off);
    const std::uint32_t frac = e.u32(d + off + 4);
    const std::uint32_t incl = e.u32(d + off + 8);
    off += 16;
    if (incl > n - off) return CaptureError::kTruncated;
    ++st.packets;
    UdpDatagram dg;
    dg.timestamp_ns = static_cast<std::int64_t>(sec) * 1000000000LL +
                      static_cast<std::int64_t>(frac) * (nanos ? 1 : 1000);
    if (extract_udp(link, d + off, incl, dg, st, &reasm)) out.push_back(std::move(dg));
    off += incl;
  }
  return CaptureError::kOk;
}

struct Interface {
  std::uint32_t link = 0;
  // Timestamp units per second: 10^6 by default (if_tsresol absent).
  std::uint64_t units_per_s = 1000000;
};

std::int64_t to_ns(std::uint64_t ts, std::uint64_t units_per_s) {
  if (units_per_s == 0) return 0;
  const std::uint64_t s = ts / units_per_s;
  const std::uint64_t rem = ts % units_per_s;
  // rem < units_per_s <= 1e18 could overflow rem * 1e9; reduce precision first for huge
  // resolutions (finer than a nanosecond).
  if (units_per_s > 1000000000ull) {
    return static_cast<std::int64_t>(s * 1000000000ull + rem / (units_per_s / 1000000000ull));
  }
  return static_cast<std::int64_t>(s * 1000000000ull + rem * 1000000000ull / units_per_s);
}

void read_idb_options(const Endian& e, const std::uint8_t* p, std::size_t n, Interface& iface) {
  std::size_t off = 0;
  while (n - off >= 4) {
    const std::uint16_t code = e.u16(p + off);
    const std::uint16_t len = e.u16(p + off + 2);
    off += 4;
    if (code == 0 || len > n - off) return;
    if (code == 9 && len >= 1) {  // if_tsresol
      const std::uint8_t v = p[off];
      const unsigned exp = v & 0x7F;
      std::uint64_t units = 1;
      if ((v & 0x80) != 0) {
        units = exp < 63 ? (1ull << exp) : 0;
      } else {
        for (unsigned i = 0; i < exp && units != 0; ++i) {
          units = units > 1844674407370955161ull ? 0 : units * 10;
        }
      }
      if (units != 0) iface.units_per_s = units;
    }
    off += (static_cast<std::size_t>(len) + 3) & ~static_cast<std::size_t>(3);
    if (off > n) return;
  }
}

CaptureError parse_pcapng(const std::uint8_t* d, std::size_t n, std::vector<UdpDatagram>& out,
                          CaptureStats& st) {
  Ipv4Reassembler reasm;
  Endian e;
  std::vector<Interface> ifaces;
  std::size_t off = 0;
  std::int64_t last_ts_ns = 0;
  while (off < n) {
    if (n - off < 12) return CaptureError::kTruncated;
    const std::uint8_t* b = d + off;
    if (le32(b) == kPcapngShb) {
      // A new section: byte order from its magic, interfaces start over.
      if (n - off < 28) return CaptureError::kTruncated;
      const std::uint32_t bo = le32(b + 8);
      if (bo == kPcapngByteOrder) {
        e.big = false;
      } else if (be32(b + 8) == kPcapngByteOrder) {
        e.big = true;
      } else {
        return CaptureError::kMalformed;
      }
      ifaces.clear();
    }
    const std::uint32_t type = e.u32(b);
    const std::uint32_t len = e.u32(b + 4);
    if (len < 12 || (len % 4) != 0) return CaptureError::kMalformed;
    if (len > n - off) return CaptureError::kTruncated;
    if (e.u32(b + len - 4) != len) return CaptureError::kMalformed;
    const std::uint8_t* body = b + 8;
    const std::size_t body_len = len - 12;
    switch (type) {
      case kPcapngShb:
        break;
      case 1: {  // interface description
        if (body_len < 8) return CaptureError::kMalformed;
        Interface iface;
        iface.link = e.u16(body);
        read_idb_options(e, body + 8, body_len - 8, iface);
        ifaces.push_back(iface);
        break;
      }
      case 6:    // enhanced packet
      case 2: {  // obsolete packet block
        if (body_len < 20) return CaptureError::kMalformed;
        const std::uint32_t id = type == 6 ? e.u32(body) : e.u16(body);
        const std::uint64_t ts =
            (static_cast<std::uint64_t>(e.u32(body + 4)) << 32) | e.u32(body + 8);
        const std::uint32_t cap = e.u32(body + 12);
        if (cap > body_len - 20) return CaptureError::kMalformed;
        ++st.packets;
        if (id >= ifaces.size()) {
          ++st.bad_packets;
          break;
        }
        UdpDatagram dg;
        dg.timestamp_ns = to_ns(ts, ifaces[id].units_per_s);
        last_ts_ns = dg.timestamp_ns;
        if (extract_udp(ifaces[id].link, body + 20, cap, dg, st, &reasm))
          out.push_back(std::move(dg));
        break;
      }
      case 3: {  // simple packet: interface 0, no timestamp
        if (body_len < 4) return CaptureError::kMalformed;
        const std::uint32_t orig = e.u32(body);
        const std::size_t cap = orig < body_len - 4 ? orig : body_len - 4;
        ++st.packets;
        if (ifaces.empty()) {
          ++st.bad_packets;
          break;
        }
        UdpDatagram dg;
        dg.timestamp_ns = last_ts_ns;
        if (extract_udp(ifaces[0].link, body + 4, cap, dg, st, &reasm))
          out.push_back(std::move(dg));
        break;
      }
      default:
        ++st.skipped_blocks;
        break;
    }
    off += len;
  }
  return CaptureError::kOk;
}

}  // namespace

CaptureError parse_capture(const std::uint8_t* data, std::size_t size,
                           std::vector<UdpDatagram>& out, CaptureStats& stats) {
  if (!looks_like_capture(data, size)) return CaptureError::kNotACapture;
  if (le32(data) == kPcapngShb) return parse_pcapng(data, size, out, stats);
  return parse_pcap(data, size, out, stats);
}

}  // namespace coflow::mocap
