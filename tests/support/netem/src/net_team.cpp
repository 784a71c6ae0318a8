#include "coflow/netem/net_team.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace coflow::netem {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

constexpr const char* kIp = "/usr/sbin/ip";
constexpr const char* kSshd = "/usr/sbin/sshd";
constexpr const char* kKeygen = "/usr/bin/ssh-keygen";
constexpr const char* kIptables = "/usr/sbin/iptables";
constexpr const char* kTc = "/usr/sbin/tc";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

int sh(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

std::string sh_output(const std::string& command) {
  std::string out;
  if (FILE* p = popen(command.c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    pclose(p);
  }
  return out;
}

NetTeam::NetTeam(const fs::path& dir, std::vector<ComputerSpec> computers, bool with_ssh)
    : dir_(dir), specs_(std::move(computers)) {
  pid_ = std::to_string(getpid());
  net_ = std::to_string(200 + getpid() % 50);
  hub_ = "cflh" + pid_;
  const std::string ip = kIp;
  bool ok = sh(ip + " netns add " + hub_) == 0 &&
            sh(ip + " -n " + hub_ + " link add br0 type bridge") == 0 &&
            sh(ip + " -n " + hub_ + " addr add " + hub_address() + "/24 dev br0") == 0 &&
            sh(ip + " -n " + hub_ + " link set br0 up") == 0 &&
            sh(ip + " -n " + hub_ + " link set lo up") == 0;
  for (int i = 1; ok && i <= size(); ++i) {
    const std::string ns = "cfl" + std::to_string(i) + "_" + pid_,
                      h = "h" + std::to_string(i) + "_" + pid_;
    names_.push_back(ns);
    ok = sh(ip + " netns add " + ns) == 0 &&
         sh(ip + " link add " + veth(i) + " netns " + ns + " type veth peer name " + h + " netns " +
            hub_) == 0 &&
         sh(ip + " -n " + hub_ + " link set " + h + " master br0") == 0 &&
         sh(ip + " -n " + hub_ + " link set " + h + " up") == 0 &&
         sh(ip + " -n " + ns + " addr add " + address(i) + "/24 dev " + veth(i)) == 0 &&
         (!spec(i).flight_controller_side ||
          sh(ip + " -n " + ns + " addr add " + flight_controller_address(i) + "/24 dev " +
             veth(i)) == 0) &&
         sh(ip + " -n " + ns + " link set " + veth(i) + " up") == 0 &&
         sh(ip + " -n " + ns + " link set lo up") == 0;
  }
  if (!ok) why_ = "cannot make the namespaces (root and iproute2 needed)";
  for (int i = 1; ok && i <= size(); ++i) {
    ok = count_rules(i);
    if (!ok) why_ = "iptables failed in " + ns(i) + " (deploy/scripts/packages.txt: iptables)";
  }
  ok_ = ok && (!with_ssh || (make_keys() && start_sshds()));
}

NetTeam::~NetTeam() {
  netem_.clear();  // SIGKILL + reap
  sshd_.clear();
  for (const std::string& ns : names_) sh(std::string(kIp) + " netns del " + ns);
  sh(std::string(kIp) + " netns del " + hub_);
}

std::string NetTeam::veth(int i) const { return "v" + std::to_string(i) + "_" + pid_; }

std::string NetTeam::address(int i) const { return "10.77." + net_ + "." + std::to_string(i); }

std::string NetTeam::flight_controller_address(int i) const {
  return spec(i).flight_controller_side ? "10.77." + net_ + "." + std::to_string(100 + i) : "";
}

std::vector<std::string> NetTeam::launcher(std::vector<std::string> args) const {
  const std::string coflow =
      launcher_bin_.empty() ? coflow::testing::binary("tools/coflow") : launcher_bin_.string();
  std::vector<std::string> v = {"netns", "exec", hub_, coflow, "launch"};
  v.insert(v.end(), args.begin(), args.end());
  return v;
}

std::vector<std::string> NetTeam::in(int i, const std::string& binary,
                                     std::vector<std::string> args) const {
  std::vector<std::string> v = {"netns", "exec", ns(i), binary};
  v.insert(v.end(), args.begin(), args.end());
  return v;
}

fs::path NetTeam::install(const std::string& tag, bool with_agent,
                          const fs::path& build_dir) const {
  const fs::path bin = dir_ / ("install_" + tag) / "bin";
  fs::create_directories(bin);
  const std::vector<std::pair<std::string, std::string>> exes = {
      {"coflow", "tools/coflow"},
      {"coflow_sim", "sim/node/coflow_sim"},
      {"coflow_planner", "planner/node/coflow_planner"},
      {"coflow_agent", "agent/node/coflow_agent"}};
  for (const auto& [name, rel] : exes) {
    if (name == "coflow_agent" && !with_agent) continue;
    std::error_code ec;
    fs::create_symlink(build_dir.empty() ? fs::path(coflow::testing::binary(rel)) : build_dir / rel,
                       bin / name, ec);
  }
  return bin.parent_path();
}

fs::path NetTeam::team_file(const std::string& tag, const std::vector<fs::path>& installs,
                            const std::vector<std::string>& extra,
                            const fs::path& profile_file) const {
  const fs::path f = dir_ / ("team_" + tag + ".yaml");
  std::ofstream o(f);
  o << "name: test-" << tag << "\n"
    << "domain: " << coflow::testing::test_domain_id() << "\n"
    << "ssh_config: " << (dir_ / "ssh_config").string()
    << "\n"
    // Generous: on a loaded test machine sshd may take seconds to send its banner.
    << "connect_timeout_s: 30\nprobe_timeout_s: 30\n";
  for (const std::string& line : extra) o << line << "\n";
  o << "computers:\n";
  for (int i = 1; i <= size(); ++i) {
    const ComputerSpec& c = spec(i);
    o << "  - name: " << c.name << "\n";
    if (!c.ssh_alias.empty()) {
      o << "    ssh: {alias: " << c.ssh_alias << "}\n";
    } else {
      const auto host = ssh_host_.find(i);
      o << "    ssh: {host: " << (host != ssh_host_.end() ? host->second : address(i))
        << ", user: root, port: 22, key: " << (dir_ / "user_key").string() << "}\n";
    }
    o << "    install: " << installs.at(static_cast<std::size_t>(i - 1)).string() << "\n"
      << "    work: " << (dir_ / ("work_" + c.name)).string() << "\n"
      << "    address: " << address(i) << "\n";
    if (c.flight_controller_side)
      o << "    flight_controller_address: " << flight_controller_address(i) << "\n";
    if (c.restart_on_failure) o << "    restart: on-failure\n";
    o << "    profile: {file: "
      << (profile_file.empty() ? fs::path(COFLOW_SOURCE_DIR) / "deploy/profiles/team.xml"
                               : profile_file)
             .string()
      << ", name: coflow_team}\n"
      << "    processes: [" << join(c.processes) << "]\n";
  }
  return f;
}

// Counters of computer i's uplink, first in its INPUT and OUTPUT chains: all UDP, then that
// to or from each flight-controller address.
bool NetTeam::count_rules(int i) {
  const std::string ipt = std::string(kIp) + " netns exec " + ns(i) + " " + kIptables + " -w ";
  bool ok = sh(ipt + "-N COFLOW_IN") == 0 && sh(ipt + "-N COFLOW_OUT") == 0 &&
            sh(ipt + "-N COFLOW_IMPAIR") == 0 && sh(ipt + "-N COFLOW_CUT") == 0 &&
            sh(ipt + "-A INPUT -i " + veth(i) + " -p udp -j COFLOW_IN") == 0 &&
            sh(ipt + "-A OUTPUT -o " + veth(i) + " -p udp -j COFLOW_OUT") == 0 &&
            sh(ipt + "-A OUTPUT -o " + veth(i) + " -p udp -j COFLOW_IMPAIR") == 0 &&
            sh(ipt + "-A COFLOW_IN") == 0 && sh(ipt + "-A COFLOW_OUT") == 0;
  for (int k = 1; ok && k <= size(); ++k) {
    const std::string fc = flight_controller_address(k);
    if (fc.empty()) continue;
    ok = sh(ipt + "-A COFLOW_IN -s " + fc) == 0 && sh(ipt + "-A COFLOW_IN -d " + fc) == 0 &&
         sh(ipt + "-A COFLOW_OUT -s " + fc) == 0 && sh(ipt + "-A COFLOW_OUT -d " + fc) == 0;
  }
  return ok;
}

LinkBytes NetTeam::bytes(int i) const {
  // Each rule's bytes, in order: rule 1 counts all, the rest the flight-controller side.
  auto column = [&](const std::string& chain) {
    std::vector<long long> v;
    std::istringstream in(sh_output(std::string(kIp) + " netns exec " + ns(i) + " " + kIptables +
                                    " -w -L " + chain + " -v -x -n 2>/dev/null"));
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      if (++n <= 2) continue;  // chain name, column names
      std::istringstream f(line);
      long long pkts = 0, b = 0;
      if (f >> pkts >> b) v.push_back(b);
    }
    return v;
  };
  LinkBytes r;
  const auto in = column("COFLOW_IN"), out = column("COFLOW_OUT");
  if (!in.empty()) r.rx = in[0];
  if (!out.empty()) r.tx = out[0];
  for (std::size_t k = 1; k < in.size(); ++k) r.rx_flight_controller += in[k];
  for (std::size_t k = 1; k < out.size(); ++k) r.tx_flight_controller += out[k];
  return r;
}

bool NetTeam::impair(int i, const LinkImpairment& p, bool flight_controller_too,
                     const std::vector<std::string>& exempt) {
  clear_impairment(i);
  const std::vector<std::string> args = {"--queue",      "0",
                                         "--loss",       std::to_string(p.loss),
                                         "--loss-burst", std::to_string(p.loss_burst),
                                         "--delay-ms",   std::to_string(p.delay_ms),
                                         "--jitter-ms",  std::to_string(p.jitter_ms),
                                         "--seed",       std::to_string(p.seed)};
  std::vector<std::string> a = args;
  if (!p.reorder) a.emplace_back("--in-order");
  auto child = std::make_unique<coflow::testing::Child>(
      kIp, in(i, coflow::testing::binary("tests/support/netem/coflow_netem"), a));
  if (!child->wait_for_line("coflow_netem: ready", 10s)) {
    why_ = "coflow_netem did not start in " + ns(i) +
           (child->lines().empty() ? std::string() : ": " + child->lines().back());
    return false;
  }
  netem_[i] = std::move(child);
  const std::string ipt = std::string(kIp) + " netns exec " + ns(i) + " " + kIptables + " -w ";
  bool ok = true;
  std::vector<std::string> spared = exempt;
  for (int k = 1; k <= size() && !flight_controller_too; ++k) {
    if (!flight_controller_address(k).empty()) spared.push_back(flight_controller_address(k));
  }
  for (const std::string& addr : spared) {
    ok = ok && sh(ipt + "-A COFLOW_IMPAIR -s " + addr + " -j RETURN") == 0 &&
         sh(ipt + "-A COFLOW_IMPAIR -d " + addr + " -j RETURN") == 0;
  }
  return ok && sh(ipt + "-A COFLOW_IMPAIR -j NFQUEUE --queue-num 0 --queue-bypass") == 0;
}

std::string NetTeam::clear_impairment(int i) {
  sh(std::string(kIp) + " netns exec " + ns(i) + " " + kIptables + " -w -F COFLOW_IMPAIR");
  const auto it = netem_.find(i);
  if (it == netem_.end()) return {};
  it->second->signal(SIGTERM);
  it->second->wait_exit(5s);
  it->second->drain();
  const std::string last = it->second->lines().empty() ? "" : it->second->lines().back();
  netem_.erase(it);
  return last;
}

bool NetTeam::cut(int i, bool flight_controller_too) {
  const std::string ipt = std::string(kIp) + " netns exec " + ns(i) + " " + kIptables + " -w ";
  bool ok = sh(ipt + "-F COFLOW_CUT") == 0;
  for (int k = 1; ok && k <= size() && !flight_controller_too; ++k) {
    const std::string fc = flight_controller_address(k);
    if (fc.empty()) continue;
    ok = sh(ipt + "-A COFLOW_CUT -s " + fc + " -j RETURN") == 0 &&
         sh(ipt + "-A COFLOW_CUT -d " + fc + " -j RETURN") == 0;
  }
  return ok && sh(ipt + "-A COFLOW_CUT -j DROP") == 0 &&
         sh(ipt + "-I INPUT 1 -i " + veth(i) + " -p udp -j COFLOW_CUT") == 0 &&
         sh(ipt + "-I OUTPUT 1 -o " + veth(i) + " -p udp -j COFLOW_CUT") == 0;
}

bool NetTeam::restore(int i) {
  const std::string ipt = std::string(kIp) + " netns exec " + ns(i) + " " + kIptables + " -w ";
  return sh(ipt + "-D INPUT -i " + veth(i) + " -p udp -j COFLOW_CUT") == 0 &&
         sh(ipt + "-D OUTPUT -o " + veth(i) + " -p udp -j COFLOW_CUT") == 0 &&
         sh(ipt + "-F COFLOW_CUT") == 0;
}

bool NetTeam::limit_rate(int i, double kbit_s) {
  const std::string tc = std::string(kIp) + " netns exec " + ns(i) + " " + kTc + " qdisc ";
  if (kbit_s <= 0.0) return sh(tc + "del dev " + veth(i) + " root") == 0;
  // A burst of 32 kB and up to 50 ms queued: past that, packets are dropped, as a saturated
  // radio link does.
  return sh(tc + "replace dev " + veth(i) + " root tbf rate " +
            std::to_string(static_cast<long long>(kbit_s)) + "kbit burst 32kb latency 50ms") == 0;
}

bool NetTeam::make_keys() {
  const fs::path d = dir_;
  bool ok = sh(std::string(kKeygen) + " -q -t ed25519 -N '' -f " + (d / "user_key").string()) == 0;
  std::error_code ec;
  fs::copy_file(d / "user_key.pub", d / "authorized_keys", fs::copy_options::overwrite_existing,
                ec);
  std::ofstream known(d / "known_hosts");
  for (int i = 1; ok && i <= size(); ++i) {
    const fs::path key = d / ("host_key_" + std::to_string(i));
    ok = sh(std::string(kKeygen) + " -q -t ed25519 -N '' -f " + key.string()) == 0;
    std::string pub = slurp(key.string() + ".pub");
    pub = pub.substr(0, pub.rfind(' '));  // drop the comment
    known << address(i) << " " << pub << "\n";
    std::ofstream cfg(d / ("sshd_config_" + std::to_string(i)));
    cfg << "ListenAddress " << address(i) << "\nPort 22\nHostKey " << key.string() << "\nPidFile "
        << (d / ("sshd_" + std::to_string(i) + ".pid")).string() << "\nAuthorizedKeysFile "
        << (d / "authorized_keys").string()
        << "\nPermitRootLogin prohibit-password\nPasswordAuthentication "
           "no\nKbdInteractiveAuthentication no\n"
        << "UsePAM no\nStrictModes no\nSubsystem sftp /usr/lib/openssh/sftp-server\n"
        << "ClientAliveInterval 2\nClientAliveCountMax 3\nLogLevel INFO\n";
    for (const auto& [k, v] : spec(i).env) cfg << "SetEnv " << k << "=" << v << "\n";
  }
  std::ofstream ssh(d / "ssh_config");
  for (int i = 1; i <= size(); ++i) {
    if (spec(i).ssh_alias.empty()) continue;
    ssh << "Host " << spec(i).ssh_alias << "\n  HostName " << address(i)
        << "\n  User root\n  IdentityFile " << (d / "user_key").string()
        << "\n  IdentitiesOnly yes\n";
  }
  ssh << "Host *\n  UserKnownHostsFile " << (d / "known_hosts").string()
      << "\n  GlobalKnownHostsFile /dev/null\n  StrictHostKeyChecking yes\n  LogLevel ERROR\n";
  if (!ok) why_ = "ssh-keygen failed";
  return ok;
}

bool NetTeam::start_sshds() {
  if (!fs::exists(kSshd)) {
    why_ = "needs openssh-server (deploy/scripts/packages.txt)";
    return false;
  }
  std::error_code ec;
  fs::create_directories("/run/sshd", ec);  // sshd's privilege-separation folder
  for (int i = 1; i <= size(); ++i) {
    sshd_.push_back(std::make_unique<coflow::testing::Child>(
        kIp, std::vector<std::string>{"netns", "exec", ns(i), kSshd, "-D", "-e", "-f",
                                      (dir_ / ("sshd_config_" + std::to_string(i))).string()}));
  }
  for (auto& s : sshd_) {
    if (!s->wait_for_line("Server listening on", 10s)) {
      why_ = "sshd did not start: " +
             (s->lines().empty() ? std::string("(no output)") : s->lines().back());
      return false;
    }
  }
  return true;
}

}  // namespace coflow::netem
