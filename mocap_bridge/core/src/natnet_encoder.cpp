#include "coflow/mocap/natnet_encoder.hpp"

#include <cstring>

namespace coflow::mocap {
namespace {

// Bounds-checked little-endian writer; once something does not fit it stays failed.
class ByteWriter {
 public:
  ByteWriter(std::uint8_t* buf, std::size_t capacity) : buf_(buf), cap_(capacity) {}
  bool ok() const { return ok_; }
  std::size_t size() const { return pos_; }

  void u8(std::uint8_t v) {
    if (room(1)) buf_[pos_++] = v;
  }
  void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v & 0xFF));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF));
  }
  void u64(std::uint64_t v) {
    u32(static_cast<std::uint32_t>(v & 0xFFFFFFFFu));
    u32(static_cast<std::uint32_t>(v >> 32));
  }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f32(float v) {
    std::uint32_t u = 0;
    std::memcpy(&u, &v, sizeof u);
    u32(u);
  }
  void f64(double v) {
    std::uint64_t u = 0;
    std::memcpy(&u, &v, sizeof u);
    u64(u);
  }
  void cstr(const std::string& s) {
    const std::size_t n = s.size() < kMaxNameLength ? s.size() : kMaxNameLength;
    if (!room(n + 1)) return;
    std::memcpy(buf_ + pos_, s.data(), n);
    pos_ += n;
    buf_[pos_++] = 0;
  }
  void zeros(std::size_t n) {
    if (!room(n)) return;
    std::memset(buf_ + pos_, 0, n);
    pos_ += n;
  }
  // Reserves a u32 to be filled in later (NatNet 4.1 section sizes).
  std::size_t placeholder() {
    const std::size_t at = pos_;
    u32(0);
    return at;
  }
  void patch_u32(std::size_t at, std::uint32_t v) {
    if (!ok_ || at + 4 > pos_) return;
    for (int i = 0; i < 4; ++i)
      buf_[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF);
  }
  void patch_u16(std::size_t at, std::uint16_t v) {
    if (!ok_ || at + 2 > pos_) return;
    buf_[at] = static_cast<std::uint8_t>(v & 0xFF);
    buf_[at + 1] = static_cast<std::uint8_t>(v >> 8);
  }

 private:
  bool room(std::size_t n) {
    if (!ok_ || cap_ - pos_ < n) ok_ = false;
    return ok_;
  }
  std::uint8_t* buf_;
  std::size_t cap_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

// Header with a payload length patched by finish().
std::size_t begin(ByteWriter& w, MessageId id) {
  w.u16(static_cast<std::uint16_t>(id));
  const std::size_t at = w.size();
  w.u16(0);
  return at;
}

std::size_t finish(ByteWriter& w, std::size_t length_at) {
  if (!w.ok()) return 0;
  const std::size_t payload = w.size() - 4;
  if (payload > 0xFFFF) return 0;
  w.patch_u16(length_at, static_cast<std::uint16_t>(payload));
  return w.size();
}

// Section count + (4.1+) byte size placeholder; returns where the size goes.
std::size_t section(ByteWriter& w, NatNetVersion v, std::int32_t count) {
  w.i32(count);
  return v.has_section_sizes() ? w.placeholder() : SIZE_MAX;
}

void end_section(ByteWriter& w, std::size_t size_at) {
  if (size_at == SIZE_MAX) return;
  w.patch_u32(size_at, static_cast<std::uint32_t>(w.size() - size_at - 4));
}

void write_sender(ByteWriter& w, const NatNetSender& s) {
  std::size_t len = 0;
  while (len < kMaxNameLength && s.name[len] != 0) ++len;
  for (std::size_t i = 0; i < len; ++i) w.u8(static_cast<std::uint8_t>(s.name[i]));
  w.zeros(kMaxNameLength + 1 - len);
  for (const std::uint8_t b : s.app_version) w.u8(b);
  for (const std::uint8_t b : s.natnet_version) w.u8(b);
}

}  // namespace

NatNetSender make_sender(const char* name, std::uint8_t app_major, std::uint8_t app_minor,
                         NatNetVersion natnet) {
  NatNetSender s;
  std::size_t len = std::strlen(name);
  if (len > kMaxNameLength) len = kMaxNameLength;
  std::memcpy(s.name.data(), name, len);
  s.name[len] = '\0';
  s.app_version = {app_major, app_minor, 0, 0};
  s.natnet_version = {natnet.major, natnet.minor, 0, 0};
  return s;
}

