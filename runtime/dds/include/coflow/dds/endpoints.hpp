#pragma once
// Typed RAII writer and reader, the one endpoint family of every process, for either kind of
// topic: coflow's (topics.hpp: QoS from qos.cpp by the topic's class, samples that fail
// invalid_reason() of validate.hpp dropped and counted, never handed on) and another system's
// (foreign_topic.hpp: PX4's, with the name, type name and QoS that system fixes).

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <fastdds/dds/core/status/DeadlineMissedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <memory>
#include <string>
#include <vector>

#include "coflow/dds/foreign_topic.hpp"
#include "coflow/dds/participant.hpp"
#include "coflow/dds/qos.hpp"
#include "coflow/dds/validate.hpp"
#include "coflow/dds/waiter.hpp"

namespace coflow::dds {

// Counters of one endpoint; read from any thread.
struct EndpointStats {
  std::atomic<std::uint64_t> samples{0};           // written or accepted
  std::atomic<std::uint64_t> dropped_invalid{0};   // rejected by invalid_reason()
  std::atomic<std::uint64_t> deadline_missed{0};   // requested/offered deadline misses
  std::atomic<std::uint64_t> liveliness_lost{0};   // alive -> not alive transitions seen
  std::atomic<std::uint64_t> liveliness_drops{0};  // reports of fewer alive writers (lost or gone)
  // Offered or requested QoS that a remote endpoint's could not match: silence, nothing else,
  // shows such a mismatch (a reliable reader of a best-effort PX4 writer, say).
  std::atomic<std::uint64_t> incompatible_qos{0};
  std::atomic<int> alive_writers{0};  // readers: writers currently alive
  std::atomic<int> matched{0};        // current matches
};

// Called on a dropped sample; rate limiting is the caller's (log_drops.hpp).
using DropHook = void (*)(const std::string& topic, const char* why);
void set_drop_hook(DropHook hook);
void report_drop(const std::string& topic, const char* why);

// Why a sample is dropped, nullptr when it is not.
template <class T>
using SampleCheck = const char* (*)(const T&);

// What an endpoint takes from its topic, of either kind. coflow's: the name of its row and
// instance, QoS by class and the participant's delivery, invalid_reason() and, per instance,
// the id. A foreign topic's: its name and QoS as given, its own check if any. A QosTiming's
// history depth applies to both; its periods to coflow's only (a foreign topic has none).
namespace endpoint {
template <class T, class PS>
std::string name(const Participant& p, const Topic<T, PS>& t) {
  return p.full_name(t.info, t.instance);
}
template <class T, class TS>
std::string name(const Participant& p, const ForeignTopic<T, TS>& t) {
  return p.full_name(t.name);
}
template <class T, class PS>
eprosima::fastdds::dds::DataWriterQos writer_qos(const Participant& p, const Topic<T, PS>& t,
                                                 const QosTiming& timing) {
  return dds::writer_qos(t.info, timing, p.options().delivery);
}
template <class T, class TS>
eprosima::fastdds::dds::DataWriterQos writer_qos(const Participant&, const ForeignTopic<T, TS>& t,
                                                 const QosTiming& timing) {
  eprosima::fastdds::dds::DataWriterQos q = t.writer_qos;
  if (timing.history_depth > 0) q.history().depth = timing.history_depth;
  return q;
}
template <class T, class PS>
eprosima::fastdds::dds::DataReaderQos reader_qos(const Participant& p, const Topic<T, PS>& t,
                                                 const QosTiming& timing) {
  return dds::reader_qos(t.info, timing, p.options().delivery);
}
template <class T, class TS>
eprosima::fastdds::dds::DataReaderQos reader_qos(const Participant&, const ForeignTopic<T, TS>& t,
                                                 const QosTiming& timing) {
  eprosima::fastdds::dds::DataReaderQos q = t.reader_qos;
  if (timing.history_depth > 0) q.history().depth = timing.history_depth;
  return q;
}
template <class T, class PS>
SampleCheck<T> check(const Topic<T, PS>&) {
  return &invalid_reason;
}
template <class T, class TS>
SampleCheck<T> check(const ForeignTopic<T, TS>& t) {
  return t.invalid_reason;
}
template <class T, class PS>
int instance(const Topic<T, PS>& t) {
  return t.instance;
}
template <class T, class TS>
int instance(const ForeignTopic<T, TS>&) {
  return -1;  // a foreign topic's name says whose samples it carries
}
}  // namespace endpoint

template <class TopicT>
class Writer {
 public:
  using T = typename TopicT::Type;

