// Two onboard computers on one machine: network namespaces joined by a veth pair (the
// "onboard LAN", 10.77.x.0/24), made by the test itself and removed after. The simulator
// and the planner run on one, the two agents on the other; the shipped LAN profile
// (multicast discovery on the whitelisted interface) and the shipped discovery-server
// profiles (`fastdds discovery -x discovery_server.xml`, no multicast) carry a lockstep
// flight between them. The veth's byte counters show that the traffic crossed the link, and
// an iptables counter in each namespace how many multicast datagrams were sent.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "coflow/testing/support.hpp"
#include "system_support.hpp"

namespace {

using namespace coflow::testing::system;
using coflow::testing::Child;

constexpr const char* kIp = "/usr/sbin/ip";
constexpr const char* kIptables = "/usr/sbin/iptables";

int sh(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()); }

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos + to.size()))
    s.replace(pos, from.size(), to);
  return s;
}

// Two namespaces "<tag>a" (10.77.<n>.1) and "<tag>b" (.2) joined by one veth pair.
class Lan {
 public:
  Lan() {
    const int n = static_cast<int>(getpid() % 200) + 20;
    a_ = "cfa" + std::to_string(getpid());
    b_ = "cfb" + std::to_string(getpid());
    addr_a_ = "10.77." + std::to_string(n) + ".1";
    addr_b_ = "10.77." + std::to_string(n) + ".2";
    const std::string va = "va" + std::to_string(getpid()), vb = "vb" + std::to_string(getpid());
    veth_b_ = vb;
    ok_ = sh(std::string(kIp) + " netns add " + a_) == 0 &&
          sh(std::string(kIp) + " netns add " + b_) == 0 &&
          sh(std::string(kIp) + " link add " + va + " netns " + a_ + " type veth peer name " + vb +
             " netns " + b_) == 0 &&
          sh(std::string(kIp) + " -n " + a_ + " addr add " + addr_a_ + "/24 dev " + va) == 0 &&
          sh(std::string(kIp) + " -n " + b_ + " addr add " + addr_b_ + "/24 dev " + vb) == 0 &&
          sh(std::string(kIp) + " -n " + a_ + " link set " + va + " up") == 0 &&
          sh(std::string(kIp) + " -n " + b_ + " link set " + vb + " up") == 0 &&
          sh(std::string(kIp) + " -n " + a_ + " link set lo up") == 0 &&
          sh(std::string(kIp) + " -n " + b_ + " link set lo up") == 0 &&
          // A LAN computer has a route for multicast (usually its default route); without
          // one, sending discovery to 239.255.0.1 fails with "network unreachable".
          sh(std::string(kIp) + " -n " + a_ + " route add 224.0.0.0/4 dev " + va) == 0 &&
          sh(std::string(kIp) + " -n " + b_ + " route add 224.0.0.0/4 dev " + vb) == 0;
  }
  ~Lan() {
    sh(std::string(kIp) + " netns del " + a_);  // takes the veth pair with it
    sh(std::string(kIp) + " netns del " + b_);
  }
  bool ok() const { return ok_; }
  // Arguments that run `binary args...` inside namespace `ns`.
  std::vector<std::string> in(const std::string& ns, const std::string& binary,
                              std::vector<std::string> args) const {
    std::vector<std::string> v = {"netns", "exec", ns, binary};
    v.insert(v.end(), args.begin(), args.end());
    return v;
  }
  // Bytes received on the agents' side of the link.
  long long rx_bytes_b() const {
    const std::string cmd = std::string(kIp) + " netns exec " + b_ + " cat /sys/class/net/" +
                            veth_b_ + "/statistics/rx_bytes";
    FILE* f = popen(cmd.c_str(), "r");
    if (f == nullptr) return -1;
    long long v = -1;
    if (std::fscanf(f, "%lld", &v) != 1) v = -1;
    pclose(f);
    return v;
  }
  // A counting rule (no target) in each computer's OUTPUT chain: every UDP datagram it
  // sends to a multicast group (224.0.0.0/4), on any interface. The kernel's own IGMP
  // reports are not UDP and are not counted.
  bool count_multicast() const {
    for (const std::string& ns : {a_, b_}) {
      if (sh(std::string(kIp) + " netns exec " + ns + " " + kIptables +
             " -w -A OUTPUT -p udp -d 224.0.0.0/4") != 0)
        return false;
    }
    return true;
  }
  // The datagrams those rules counted, both computers together (-1: unreadable).
  long long multicast_datagrams() const {
    long long sum = 0;
    for (const std::string& ns : {a_, b_}) {
      const std::string cmd = std::string(kIp) + " netns exec " + ns + " " + kIptables +
                              " -w -L OUTPUT -v -x -n 2>/dev/null";
      FILE* f = popen(cmd.c_str(), "r");
      if (f == nullptr) return -1;
      char line[512];
      int n = 0;
      long long pkts = -1;
      while (std::fgets(line, sizeof line, f) != nullptr) {
        // Chain name, column names, then the one rule: its packet count first.
        if (++n == 3 && std::sscanf(line, "%lld", &pkts) != 1) pkts = -1;
      }
      pclose(f);
      if (pkts < 0) return -1;
      sum += pkts;
    }
    return sum;
  }
  const std::string& a() const { return a_; }
  const std::string& b() const { return b_; }
  const std::string& addr_a() const { return addr_a_; }
  const std::string& addr_b() const { return addr_b_; }

