#pragma once
// A DDS participant made from a coflow XML profile, owning its topics, publisher and
// subscriber. Constructors throw DdsError; the destructor deletes what was created.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>

#include "coflow/dds/qos.hpp"
#include "coflow/dds/topics.hpp"

namespace coflow::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kDefaultProfile = "coflow_loopback";

struct ParticipantOptions {
  int domain_id{0};                      // 0..232 (a higher id makes Fast DDS call exit())
  std::string profile{kDefaultProfile};  // participant profile name
  std::string profile_file;    // XML file; empty: the shipped deploy/profiles/loopback.xml
  std::string topic_prefix;    // put before every topic name (tests isolate themselves)
  std::string name{"coflow"};  // participant name, seen by discovery tools
  // DDS partition of every endpoint; "" is the default partition. `coflow run` gives each
  // run a partition of its own, so that runs on one host never match each other's
  // endpoints, whatever their domain id.
  std::string partition;
  // DDS Security (docs/security.md): a folder made by `coflow security init`; empty: plain
  // DDS. When set, every file is checked first (DdsError naming the file) and the
  // participant is made with authentication, access control and encryption, or not at all.
  std::string security_dir;
  std::string security_identity;  // identity in security_dir; empty: name without "coflow_"
  // How this participant's stream endpoints deliver (qos.hpp): lockstep processes durable,
  // wall-clock processes and tools the latest value (NodeContext and the tools set it).
  Delivery delivery{Delivery::kDurable};
  // An IPv4 address the profile's UDPv4 transports are bound to instead of the profile's own
  // (interface whitelist and unicast locators): a second participant of one process on a
  // second address of its computer. "" = as the profile says. Not with security_dir.
  std::string bind_address;
};

// The shipped loopback profile file: $COFLOW_DEPLOY_DIR/profiles, share/coflow beside the
// executable's bin/ (an installed or unpacked package), the source tree's deploy/ (build-tree
// runs), then the configured install prefix. Throws DdsError when none exists.
std::string default_profile_file();
// Where deploy/ was found (scenarios, profiles).
std::string deploy_dir();

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant& get() { return *participant_; }
  eprosima::fastdds::dds::Publisher& publisher() { return *publisher_; }
  eprosima::fastdds::dds::Subscriber& subscriber() { return *subscriber_; }
  const ParticipantOptions& options() const { return options_; }
  // True when made with DDS Security (authenticated with security_identity()).
  bool secure() const { return !identity_.empty(); }
  const std::string& security_identity() const { return identity_; }
  // For errors of refused endpoints: "" when plain, else which permissions may refuse.
  std::string refusal_hint() const;

  // The topic for `t` (of its instance), created (and its type registered) on first use.
  template <class TopicT>
  eprosima::fastdds::dds::Topic& topic(const TopicT& t) {
    return topic_named<typename TopicT::TypeSupport>(full_name(t.info, t.instance));
  }
  // The topic of DDS name `name` (a full_name()) and type support TS, made on first use.
  template <class TS>
  eprosima::fastdds::dds::Topic& topic_named(const std::string& name) {
    return topic_impl(name, []() -> eprosima::fastdds::dds::TopicDataType* { return new TS(); });
  }
  // The DDS name: the prefix, the table's name and, for a per-instance topic, "/<instance>".
  // Throws DdsError for a per-instance topic without an instance, or an instance of one
  // that has none.
  std::string full_name(const TopicInfo& info, int instance = -1) const;
  // A foreign topic's DDS name (foreign_topic.hpp): the prefix and its own name.
  std::string full_name(std::string_view foreign_name) const {
    return options_.topic_prefix + std::string(foreign_name);
  }

 private:
  eprosima::fastdds::dds::Topic& topic_impl(const std::string& name,
                                            eprosima::fastdds::dds::TopicDataType* (*make_type)());

  void create_secure(const std::string& profile_file);
  void create_bound(const std::string& profile_file);

  ParticipantOptions options_;
  std::string identity_;     // the security identity, "" when plain
  std::string permissions_;  // its permissions document
  eprosima::fastdds::dds::DomainParticipant* participant_{nullptr};
  eprosima::fastdds::dds::Publisher* publisher_{nullptr};
  eprosima::fastdds::dds::Subscriber* subscriber_{nullptr};
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace coflow::dds
