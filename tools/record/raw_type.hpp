#pragma once
// A TopicDataType that moves a sample's serialized bytes (the encapsulation header and the
// CDR body, as they are on the wire) without decoding them: the recorder reads and the
// replayer writes coflow's topics under their own type names, byte for byte. Keyed types
// still need their key hash: it comes from the generated type `Inner`, decoded on the side.

#include <cstdint>
#include <cstring>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <functional>
#include <vector>

namespace coflow::record {

struct RawSample {
  std::vector<std::uint8_t> bytes;  // encapsulation (4 bytes) + CDR body
};

template <class Inner>
class RawPubSub : public eprosima::fastdds::dds::TopicDataType {
 public:
  using SerializedPayload = eprosima::fastrtps::rtps::SerializedPayload_t;
  using InstanceHandle = eprosima::fastrtps::rtps::InstanceHandle_t;

  RawPubSub() {
    Inner inner;
    setName(inner.getName());  // matched by type name: the same as the typed processes'
    m_typeSize = inner.m_typeSize;
    m_isGetKeyDefined = inner.m_isGetKeyDefined;
  }
  bool serialize(void* data, SerializedPayload* payload) override {
    const auto& s = *static_cast<RawSample*>(data);
    if (s.bytes.size() < 4 || s.bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, s.bytes.data(), s.bytes.size());
    payload->length = static_cast<std::uint32_t>(s.bytes.size());
    // The header's second byte: 1 little endian, 0 big endian (CDR_LE / CDR_BE).
    payload->encapsulation = s.bytes[1] == 1 ? CDR_LE : CDR_BE;
    return true;
  }
  bool deserialize(SerializedPayload* payload, void* data) override {
    auto& s = *static_cast<RawSample*>(data);
    s.bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return
        [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void* data, InstanceHandle* handle, bool force_md5) override {
    if (!m_isGetKeyDefined) return false;
    const auto& s = *static_cast<RawSample*>(data);
    SerializedPayload p(static_cast<std::uint32_t>(s.bytes.size()));
    std::memcpy(p.data, s.bytes.data(), s.bytes.size());
    p.length = static_cast<std::uint32_t>(s.bytes.size());
    Inner inner;
    typename Inner::type typed;
    return inner.deserialize(&p, &typed) && inner.getKey(&typed, handle, force_md5);
  }
};

}  // namespace coflow::record