 private:
  bool ok_{false};
  std::string a_, b_, addr_a_, addr_b_, veth_b_;
};

struct Profiles {
  fs::path a, b;
  std::string name;
};

// The shipped LAN profile with this computer's address put in the whitelist.
Profiles lan_profiles(const Lan& lan, const fs::path& dir) {
  const std::string text = slurp(fs::path(COFLOW_SOURCE_DIR) / "deploy/profiles/lan.xml");
  Profiles p{dir / "lan_a.xml", dir / "lan_b.xml", "coflow_lan"};
  std::ofstream(p.a) << replace_all(text, "10.42.0.1", lan.addr_a());
  std::ofstream(p.b) << replace_all(text, "10.42.0.1", lan.addr_b());
  return p;
}

// The shipped discovery-client profile: the server on computer a, each client's own address.
Profiles discovery_profiles(const Lan& lan, const fs::path& dir) {
  const std::string text =
      slurp(fs::path(COFLOW_SOURCE_DIR) / "deploy/profiles/discovery_client.xml");
  Profiles p{dir / "ds_a.xml", dir / "ds_b.xml", "coflow_discovery_client"};
  const std::string server = replace_all(text, "10.42.0.1", "SERVER");
  std::ofstream(p.a) << replace_all(replace_all(server, "10.42.0.2", lan.addr_a()), "SERVER",
                                    lan.addr_a());
  std::ofstream(p.b) << replace_all(replace_all(server, "10.42.0.2", lan.addr_b()), "SERVER",
                                    lan.addr_a());
  return p;
}

// Simulator + planner on computer a, both agents on b; returns the simulator's summary.
json fly_across(const Lan& lan, const Profiles& prof, const fs::path& out, long long* rx_bytes) {
  coflow::testing::ShmJanitor janitor;
  const std::string scenario = std::string(COFLOW_SOURCE_DIR) + "/tests/system/short_hop.yaml";
  auto args = [&](const fs::path& profile, std::vector<std::string> extra) {
    std::vector<std::string> v = {
        "--scenario",     scenario,
        "--out",          out.string(),
        "--clock",        "lockstep",
        "--domain",       std::to_string(coflow::testing::test_domain_id()),
        "--profile-file", profile.string(),
        "--profile",      prof.name};
    v.insert(v.end(), extra.begin(), extra.end());
    return v;
  };
  using coflow::testing::binary;
  const long long rx0 = lan.rx_bytes_b();
  Child agent1(kIp,
               lan.in(lan.b(), binary("agent/node/coflow_agent"), args(prof.b, {"--id", "1"})));
  Child agent2(kIp,
               lan.in(lan.b(), binary("agent/node/coflow_agent"), args(prof.b, {"--id", "2"})));
  Child planner(kIp, lan.in(lan.a(), binary("planner/node/coflow_planner"), args(prof.a, {})));
  Child sim(kIp, lan.in(lan.a(), binary("sim/node/coflow_sim"), args(prof.a, {})));
  const auto code = sim.wait_exit(120s);
  for (Child* c : {&agent1, &agent2, &planner}) c->wait_exit(10s);
  const long long rx1 = lan.rx_bytes_b();
  EXPECT_GE(rx0, 0) << "cannot read the veth's counters";
  *rx_bytes = rx1 - rx0;
  EXPECT_TRUE(code && *code == 0) << (sim.lines().empty() ? "" : sim.lines().back());
  std::ifstream in(out / "sim_summary.json");
  return json::parse(in, nullptr, false);
}