  // `waiter` (optional) is notified on matches and on QoS a reader could not accept.
  Writer(Participant& p, const TopicT& topic, Waiter* waiter, const QosTiming& timing = {})
      : name_(endpoint::name(p, topic)), listener_(stats_, waiter) {
    writer_ = p.publisher().create_datawriter(&p.topic_named<typename TopicT::TypeSupport>(name_),
                                              endpoint::writer_qos(p, topic, timing), &listener_,
                                              status_mask());
    if (writer_ == nullptr)
      throw DdsError("coflow: cannot create a writer for " + name_ + p.refusal_hint());
    publisher_ = &p.publisher();
  }
  Writer(Participant& p, const TopicT& topic, const QosTiming& timing = {})
      : Writer(p, topic, nullptr, timing) {}
  ~Writer() { publisher_->delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  bool write(const T& sample) {
    T copy = sample;  // Fast DDS 2.9 takes a non-const pointer
    const bool ok = writer_->write(&copy);
    if (ok) stats_.samples.fetch_add(1, std::memory_order_relaxed);
    return ok;
  }
  const EndpointStats& stats() const { return stats_; }
  int matched() const { return stats_.matched.load(); }
  // Exclusive topics (TopicInfo::exclusive): this writer's ownership strength; readers take
  // the samples of the strongest live writer. It may change at any time (a standby that
  // takes the lead), and the readers then learn it through discovery.
  bool set_strength(std::int32_t strength) {
    eprosima::fastdds::dds::DataWriterQos q = writer_->get_qos();
    q.ownership_strength().value = static_cast<std::uint32_t>(strength);
    return writer_->set_qos(q) == ReturnCode_t::RETCODE_OK;
  }
  // Manual-liveliness topics: "this loop is alive" without a sample, for a process that
  // is waiting (for a tick, say) longer than the lease.
  void assert_liveliness() { writer_->assert_liveliness(); }
  // Reliable topics: bounded wait until every matched reader acknowledged what was
  // written (call before exiting after a last, important sample).
  bool wait_acked(std::chrono::milliseconds timeout) {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    const eprosima::fastrtps::Duration_t d(static_cast<int32_t>(ns / 1000000000),
                                           static_cast<uint32_t>(ns % 1000000000));
    return writer_->wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK;
  }
  // Bounded wait for discovery; true when at least `n` readers are matched.
  bool wait_matched(int n, std::chrono::milliseconds timeout, Waiter& waiter) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    // Installed before the first look, so that a match landing in between still wakes
    // us; the constructor's back after, so that the listener never holds a waiter that has
    // gone.
    Waiter* const before = listener_.waiter.exchange(&waiter);
    bool ok = false;
    for (;;) {
      const auto seen = waiter.generation();
      if (matched() >= n) {
        ok = true;
        break;
      }
      if (!waiter.wait_until(seen, until) && matched() < n) break;
    }
    listener_.waiter = before;
    return ok;
  }
  const std::string& name() const { return name_; }
  eprosima::fastdds::dds::InstanceHandle_t instance_handle() const {
    return writer_->get_instance_handle();
  }

 private:
  static eprosima::fastdds::dds::StatusMask status_mask() {
    using eprosima::fastdds::dds::StatusMask;
    return StatusMask::publication_matched()
           << StatusMask::offered_deadline_missed() << StatusMask::liveliness_lost()
           << StatusMask::offered_incompatible_qos();
  }
  struct Listener : eprosima::fastdds::dds::DataWriterListener {
    Listener(EndpointStats& s, Waiter* w) : stats(s), waiter(w) {}
    void wake() {
      if (Waiter* w = waiter.load()) w->notify();
    }
    void on_publication_matched(
        eprosima::fastdds::dds::DataWriter*,
        const eprosima::fastdds::dds::PublicationMatchedStatus& st) override {
      stats.matched.store(st.current_count);
      wake();
    }
    void on_offered_incompatible_qos(
        eprosima::fastdds::dds::DataWriter*,
        const eprosima::fastdds::dds::OfferedIncompatibleQosStatus&) override {
      stats.incompatible_qos.fetch_add(1);
      wake();
    }
    void on_offered_deadline_missed(
        eprosima::fastdds::dds::DataWriter*,
        const eprosima::fastdds::dds::OfferedDeadlineMissedStatus&) override {
      stats.deadline_missed.fetch_add(1);
    }
    void on_liveliness_lost(eprosima::fastdds::dds::DataWriter*,
                            const eprosima::fastdds::dds::LivelinessLostStatus&) override {
      stats.liveliness_lost.fetch_add(1);
    }
    EndpointStats& stats;
    std::atomic<Waiter*> waiter;
  };

