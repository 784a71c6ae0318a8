#include "replayer.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fstream>
#include <iterator>
#include <map>
#include <numeric>
#include <optional>
#include <thread>
#include <vector>

#include "coflow/dds/qos.hpp"
#include "coflow/dds/waiter.hpp"
#include "coflow/mcap/reader.hpp"
#include "file_sink.hpp"
#include "raw_type.hpp"
#include "topic_types.hpp"

namespace coflow::record {

namespace fdds = eprosima::fastdds::dds;
using nlohmann::json;
using SteadyClock = std::chrono::steady_clock;

namespace {

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RecordError(path + ": cannot read");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (in.bad()) throw RecordError(path + ": read error");
  return bytes;
}

fdds::DataWriterQos replay_qos(const dds::TopicInfo& info, dds::Delivery delivery) {
  fdds::DataWriterQos q = dds::writer_qos(info, {}, delivery);
  // Reliable even where the run's writers are not (the sensor class): a best-effort reader
  // still matches, and a reliable one (coflow record --reliable) gets every message.
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  q.resource_limits().max_instances = 32;
  q.resource_limits().max_samples_per_instance = 20000;
  q.resource_limits().max_samples = 32 * 20000;
  return q;
}

struct MatchListener : fdds::DataWriterListener {
  explicit MatchListener(dds::Waiter& w) : waiter(w) {}
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus&) override {
    waiter.notify();
  }
  dds::Waiter& waiter;
};

int instance_of(const mcap::ChannelRecord& c) {
  const auto it = c.metadata.find("instance");
  if (it == c.metadata.end()) return -1;
  try {
    return std::stoi(it->second);
  } catch (const std::exception&) {
    return -1;
  }
}

std::string table_topic_of(const mcap::ChannelRecord& c) {
  const auto table = c.metadata.find("table_topic");
  return table != c.metadata.end() ? table->second : c.topic;
}

bool is_excluded(const mcap::ChannelRecord& c, const std::vector<std::string>& exclude) {
  const std::string table = table_topic_of(c);
  return std::any_of(exclude.begin(), exclude.end(),
                     [&](const std::string& e) { return e == table || e == c.topic; });
}

class Writers {
 public:
  Writers(dds::Participant& p, const mcap::McapFile& f, const ReplayOptions& o, dds::Waiter& w)
      : p_(p), listener_(w) {
    for (const auto& [id, channel] : f.channels) {
      const std::string topic = table_topic_of(channel);
      if (is_excluded(channel, o.exclude)) {
        ++excluded_;
        continue;
      }
      if (topic == dds::kClockTopic.info.name) clock_channels_.push_back(id);
      const int instance = instance_of(channel);
      fdds::DataWriter* made = nullptr;
      for_each_topic([&](const auto& t) {
        if (made != nullptr || t.info.name != topic || t.info.per_instance != (instance >= 0))
          return;
        using TS = RawPubSub<typename std::decay_t<decltype(t)>::TypeSupport>;
        made = p_.publisher().create_datawriter(&p_.topic_named<TS>(p_.full_name(t.info, instance)),
                                                replay_qos(t.info, o.delivery), &listener_,
                                                fdds::StatusMask::publication_matched());
        if (made == nullptr)
          throw dds::DdsError("coflow replay: cannot create a writer for " + topic +
                              p_.refusal_hint());
      });
      if (made == nullptr) {
        ++skipped_;
      } else {
        by_channel_[id] = made;
      }
    }
  }
  ~Writers() {
    for (auto& [id, w] : by_channel_) p_.publisher().delete_datawriter(w);
  }
  Writers(const Writers&) = delete;
  Writers& operator=(const Writers&) = delete;

