#include "recorder.hpp"

#include <atomic>
#include <chrono>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>
#include <mutex>
#include <vector>

#include "coflow/dds/qos.hpp"
#include "file_sink.hpp"
#include "raw_type.hpp"
#include "schemas.hpp"
#include "topic_types.hpp"

namespace coflow::record {

namespace fdds = eprosima::fastdds::dds;
using nlohmann::json;

namespace {

constexpr int kMaxInstance = 16;  // scenario::kMaxTeamSize: bodies 0..N, agents 1..N

// Readers: one per topic, one per instance 0..kMaxInstance of a per-instance topic.
constexpr std::size_t channel_count() {
  std::size_t n = 0;
  for (const dds::TopicInfo& t : dds::kAllTopics) n += t.per_instance ? kMaxInstance + 1 : 1;
  return n;
}
constexpr std::size_t kChannels = channel_count();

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

  // Takes the reader's samples where Fast DDS announces them (on its receive thread): no
  // thread of ours to wake per sample, and only the readers that have data are looked at.
  struct TakeListener : fdds::DataReaderListener {
    TakeListener(Impl& i, std::size_t c) : impl(i), channel(c) {}
    void on_data_available(fdds::DataReader*) override { impl.announce(channel); }
    Impl& impl;
    std::size_t channel;
  };

  Impl(const dds::ParticipantOptions& po, RecorderOptions o)
      : options(std::move(o)), sink(options.path), participant(po) {
    writer = std::make_unique<mcap::Writer>(
        sink, mcap::WriterOptions{"", "coflow record", options.compression, 1U << 20U});
    writer->write_metadata("coflow", options.metadata);
    // Sized before any reader exists: a listener may run as soon as its reader does.
    pending = std::make_unique<std::atomic<bool>[]>(kChannels);
    for (std::size_t i = 0; i < kChannels; ++i) pending[i].store(false);
    // Held while the readers are made: a listener called meanwhile only flags its channel.
    std::lock_guard<std::mutex> lock(mutex);
    channels.reserve(kChannels);
    listeners.reserve(kChannels);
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
      listeners.push_back(std::make_unique<TakeListener>(*this, channels.size()));
      Channel c;
      c.name = participant.full_name(topic.info, id);
      c.type_name = std::string(topic.info.type_name);
      c.table_topic = std::string(topic.info.name);
      c.instance = id;
      c.qos = std::string(dds::to_string(topic.info.qos));
      c.reader = participant.subscriber().create_datareader(
          &participant.topic_named<TS>(c.name),
          recording_qos(topic.info, options.delivery, options.reliable), listeners.back().get(),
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

  // Fast DDS calls a listener with that reader's lock held, and taking from another reader
  // takes its lock: a listener waiting for `mutex` while its holder takes from the
  // listener's reader would deadlock. So a listener only flags its channel and tries the
  // lock; whoever holds it takes every flagged channel, and looks again once it let go.
  void announce(std::size_t index) {
    pending[index].store(true);
    any_flag.store(true);  // after the channel's: whoever clears it looks at the channels next
    settle();
  }
  void settle() {
    while (true) {
      std::unique_lock<std::mutex> lock(mutex, std::try_to_lock);
      if (!lock.owns_lock() || !recording) return;  // its holder sees the flag; start() takes all
      take_pending_locked();
      lock.unlock();
      if (!any_pending()) return;
    }
  }
  bool any_pending() const { return any_flag.load(); }
  void take_pending_locked() {
    any_flag.store(false);
    for (std::size_t i = 0; i < channels.size(); ++i)
      if (pending[i].load() && pending[i].exchange(false)) take_locked(channels[i]);
  }
  void take_locked(Channel& c) {
    while (c.reader->take_next_sample(&sample, &sample_info) == ReturnCode_t::RETCODE_OK)
      if (sample_info.valid_data) write(c, sample, sample_info);
  }
  // What every reader holds (at start: what came before; at stop: what is left).
  void take_all_locked() {
    any_flag.store(false);
    for (std::size_t i = 0; i < channels.size(); ++i) {
      pending[i].store(false);
      take_locked(channels[i]);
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
  // Before the participant: these outlive its readers, whose listeners use them.
  std::mutex mutex;  // the listeners run on Fast DDS's receive threads
  bool recording{false};
  std::vector<std::unique_ptr<TakeListener>> listeners;  // one per channel
  // Per channel: its listener was called and its reader may hold samples. Before start()
  // and after stop() they stay set: the samples stay in their readers.
  std::unique_ptr<std::atomic<bool>[]> pending;
  std::atomic<bool> any_flag{false};  // some channel's flag may be set
  dds::Participant participant;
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
  RawSample sample;  // reused: its bytes keep their capacity
  fdds::SampleInfo sample_info;
  bool stopped{false};
  json result;
};

Recorder::Recorder(const dds::ParticipantOptions& participant, RecorderOptions options)
    : impl_(std::make_unique<Impl>(participant, std::move(options))) {}

Recorder::~Recorder() { stop(); }

void Recorder::start() {
  Impl& i = *impl_;
  {
    std::lock_guard<std::mutex> lock(i.mutex);
    if (i.recording || i.stopped) return;
    i.recording = true;
    i.take_all_locked();
  }
  i.settle();  // a listener that came while the lock was held left its flag
}

nlohmann::json Recorder::stop() {
  Impl& i = *impl_;
  std::lock_guard<std::mutex> lock(i.mutex);
  if (i.stopped) return i.result;
  i.recording = true;
  i.take_all_locked();
  i.recording = false;  // a listener called from now on leaves its samples where they are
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
