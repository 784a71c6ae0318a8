#include "coflow/dds/participant.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <filesystem>

#include "coflow/dds/security.hpp"

namespace coflow::dds {

namespace fdds = eprosima::fastdds::dds;
namespace fs = std::filesystem;

std::string deploy_dir() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("COFLOW_DEPLOY_DIR")) candidates.emplace_back(env);
  // Installed: <prefix>/bin/<exe> -> <prefix>/share/coflow, wherever the prefix is (a .deb
  // in /usr, an install in /usr/local, a package unpacked in a folder).
  std::error_code self_ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", self_ec);
  if (!self_ec) candidates.push_back(self.parent_path().parent_path() / "share" / "coflow");
  candidates.emplace_back(COFLOW_SOURCE_DEPLOY_DIR);
  candidates.emplace_back(COFLOW_INSTALL_DEPLOY_DIR);
  for (const fs::path& p : candidates) {
    std::error_code ec;
    if (fs::exists(p / "profiles" / "loopback.xml", ec)) return p.string();
  }
  throw DdsError(
      "coflow: cannot find deploy/profiles/loopback.xml (looked in " COFLOW_SOURCE_DEPLOY_DIR
      " and " COFLOW_INSTALL_DEPLOY_DIR "; set COFLOW_DEPLOY_DIR)");
}

std::string default_profile_file() { return deploy_dir() + "/profiles/loopback.xml"; }

Participant::Participant(const ParticipantOptions& options) : options_(options) {
  if (options_.domain_id < 0 || options_.domain_id > 232) {
    throw DdsError("coflow: domain id must be in 0..232, not " +
                   std::to_string(options_.domain_id));
  }
  // A DEFAULT_FASTRTPS_PROFILES.xml in the working directory would otherwise be loaded
  // and could replace our transports by accident (fastdds-notes.md).
  setenv("SKIP_DEFAULT_XML_FILE", "1", 1);
  const std::string file =
      options_.profile_file.empty() ? default_profile_file() : options_.profile_file;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("coflow: cannot load DDS profiles from " + file);
  }
  if (!options_.security_dir.empty()) {
    create_secure(file);
  } else if (!options_.bind_address.empty()) {
    create_bound(file);
  } else {
    // Created by profile name, never from get_default_participant_qos(): that call made
    // before the XML is parsed returns hard-coded defaults that bind 0.0.0.0.
    participant_ = factory->create_participant_with_profile(
        static_cast<fdds::DomainId_t>(options_.domain_id), options_.profile);
  }
  if (participant_ == nullptr) {
    throw DdsError("coflow: cannot create a DDS participant with profile '" + options_.profile +
                   "' from " + file);
  }
  fdds::PublisherQos pq = fdds::PUBLISHER_QOS_DEFAULT;
  fdds::SubscriberQos sq = fdds::SUBSCRIBER_QOS_DEFAULT;
  if (!options_.partition.empty()) {
    pq.partition().push_back(options_.partition.c_str());
    sq.partition().push_back(options_.partition.c_str());
  }
  publisher_ = participant_->create_publisher(pq);
  subscriber_ = participant_->create_subscriber(sq);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("coflow: cannot create a publisher or subscriber");
  }
}

