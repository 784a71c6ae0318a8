#include "recorder.hpp"

#include <chrono>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>
#include <mutex>
#include <vector>

#include "coflow/dds/qos.hpp"
#include "coflow/dds/waiter.hpp"
#include "file_sink.hpp"
#include "raw_type.hpp"
#include "schemas.hpp"
#include "topic_types.hpp"

namespace coflow::record {

namespace fdds = eprosima::fastdds::dds;
using nlohmann::json;

namespace {

constexpr int kMaxInstance = 16;  // scenario::kMaxTeamSize: bodies 0..N, agents 1..N

std::uint64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  return t.seconds() < 0 ? 0 : static_cast<std::uint64_t>(t.to_ns());
}

// Every sample of the run's writers, reliably where they are reliable: a history that keeps
// all (bounded far above a flight's backlog) instead of the class's last one.
fdds::DataReaderQos recording_qos(const dds::TopicInfo& info, dds::Delivery delivery,
                                  bool reliable) {
  fdds::DataReaderQos q = dds::reader_qos(info, {}, delivery);
  if (reliable) q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  q.resource_limits().max_instances = 32;
  q.resource_limits().max_samples_per_instance = 20000;
  q.resource_limits().max_samples = 32 * 20000;
  // No deadline and no liveliness to watch (any writer's offer still matches): a recorder
  // judges nothing, and a keep-all reader's deadline timer made Fast DDS 2.9 log an error
  // under load ("Could not set next deadline in the history", seen on a replay's recorder).
  q.deadline().period = eprosima::fastrtps::c_TimeInfinite;
  q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
  return q;
}

struct WakeListener : fdds::DataReaderListener {
  explicit WakeListener(dds::Waiter& w) : waiter(w) {}
  void on_data_available(fdds::DataReader*) override { waiter.notify(); }
  dds::Waiter& waiter;
};

}  // namespace

struct Recorder::Impl {
  struct Channel {
    fdds::DataReader* reader{nullptr};
    std::string name;       // DDS name, as on the wire (with any topic prefix)
    std::string type_name;  // coflow::msg::...
    std::string table_topic;
    int instance{-1};
    std::string qos;
    int id{-1};  // MCAP channel id, once its first sample came
    std::uint32_t sequence{0};
  };

  Impl(const dds::ParticipantOptions& po, RecorderOptions o)
      : options(std::move(o)), sink(options.path), participant(po), listener(waiter) {
    writer = std::make_unique<mcap::Writer>(
        sink, mcap::WriterOptions{"", "coflow record", options.compression, 1U << 20U});
    writer->write_metadata("coflow", options.metadata);
    for_each_topic([this](const auto& topic) { add_readers(topic); });
  }
  ~Impl() {
    for (Channel& c : channels) participant.subscriber().delete_datareader(c.reader);
  }

  template <class TopicT>
  void add_readers(const TopicT& topic) {
    using TS = RawPubSub<typename TopicT::TypeSupport>;
    const int first = topic.info.per_instance ? 0 : -1;
    const int last = topic.info.per_instance ? kMaxInstance : -1;
    for (int id = first; id <= last; ++id) {
      Channel c;
      c.name = participant.full_name(topic.info, id);
      c.type_name = std::string(topic.info.type_name);
      c.table_topic = std::string(topic.info.name);
      c.instance = id;
      c.qos = std::string(dds::to_string(topic.info.qos));
      c.reader = participant.subscriber().create_datareader(
          &participant.topic_named<TS>(c.name),
          recording_qos(topic.info, options.delivery, options.reliable), &listener,
          fdds::StatusMask::data_available());
      if (c.reader == nullptr)
        throw dds::DdsError("coflow record: cannot create a reader for " + c.name +
                            participant.refusal_hint());
      channels.push_back(std::move(c));
    }
  }

  std::uint16_t schema_of(const std::string& type_name) {
    const auto it = schemas.find(type_name);
    if (it != schemas.end()) return it->second;
    const std::uint16_t id = writer->add_schema(type_name, kSchemaEncoding,
                                                flattened_idl(coflow_idl_files(), type_name));
    schemas[type_name] = id;
    return id;
  }

