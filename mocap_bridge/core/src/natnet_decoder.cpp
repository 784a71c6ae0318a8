#include "coflow/mocap/natnet_decoder.hpp"

#include <cstring>

#include "coflow/mocap/byte_reader.hpp"

namespace coflow::mocap {

const char* to_string(ParseError e) {
  switch (e) {
    case ParseError::kOk:
      return "ok";
    case ParseError::kTooShort:
      return "too short for a NatNet header";
    case ParseError::kLengthMismatch:
      return "header length runs past the datagram";
    case ParseError::kTruncated:
      return "truncated field";
    case ParseError::kNegativeCount:
      return "negative count";
    case ParseError::kCountTooLarge:
      return "count too large";
    case ParseError::kBadString:
      return "unterminated string";
    case ParseError::kBadSectionSize:
      return "section byte count disagrees with content";
    case ParseError::kUnsupportedVersion:
      return "unsupported NatNet version";
    case ParseError::kUnknownMessage:
      return "unknown message id";
    case ParseError::kWrongMessage:
      return "unexpected message id";
    case ParseError::kCount_:
      break;
  }
  return "?";
}

const char* to_string(MessageId id) {
  switch (id) {
    case MessageId::kConnect:
      return "connect";
    case MessageId::kServerInfo:
      return "server_info";
    case MessageId::kRequest:
      return "request";
    case MessageId::kResponse:
      return "response";
    case MessageId::kRequestModelDef:
      return "request_model_def";
    case MessageId::kModelDef:
      return "model_def";
    case MessageId::kRequestFrameOfData:
      return "request_frame";
    case MessageId::kFrameOfData:
      return "frame_of_data";
    case MessageId::kMessageString:
      return "message_string";
    case MessageId::kDisconnect:
      return "disconnect";
    case MessageId::kKeepAlive:
      return "keep_alive";
    case MessageId::kDisconnectByTimeout:
      return "disconnect_by_timeout";
    case MessageId::kEchoRequest:
      return "echo_request";
    case MessageId::kEchoResponse:
      return "echo_response";
    case MessageId::kDiscovery:
      return "discovery";
    case MessageId::kUnrecognizedRequest:
      return "unrecognized_request";
  }
  return "?";
}

namespace {

// Minimum wire sizes of repeated elements, used to reject counts that cannot fit before
// any loop runs (NatNet 3+ layouts).
constexpr std::size_t kMarkerBytes = 12;         // x y z
constexpr std::size_t kMarkerSetMinBytes = 5;    // name NUL + count
constexpr std::size_t kRigidBodyBytes = 38;      // id, xyz, quat, error, params
constexpr std::size_t kSkeletonMinBytes = 8;     // id + bone count
constexpr std::size_t kAssetMinBytes = 12;       // id + bone count + marker count
constexpr std::size_t kAssetMarkerBytes = 26;    // id xyz size params residual
constexpr std::size_t kLabeledMarkerBytes = 26;  // id xyz size params residual
constexpr std::size_t kAnalogMinBytes = 8;       // id + channel count
constexpr std::size_t kChannelMinBytes = 4;      // frame count
constexpr std::size_t kSenderBytes = 264;        // name[256] + 2 * u8[4]

// Decoding context: the reader plus the first error seen.
struct Ctx {
  ByteReader r;
  ParseError err = ParseError::kOk;

