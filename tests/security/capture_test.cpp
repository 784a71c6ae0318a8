// What an eavesdropper on the network sees: a raw AF_PACKET capture of the loopback
// interface (of this test's own network namespace) while a setpoint publisher in another
// process sends a known, distinctive value. Secure: its 8 bytes appear nowhere in the
// capture; plain: they do (so the search can fail).
#include <arpa/inet.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <thread>

#include "security_support.hpp"

namespace {

using namespace std::chrono_literals;
using namespace coflow::testing;
namespace cdds = coflow::dds;

// Every frame on `lo`, captured from before the first participant exists until stop().
class LoopbackCapture {
 public:
  LoopbackCapture() {
    fd_ = socket(AF_PACKET, SOCK_RAW | SOCK_CLOEXEC, htons(ETH_P_ALL));
    if (fd_ < 0) return;
    sockaddr_ll addr{};
    addr.sll_family = AF_PACKET;
    addr.sll_protocol = htons(ETH_P_ALL);
    addr.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    const int buf = 64 << 20;  // a burst must not overflow the queue: drops are checked
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &buf, sizeof(buf));
    if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
      close(fd_);
      fd_ = -1;
      return;
    }
    thread_ = std::thread([this] {
      while (!stop_.load()) {
        pollfd p{fd_, POLLIN, 0};
        if (poll(&p, 1, 50) > 0) drain();
      }
    });
  }
  ~LoopbackCapture() {
    stop();
    if (fd_ >= 0) close(fd_);
  }
  bool ok() const { return fd_ >= 0; }
  // Stops capturing; every frame sent before the call is in frames() afterwards.
  void stop() {
    if (stop_.exchange(true)) return;
    if (thread_.joinable()) thread_.join();
    drain();
    tpacket_stats st{};
    socklen_t len = sizeof(st);
    if (getsockopt(fd_, SOL_PACKET, PACKET_STATISTICS, &st, &len) == 0) drops_ += st.tp_drops;
  }
  bool contains(const std::string& needle) const {
    for (const auto& f : frames_) {
      if (f.find(needle) != std::string::npos) return true;
    }
    return false;
  }
  std::size_t frames() const { return frames_.size(); }
  unsigned drops() const { return drops_; }

 private:
  void drain() {
    std::lock_guard<std::mutex> lock(mutex_);
    char buf[70000];
    for (;;) {
      const ssize_t n = recv(fd_, buf, sizeof(buf), MSG_DONTWAIT);
      if (n <= 0) break;
      frames_.emplace_back(buf, static_cast<std::size_t>(n));
    }
  }
  int fd_{-1};
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::vector<std::string> frames_;
  unsigned drops_{0};
};

// The interfaces this test could see: only lo, or it is not in a namespace of its own.
std::string foreign_interface() {
  std::string found;
  if (struct if_nameindex* ifs = if_nameindex()) {
    for (auto* i = ifs; i->if_index != 0; ++i) {
      if (std::strcmp(i->if_name, "lo") != 0) found = i->if_name;
    }
    if_freenameindex(ifs);
  }
  return found;
}

class Capture : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!running_as_root()) GTEST_SKIP() << "a raw packet socket needs root (CAP_NET_RAW)";
    const std::string other = foreign_interface();
    if (!other.empty()) {
      GTEST_SKIP() << "interface " << other
                   << " is visible: run inside a network namespace of its own (unshare -n)";
    }
    security_init(dir_);
  }

  struct Seen {
    bool value_in_capture{false};
    std::size_t frames{0};
    unsigned drops{0};
    int samples_taken{0};
    bool subject_in_capture{false};  // the publisher's certificate subject
  };

  // A publisher in another process sends x; a reader here takes it; lo is captured.
  Seen publish_and_capture(bool secure, double x) {
    Seen seen;
    LoopbackCapture cap;
    EXPECT_TRUE(cap.ok()) << "cannot open a packet socket on lo: " << std::strerror(errno);
    cdds::Participant reader_p(secure ? participant_options(dir_, "agent_1")
                                      : participant_options());
    cdds::Waiter w;
    cdds::Reader<decltype(cdds::kSetpointTopic)> reader(reader_p, cdds::kSetpointTopic, &w);
    char exact[64];
    std::snprintf(exact, sizeof(exact), "%.17g", x);  // round-trips the double exactly
    std::vector<std::string> args = {"--domain", std::to_string(test_domain_id()),
                                     "--prefix", unique_topic_prefix(),
                                     "--x",      exact};
    if (secure) args.insert(args.end(), {"--security", dir_, "--identity", "planner"});
    Child peer(binary("tests/security/security_peer"), args);
    const auto ready = peer.wait_for_line("ready", 30s);
    EXPECT_TRUE(ready.has_value()) << joined(peer.lines());
    EXPECT_NE(ready.value_or("").find(secure ? "secure=1" : "secure=0"), std::string::npos);
    coflow::msg::CentroidSetpoint s;
    wait_until(w, 30s, [&] {
      while (reader.take(s)) seen.samples_taken += s.position_m().x() == x ? 1 : 0;
      return seen.samples_taken >= 5;
    });
    peer.signal(SIGTERM);
    EXPECT_EQ(peer.wait_exit(10s).value_or(-1), 0);
    cap.stop();
    std::string bytes(sizeof(double), '\0');
    std::memcpy(bytes.data(), &x, sizeof(double));  // as CDR little endian carries it (x86)
    seen.value_in_capture = cap.contains(bytes);
    seen.subject_in_capture = cap.contains("CN=planner,OU=team,O=coflow");
    seen.frames = cap.frames();
    seen.drops = cap.drops();
    return seen;
  }

  TempDir tmp_;
  std::string dir_ = tmp_ / "keys";
  ShmJanitor janitor_;
};

// A value whose 8 bytes occur by chance in random ciphertext with odds ~2^-64 per offset.
constexpr double kDistinctive = 1234.56789012345678;

TEST_F(Capture, SecureSetpointLeavesNoPlaintextOnTheWire) {
  const Seen s = publish_and_capture(true, kDistinctive);
  ASSERT_GE(s.samples_taken, 5) << "the secure reader must have received the value over lo";
  EXPECT_EQ(s.drops, 0u) << "the capture missed frames: it proves nothing";
  EXPECT_GT(s.frames, 20u);
  EXPECT_FALSE(s.value_in_capture) << "the setpoint's bytes crossed lo in plaintext";
  // What DDS Security 1.1 leaves readable, as docs/security.md says: participant
  // announcements carry the identity token, with the certificate's subject in clear.
  EXPECT_TRUE(s.subject_in_capture)
      << "docs/security.md says identity names are visible: update it";
}

TEST_F(Capture, PlainSetpointIsReadableOnTheWire) {
  const Seen s = publish_and_capture(false, kDistinctive);
  ASSERT_GE(s.samples_taken, 5);
  EXPECT_EQ(s.drops, 0u);
  EXPECT_TRUE(s.value_in_capture) << "the search would not find plaintext even where there is some";
}

}  // namespace
