#include "coflow/mocap/mocap_decode.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "coflow/mocap/capture_reader.hpp"
#include "coflow/mocap/capture_replay_source.hpp"
#include "coflow/mocap/natnet_decoder.hpp"
#include "coflow/mocap/pose_pipeline.hpp"

namespace coflow::mocap {
namespace {

constexpr const char* kHeader = "frame,timestamp_s,body_id,x,y,z,qx,qy,qz,qw,valid,latency_ms\n";

class Printer {
 public:
  Printer(UpAxis up, std::ostream& out)
      : pipeline_(FrameConvention{up, 1.0}, RigidBodyMap::passthrough()), out_(out) {}

  void frame(const NatNetDecoder& d, std::int64_t receive_ns) {
    to_mocap_frame(d.frame(), d.clock_frequency_hz(), receive_ns, nullptr, mf_);
    const std::size_t n = pipeline_.process(mf_, poses_);
    char line[320];
    for (std::size_t i = 0; i < n; ++i) {
      const BodyPose& p = poses_[i];
      const double lat_ms = p.latency_s * 1e3;
      char lat[32];
      if (std::isfinite(lat_ms)) {
        std::snprintf(lat, sizeof lat, "%.3f", lat_ms);
      } else {
        std::snprintf(lat, sizeof lat, "nan");
      }
      std::snprintf(line, sizeof line, "%lld,%.6f,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d,%s\n",
                    static_cast<long long>(p.frame_number), mf_.source_timestamp_s, p.body_id,
                    p.position_m.x(), p.position_m.y(), p.position_m.z(), p.orientation.x(),
                    p.orientation.y(), p.orientation.z(), p.orientation.w(), p.valid ? 1 : 0, lat);
      out_ << line;
    }
  }

 private:
  PosePipeline pipeline_;
  std::ostream& out_;
  MocapFrame mf_{};
  PoseArray poses_{};
};

// Packets that looked like NatNet (a valid header) but did not decode: counted, the first
// one described, reported in one line at the end.
struct Drops {
  std::size_t natnet{0};  // NatNet packets seen
  std::size_t dropped{0};
  std::string first;  // "packet 7 (FrameOfData): <why>"
  void drop(std::size_t index, MessageId id, ParseError e) {
    if (dropped++ == 0)
      first = "packet " + std::to_string(index) + " (" + to_string(id) + "): " + to_string(e);
  }
};

// Writes rows into `out` (a buffer: nothing reaches the caller's stream for a file that is
// not NatNet at all). Returns 2 for bad input; `drops` says what was left out.
int decode_into(const std::string& file, char up_axis, std::ostream& out, std::ostream& err,
                Drops& drops) {
  const std::string prefix = "coflow mocap decode: " + file + ": ";
  UpAxis up = UpAxis::kY;
  if (!parse_up_axis(std::string(1, up_axis), up)) {
    err << "coflow mocap decode: --up-axis: expected y or z, got '" << up_axis << "'\n";
    return 2;
  }
  std::vector<std::uint8_t> bytes;
  try {
    bytes = read_file_bytes(file);
  } catch (const std::exception&) {
    err << prefix << "cannot open\n";
    return 2;
  }
  NatNetDecoder decoder;
  Printer printer(up, out);
  out << kHeader;

  if (looks_like_capture(bytes.data(), bytes.size())) {
    std::vector<UdpDatagram> datagrams;
    CaptureStats stats;
    const CaptureError ce = parse_capture(bytes.data(), bytes.size(), datagrams, stats);
    for (const UdpDatagram& d : datagrams) {
      // A datagram without a NatNet header is other traffic on the wire, not a lost frame.
      NatNetHeader h;
      if (parse_header(d.payload.data(), d.payload.size(), h) != ParseError::kOk) continue;
      const std::size_t index = drops.natnet++;
      const ParseError e = decoder.decode(d.payload.data(), d.payload.size());
      if (e != ParseError::kOk) {
        drops.drop(index, static_cast<MessageId>(h.message_id), e);
        continue;
      }
      if (decoder.message() == MessageId::kFrameOfData) printer.frame(decoder, d.timestamp_ns);
    }
    if (ce != CaptureError::kOk) {
      err << prefix << to_string(ce) << " after " << stats.packets << " packets\n";
      return 2;
    }
    if (drops.natnet == 0) {
      err << prefix << "no NatNet packets among " << datagrams.size() << " UDP datagrams\n";
      return 2;
    }
    return 0;
  }

  // Raw NatNet: one or more packets back to back.
  std::size_t off = 0;
  while (off < bytes.size()) {
    NatNetHeader h;
    const ParseError he = parse_header(bytes.data() + off, bytes.size() - off, h);
    if (he != ParseError::kOk) {
      if (drops.natnet == 0) {
        err << prefix << "not a NatNet packet or capture: " << to_string(he) << "\n";
        return 2;
      }
      // No length to skip by: the rest of the file is lost.
      drops.drop(drops.natnet++, static_cast<MessageId>(0xffff), he);  // "?"
      break;
    }
    const std::size_t len = 4 + static_cast<std::size_t>(h.payload_bytes);
    const std::size_t index = drops.natnet++;
    const ParseError e = decoder.decode(bytes.data() + off, len);
    if (e != ParseError::kOk) {
      drops.drop(index, static_cast<MessageId>(h.message_id), e);
    } else if (decoder.message() == MessageId::kFrameOfData) {
      printer.frame(decoder, 0);
    }
    off += len;
  }
  if (drops.natnet == 0) {
    err << prefix << "empty file\n";
    return 2;
  }
  if (drops.dropped == drops.natnet) {
    err << prefix << "not a NatNet packet or capture: " << drops.first << "\n";
    drops.dropped = 0;  // said already
    return 2;
  }
  return 0;
}

}  // namespace

int run_mocap_decode(const std::string& file, char up_axis, std::ostream& out, std::ostream& err) {
  std::ostringstream rows;
  Drops drops;
  const int status = decode_into(file, up_axis, rows, err, drops);
  if (status != 0) return status;
  // Every frame that decoded is printed; what did not is said in one line, and the exit
  // status says the file was not whole.
  out << rows.str();
  if (drops.dropped == 0) return 0;
  err << "coflow mocap decode: " << file << ": " << drops.dropped << " of " << drops.natnet
      << " NatNet packets dropped (first: " << drops.first << ")\n";
  return 2;
}

int run_mocap_decode(int argc, char** argv) {
  std::string file;
  char up = 'y';
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--up-axis") {
      if (i + 1 >= argc) {
        std::cerr << "coflow mocap decode: --up-axis needs a value (y or z)\n";
        return 2;
      }
      const std::string v = argv[++i];
      if (v.size() != 1) {
        std::cerr << "coflow mocap decode: --up-axis: expected y or z, got '" << v << "'\n";
        return 2;
      }
      up = v[0];
    } else if (file.empty() && !a.empty() && a[0] != '-') {
      file = a;
    } else {
      std::cerr << "coflow mocap decode: unexpected argument '" << a
                << "' (usage: coflow mocap decode FILE [--up-axis y|z])\n";
      return 2;
    }
  }
  if (file.empty()) {
    std::cerr << "coflow mocap decode: missing FILE (usage: coflow mocap decode FILE "
                 "[--up-axis y|z])\n";
    return 2;
  }
  return run_mocap_decode(file, up, std::cout, std::cerr);
}

}  // namespace coflow::mocap
