#pragma once
// RAII writer and reader for one PX4 topic on a coflow participant, with PX4's type name and
// the QoS of qos.hpp. Listeners only count and signal a Waiter; the node's loop takes samples
// and passes them through convert.hpp and the core's checks. An incompatible-QoS count is kept
// because a QoS mismatch with PX4's agent shows up as silence, nothing else.

#include <atomic>
#include <cstdint>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <string>

#include "coflow/dds/participant.hpp"
#include "coflow/dds/waiter.hpp"
#include "coflow/px4/io/qos.hpp"

namespace coflow::px4::io {

struct Px4EndpointStats {
  std::atomic<std::uint64_t> samples{0};           // written / taken
  std::atomic<std::uint64_t> incompatible_qos{0};  // offered/requested incompatible QoS events
  std::atomic<int> matched{0};
};

// What coflow::dds::Participant::topic() needs: a TopicInfo and the type support class.
template <class T, class TS>
struct Px4BoundTopic {
  using Type = T;
  using TypeSupport = TS;
  dds::TopicInfo info;
  int instance{-1};  // PX4 topics are named per vehicle already
};

template <class T, class TS>
class Px4Writer {
 public:
  Px4Writer(dds::Participant& p, const std::string& topic_name,
            const eprosima::fastdds::dds::DataWriterQos& qos = bridge_writer_qos(),
            dds::Waiter* waiter = nullptr)
      : name_(topic_name), listener_(stats_, waiter) {
    const Px4BoundTopic<T, TS> bound{{name_, "", dds::QosClass::kSensor, 0.0, "px4"}};
    using eprosima::fastdds::dds::StatusMask;
    writer_ = p.publisher().create_datawriter(&p.topic(bound), qos, &listener_,
                                              StatusMask::publication_matched()
                                                  << StatusMask::offered_incompatible_qos());
    if (writer_ == nullptr) throw dds::DdsError("coflow: cannot create a writer for " + name_);
    publisher_ = &p.publisher();
  }
  ~Px4Writer() { publisher_->delete_datawriter(writer_); }
  Px4Writer(const Px4Writer&) = delete;
  Px4Writer& operator=(const Px4Writer&) = delete;

  bool write(const T& sample) {
    T copy = sample;  // Fast DDS 2.9 takes a non-const pointer
    const bool ok = writer_->write(&copy);
    if (ok) stats_.samples.fetch_add(1, std::memory_order_relaxed);
    return ok;
  }
  const Px4EndpointStats& stats() const { return stats_; }
  int matched() const { return stats_.matched.load(); }
  const std::string& name() const { return name_; }

 private:
  struct Listener : eprosima::fastdds::dds::DataWriterListener {
    Listener(Px4EndpointStats& s, dds::Waiter* w) : stats(s), waiter(w) {}
    void on_publication_matched(
        eprosima::fastdds::dds::DataWriter*,
        const eprosima::fastdds::dds::PublicationMatchedStatus& st) override {
      stats.matched.store(st.current_count);
      if (waiter != nullptr) waiter->notify();
    }
    void on_offered_incompatible_qos(
        eprosima::fastdds::dds::DataWriter*,
        const eprosima::fastdds::dds::OfferedIncompatibleQosStatus&) override {
      stats.incompatible_qos.fetch_add(1);
      if (waiter != nullptr) waiter->notify();
    }
    Px4EndpointStats& stats;
    dds::Waiter* waiter;
  };

  std::string name_;
  Px4EndpointStats stats_;
  Listener listener_;
  eprosima::fastdds::dds::Publisher* publisher_{nullptr};
  eprosima::fastdds::dds::DataWriter* writer_{nullptr};
};

template <class T, class TS>
class Px4Reader {
 public:
  Px4Reader(dds::Participant& p, const std::string& topic_name, dds::Waiter* waiter = nullptr,
            const eprosima::fastdds::dds::DataReaderQos& qos = bridge_reader_qos())
      : name_(topic_name), listener_(stats_, waiter) {
    const Px4BoundTopic<T, TS> bound{{name_, "", dds::QosClass::kSensor, 0.0, "px4"}};
    using eprosima::fastdds::dds::StatusMask;
    reader_ = p.subscriber().create_datareader(&p.topic(bound), qos, &listener_,
                                               StatusMask::data_available()
                                                   << StatusMask::subscription_matched()
                                                   << StatusMask::requested_incompatible_qos());
    if (reader_ == nullptr) throw dds::DdsError("coflow: cannot create a reader for " + name_);
    subscriber_ = &p.subscriber();
  }
  ~Px4Reader() { subscriber_->delete_datareader(reader_); }
  Px4Reader(const Px4Reader&) = delete;
  Px4Reader& operator=(const Px4Reader&) = delete;

  // The next sample, or false when there is none. Checks are the caller's (convert + core).
  bool take(T& out) {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      stats_.samples.fetch_add(1, std::memory_order_relaxed);
      return true;
    }
    return false;
  }
  const Px4EndpointStats& stats() const { return stats_; }
  int matched() const { return stats_.matched.load(); }
  const std::string& name() const { return name_; }

 private:
  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    Listener(Px4EndpointStats& s, dds::Waiter* w) : stats(s), waiter(w) {}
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
    void on_requested_incompatible_qos(
        eprosima::fastdds::dds::DataReader*,
        const eprosima::fastdds::dds::RequestedIncompatibleQosStatus&) override {
      stats.incompatible_qos.fetch_add(1);
      wake();
    }
    Px4EndpointStats& stats;
    dds::Waiter* waiter;
  };

  std::string name_;
  Px4EndpointStats stats_;
  Listener listener_;
  eprosima::fastdds::dds::Subscriber* subscriber_{nullptr};
  eprosima::fastdds::dds::DataReader* reader_{nullptr};
};

}  // namespace coflow::px4::io