  fdds::DataWriter* of(std::uint16_t channel) const {
    const auto it = by_channel_.find(channel);
    return it == by_channel_.end() ? nullptr : it->second;
  }
  bool all_matched(int n) const {
    for (const auto& [id, w] : by_channel_) {
      fdds::PublicationMatchedStatus st;
      w->get_publication_matched_status(st);
      if (st.current_count < n) return false;
    }
    return true;
  }
  int unacked(double wait_s) const {
    int n = 0;
    const auto until = SteadyClock::now() + std::chrono::duration<double>(wait_s);
    for (const auto& [id, w] : by_channel_) {
      const auto left_ns = std::max<std::int64_t>(
          0,
          std::chrono::duration_cast<std::chrono::nanoseconds>(until - SteadyClock::now()).count());
      // Duration_t's own (seconds, nanoseconds): its double constructor takes a long double.
      const eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(left_ns / 1000000000),
                                             static_cast<std::uint32_t>(left_ns % 1000000000));
      if (w->wait_for_acknowledgments(d) != ReturnCode_t::RETCODE_OK) ++n;
    }
    return n;
  }
  std::size_t size() const { return by_channel_.size(); }
  int skipped() const { return skipped_; }
  int excluded() const { return excluded_; }
  bool is_clock(std::uint16_t channel) const {
    return std::find(clock_channels_.begin(), clock_channels_.end(), channel) !=
           clock_channels_.end();
  }

 private:
  dds::Participant& p_;
  MatchListener listener_;
  std::map<std::uint16_t, fdds::DataWriter*> by_channel_;
  std::vector<std::uint16_t> clock_channels_;
  int skipped_{0};
  int excluded_{0};
};

struct WakeListener : fdds::DataReaderListener {
  explicit WakeListener(dds::Waiter& w) : waiter(w) {}
  void on_data_available(fdds::DataReader*) override { waiter.notify(); }
  dds::Waiter& waiter;
};

// A clock sample's step and end flag, decoded by its generated type (the bytes are the
// wire's); nullopt when they do not decode.
struct TickOf {
  std::uint64_t step{0};
  bool finished{false};
};
std::optional<TickOf> tick_of(const std::vector<std::uint8_t>& bytes) {
  using TS = decltype(dds::kClockTopic)::TypeSupport;
  eprosima::fastrtps::rtps::SerializedPayload_t p(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(p.data, bytes.data(), bytes.size());
  p.length = static_cast<std::uint32_t>(bytes.size());
  TS ts;
  decltype(dds::kClockTopic)::Type tick;
  if (!ts.deserialize(&p, &tick)) return std::nullopt;
  return TickOf{tick.step(), tick.finished()};
}

// The replay paced by a process's answers: one reader of `await_topic` (reliable, keeping
// every sample), and after each new tick a bounded wait for one more of its samples.
class AnswerPacer {
 public:
  AnswerPacer(dds::Participant& p, const ReplayOptions& o, dds::Waiter& w)
      : p_(p), waiter_(w), listener_(w), wait_s_(o.wait_s) {
    if (o.await_topic.empty()) return;
    for_each_topic([&](const auto& t) {
      if (reader_ != nullptr || t.info.name != o.await_topic || t.info.per_instance) return;
      using TS = RawPubSub<typename std::decay_t<decltype(t)>::TypeSupport>;
      fdds::DataReaderQos q = dds::reader_qos(t.info, {}, o.delivery);
      q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      // Counts answers, judges nothing: no deadline, no liveliness (as the recorder's).
      q.deadline().period = eprosima::fastrtps::c_TimeInfinite;
      q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
      q.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
      reader_ = p_.subscriber().create_datareader(&p_.topic_named<TS>(p_.full_name(t.info)), q,
                                                  &listener_, fdds::StatusMask::data_available());
      if (reader_ == nullptr)
        throw dds::DdsError("coflow replay: cannot create a reader for " + o.await_topic +
                            p_.refusal_hint());
    });
    if (reader_ == nullptr)
      throw RecordError("--await " + o.await_topic + ": not a team topic of the table");
  }
  ~AnswerPacer() {
    if (reader_ != nullptr) p_.subscriber().delete_datareader(reader_);
  }
  AnswerPacer(const AnswerPacer&) = delete;
  AnswerPacer& operator=(const AnswerPacer&) = delete;

  // After a clock sample was written: a tick of a new step waits for its answer. False when
  // it did not come within wait_s (or a stop was requested): the replay ends there.
  bool after_clock(const std::vector<std::uint8_t>& bytes,
                   const std::function<bool()>& stop_requested) {
    if (reader_ == nullptr) return true;
    const std::optional<TickOf> t = tick_of(bytes);
    if (!t || t->finished || (awaited_ > 0 && t->step <= last_step_)) return true;
    last_step_ = t->step;
    ++awaited_;
    const auto until = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                                std::chrono::duration<double>(wait_s_));
    for (;;) {
      const auto seen = waiter_.generation();
      take();
      if (answers_ >= awaited_) return true;
      if (stop_requested()) return false;
      if (SteadyClock::now() >= until) {
        ++timeouts_;
        return false;
      }
      waiter_.wait_until(seen,
                         std::min(until, SteadyClock::now() + std::chrono::milliseconds(100)));
    }
  }
  void to_json(json& j) {
    if (reader_ == nullptr) return;
    take();
    j["ticks_awaited"] = awaited_;
    j["answers"] = answers_;
    j["answer_timeouts"] = timeouts_;
  }

 private:
  void take() {
    RawSample s;
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) ++answers_;
  }

  dds::Participant& p_;
  dds::Waiter& waiter_;
  WakeListener listener_;
  double wait_s_;
  fdds::DataReader* reader_{nullptr};
  std::uint64_t last_step_{0};
  std::uint64_t awaited_{0};
  std::uint64_t answers_{0};
  std::uint64_t timeouts_{0};
};

