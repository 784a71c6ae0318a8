// `coflow security init` (the real command): what it writes, that it refuses to overwrite,
// that its keys are 0600, and that the Debian openssl command verifies everything it made.
#include <sys/stat.h>

#include <filesystem>
#include <regex>
#include <set>
#include <sstream>

#include "coflow/dds/security.hpp"
#include "coflow/security/policy.hpp"
#include "security_support.hpp"

namespace {

using namespace coflow::testing;
namespace fs = std::filesystem;

mode_t mode_of(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(stat(path.c_str(), &st), 0) << path;
  return st.st_mode & 07777;
}

std::string openssl() { return "/usr/bin/openssl"; }

TEST(SecurityInit, WritesEveryIdentityOfTheTeamWithKeys0600AndFolders0700) {
  TempDir t;
  const std::string dir = t / "keys";
  security_init(dir, 3);
  EXPECT_EQ(mode_of(dir), 0700u);
  EXPECT_EQ(mode_of(dir + "/ca_key.pem"), 0600u);
  EXPECT_EQ(mode_of(dir + "/ca.pem"), 0644u);
  const std::vector<std::string> expected = {
      "planner",      "planner_standby", "agent_1",      "agent_2",      "agent_3",
      "sim",          "mocap_bridge",    "px4_bridge_1", "px4_bridge_2", "px4_bridge_3",
      "arm_bridge_1", "arm_bridge_2",    "arm_bridge_3", "operator"};
  EXPECT_EQ(coflow::security::team_identities(3), expected);
  std::set<std::string> on_disk;
  for (const auto& e : fs::directory_iterator(dir + "/identities"))
    on_disk.insert(e.path().filename().string());
  EXPECT_EQ(on_disk, std::set<std::string>(expected.begin(), expected.end()));
  const std::string manifest = read_all(dir + "/manifest");
  for (const auto& id : expected) {
    EXPECT_EQ(mode_of(dir + "/identities/" + id), 0700u) << id;
    EXPECT_EQ(mode_of(identity_file(dir, id, "key.pem")), 0600u) << id;
    EXPECT_NE(manifest.find("file key " + id + " identities/" + id + "/key.pem"), std::string::npos)
        << id;
    EXPECT_NE(manifest.find("file permissions " + id + " identities/" + id + "/permissions.p7s"),
              std::string::npos);
  }
}

TEST(SecurityInit, RefusesToOverwriteWithoutForceInOneLine) {
  TempDir t;
  const std::string dir = t / "keys";
  security_init(dir);
  const std::string ca_before = read_all(dir + "/ca.pem");
  const CommandResult again =
      run_command(coflow_binary(), {"security", "init", dir, "--agents", "2"});
  EXPECT_EQ(again.exit_code, 2);
  ASSERT_EQ(again.lines.size(), 1u) << joined(again.lines);
  EXPECT_NE(again.lines[0].find(dir), std::string::npos) << again.lines[0];
  EXPECT_NE(again.lines[0].find("--force"), std::string::npos) << again.lines[0];
  EXPECT_EQ(read_all(dir + "/ca.pem"), ca_before) << "the refused run changed the CA";

  // --force replaces what the manifest lists, and leaves a file coflow never wrote alone.
  write_all(dir + "/notes.txt", "mine");
  const CommandResult forced =
      run_command(coflow_binary(), {"security", "init", dir, "--agents", "1", "--force"});
  ASSERT_EQ(forced.exit_code, 0) << joined(forced.lines);
  EXPECT_NE(read_all(dir + "/ca.pem"), ca_before) << "--force must make a new CA";
  EXPECT_EQ(read_all(dir + "/notes.txt"), "mine");
  EXPECT_FALSE(fs::exists(dir + "/identities/agent_2")) << "a team of 1 keeps no agent_2";
  EXPECT_EQ(mode_of(identity_file(dir, "agent_1", "key.pem")), 0600u);

  // A folder that is not a coflow security folder is never touched, --force or not.
  const std::string other = t / "other";
  fs::create_directory(other);
  write_all(other + "/thesis.tex", "x");
  const CommandResult foreign =
      run_command(coflow_binary(), {"security", "init", other, "--agents", "2", "--force"});
  EXPECT_EQ(foreign.exit_code, 2);
  ASSERT_EQ(foreign.lines.size(), 1u) << joined(foreign.lines);
  EXPECT_NE(foreign.lines[0].find("not a coflow security folder"), std::string::npos)
      << foreign.lines[0];
  EXPECT_EQ(read_all(other + "/thesis.tex"), "x");
}

TEST(SecurityInit, OpensslVerifiesCertificatesAndSignedDocuments) {
  TempDir t;
  const std::string dir = t / "keys";
  security_init(dir, 2);
  for (const auto& id : coflow::security::team_identities(2)) {
    const std::string cert = identity_file(dir, id, "cert.pem");
    const CommandResult v = run_command(openssl(), {"verify", "-CAfile", dir + "/ca.pem", cert});
    EXPECT_EQ(v.exit_code, 0) << joined(v.lines);
    const CommandResult p =
        run_command(openssl(), {"smime", "-verify", "-text", "-CAfile", dir + "/ca.pem", "-in",
                                identity_file(dir, id, "permissions.p7s"), "-out", t / "p.xml"});
    EXPECT_EQ(p.exit_code, 0) << joined(p.lines);
    // The grant's subject is the certificate's, field by field in RFC 2253 order.
    const CommandResult s =
        run_command(openssl(), {"x509", "-in", cert, "-noout", "-subject", "-nameopt", "RFC2253"});
    ASSERT_EQ(s.exit_code, 0);
    ASSERT_EQ(s.lines.size(), 1u);
    const std::string subject = s.lines[0].substr(std::string("subject=").size());
    EXPECT_EQ(subject, "CN=" + id + ",OU=team,O=coflow");
    EXPECT_NE(read_all(t / "p.xml").find("<subject_name>" + subject + "</subject_name>"),
              std::string::npos)
        << id;
    // An EC P-256 key that belongs to the certificate.
    const CommandResult k = run_command(
        openssl(), {"pkey", "-in", identity_file(dir, id, "key.pem"), "-noout", "-text"});
    EXPECT_EQ(k.exit_code, 0);
    EXPECT_NE(joined(k.lines).find("prime256v1"), std::string::npos) << id;
  }
  const CommandResult g =
      run_command(openssl(), {"smime", "-verify", "-text", "-CAfile", dir + "/ca.pem", "-in",
                              dir + "/governance.p7s", "-out", t / "g.xml"});
  EXPECT_EQ(g.exit_code, 0) << joined(g.lines);
  const std::string gov = read_all(t / "g.xml");
  for (const char* needle :
       {"<allow_unauthenticated_participants>false<", "<enable_join_access_control>true<",
        "<rtps_protection_kind>ENCRYPT<", "<discovery_protection_kind>ENCRYPT<",
        "<liveliness_protection_kind>ENCRYPT<", "<data_protection_kind>ENCRYPT<",
        "<metadata_protection_kind>ENCRYPT<", "<min>0</min><max>232</max>"}) {
    EXPECT_NE(gov.find(needle), std::string::npos) << needle;
  }
  // A certificate from this CA, an S/MIME document it did not sign: openssl refuses both.
  TempDir t2;
  security_init(t2 / "keys", 1);
  EXPECT_NE(run_command(openssl(), {"verify", "-CAfile", dir + "/ca.pem",
                                    identity_file(t2 / "keys", "agent_1", "cert.pem")})
                .exit_code,
            0);
  EXPECT_NE(run_command(openssl(), {"smime", "-verify", "-text", "-CAfile", dir + "/ca.pem", "-in",
                                    t2 / "keys/governance.p7s", "-out", "/dev/null"})
                .exit_code,
            0);
}

TEST(SecurityInit, ValidityFollowsDays) {
  TempDir t;
  const std::string dir = t / "keys";
  const CommandResult r =
      run_command(coflow_binary(), {"security", "init", dir, "--agents", "1", "--days", "30"});
  ASSERT_EQ(r.exit_code, 0) << joined(r.lines);
  const CommandResult end =
      run_command(openssl(), {"x509", "-in", identity_file(dir, "planner", "cert.pem"), "-noout",
                              "-checkend", std::to_string(29 * 86400)});
  EXPECT_EQ(end.exit_code, 0) << "valid for 29 more days";
  const CommandResult gone =
      run_command(openssl(), {"x509", "-in", identity_file(dir, "planner", "cert.pem"), "-noout",
                              "-checkend", std::to_string(31 * 86400)});
  EXPECT_NE(gone.exit_code, 0) << "but not 31";
}

// The identities a team file's own text asks for: every `processes: [...]` entry ("agent 2"
// -> agent_2), and the operator. Read here with a regex, not with the reader under test.
std::set<std::string> processes_listed_in(const std::string& path) {
  std::set<std::string> ids{"operator"};
  const std::string text = read_all(path);
  const std::regex list(R"(processes:\s*\[([^\]]*)\])");
  for (auto m = std::sregex_iterator(text.begin(), text.end(), list); m != std::sregex_iterator();
       ++m) {
    std::stringstream items((*m)[1].str());
    std::string item;
    while (std::getline(items, item, ',')) {
      item = std::regex_replace(item, std::regex(R"(^\s+|\s+$)"), "");
      ids.insert(std::regex_replace(item, std::regex(" "), "_"));
    }
  }
  return ids;
}

std::set<std::string> identities_on_disk(const std::string& dir) {
  std::set<std::string> on_disk;
  for (const auto& e : fs::directory_iterator(dir + "/identities"))
    on_disk.insert(e.path().filename().string());
  return on_disk;
}

// GIVEN every team file shipped in deploy/teams (the files `coflow launch --team` takes)
// WHEN coflow security init --team reads it THEN it makes one identity per process the
// team's computers run, and the operator's, and nothing else.
TEST(SecurityInit, EveryShippedTeamFileGivesTheIdentitiesOfItsProcesses) {
  TempDir t;
  int files = 0;
  for (const auto& e : fs::directory_iterator(std::string(COFLOW_SOURCE_DIR) + "/deploy/teams")) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    const std::string dir = t / e.path().stem().string();
    const CommandResult r =
        run_command(coflow_binary(), {"security", "init", dir, "--team", e.path().string()});
    ASSERT_EQ(r.exit_code, 0) << e.path() << ": " << joined(r.lines);
    const std::set<std::string> expected = processes_listed_in(e.path().string());
    EXPECT_GE(expected.size(), 4u) << e.path() << ": planner, two agents, operator at least";
    EXPECT_EQ(identities_on_disk(dir), expected) << e.path();
    for (const auto& id : expected) {
      EXPECT_TRUE(fs::exists(identity_file(dir, id, "permissions.p7s"))) << e.path() << " " << id;
    }
  }
  EXPECT_GE(files, 2) << "deploy/teams/demo.yaml and rehearsal_localhost.yaml at least";
}