  bool fail(ParseError e) {
    if (err == ParseError::kOk) err = e;
    return false;
  }
  bool truncated() { return fail(ParseError::kTruncated); }
  bool i32(std::int32_t& v) { return r.i32(v) || truncated(); }
  bool u32(std::uint32_t& v) { return r.u32(v) || truncated(); }
  bool u64(std::uint64_t& v) { return r.u64(v) || truncated(); }
  bool i16(std::int16_t& v) { return r.i16(v) || truncated(); }
  bool f32(float& v) { return r.f32(v) || truncated(); }
  bool f64(double& v) { return r.f64(v) || truncated(); }
  bool skip(std::size_t n) { return r.skip(n) || truncated(); }
  bool cstr(const char*& s, std::size_t& n) {
    return r.cstring(s, n, kMaxNameLength) || fail(ParseError::kBadString);
  }
  bool skip_cstr() {
    const char* s = nullptr;
    std::size_t n = 0;
    return cstr(s, n);
  }
  // A count >= 0 whose elements (each >= min_bytes) fit in what is left.
  bool count(std::int32_t& n, std::size_t min_bytes) {
    if (!i32(n)) return false;
    if (n < 0) return fail(ParseError::kNegativeCount);
    if (static_cast<std::uint64_t>(n) * min_bytes > r.remaining()) {
      return fail(ParseError::kCountTooLarge);
    }
    return true;
  }
};

// NatNet 4.1+: a byte count follows each section count. Returns the expected end offset
// of the section (or SIZE_MAX when the version has none).
bool section_size(Ctx& c, NatNetVersion v, std::size_t& end_offset) {
  end_offset = SIZE_MAX;
  if (!v.has_section_sizes()) return true;
  std::int32_t n = 0;
  if (!c.i32(n)) return false;
  if (n < 0 || static_cast<std::size_t>(n) > c.r.remaining()) {
    return c.fail(ParseError::kBadSectionSize);
  }
  end_offset = c.r.offset() + static_cast<std::size_t>(n);
  return true;
}

// Checks the content of a section against its declared size; non-strict skips any
// bytes the declared size adds (fields of a newer minor version).
bool section_end(Ctx& c, std::size_t end_offset, bool strict) {
  if (end_offset == SIZE_MAX) return true;
  const std::size_t at = c.r.offset();
  if (at == end_offset) return true;
  if (strict || at > end_offset) return c.fail(ParseError::kBadSectionSize);
  return c.skip(end_offset - at);
}

bool read_rigid_body(Ctx& c, NatNetRigidBody& b) {
  return c.i32(b.id) && c.f32(b.x) && c.f32(b.y) && c.f32(b.z) && c.f32(b.qx) && c.f32(b.qy) &&
         c.f32(b.qz) && c.f32(b.qw) && c.f32(b.mean_error) && c.i16(b.params);
}

bool read_labeled_marker(Ctx& c, NatNetLabeledMarker& m) {
  return c.i32(m.id) && c.f32(m.x) && c.f32(m.y) && c.f32(m.z) && c.f32(m.size) &&
         c.i16(m.params) && c.f32(m.residual);
}

// Force plates and devices share a layout: id, channel count, per channel a frame count
// and that many floats.
bool skip_analog_items(Ctx& c, std::int32_t count) {
  for (std::int32_t i = 0; i < count; ++i) {
    std::int32_t id = 0;
    std::int32_t channels = 0;
    if (!c.i32(id) || !c.count(channels, kChannelMinBytes)) return false;
    for (std::int32_t ch = 0; ch < channels; ++ch) {
      std::int32_t frames = 0;
      if (!c.count(frames, 4) || !c.skip(static_cast<std::size_t>(frames) * 4)) return false;
    }
  }
  return true;
}

bool read_frame(Ctx& c, NatNetVersion v, NatNetFrame& f, bool strict) {
  std::size_t end = 0;
  if (!c.i32(f.frame_number)) return false;

  // Marker sets: name, count, xyz each.
  if (!c.count(f.marker_set_count, kMarkerSetMinBytes) || !section_size(c, v, end)) return false;
  for (std::int32_t i = 0; i < f.marker_set_count; ++i) {
    std::int32_t n = 0;
    if (!c.skip_cstr() || !c.count(n, kMarkerBytes) ||
        !c.skip(static_cast<std::size_t>(n) * kMarkerBytes)) {
      return false;
    }
  }
  if (!section_end(c, end, strict)) return false;

  // Legacy "other" (unlabeled) markers.
  if (!c.count(f.other_marker_count, kMarkerBytes) || !section_size(c, v, end) ||
      !c.skip(static_cast<std::size_t>(f.other_marker_count) * kMarkerBytes) ||
      !section_end(c, end, strict)) {
    return false;
  }

  // Rigid bodies.
  std::int32_t n_bodies = 0;
  if (!c.count(n_bodies, kRigidBodyBytes)) return false;
  if (static_cast<std::size_t>(n_bodies) > kMaxRigidBodies) {
    return c.fail(ParseError::kCountTooLarge);
  }
  if (!section_size(c, v, end)) return false;
  f.rigid_body_count = static_cast<std::size_t>(n_bodies);
  for (std::size_t i = 0; i < f.rigid_body_count; ++i) {
    if (!read_rigid_body(c, f.rigid_bodies[i])) return false;
  }
  if (!section_end(c, end, strict)) return false;

  // Skeletons: id, bones (rigid-body layout).
  if (!c.count(f.skeleton_count, kSkeletonMinBytes) || !section_size(c, v, end)) return false;
  for (std::int32_t i = 0; i < f.skeleton_count; ++i) {
    std::int32_t id = 0;
    std::int32_t bones = 0;
    if (!c.i32(id) || !c.count(bones, kRigidBodyBytes) ||
        !c.skip(static_cast<std::size_t>(bones) * kRigidBodyBytes)) {
      return false;
    }
    f.skeleton_rigid_body_count += bones;
  }
  if (!section_end(c, end, strict)) return false;

  // Assets (NatNet 4.1+): id, bones, markers.
  if (v.at_least(4, 1)) {
    if (!c.count(f.asset_count, kAssetMinBytes) || !section_size(c, v, end)) return false;
    for (std::int32_t i = 0; i < f.asset_count; ++i) {
      std::int32_t id = 0;
      std::int32_t bones = 0;
      std::int32_t markers = 0;
      if (!c.i32(id) || !c.count(bones, kRigidBodyBytes) ||
          !c.skip(static_cast<std::size_t>(bones) * kRigidBodyBytes) ||
          !c.count(markers, kAssetMarkerBytes) ||
          !c.skip(static_cast<std::size_t>(markers) * kAssetMarkerBytes)) {
        return false;
      }
    }
    if (!section_end(c, end, strict)) return false;
  }

  // Labeled markers: the first kMaxLabeledMarkers are kept.
  if (!c.count(f.labeled_marker_count, kLabeledMarkerBytes) || !section_size(c, v, end)) {
    return false;
  }
  for (std::int32_t i = 0; i < f.labeled_marker_count; ++i) {
    NatNetLabeledMarker m;
    if (!read_labeled_marker(c, m)) return false;
    if (f.labeled_markers_stored < kMaxLabeledMarkers) {
      f.labeled_markers[f.labeled_markers_stored++] = m;
    }
  }
  if (!section_end(c, end, strict)) return false;

  // Force plates, devices.
  if (!c.count(f.force_plate_count, kAnalogMinBytes) || !section_size(c, v, end) ||
      !skip_analog_items(c, f.force_plate_count) || !section_end(c, end, strict)) {
    return false;
  }
  if (!c.count(f.device_count, kAnalogMinBytes) || !section_size(c, v, end) ||
      !skip_analog_items(c, f.device_count) || !section_end(c, end, strict)) {
    return false;
  }

  // Suffix.
  if (!c.u32(f.timecode) || !c.u32(f.timecode_subframe) || !c.f64(f.timestamp_s) ||
      !c.u64(f.mid_exposure_ticks) || !c.u64(f.camera_data_received_ticks) ||
      !c.u64(f.transmit_ticks)) {
    return false;
  }
  // NatNet 4.1 added two u32 precision-timestamp fields before the frame params; some
  // servers leave them out, so they are read only when the bytes for them are there
  // (params 2 + precision 8 at least).
  if (v.at_least(4, 1) && c.r.remaining() >= 10) {
    f.has_precision_timestamp = true;
    if (!c.u32(f.precision_timestamp_s) || !c.u32(f.precision_timestamp_fraction)) return false;
  }
  if (!c.i16(f.params)) return false;
  // End-of-data tag (int32 0); optional, since some encoders omit it, but 1-3 stray
  // bytes are a cut tag.
  if (c.r.remaining() > 0) {
    std::int32_t eod = 0;
    if (!c.i32(eod)) return false;
  }
  if (strict && c.r.remaining() != 0) return c.fail(ParseError::kBadSectionSize);
  return true;
}

bool read_sender(Ctx& c, NatNetSender& s) {
  if (c.r.remaining() < kSenderBytes) return c.truncated();
  const std::uint8_t* p = c.r.position();
  // The name field is 256 bytes; Motive leaves garbage after the NUL.
  std::size_t len = 0;
  while (len < kMaxNameLength && p[len] != 0) ++len;
  std::memcpy(s.name.data(), p, len);
  s.name[len] = '\0';
  c.skip(kMaxNameLength + 1);
  for (auto& b : s.app_version) {
    std::uint8_t v = 0;
    c.r.u8(v);
    b = v;
  }
  for (auto& b : s.natnet_version) {
    std::uint8_t v = 0;
    c.r.u8(v);
    b = v;
  }
  return true;
}

// Rigid body description (NAT_MODELDEF type 1), NatNet 3+.
bool read_rigid_body_description(Ctx& c, NatNetVersion v, NatNetRigidBodyDescription* d) {
  const char* name = nullptr;
  std::size_t len = 0;
  std::int32_t id = 0;
  std::int32_t parent = 0;
  std::array<float, 3> offset{};
  if (!c.cstr(name, len) || !c.i32(id) || !c.i32(parent) || !c.f32(offset[0]) ||
      !c.f32(offset[1]) || !c.f32(offset[2])) {
    return false;
  }
  if (v.at_least(4, 2) && !c.skip(16)) return false;  // orientation quaternion (4.2+)
  std::int32_t markers = 0;
  if (!c.count(markers, kMarkerBytes + 4)) return false;
  const std::size_t n = static_cast<std::size_t>(markers);
  if (d != nullptr) {
    d->name.assign(name, len);
    d->id = id;
    d->parent_id = parent;
    d->offset = offset;
    d->marker_offsets.resize(n);
    d->marker_active_labels.resize(n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::array<float, 3> m{};
    if (!c.f32(m[0]) || !c.f32(m[1]) || !c.f32(m[2])) return false;
    if (d != nullptr) d->marker_offsets[i] = m;
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::int32_t label = 0;
    if (!c.i32(label)) return false;
    if (d != nullptr) d->marker_active_labels[i] = label;
  }
  if (v.major >= 4) {
    for (std::size_t i = 0; i < n; ++i) {
      const char* mname = nullptr;
      std::size_t mlen = 0;
      if (!c.cstr(mname, mlen)) return false;
      if (d != nullptr) d->marker_names.emplace_back(mname, mlen);
    }
  }
  return true;
}

bool read_model_definitions(Ctx& c, NatNetVersion v, NatNetModelDefinitions& m) {
  std::int32_t datasets = 0;
  if (!c.count(datasets, 4)) return false;
  for (std::int32_t i = 0; i < datasets; ++i) {
    std::int32_t type = 0;
    if (!c.i32(type)) return false;
    std::size_t end = SIZE_MAX;
    if (v.has_section_sizes() && !section_size(c, v, end)) return false;
    switch (type) {
      case 0: {  // marker set
        const char* name = nullptr;
        std::size_t len = 0;
        std::int32_t n = 0;
        if (!c.cstr(name, len) || !c.count(n, 1)) return false;
        NatNetMarkerSetDescription ms;
        ms.name.assign(name, len);
        for (std::int32_t k = 0; k < n; ++k) {
          const char* mn = nullptr;
          std::size_t ml = 0;
          if (!c.cstr(mn, ml)) return false;
          ms.marker_names.emplace_back(mn, ml);
        }
        m.marker_sets.push_back(std::move(ms));
        break;
      }
      case 1: {  // rigid body
        NatNetRigidBodyDescription d;
        if (!read_rigid_body_description(c, v, &d)) return false;
        m.rigid_bodies.push_back(std::move(d));
        break;
      }
      case 2: {  // skeleton: name, id, bones
        std::int32_t id = 0;
        std::int32_t bones = 0;
        if (!c.skip_cstr() || !c.i32(id) || !c.count(bones, 25)) return false;
        for (std::int32_t k = 0; k < bones; ++k) {
          if (!read_rigid_body_description(c, v, nullptr)) return false;
        }
        ++m.skeleton_count;
        break;
      }
      case 3: {  // force plate
        std::int32_t id = 0;
        std::int32_t channels = 0;
        std::int32_t plate_type = 0;
        std::int32_t data_type = 0;
        // width, length, origin(3), calibration 12x12, corners 4x3
        if (!c.i32(id) || !c.skip_cstr() || !c.skip(std::size_t{4} * (2 + 3 + 144 + 12)) ||
            !c.i32(plate_type) || !c.i32(data_type) || !c.count(channels, 1)) {
          return false;
        }
        for (std::int32_t k = 0; k < channels; ++k) {
          if (!c.skip_cstr()) return false;
        }
        ++m.force_plate_count;
        break;
      }
      case 4: {  // device
        std::int32_t id = 0;
        std::int32_t dtype = 0;
        std::int32_t data_type = 0;
        std::int32_t channels = 0;
        if (!c.i32(id) || !c.skip_cstr() || !c.skip_cstr() || !c.i32(dtype) || !c.i32(data_type) ||
            !c.count(channels, 1)) {
          return false;
        }
        for (std::int32_t k = 0; k < channels; ++k) {
          if (!c.skip_cstr()) return false;
        }
        ++m.device_count;
        break;
      }
      case 5: {  // camera: name, position, orientation
        if (!c.skip_cstr() || !c.skip(12 + 16)) return false;
        ++m.camera_count;
        break;
      }
      default: {
        // Assets (6) and newer types: only skippable where the size field exists.
        if (end == SIZE_MAX) return c.fail(ParseError::kUnknownMessage);
        if (type == 6) {
          ++m.asset_count;
        } else {
          ++m.unknown_count;
        }
        if (!c.skip(end - c.r.offset())) return false;
        break;
      }
    }
    if (!section_end(c, end, false)) return false;
  }
  return true;
}

}  // namespace

ParseError parse_header(const std::uint8_t* data, std::size_t size, NatNetHeader& out) {
  ByteReader r(data, size);
  if (!r.u16(out.message_id) || !r.u16(out.payload_bytes)) return ParseError::kTooShort;
  if (out.payload_bytes > r.remaining()) return ParseError::kLengthMismatch;
  return ParseError::kOk;
}

ParseError parse_frame(const std::uint8_t* payload, std::size_t size, NatNetVersion version,
                       NatNetFrame& out, bool strict) {
  if (version.major < 3 || version.major > 4) return ParseError::kUnsupportedVersion;
  Ctx c{ByteReader(payload, size)};
  // Reset only what a decode sets, not the whole 10 kB of arrays.
  out.marker_set_count = out.other_marker_count = out.skeleton_count = 0;
  out.skeleton_rigid_body_count = out.asset_count = out.labeled_marker_count = 0;
  out.force_plate_count = out.device_count = 0;
  out.rigid_body_count = 0;
  out.labeled_markers_stored = 0;
  out.has_precision_timestamp = false;
  out.precision_timestamp_s = out.precision_timestamp_fraction = 0;
  if (!read_frame(c, version, out, strict)) {
    out.rigid_body_count = 0;
    return c.err == ParseError::kOk ? ParseError::kTruncated : c.err;
  }
  return ParseError::kOk;
}

ParseError parse_sender(const std::uint8_t* payload, std::size_t size, NatNetSender& out) {
  Ctx c{ByteReader(payload, size)};
  if (!read_sender(c, out)) return c.err;
  return ParseError::kOk;
}

ParseError parse_server_info(const std::uint8_t* payload, std::size_t size, NatNetServerInfo& out) {
  Ctx c{ByteReader(payload, size)};
  out = NatNetServerInfo{};
  if (!read_sender(c, out.sender)) return c.err;
  if (c.r.remaining() == 0) return ParseError::kOk;  // pre-3.0 server: sender only
  std::uint16_t port = 0;
  std::uint8_t multicast = 0;
  if (!c.u64(out.clock_frequency_hz) || !(c.r.u16(port) || c.truncated()) ||
      !(c.r.u8(multicast) || c.truncated())) {
    return c.err;
  }
  for (auto& b : out.multicast_group) {
    if (!c.r.u8(b)) return ParseError::kTruncated;
  }
  out.has_clock = true;
  out.data_port = port;
  out.is_multicast = multicast != 0;
  return ParseError::kOk;
}

ParseError parse_model_definitions(const std::uint8_t* payload, std::size_t size,
                                   NatNetVersion version, NatNetModelDefinitions& out) {
  if (version.major < 3 || version.major > 4) return ParseError::kUnsupportedVersion;
  Ctx c{ByteReader(payload, size)};
  out = NatNetModelDefinitions{};
  if (!read_model_definitions(c, version, out)) {
    return c.err == ParseError::kOk ? ParseError::kTruncated : c.err;
  }
  return ParseError::kOk;
}

ParseError parse_echo(const std::uint8_t* payload, std::size_t size, bool is_response,
                      NatNetEcho& out) {
  Ctx c{ByteReader(payload, size)};
  out = NatNetEcho{};
  out.is_response = is_response;
  if (!c.u64(out.request_stamp)) return c.err;
  if (is_response && !c.u64(out.server_ticks)) return c.err;
  return ParseError::kOk;
}

ParseError NatNetDecoder::count(ParseError e) {
  if (e == ParseError::kOk) return e;
  ++stats_.rejected;
  ++stats_.by_error[static_cast<std::size_t>(e)];
  return e;
}

ParseError NatNetDecoder::decode(const std::uint8_t* data, std::size_t size) {
  ++stats_.packets;
  NatNetHeader h;
  if (const ParseError e = parse_header(data, size, h); e != ParseError::kOk) return count(e);
  const std::uint8_t* p = data + 4;
  const std::size_t n = h.payload_bytes;
  const auto id = static_cast<MessageId>(h.message_id);
  ParseError e = ParseError::kOk;
  switch (id) {
    case MessageId::kFrameOfData: {
      if (version_known_) {
        e = parse_frame(p, n, version_, frame_, false);
      } else {
        // No server info yet: the 4.1 layout is tried strictly first (its section byte
        // counts make a false match practically impossible), then the 3.x/4.0 one.
        e = parse_frame(p, n, NatNetVersion{4, 1}, frame_, true);
        if (e != ParseError::kOk) e = parse_frame(p, n, NatNetVersion{3, 0}, frame_, false);
      }
      if (e == ParseError::kOk) ++stats_.frames;
      break;
    }
    case MessageId::kServerInfo:
      e = parse_server_info(p, n, server_info_);
      if (e == ParseError::kOk) {
        has_server_info_ = true;
        const NatNetVersion v = server_info_.version();
        if (v.major >= 3 && v.major <= 4) {
          version_ = v;
          version_known_ = true;
        }
        if (server_info_.has_clock) clock_frequency_hz_ = server_info_.clock_frequency_hz;
      }
      break;
    case MessageId::kModelDef:
      if (version_known_) {
        e = parse_model_definitions(p, n, version_, model_);
      } else {
        // Layouts differ by version (marker names from 4.0, sizes from 4.1): take the
        // first that parses.
        for (const NatNetVersion v :
             {NatNetVersion{4, 1}, NatNetVersion{3, 0}, NatNetVersion{4, 0}}) {
          e = parse_model_definitions(p, n, v, model_);
          if (e == ParseError::kOk) break;
        }
      }
      break;
    case MessageId::kEchoRequest:
    case MessageId::kEchoResponse:
      e = parse_echo(p, n, id == MessageId::kEchoResponse, echo_);
      break;
    case MessageId::kConnect:
    case MessageId::kDiscovery:
      e = parse_sender(p, n, sender_);
      break;
    case MessageId::kRequest:
    case MessageId::kResponse:
    case MessageId::kRequestModelDef:
    case MessageId::kRequestFrameOfData:
    case MessageId::kMessageString:
    case MessageId::kDisconnect:
    case MessageId::kKeepAlive:
    case MessageId::kDisconnectByTimeout:
    case MessageId::kUnrecognizedRequest:
      break;  // nothing coflow needs in them; accepted as well-framed
    default:
      e = ParseError::kUnknownMessage;
      break;
  }
  if (e == ParseError::kOk) message_ = id;
  return count(e);
}

}  // namespace coflow::mocap