  void write(Channel& c, const RawSample& s, const fdds::SampleInfo& info) {
    if (c.id < 0) {
      c.id = writer->add_channel(schema_of(c.type_name), c.name, kMessageEncoding,
                                 {{"type", c.type_name},
                                  {"table_topic", c.table_topic},
                                  {"instance", std::to_string(c.instance)},
                                  {"qos", c.qos}});
    }
    // A writer numbers its samples 1, 2, ... across its instances, and a keyed reader hands
    // them out by instance: what never came here is the highest number less the count.
    WriterSeen& seen = writers_seen[info.sample_identity.writer_guid()];
    seen.channel = c.id;  // a writer writes one topic: one channel (its instances' are one)
    seen.max_seq =
        std::max(seen.max_seq,
                 static_cast<std::uint64_t>(info.sample_identity.sequence_number().to64long()));
    ++seen.taken;
    const std::uint64_t log_ns = to_ns(info.reception_timestamp);
    if (!writer->write_message(static_cast<std::uint16_t>(c.id), c.sequence++,
                               log_ns != 0 ? log_ns : now_ns(), to_ns(info.source_timestamp),
                               s.bytes.data(), s.bytes.size()))
      ++dropped;
  }

  static std::uint64_t now_ns() {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::system_clock::now().time_since_epoch())
                                          .count());
  }

  // Every sample the readers hold now, round robin so that no topic waits behind another.
  void drain() {
    std::lock_guard<std::mutex> lock(mutex);
    RawSample s;
    fdds::SampleInfo info;
    for (bool any = true; any;) {
      any = false;
      for (Channel& c : channels) {
        if (c.reader->take_next_sample(&s, &info) != ReturnCode_t::RETCODE_OK) continue;
        any = true;
        if (info.valid_data) write(c, s, info);
      }
    }
  }

  void loop() {
    using namespace std::chrono_literals;
    while (!stopping.load()) {
      const auto seen = waiter.generation();
      drain();
      waiter.wait_for(seen, 100ms);
    }
  }

  // Of every writer, or (channel >= 0) of that channel's writers.
  std::uint64_t missed(int channel = -1) const {
    std::uint64_t n = 0;
    for (const auto& [guid, seen] : writers_seen)
      if (channel < 0 || seen.channel == channel)
        n += seen.max_seq > seen.taken ? seen.max_seq - seen.taken : 0;
    return n;
  }

  json summary() const {
    json channels_j = json::array();
    for (const Channel& c : channels) {
      if (c.id < 0) continue;
      const auto& counts = writer->stats().channel_message_counts;
      const auto it = counts.find(static_cast<std::uint16_t>(c.id));
      channels_j.push_back({{"id", c.id},
                            {"topic", c.name},
                            {"schema", c.type_name},
                            {"messages", it != counts.end() ? it->second : 0},
                            {"missed", missed(c.id)}});
    }
    json schemas_j = json::array();
    for (const auto& [name, id] : schemas)
      schemas_j.push_back({{"id", id}, {"name", name}, {"encoding", kSchemaEncoding}});
    const mcap::WriterStats& st = writer->stats();
    return {{"file", options.path},
            {"compression", options.compression == mcap::Compression::kNone
                                ? std::string("none")
                                : std::string(mcap::chunk_compression_name(options.compression))},
            {"messages", st.message_count},
            {"dropped", dropped},
            {"missed", missed()},
            {"chunks", st.chunk_count},
            {"bytes", st.bytes_written},
            {"channels", channels_j},
            {"schemas", schemas_j},
            {"ok", file_ok}};
  }

  RecorderOptions options;
  FileSink sink;
  dds::Participant participant;
  dds::Waiter waiter;
  WakeListener listener;
  std::unique_ptr<mcap::Writer> writer;
  std::vector<Channel> channels;
  std::map<std::string, std::uint16_t> schemas;
  struct WriterSeen {
    std::uint64_t max_seq{0};
    std::uint64_t taken{0};
    int channel{-1};
  };
  std::map<eprosima::fastrtps::rtps::GUID_t, WriterSeen> writers_seen;
  std::uint64_t dropped{0};
  bool file_ok{true};
  std::mutex mutex;
  std::atomic<bool> stopping{false};
  std::thread thread;
  bool stopped{false};
  json result;
};

Recorder::Recorder(const dds::ParticipantOptions& participant, RecorderOptions options)
    : impl_(std::make_unique<Impl>(participant, std::move(options))) {}

Recorder::~Recorder() { stop(); }

void Recorder::start() {
  if (!impl_->thread.joinable() && !impl_->stopped)
    impl_->thread = std::thread([this] { impl_->loop(); });
}

nlohmann::json Recorder::stop() {
  Impl& i = *impl_;
  if (i.stopped) return i.result;
  i.stopping = true;
  i.waiter.notify();
  if (i.thread.joinable()) i.thread.join();
  i.drain();
  const bool written = i.writer->close();
  i.file_ok = i.sink.close() && written;
  i.stopped = true;
  i.result = i.summary();
  return i.result;
}

std::uint64_t Recorder::messages() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->writer->stats().message_count;
}

}  // namespace coflow::record