// GIVEN a team file that coflow launch accepts (three agents, a motion-capture bridge, no
// simulator) WHEN security init reads it THEN those processes' identities; a file launch
// refuses is refused too: exit 2, one line naming the file and the key, no folder made.
TEST(SecurityInit, TeamFileIsReadAsCoflowLaunchReadsIt) {
  TempDir t;
  const std::string profile = std::string(COFLOW_SOURCE_DIR) + "/deploy/profiles/team.xml";
  const std::string computer =
      "    ssh: {alias: uav}\n    profile: {file: " + profile + ", name: coflow_team}\n";
  write_all(t / "lab.yaml", "name: lab\ncomputers:\n  - name: ground\n" + computer +
                                "    processes: [mocap_bridge, planner]\n"
                                "  - name: uav1\n" +
                                computer + "    processes: [agent 1, agent 2]\n  - name: uav3\n" +
                                computer + "    processes: [agent 3]\n");
  const CommandResult a =
      run_command(coflow_binary(), {"security", "init", t / "a", "--team", t / "lab.yaml"});
  ASSERT_EQ(a.exit_code, 0) << joined(a.lines);
  EXPECT_EQ(identities_on_disk(t / "a"),
            (std::set<std::string>{"planner", "agent_1", "agent_2", "agent_3", "mocap_bridge",
                                   "operator"}));
  EXPECT_NE(run_command(openssl(), {"x509", "-in", t / "a/identities/agent_3/cert.pem", "-noout",
                                    "-subject", "-nameopt", "RFC2253"})
                .lines.at(0)
                .find("OU=lab"),
            std::string::npos);
  // A scenario's team.agents: the whole team, bridges included.
  const CommandResult s = run_command(
      coflow_binary(), {"security", "init", t / "s", "--team",
                        std::string(COFLOW_SOURCE_DIR) + "/deploy/scenarios/single_obstacle.yaml"});
  ASSERT_EQ(s.exit_code, 0) << joined(s.lines);
  const auto whole = coflow::security::team_identities(2);
  EXPECT_EQ(identities_on_disk(t / "s"), std::set<std::string>(whole.begin(), whole.end()));
  // Files launch refuses: a bad process, an unknown key, no computers.
  write_all(t / "bad.yaml",
            "name: lab\ncomputers:\n  - name: uav1\n" + computer + "    processes: [agent lots]\n");
  write_all(t / "old.yaml", "name: lab\nagents: 3\n");
  write_all(t / "none.yaml", "name: x\n");
  for (const auto& [file, key] : std::vector<std::pair<std::string, std::string>>{
           {"bad.yaml", "processes[0]"}, {"old.yaml", "agents"}, {"none.yaml", "computers"}}) {
    const std::string dir = t / ("out_" + file);
    const CommandResult bad =
        run_command(coflow_binary(), {"security", "init", dir, "--team", t / file});
    EXPECT_EQ(bad.exit_code, 2) << file;
    ASSERT_EQ(bad.lines.size(), 1u) << file << ": " << joined(bad.lines);
    EXPECT_NE(bad.lines[0].find(t / file), std::string::npos) << bad.lines[0];
    EXPECT_NE(bad.lines[0].find(key), std::string::npos) << bad.lines[0];
    EXPECT_FALSE(fs::exists(dir)) << file;
  }
}

