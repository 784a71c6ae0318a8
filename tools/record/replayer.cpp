#include "replayer.hpp"

#include <algorithm>
#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fstream>
#include <iterator>
#include <map>
#include <numeric>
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

class Writers {
 public:
  Writers(dds::Participant& p, const mcap::McapFile& f, dds::Delivery delivery, dds::Waiter& w)
      : p_(p), listener_(w) {
    for (const auto& [id, channel] : f.channels) {
      const auto table = channel.metadata.find("table_topic");
      const std::string topic = table != channel.metadata.end() ? table->second : channel.topic;
      const int instance = instance_of(channel);
      fdds::DataWriter* made = nullptr;
      for_each_topic([&](const auto& t) {
        if (made != nullptr || t.info.name != topic || t.info.per_instance != (instance >= 0))
          return;
        using TS = RawPubSub<typename std::decay_t<decltype(t)>::TypeSupport>;
        made = p_.publisher().create_datawriter(&p_.topic_named<TS>(p_.full_name(t.info, instance)),
                                                replay_qos(t.info, delivery), &listener_,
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

 private:
  dds::Participant& p_;
  MatchListener listener_;
  std::map<std::uint16_t, fdds::DataWriter*> by_channel_;
  int skipped_{0};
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
  Writers writers(p, f, o.delivery, waiter);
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
  // Log-time order; equal times keep the file's order.
  std::vector<std::size_t> order(f.messages.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return f.messages[a].log_time_ns < f.messages[b].log_time_ns;
  });
  const auto start = SteadyClock::now();
  const std::uint64_t first_ns = order.empty() ? 0 : f.messages[order.front()].log_time_ns;
  std::uint64_t written = 0;
  RawSample s;
  for (const std::size_t i : order) {
    const mcap::MessageRecord& m = f.messages[i];
    fdds::DataWriter* w = writers.of(m.channel_id);
    if (w == nullptr) continue;
    if (o.rate > 0.0) {
      const double at_s = 1e-9 * static_cast<double>(m.log_time_ns - first_ns) / o.rate;
      if (!sleep_until(start + std::chrono::duration_cast<SteadyClock::duration>(
                                   std::chrono::duration<double>(at_s)),
                       stop_requested))
        break;
    } else if (stop_requested()) {
      break;
    }
    s.bytes = m.data;
    if (w->write(&s)) ++written;
  }
  const int unacked = writers.unacked(o.wait_s);
  return {{"file", o.path},
          {"messages", written},
          {"messages_in_file", f.messages.size()},
          {"channels", writers.size()},
          {"skipped_channels", writers.skipped()},
          {"unacked_writers", unacked},
          {"readers_found", readers_found},
          {"wall_time_s", std::chrono::duration<double>(SteadyClock::now() - start).count()}};
}

}  // namespace coflow::record