class TwoComputers : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0 || !fs::exists(kIp))
      GTEST_SKIP() << "needs root and iproute2 to make network namespaces";
    lan_ = std::make_unique<Lan>();
    if (!lan_->ok()) GTEST_SKIP() << "cannot make network namespaces with a veth pair here";
    dir_ = out_dir("netns");
    fs::create_directories(dir_);
  }
  void TearDown() override {
    lan_.reset();
    fs::remove_all(dir_);
  }
  std::unique_ptr<Lan> lan_;
  fs::path dir_;
};

// GIVEN two onboard computers on a LAN WHEN they fly with the shipped LAN profile THEN
// the flight arrives and its traffic crossed the link, and the computers sent multicast
// (its discovery: what shows that the counter of the discovery-server test counts).
TEST_F(TwoComputers, LanProfileFliesAcrossTheLink) {
  ASSERT_TRUE(lan_->count_multicast()) << "iptables failed (deploy/scripts/packages.txt)";
  long long rx = 0;
  const json s = fly_across(*lan_, lan_profiles(*lan_, dir_), dir_ / "lan", &rx);
  ASSERT_TRUE(s.is_object());
  EXPECT_TRUE(s.value("reached", false)) << s.dump();
  EXPECT_GT(rx, 100000) << "the agents' computer received almost nothing over the link";
  RecordProperty("link_rx_bytes", static_cast<int>(rx));
  const long long multicast = lan_->multicast_datagrams();
  EXPECT_GT(multicast, 0) << "multicast discovery was not counted";
  RecordProperty("multicast_datagrams", static_cast<int>(multicast));
}

// GIVEN a discovery server on one computer WHEN both fly with the shipped client profile
// THEN the flight arrives with no multicast at all: neither computer (the server, the
// simulator, the planner, the agents) sent one multicast datagram.
TEST_F(TwoComputers, DiscoveryServerProfileFliesAcrossTheLink) {
  if (!fs::exists("/usr/bin/fastdds")) GTEST_SKIP() << "fastdds (fastdds-tools) is not installed";
  ASSERT_TRUE(lan_->count_multicast()) << "iptables failed (deploy/scripts/packages.txt)";
  // The shipped server profile, bound to computer a's LAN address.
  const fs::path server_xml = dir_ / "ds_server.xml";
  std::ofstream(server_xml) << replace_all(
      slurp(fs::path(COFLOW_SOURCE_DIR) / "deploy/profiles/discovery_server.xml"), "10.42.0.1",
      lan_->addr_a());
  Child server(kIp,
               lan_->in(lan_->a(), "/usr/bin/fastdds", {"discovery", "-x", server_xml.string()}));
  ASSERT_TRUE(server.wait_for_line("Server is running", 10s))
      << (server.lines().empty() ? "" : server.lines().back());
  long long rx = 0;
  const json s = fly_across(*lan_, discovery_profiles(*lan_, dir_), dir_ / "ds", &rx);
  ASSERT_TRUE(s.is_object());
  EXPECT_TRUE(s.value("reached", false)) << s.dump();
  EXPECT_GT(rx, 100000);
  RecordProperty("link_rx_bytes", static_cast<int>(rx));
  server.signal(SIGINT);
  server.wait_exit(5s);
  EXPECT_EQ(lan_->multicast_datagrams(), 0);
}

}  // namespace