// The profile's QoS plus the security properties; the files are checked first, and the
// result is proved to be authenticated, so that nothing ever runs plain by accident.
void Participant::create_secure(const std::string& profile_file) {
  const std::string identity = options_.security_identity.empty() ? default_identity(options_.name)
                                                                  : options_.security_identity;
  const SecurityFiles files = security_files(options_.security_dir, identity);
  check_security_files(files, options_.domain_id);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  factory->load_profiles();  // what create_participant_with_profile does first
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options_.profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("coflow: no participant profile '" + options_.profile + "' in " + profile_file);
  }
  // Ours replace any dds.sec.* a profile might carry: the first of a name would win.
  auto& props = qos.properties().properties();
  props.erase(std::remove_if(props.begin(), props.end(),
                             [](const auto& p) { return p.name().rfind("dds.sec.", 0) == 0; }),
              props.end());
  for (const auto& [name, value] : security_properties(files)) props.emplace_back(name, value);
  participant_ =
      factory->create_participant(static_cast<fdds::DomainId_t>(options_.domain_id), qos);
  if (participant_ == nullptr) {
    throw DdsError("coflow: security: Fast DDS refused identity '" + identity + "' of " +
                   files.dir + " (its own log says why)");
  }
  // PKI-DH derives the GUID prefix from the certificate's subject; any other prefix means
  // the authentication plugin is not in charge of this participant.
  const auto expected = expected_guid_prefix(files.certificate);
  const auto& prefix = participant_->guid().guidPrefix.value;
  if (!std::equal(expected.begin(), expected.end(), prefix)) {
    factory->delete_participant(participant_);
    participant_ = nullptr;
    throw DdsError("coflow: security: the participant of identity '" + identity +
                   "' is not authenticated by DDS Security (this Fast DDS has no security "
                   "plugins?); refusing to run plain");
  }
  identity_ = identity;
  permissions_ = files.permissions;
}

// The profile's QoS with every UDPv4 transport and unicast locator moved to bind_address.
void Participant::create_bound(const std::string& profile_file) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  factory->load_profiles();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options_.profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("coflow: no participant profile '" + options_.profile + "' in " + profile_file);
  }
  eprosima::fastrtps::rtps::Locator_t probe;
  if (!eprosima::fastrtps::rtps::IPLocator::setIPv4(probe, options_.bind_address) ||
      !eprosima::fastrtps::rtps::IPLocator::isIPv4(options_.bind_address)) {
    throw DdsError("coflow: " + options_.bind_address + " is not an IPv4 address");
  }
  int moved = 0;
  for (auto& t : qos.transport().user_transports) {
    if (auto udp =
            std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      auto copy = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*udp);
      copy->interfaceWhiteList = {options_.bind_address};
      t = copy;
      ++moved;
    }
  }
  if (moved == 0 || qos.transport().use_builtin_transports) {
    throw DdsError("coflow: profile '" + options_.profile + "' of " + profile_file +
                   " has no UDPv4 transport of its own to bind to " + options_.bind_address);
  }
  auto rebind = [&](eprosima::fastrtps::rtps::LocatorList_t& list) {
    for (auto& l : list) {
      if (l.kind == LOCATOR_KIND_UDPv4)
        eprosima::fastrtps::rtps::IPLocator::setIPv4(l, options_.bind_address);
    }
  };
  rebind(qos.wire_protocol().builtin.metatrafficUnicastLocatorList);
  rebind(qos.wire_protocol().default_unicast_locator_list);
  participant_ =
      factory->create_participant(static_cast<fdds::DomainId_t>(options_.domain_id), qos);
}

std::string Participant::refusal_hint() const {
  if (identity_.empty()) return std::string();
  return " (refused by the permissions of identity '" + identity_ + "', " + permissions_ + ")";
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::string Participant::full_name(const TopicInfo& info, int instance) const {
  if (info.per_instance != (instance >= 0)) {
    throw DdsError("coflow: topic " + std::string(info.name) +
                   (info.per_instance ? " is one per agent: it needs an id"
                                      : " is one for the team: it takes no id"));
  }
  std::string name = options_.topic_prefix + std::string(info.name);
  if (info.per_instance) name += "/" + std::to_string(instance);
  return name;
}

fdds::Topic& Participant::topic_impl(const std::string& name, fdds::TopicDataType* (*make_type)()) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = topics_.find(name);
  if (it != topics_.end()) return *it->second;
  fdds::TypeSupport type(make_type());
  const std::string& type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("coflow: cannot register type " + type_name);
  }
  fdds::Topic* t = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw DdsError("coflow: cannot create topic " + name);
  topics_.emplace(name, t);
  return *t;
}

}  // namespace coflow::dds