  std::string name_;
  EndpointStats stats_;
  Listener listener_;
  eprosima::fastdds::dds::Publisher* publisher_{nullptr};
  eprosima::fastdds::dds::DataWriter* writer_{nullptr};
};

template <class TopicT>
class Reader {
 public:
  using T = typename TopicT::Type;

  // `waiter` (optional) is notified on data, matches, deadline and liveliness changes.
  Reader(Participant& p, const TopicT& topic, Waiter* waiter = nullptr,
         const QosTiming& timing = {})
      : name_(endpoint::name(p, topic)),
        check_(endpoint::check(topic)),
        instance_(endpoint::instance(topic)),
        listener_(stats_, waiter) {
    reader_ = p.subscriber().create_datareader(&p.topic_named<typename TopicT::TypeSupport>(name_),
                                               endpoint::reader_qos(p, topic, timing), &listener_,
                                               status_mask());
    if (reader_ == nullptr)
      throw DdsError("coflow: cannot create a reader for " + name_ + p.refusal_hint());
    subscriber_ = &p.subscriber();
  }
  ~Reader() { subscriber_->delete_datareader(reader_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Takes the next valid sample; false when there is none (then `out` is unchanged).
  // Invalid ones are dropped and counted on the way, and never reach `out`.
  bool take(T& out, eprosima::fastdds::dds::SampleInfo* info_out = nullptr) {
    eprosima::fastdds::dds::SampleInfo info;
    // Read before the take: a report racing it makes the sample count as older.
    const std::uint64_t epoch = stats_.liveliness_drops.load();
    while (reader_->take_next_sample(&scratch_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;  // disposal or unregistration notice
      const char* why = check_ != nullptr ? check_(scratch_) : nullptr;
      // A per-instance topic carries its own agent's (or body's) samples only.
      if (why == nullptr && instance_ >= 0 && !of_instance(scratch_, instance_))
        why = "sample of another id than its topic's";
      if (why != nullptr) {
        stats_.dropped_invalid.fetch_add(1, std::memory_order_relaxed);
        report_drop(name_, why);
        continue;
      }
      heard(info.publication_handle, epoch);
      stats_.samples.fetch_add(1, std::memory_order_relaxed);
      out = scratch_;
      if (info_out != nullptr) *info_out = info;
      return true;
    }
    return false;
  }
  // Takes everything pending, keeping the newest valid sample in `out`.
  bool take_latest(T& out) {
    bool any = false;
    while (take(out)) any = true;
    return any;
  }
  const EndpointStats& stats() const { return stats_; }
  int matched() const { return stats_.matched.load(); }
  const std::string& name() const { return name_; }
  // Liveliness changes of this writer (the process's own, matched to its own reader) are not
  // counted. Call before the writer could lose it.
  void ignore_liveliness_of(const eprosima::fastdds::dds::InstanceHandle_t& writer) {
    listener_.ignored = writer;
    listener_.has_ignored.store(true);
  }
  // Writers alive: those liveliness counts, or, when more, those a valid sample was taken
  // from since the last report of fewer alive writers (a lease lost, a writer gone). Fast
  // DDS 2.9.1 can leave its count short until the next change - when a lease expires just
  // as the writer re-asserts it, its LivelinessManager reports both from two threads
  // without a lock, and the older count can be the last one stored - while the samples
  // keep coming (docs/failsafe.md). A writer that is really gone sends nothing after the
  // report, so it is not counted; the age of its last sample is the caller's to judge.
  int alive_writers() const {
    const std::uint64_t now = stats_.liveliness_drops.load();
    int heard_since = 0;
    for (std::size_t i = 0; i < heard_n_; ++i) heard_since += heard_[i].epoch == now ? 1 : 0;
    return std::max(stats_.alive_writers.load(), heard_since);
  }

 private:
  static eprosima::fastdds::dds::StatusMask status_mask() {
    using eprosima::fastdds::dds::StatusMask;
    return StatusMask::data_available()
           << StatusMask::subscription_matched() << StatusMask::requested_deadline_missed()
           << StatusMask::liveliness_changed() << StatusMask::requested_incompatible_qos();
  }
  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    Listener(EndpointStats& s, Waiter* w) : stats(s), waiter(w) {}
    void wake() {
      if (waiter != nullptr) waiter->notify();
    }
    void on_data_available(eprosima::fastdds::dds::DataReader*) override { wake(); }
    void on_subscription_matched(
        eprosima::fastdds::dds::DataReader*,
        const eprosima::fastdds::dds::SubscriptionMatchedStatus& st) override {
      stats.matched.store(st.current_count);
      wake();
    }
    void on_requested_deadline_missed(
        eprosima::fastdds::dds::DataReader*,
        const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override {
      stats.deadline_missed.fetch_add(1);
      wake();
    }
    void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::LivelinessChangedStatus& st) override {
      stats.alive_writers.store(st.alive_count);
      if (has_ignored.load() && st.last_publication_handle == ignored) {
        wake();
        return;
      }
      if (st.not_alive_count_change > 0) stats.liveliness_lost.fetch_add(st.not_alive_count_change);
      if (st.not_alive_count_change > 0 || st.alive_count_change < 0)
        stats.liveliness_drops.fetch_add(1);
      wake();
    }
    void on_requested_incompatible_qos(
        eprosima::fastdds::dds::DataReader*,
        const eprosima::fastdds::dds::RequestedIncompatibleQosStatus&) override {
      stats.incompatible_qos.fetch_add(1);
      wake();
    }
    EndpointStats& stats;
    Waiter* waiter;
    std::atomic<bool> has_ignored{false};
    eprosima::fastdds::dds::InstanceHandle_t ignored;
  };

  // Each writer a sample was taken from, with the report count (epoch) then; a fixed
  // table, so that a take never allocates (past its size the oldest entry is reused).
  struct Heard {
    eprosima::fastdds::dds::InstanceHandle_t writer;
    std::uint64_t epoch;
  };
  void heard(const eprosima::fastdds::dds::InstanceHandle_t& writer, std::uint64_t epoch) {
    std::size_t oldest = 0;
    for (std::size_t i = 0; i < heard_n_; ++i) {
      if (heard_[i].writer == writer) {
        heard_[i].epoch = epoch;
        return;
      }
      if (heard_[i].epoch < heard_[oldest].epoch) oldest = i;
    }
    if (heard_n_ < heard_.size()) {
      heard_[heard_n_++] = {writer, epoch};
    } else {
      heard_[oldest] = {writer, epoch};
    }
  }
  std::array<Heard, 32> heard_{};
  std::size_t heard_n_{0};

  T scratch_;  // what take_next_sample fills; copied out only when valid
  std::string name_;
  SampleCheck<T> check_;  // nullptr: every sample is valid (a foreign topic without a check)
  int instance_;
  EndpointStats stats_;
  Listener listener_;
  eprosima::fastdds::dds::Subscriber* subscriber_{nullptr};
  eprosima::fastdds::dds::DataReader* reader_{nullptr};
};

// The endpoints of a per-instance topic for ids first..last (a simulator's writers of every
// agent's onboard state, say): element i is id first + i. Typed as the table's constants
// are (`Writer<decltype(kOnboardTopic)>`).
template <class TopicT>
std::vector<std::unique_ptr<Writer<const TopicT>>> instance_writers(Participant& p,
                                                                    const TopicT& topic, int first,
                                                                    int last) {
  std::vector<std::unique_ptr<Writer<const TopicT>>> v;
  for (int id = first; id <= last; ++id)
    v.push_back(std::make_unique<Writer<const TopicT>>(p, topic.of(id)));
  return v;
}
template <class TopicT>
std::vector<std::unique_ptr<Reader<const TopicT>>> instance_readers(Participant& p,
                                                                    const TopicT& topic, int first,
                                                                    int last, Waiter* waiter,
                                                                    const QosTiming& timing = {}) {
  std::vector<std::unique_ptr<Reader<const TopicT>>> v;
  for (int id = first; id <= last; ++id)
    v.push_back(std::make_unique<Reader<const TopicT>>(p, topic.of(id), waiter, timing));
  return v;
}

}  // namespace coflow::dds