TEST(SecurityInit, IssueReplacesOneIdentityAndRevokeListsIt) {
  TempDir t;
  const std::string dir = t / "keys";
  security_init(dir, 2);
  const std::string old_cert = read_all(identity_file(dir, "agent_2", "cert.pem"));
  const std::string planner_cert = read_all(identity_file(dir, "planner", "cert.pem"));
  const CommandResult i = run_command(
      coflow_binary(), {"security", "issue", dir, "--identity", "agent_2", "--days", "10"});
  ASSERT_EQ(i.exit_code, 0) << joined(i.lines);
  EXPECT_NE(read_all(identity_file(dir, "agent_2", "cert.pem")), old_cert);
  EXPECT_EQ(read_all(identity_file(dir, "planner", "cert.pem")), planner_cert);
  EXPECT_EQ(mode_of(identity_file(dir, "agent_2", "key.pem")), 0600u);
  EXPECT_EQ(run_command(openssl(), {"verify", "-CAfile", dir + "/ca.pem",
                                    identity_file(dir, "agent_2", "cert.pem")})
                .exit_code,
            0);
  // One more bridge for a third vehicle, from the same CA.
  ASSERT_EQ(run_command(coflow_binary(), {"security", "issue", dir, "--identity", "px4_bridge_3"})
                .exit_code,
            0);
  EXPECT_NE(read_all(dir + "/manifest").find("identities/px4_bridge_3/key.pem"), std::string::npos);
  // An unknown identity is bad input.
  const CommandResult u =
      run_command(coflow_binary(), {"security", "issue", dir, "--identity", "intruder"});
  EXPECT_EQ(u.exit_code, 2);
  EXPECT_EQ(u.lines.size(), 1u) << joined(u.lines);

  const CommandResult r =
      run_command(coflow_binary(), {"security", "revoke", dir, "--identity", "agent_2"});
  ASSERT_EQ(r.exit_code, 0) << joined(r.lines);
  const CommandResult crl = run_command(
      openssl(), {"crl", "-in", dir + "/crl.pem", "-noout", "-text", "-CAfile", dir + "/ca.pem"});
  ASSERT_EQ(crl.exit_code, 0) << joined(crl.lines);
  EXPECT_NE(joined(crl.lines).find("verify OK"), std::string::npos) << joined(crl.lines);
  const CommandResult serial = run_command(
      openssl(), {"x509", "-in", identity_file(dir, "agent_2", "cert.pem"), "-noout", "-serial"});
  const std::string hex = serial.lines.at(0).substr(std::string("serial=").size());
  EXPECT_NE(joined(crl.lines).find(hex), std::string::npos)
      << "the CRL lists agent_2's serial " << hex;
  // openssl itself now refuses agent_2 against the CA plus CRL, and still accepts agent_1.
  EXPECT_NE(run_command(openssl(), {"verify", "-crl_check", "-CAfile", dir + "/ca.pem", "-CRLfile",
                                    dir + "/crl.pem", identity_file(dir, "agent_2", "cert.pem")})
                .exit_code,
            0);
  EXPECT_EQ(run_command(openssl(), {"verify", "-crl_check", "-CAfile", dir + "/ca.pem", "-CRLfile",
                                    dir + "/crl.pem", identity_file(dir, "agent_1", "cert.pem")})
                .exit_code,
            0);
}

}  // namespace