// Sleeps until `t` in short slices, so that a stop request is seen; false when stopped.
bool sleep_until(SteadyClock::time_point t, const std::function<bool()>& stop_requested) {
  using namespace std::chrono_literals;
  while (SteadyClock::now() < t) {
    if (stop_requested()) return false;
    std::this_thread::sleep_for(std::min<SteadyClock::duration>(t - SteadyClock::now(), 100ms));
  }
  return !stop_requested();
}

}  // namespace

json replay(const dds::ParticipantOptions& po, const ReplayOptions& o,
            const std::function<bool()>& stop_requested) {
  const mcap::McapFile f = mcap::read_mcap(read_file(o.path));
  dds::Participant p(po);
  dds::Waiter waiter;
  Writers writers(p, f, o, waiter);
  AnswerPacer pacer(p, o, waiter);
  bool readers_found = true;
  if (o.expect_readers > 0) {
    const SteadyClock::time_point until =
        SteadyClock::now() +
        std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(o.wait_s));
    while (!writers.all_matched(o.expect_readers) && !stop_requested()) {
      const auto seen = waiter.generation();
      if (SteadyClock::now() >= until) {
        readers_found = false;
        break;
      }
      waiter.wait_until(seen, std::min(until, SteadyClock::now() + std::chrono::milliseconds(100)));
    }
  }
  // Log-time (or publish-time) order; equal times keep the file's order.
  const auto time_of = [&](std::size_t i) {
    return o.by_publish_time ? f.messages[i].publish_time_ns : f.messages[i].log_time_ns;
  };
  std::vector<std::size_t> order(f.messages.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return time_of(a) < time_of(b); });
  const auto start = SteadyClock::now();
  const std::uint64_t first_ns = order.empty() ? 0 : time_of(order.front());
  std::uint64_t written = 0;
  RawSample s;
  for (const std::size_t i : order) {
    const mcap::MessageRecord& m = f.messages[i];
    fdds::DataWriter* w = writers.of(m.channel_id);
    if (w == nullptr) continue;
    if (o.rate > 0.0) {
      const double at_s = 1e-9 * static_cast<double>(time_of(i) - first_ns) / o.rate;
      if (!sleep_until(start + std::chrono::duration_cast<SteadyClock::duration>(
                                   std::chrono::duration<double>(at_s)),
                       stop_requested))
        break;
    } else if (stop_requested()) {
      break;
    }
    s.bytes = m.data;
    if (w->write(&s)) ++written;
    if (writers.is_clock(m.channel_id) && !pacer.after_clock(m.data, stop_requested)) break;
  }
  const int unacked = writers.unacked(o.wait_s);
  json j = {{"file", o.path},
            {"messages", written},
            {"messages_in_file", f.messages.size()},
            {"channels", writers.size()},
            {"skipped_channels", writers.skipped()},
            {"excluded_channels", writers.excluded()},
            {"unacked_writers", unacked},
            {"readers_found", readers_found},
            {"wall_time_s", std::chrono::duration<double>(SteadyClock::now() - start).count()}};
  pacer.to_json(j);
  return j;
}

}  // namespace coflow::record
