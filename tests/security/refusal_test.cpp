// Bad security files: each refused with one line naming the file, by coflow's checks
// before Fast DDS sees them (Participant throws DdsError), and - with the checks bypassed,
// the same properties handed to Fast DDS directly - by Fast DDS itself where it does.
#include <sys/stat.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <filesystem>

#include "coflow/dds/security.hpp"
#include "coflow/security/folder.hpp"
#include "coflow/security/pki.hpp"
#include "security_support.hpp"

namespace {

using namespace std::chrono_literals;
using namespace coflow::testing;
namespace cdds = coflow::dds;
namespace fdds = eprosima::fastdds::dds;
namespace fs = std::filesystem;

constexpr std::int64_t kDay = 86400;

class Refusal : public ::testing::Test {
 protected:
  void SetUp() override { security_init(dir_); }

  // The one-line error of a participant made with identity `id`, or "" when none.
  std::string refusal(const std::string& id) {
    try {
      cdds::Participant p(participant_options(dir_, id));
      return std::string();
    } catch (const cdds::DdsError& e) {
      return e.what();
    }
  }
  // Fast DDS alone, with coflow's checks bypassed: does it make the participant?
  bool fast_dds_accepts(const std::string& id) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    EXPECT_EQ(factory->load_XML_profiles_file(cdds::default_profile_file()),
              ReturnCode_t::RETCODE_OK);
    fdds::DomainParticipantQos qos;
    EXPECT_EQ(factory->get_participant_qos_from_profile(cdds::kDefaultProfile, qos),
              ReturnCode_t::RETCODE_OK);
    for (const auto& [k, v] : cdds::security_properties(cdds::security_files(dir_, id))) {
      qos.properties().properties().emplace_back(k, v);
    }
    fdds::DomainParticipant* p =
        factory->create_participant(static_cast<fdds::DomainId_t>(test_domain_id()), qos);
    if (p == nullptr) return false;
    factory->delete_participant(p);
    return true;
  }
  void expect_one_line_naming(const std::string& what, const std::string& file,
                              const std::string& problem) {
    EXPECT_FALSE(what.empty()) << "not refused";
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find(problem), std::string::npos) << what;
  }
  std::string file(const std::string& id, const std::string& name) {
    return identity_file(dir_, id, name);
  }

  TempDir tmp_;
  std::string dir_ = tmp_ / "keys";
};

TEST_F(Refusal, TheUnspoiltFolderIsAcceptedByBoth) {
  EXPECT_EQ(refusal("agent_1"), "");
  EXPECT_TRUE(fast_dds_accepts("agent_1"))
      << "the bypass itself must work, or its refusals prove nothing";
}

TEST_F(Refusal, ExpiredCertificate) {
  coflow::security::issue_certificate_window(dir_, "agent_1", -10 * kDay, -1 * kDay);
  expect_one_line_naming(refusal("agent_1"), file("agent_1", "cert.pem"), "expired on");
  EXPECT_FALSE(fast_dds_accepts("agent_1"));
}

TEST_F(Refusal, CertificateNotYetValid) {
  coflow::security::issue_certificate_window(dir_, "agent_1", 2 * kDay, 10 * kDay);
  expect_one_line_naming(refusal("agent_1"), file("agent_1", "cert.pem"), "not valid before");
  EXPECT_FALSE(fast_dds_accepts("agent_1"));
}

TEST_F(Refusal, CertificateFromAnotherCa) {
  TempDir other;
  security_init(other / "keys");
  for (const char* f : {"cert.pem", "key.pem"}) {
    fs::copy_file(identity_file(other / "keys", "agent_1", f), file("agent_1", f),
                  fs::copy_options::overwrite_existing);
  }
  expect_one_line_naming(refusal("agent_1"), file("agent_1", "cert.pem"),
                         "not issued by the CA in " + dir_ + "/ca.pem");
  EXPECT_FALSE(fast_dds_accepts("agent_1"));
}

TEST_F(Refusal, TamperedGovernance) {
  // The attack that matters: switching the encryption off in the signed text.
  const std::string g = dir_ + "/governance.p7s";
  std::string text = read_all(g);
  const std::string from = "<rtps_protection_kind>ENCRYPT</rtps_protection_kind>";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "<rtps_protection_kind>NONE</rtps_protection_kind>");
  write_all(g, text);
  expect_one_line_naming(refusal("planner"), g, "signature does not verify");
  EXPECT_FALSE(fast_dds_accepts("planner"));
}

TEST_F(Refusal, TamperedPermissions) {
  // agent_1 grants itself the setpoint.
  const std::string p = file("agent_1", "permissions.p7s");
  std::string text = read_all(p);
  const std::string from = "<topic>*coflow/agent/command/1</topic>";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "<topic>*coflow/planner/setpoint</topic>");
  write_all(p, text);
  expect_one_line_naming(refusal("agent_1"), p, "signature does not verify");
  EXPECT_FALSE(fast_dds_accepts("agent_1"));
}

