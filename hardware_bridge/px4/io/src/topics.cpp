#include "coflow/px4/io/topics.hpp"

#include "coflow/px4/io/qos.hpp"

namespace coflow::px4::io {

const Px4TopicRow& row(Px4Topic t) {
  for (const Px4TopicRow& r : kPx4Topics)
    if (r.topic == t) return r;
  return kPx4Topics.front();  // unreachable: every enumerator has a row (tested)
}

std::string topic_name(Px4Topic t, Release r, std::string_view ns) {
  const Px4TopicRow& info = row(t);
  std::string name = "rt/";
  if (!ns.empty()) {
    name += ns;
    name += '/';
  }
  name += info.direction == Direction::kToPx4 ? "fmu/in/" : "fmu/out/";
  name += info.uorb_name;
  const std::uint32_t version = info.message_version[release_index(r)];
  if (version > 0) name += "_v" + std::to_string(version);
  return name;
}

eprosima::fastdds::dds::DataWriterQos writer_qos_of(Direction d) {
  return d == Direction::kToPx4 ? bridge_writer_qos() : px4_side_writer_qos();
}

eprosima::fastdds::dds::DataReaderQos reader_qos_of(Direction d) {
  return d == Direction::kToPx4 ? px4_side_reader_qos() : bridge_reader_qos();
}

}  // namespace coflow::px4::io
