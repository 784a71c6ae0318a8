#include "coflow/security/documents.hpp"

#include <algorithm>
#include <sstream>

namespace coflow::security {

namespace {

constexpr char kHeader[] = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";

std::string domains() {
  return "<domains><id_range><min>0</min><max>" + std::to_string(kMaxDomainId) +
         "</max></id_range></domains>";
}

void criteria(std::ostringstream& out, const char* tag, const std::vector<std::string_view>& topics,
              int instance, const std::vector<std::string_view>& every_instance = {}) {
  if (topics.empty()) return;
  out << "        <" << tag << ">\n          <topics>\n";
  for (const auto t : topics) {
    const bool every =
        std::find(every_instance.begin(), every_instance.end(), t) != every_instance.end();
    out << "            <topic>" << topic_pattern(t, every ? 0 : instance) << "</topic>\n";
  }
  out << "          </topics>\n"
         // Any partition, none included: the lead may give each run its own (issue #11).
         "          <partitions><partition>*</partition></partitions>\n"
      << "        </" << tag << ">\n";
}

}  // namespace

std::string governance_xml() {
  std::ostringstream out;
  out << kHeader
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
         "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_governance.xsd\">\n"
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      "
      << domains()
      << "\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
  return out.str();
}

std::string permissions_xml(const std::string& identity, const std::string& subject,
                            const std::string& not_before, const std::string& not_after,
                            const Grants& grants) {
  std::ostringstream out;
  out << kHeader
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
         "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_permissions.xsd\">\n"
         "  <permissions>\n"
      << "    <grant name=\"" << identity << "\">\n"
      << "      <subject_name>" << subject << "</subject_name>\n"
      << "      <validity>\n"
      << "        <not_before>" << not_before << "</not_before>\n"
      << "        <not_after>" << not_after << "</not_after>\n"
      << "      </validity>\n"
      << "      <allow_rule>\n"
      << "        " << domains() << "\n";
  criteria(out, "publish", grants.publish, grants.instance);
  criteria(out, "subscribe", grants.subscribe, grants.instance, grants.every_instance);
  out << "      </allow_rule>\n"
         "      <default>DENY</default>\n"
         "    </grant>\n"
         "  </permissions>\n"
         "</dds>\n";
  return out.str();
}

}  // namespace coflow::security