TEST_F(Refusal, PermissionsOfAnotherIdentity) {
  // A validly signed document, but its grant names the planner, not agent_1.
  fs::copy_file(file("planner", "permissions.p7s"), file("agent_1", "permissions.p7s"),
                fs::copy_options::overwrite_existing);
  expect_one_line_naming(refusal("agent_1"), file("agent_1", "permissions.p7s"),
                         "no grant for 'CN=agent_1,OU=team,O=coflow'");
  EXPECT_FALSE(fast_dds_accepts("agent_1"));
}

TEST_F(Refusal, RevokedCertificate) {
  coflow::security::revoke(dir_, "agent_1");
  expect_one_line_naming(refusal("agent_1"), file("agent_1", "cert.pem"), "revoked");
  EXPECT_FALSE(fast_dds_accepts("agent_1")) << "Fast DDS 2.9 checks identity_crl";
  EXPECT_EQ(refusal("agent_2"), "") << "the others still start";
}

TEST_F(Refusal, MissingUnreadableNotACertificateNotAKeyAndForeignKey) {
  fs::remove(file("agent_1", "cert.pem"));
  expect_one_line_naming(refusal("agent_1"), file("agent_1", "cert.pem"), "missing");
  EXPECT_FALSE(fast_dds_accepts("agent_1"));

  write_all(file("agent_2", "cert.pem"),
            "-----BEGIN CERTIFICATE-----\nbm90IGEgY2VydA==\n-----END CERTIFICATE-----\n");
  expect_one_line_naming(refusal("agent_2"), file("agent_2", "cert.pem"), "not a PEM certificate");
  EXPECT_FALSE(fast_dds_accepts("agent_2"));

  fs::copy_file(file("sim", "key.pem"), file("planner", "key.pem"),
                fs::copy_options::overwrite_existing);
  expect_one_line_naming(refusal("planner"), file("planner", "key.pem"), "does not belong to");
  EXPECT_FALSE(fast_dds_accepts("planner"));

  write_all(file("sim", "key.pem"),
            "-----BEGIN PRIVATE KEY-----\nbm90IGEga2V5\n-----END PRIVATE KEY-----\n");
  expect_one_line_naming(refusal("sim"), file("sim", "key.pem"), "not a PEM private key");
  EXPECT_FALSE(fast_dds_accepts("sim"));

  // Unreadable (as root, a mode does not stop a read: a folder in the file's place does).
  fs::remove(file("operator", "permissions.p7s"));
  fs::create_directory(file("operator", "permissions.p7s"));
  expect_one_line_naming(refusal("operator"), file("operator", "permissions.p7s"),
                         "not a regular file");
  EXPECT_FALSE(fast_dds_accepts("operator"));

  fs::remove(dir_ + "/ca.pem");
  expect_one_line_naming(refusal("mocap_bridge"), dir_ + "/ca.pem", "missing");
  EXPECT_FALSE(fast_dds_accepts("mocap_bridge"));
}

TEST_F(Refusal, KeyReadableByOthers) {
  ASSERT_EQ(chmod(file("sim", "key.pem").c_str(), 0644), 0);
  expect_one_line_naming(refusal("sim"), file("sim", "key.pem"), "mode 0644");
  // Fast DDS itself does not look at the mode: this check is coflow's alone.
  EXPECT_TRUE(fast_dds_accepts("sim"));
}

TEST_F(Refusal, GovernanceThatLeavesTheDomainUnprotected) {
  // Validly signed by the CA, but it covers domain 0 only: Fast DDS would give any other
  // domain no protection at all. coflow refuses it for that domain.
  const std::string g = dir_ + "/governance.p7s";
  const std::string ca_pem = read_all(dir_ + "/ca.pem");
  const std::string key_pem = read_all(dir_ + "/ca_key.pem");
  auto ca = coflow::security::certificate_from_pem(ca_pem, "ca");
  auto key = coflow::security::private_key_from_pem(key_pem, "ca key");
  std::string xml = read_all(g);
  const auto begin = xml.find("<?xml");
  const auto end = xml.find("</dds>");
  ASSERT_NE(begin, std::string::npos);
  xml = xml.substr(begin, end + 6 - begin);
  const std::string range = "<id_range><min>0</min><max>232</max></id_range>";
  xml.replace(xml.find(range), range.size(), "<id>0</id>");
  std::string crlf_free;
  for (char c : xml) {
    if (c != '\r') crlf_free.push_back(c);
  }
  write_all(g, coflow::security::smime_sign(crlf_free, ca.get(), key.get()));
  ASSERT_NE(test_domain_id(), 0) << "this test needs a domain other than 0";
  expect_one_line_naming(refusal("planner"), g,
                         "no domain_rule covers domain " + std::to_string(test_domain_id()));
  // Fast DDS 2.9.1 alone makes that participant (with every protection off).
  EXPECT_TRUE(fast_dds_accepts("planner"));
}

TEST_F(Refusal, NotASecurityFolder) {
  const std::string what = [&] {
    try {
      cdds::Participant p(participant_options(tmp_ / "nowhere", "planner"));
      return std::string();
    } catch (const cdds::DdsError& e) {
      return std::string(e.what());
    }
  }();
  expect_one_line_naming(what, tmp_ / "nowhere", "not a security folder");
  EXPECT_THROW(cdds::security_files(dir_, "../planner"), cdds::DdsError);
}

}  // namespace
