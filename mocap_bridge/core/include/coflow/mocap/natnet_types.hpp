#pragma once
// NatNet (OptiTrack Motive) wire types as coflow decodes them. Layout notes live in
// docs/mocap.md. Everything here is plain data with fixed capacity, so that decoding a
// frame allocates nothing.

#include <array>
#include <cstddef>
#include <cstdint>

namespace coflow::mocap {

// Message ids (u16 at offset 0 of every NatNet packet).
enum class MessageId : std::uint16_t {
  kConnect = 0,
  kServerInfo = 1,
  kRequest = 2,
  kResponse = 3,
  kRequestModelDef = 4,
  kModelDef = 5,
  kRequestFrameOfData = 6,
  kFrameOfData = 7,
  kMessageString = 8,
  kDisconnect = 9,
  kKeepAlive = 10,
  kDisconnectByTimeout = 11,
  kEchoRequest = 12,
  kEchoResponse = 13,
  kDiscovery = 14,
  kUnrecognizedRequest = 100,
};

// Why a packet was rejected. kOk is the only success.
enum class ParseError : std::uint8_t {
  kOk = 0,
  kTooShort,            // fewer than 4 header bytes
  kLengthMismatch,      // header payload length runs past the datagram
  kTruncated,           // a field runs past the payload
  kNegativeCount,       // a count field < 0
  kCountTooLarge,       // a count that cannot fit in the bytes left, or above capacity
  kBadString,           // a string without NUL within its limit
  kBadSectionSize,      // NatNet 4.1+ section byte count disagrees with the content
  kUnsupportedVersion,  // NatNet major < 3 or > 4 (not decoded)
  kUnknownMessage,      // message id not known
  kWrongMessage,        // asked to decode one message type, got another
  kCount_               // number of error kinds (for counters)
};

const char* to_string(ParseError e);
const char* to_string(MessageId id);

// NatNet bitstream version (the frame layout depends on major.minor).
struct NatNetVersion {
  std::uint8_t major = 3;
  std::uint8_t minor = 0;
  bool at_least(int maj, int min) const { return major > maj || (major == maj && minor >= min); }
  // NatNet 4.1 added a byte count after every section count of a frame.
  bool has_section_sizes() const { return at_least(4, 1); }
};

inline constexpr std::size_t kMaxRigidBodies = 64;      // per frame (top-level)
inline constexpr std::size_t kMaxLabeledMarkers = 256;  // stored per frame; more are counted
inline constexpr std::size_t kMaxNameLength = 255;      // NatNet MAX_NAMELENGTH is 256 incl. NUL

// One rigid body as streamed, in the stream's own frame and units (Motive: metres, Y-up
// by default). Quaternion order on the wire is qx qy qz qw.
struct NatNetRigidBody {
  std::int32_t id = 0;
  float x = 0, y = 0, z = 0;             // [stream units; stream frame]
  float qx = 0, qy = 0, qz = 0, qw = 1;  // body -> stream frame
  float mean_error = 0;                  // [stream units] mean marker error
  std::int16_t params = 0;               // bit 0: tracking valid
  bool tracking_valid() const { return (params & 0x01) != 0; }
};

struct NatNetLabeledMarker {
  std::int32_t id = 0;        // (model id << 16) | marker id for passive markers
  float x = 0, y = 0, z = 0;  // [stream units; stream frame]
  float size = 0;             // [stream units]
  std::int16_t params = 0;    // bit 0 occluded, 1 point-cloud solved, 2 model solved
  float residual = 0;         // [stream units] (NatNet 3+)
};

// One NAT_FRAMEOFDATA message.
struct NatNetFrame {
  std::int32_t frame_number = 0;
  // Counts of sections coflow parses and checks but does not keep element by element.
  std::int32_t marker_set_count = 0;
  std::int32_t other_marker_count = 0;
  std::int32_t skeleton_count = 0;
  std::int32_t skeleton_rigid_body_count = 0;  // bones over all skeletons
  std::int32_t asset_count = 0;                // NatNet 4.1+
  std::int32_t labeled_marker_count = 0;       // as streamed (may exceed what is stored)
  std::int32_t force_plate_count = 0;
  std::int32_t device_count = 0;

  std::size_t rigid_body_count = 0;
  std::array<NatNetRigidBody, kMaxRigidBodies> rigid_bodies{};
  std::size_t labeled_markers_stored = 0;
  std::array<NatNetLabeledMarker, kMaxLabeledMarkers> labeled_markers{};

  std::uint32_t timecode = 0;
  std::uint32_t timecode_subframe = 0;
  double timestamp_s = 0.0;  // [s] Motive's frame timestamp (since Motive started streaming)
  // Motive high-resolution clock ticks (NatNet 3+); see ServerInfo::clock_frequency_hz.
  std::uint64_t mid_exposure_ticks = 0;
  std::uint64_t camera_data_received_ticks = 0;
  std::uint64_t transmit_ticks = 0;
  // NatNet 4.1+, when present (0 otherwise).
  bool has_precision_timestamp = false;
  std::uint32_t precision_timestamp_s = 0;
  std::uint32_t precision_timestamp_fraction = 0;
  std::int16_t params = 0;  // bit 0 recording, bit 1 tracked models changed
};

// NAT_SERVERINFO / NAT_CONNECT / NAT_DISCOVERY payload head (sSender).
struct NatNetSender {
  std::array<char, kMaxNameLength + 1> name{};  // NUL-terminated
  std::array<std::uint8_t, 4> app_version{};
  std::array<std::uint8_t, 4> natnet_version{};
};

struct NatNetServerInfo {
  NatNetSender sender;
  bool has_clock = false;                // false for pre-3.0 servers (shorter payload)
  std::uint64_t clock_frequency_hz = 0;  // [ticks/s] Motive high-resolution clock
  std::uint16_t data_port = 0;
  bool is_multicast = false;
  std::array<std::uint8_t, 4> multicast_group{};
  NatNetVersion version() const { return {sender.natnet_version[0], sender.natnet_version[1]}; }
};

struct NatNetEcho {
  std::uint64_t request_stamp = 0;  // client's own stamp, echoed back
  std::uint64_t server_ticks = 0;   // Motive clock when it received the request (response only)
  bool is_response = false;
};

}  // namespace coflow::mocap