namespace {

// GIVEN the largest team coflow flies (scenario::kMaxTeamSize, 16) WHEN a folder is made or an
// identity issued for more THEN exit 2 with one line: no key exists for an aircraft that no
// team can have.
TEST(SecurityInit, TeamSizeLimitsMatchTheLargestTeam) {
  TempDir t;
  const std::string dir = t / "keys";
  const CommandResult big =
      run_command(coflow_binary(), {"security", "init", dir, "--agents", "17"});
  EXPECT_EQ(big.exit_code, 2) << joined(big.lines);
  EXPECT_FALSE(std::filesystem::exists(dir));
  security_init(dir, 2);
  for (const char* id : {"agent_17", "px4_bridge_17", "arm_bridge_100", "agent_0"}) {
    const CommandResult r =
        run_command(coflow_binary(), {"security", "issue", dir, "--identity", id});
    EXPECT_EQ(r.exit_code, 2) << id << ": " << joined(r.lines);
    EXPECT_EQ(r.lines.size(), 1u) << joined(r.lines);
  }
  for (const char* id : {"agent_16", "px4_bridge_16"}) {
    EXPECT_EQ(run_command(coflow_binary(), {"security", "issue", dir, "--identity", id}).exit_code,
              0)
        << id;
  }
}

}  // namespace