std::size_t encode_frame(const NatNetFrame& f, NatNetVersion v, std::uint8_t* buf,
                         std::size_t capacity) {
  ByteWriter w(buf, capacity);
  const std::size_t len_at = begin(w, MessageId::kFrameOfData);
  w.i32(f.frame_number);
  end_section(w, section(w, v, 0));  // marker sets
  end_section(w, section(w, v, 0));  // other markers
  const std::size_t n_bodies =
      f.rigid_body_count < kMaxRigidBodies ? f.rigid_body_count : kMaxRigidBodies;
  std::size_t at = section(w, v, static_cast<std::int32_t>(n_bodies));
  for (std::size_t i = 0; i < n_bodies; ++i) {
    const NatNetRigidBody& b = f.rigid_bodies[i];
    w.i32(b.id);
    w.f32(b.x);
    w.f32(b.y);
    w.f32(b.z);
    w.f32(b.qx);
    w.f32(b.qy);
    w.f32(b.qz);
    w.f32(b.qw);
    w.f32(b.mean_error);
    w.i16(b.params);
  }
  end_section(w, at);
  end_section(w, section(w, v, 0));                        // skeletons
  if (v.at_least(4, 1)) end_section(w, section(w, v, 0));  // assets
  const std::size_t n_markers =
      f.labeled_markers_stored < kMaxLabeledMarkers ? f.labeled_markers_stored : kMaxLabeledMarkers;
  at = section(w, v, static_cast<std::int32_t>(n_markers));
  for (std::size_t i = 0; i < n_markers; ++i) {
    const NatNetLabeledMarker& m = f.labeled_markers[i];
    w.i32(m.id);
    w.f32(m.x);
    w.f32(m.y);
    w.f32(m.z);
    w.f32(m.size);
    w.i16(m.params);
    w.f32(m.residual);
  }
  end_section(w, at);
  end_section(w, section(w, v, 0));  // force plates
  end_section(w, section(w, v, 0));  // devices
  w.u32(f.timecode);
  w.u32(f.timecode_subframe);
  w.f64(f.timestamp_s);
  w.u64(f.mid_exposure_ticks);
  w.u64(f.camera_data_received_ticks);
  w.u64(f.transmit_ticks);
  if (v.at_least(4, 1)) {
    w.u32(f.precision_timestamp_s);
    w.u32(f.precision_timestamp_fraction);
  }
  w.i16(f.params);
  w.i32(0);  // end of data
  return finish(w, len_at);
}

std::size_t encode_server_info(const NatNetServerInfo& info, std::uint8_t* buf,
                               std::size_t capacity) {
  ByteWriter w(buf, capacity);
  const std::size_t len_at = begin(w, MessageId::kServerInfo);
  write_sender(w, info.sender);
  w.u64(info.clock_frequency_hz);
  w.u16(info.data_port);
  w.u8(info.is_multicast ? 1 : 0);
  for (const std::uint8_t b : info.multicast_group) w.u8(b);
  return finish(w, len_at);
}

std::size_t encode_sender(MessageId id, const NatNetSender& sender, std::uint8_t* buf,
                          std::size_t capacity) {
  ByteWriter w(buf, capacity);
  const std::size_t len_at = begin(w, id);
  write_sender(w, sender);
  return finish(w, len_at);
}

std::size_t encode_model_definitions(const NatNetModelDefinitions& defs, NatNetVersion v,
                                     std::uint8_t* buf, std::size_t capacity) {
  ByteWriter w(buf, capacity);
  const std::size_t len_at = begin(w, MessageId::kModelDef);
  w.i32(static_cast<std::int32_t>(defs.marker_sets.size() + defs.rigid_bodies.size()));
  for (const auto& ms : defs.marker_sets) {
    w.i32(0);
    const std::size_t at = v.has_section_sizes() ? w.placeholder() : SIZE_MAX;
    w.cstr(ms.name);
    w.i32(static_cast<std::int32_t>(ms.marker_names.size()));
    for (const auto& n : ms.marker_names) w.cstr(n);
    end_section(w, at);
  }
  for (const auto& rb : defs.rigid_bodies) {
    w.i32(1);
    const std::size_t at = v.has_section_sizes() ? w.placeholder() : SIZE_MAX;
    w.cstr(rb.name);
    w.i32(rb.id);
    w.i32(rb.parent_id);
    for (const float o : rb.offset) w.f32(o);
    if (v.at_least(4, 2)) {
      w.f32(0.0f);
      w.f32(0.0f);
      w.f32(0.0f);
      w.f32(1.0f);
    }
    const std::size_t n = rb.marker_offsets.size();
    w.i32(static_cast<std::int32_t>(n));
    for (const auto& m : rb.marker_offsets) {
      for (const float c : m) w.f32(c);
    }
    for (std::size_t i = 0; i < n; ++i) {
      w.i32(i < rb.marker_active_labels.size() ? rb.marker_active_labels[i] : 0);
    }
    if (v.major >= 4) {
      for (std::size_t i = 0; i < n; ++i) {
        w.cstr(i < rb.marker_names.size() ? rb.marker_names[i] : std::string());
      }
    }
    end_section(w, at);
  }
  return finish(w, len_at);
}

std::size_t encode_echo_request(std::uint64_t stamp, std::uint8_t* buf, std::size_t capacity) {
  ByteWriter w(buf, capacity);
  const std::size_t len_at = begin(w, MessageId::kEchoRequest);
  w.u64(stamp);
  return finish(w, len_at);
}

std::size_t encode_echo_response(std::uint64_t request_stamp, std::uint64_t server_ticks,
                                 std::uint8_t* buf, std::size_t capacity) {
  ByteWriter w(buf, capacity);
  const std::size_t len_at = begin(w, MessageId::kEchoResponse);
  w.u64(request_stamp);
  w.u64(server_ticks);
  return finish(w, len_at);
}

std::size_t encode_empty(MessageId id, std::uint8_t* buf, std::size_t capacity) {
  ByteWriter w(buf, capacity);
  const std::size_t len_at = begin(w, id);
  return finish(w, len_at);
}

}  // namespace coflow::mocap
