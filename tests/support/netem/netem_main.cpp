// coflow_netem: a lossy, jittery link for the multi-computer tests, in user space.
//
// The kernel here has no netem qdisc; it has the iptables NFQUEUE target, which hands each
// packet of a rule to a user-space program and holds it until that program says what
// becomes of it. This program draws each packet's fate from a seeded LinkImpairment
// (coflow/netem/impairment.hpp): dropped at once, or accepted when its delay is up (packets
// that drew a shorter delay overtake the others). The test harness (net_team.hpp) runs one
// per network namespace ("computer") and points its outgoing UDP at it:
//
//   iptables -A OUTPUT -o <veth> -p udp -j NFQUEUE --queue-num 0 --queue-bypass
//
// Bounded: at most --max-held packets wait at once (the rest are dropped and counted), and
// a packet waits at most delay + jitter. Prints "coflow_netem: ready" once bound; on SIGTERM
// or SIGINT lets every held packet go, prints one line of JSON with its counters, exits 0.
#include <arpa/inet.h>
#include <fcntl.h>
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <linux/netlink.h>
#include <poll.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <queue>
#include <string>
#include <vector>

#include "coflow/netem/impairment.hpp"

namespace {

using coflow::netem::ImpairmentModel;
using coflow::netem::LinkImpairment;

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

struct Held {
  std::int64_t release_ns;
  std::uint32_t id;
  bool operator>(const Held& o) const { return release_ns > o.release_ns; }
};

struct Delayer {
  explicit Delayer(const LinkImpairment& p) : model(p) {}
  ImpairmentModel model;
  nfq_q_handle* queue{nullptr};
  std::priority_queue<Held, std::vector<Held>, std::greater<>> held;
  std::size_t max_held{4096};
  std::uint64_t dropped_full{0}, verdict_errors{0};
  std::size_t peak_held{0};

  void verdict(std::uint32_t id, std::uint32_t v) {
    if (nfq_set_verdict(queue, id, v, 0, nullptr) < 0) ++verdict_errors;
  }
  void release_due(std::int64_t t_ns) {
    while (!held.empty() && held.top().release_ns <= t_ns) {
      verdict(held.top().id, NF_ACCEPT);
      held.pop();
    }
  }
};

int on_packet(nfq_q_handle*, nfgenmsg*, nfq_data* nfa, void* data) {
  auto* d = static_cast<Delayer*>(data);
  const nfqnl_msg_packet_hdr* ph = nfq_get_msg_packet_hdr(nfa);
  if (ph == nullptr) return 0;
  const std::uint32_t id = ntohl(ph->packet_id);
  const std::int64_t t = now_ns();
  const auto release = d->model.admit(t);
  if (!release) {
    d->verdict(id, NF_DROP);
  } else if (*release <= t) {
    d->verdict(id, NF_ACCEPT);
  } else if (d->held.size() >= d->max_held) {
    ++d->dropped_full;
    d->verdict(id, NF_DROP);
  } else {
    d->held.push({*release, id});
    if (d->held.size() > d->peak_held) d->peak_held = d->held.size();
  }
  return 0;
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "coflow_netem: %s\nusage: coflow_netem [--queue N] [--loss P] [--loss-burst B] "
               "[--delay-ms D] [--jitter-ms J] [--in-order] [--seed S] [--max-held M]\n",
               why);
  std::exit(2);
}

double number(const char* option, const char* text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  if (errno != 0 || end == text || *end != '\0')
    usage((std::string(option) + ": not a number").c_str());
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  LinkImpairment p;
  int queue_num = 0;
  std::size_t max_held = 4096;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage((a + " needs a value").c_str());
      return argv[++i];
    };
    if (a == "--queue") {
      queue_num = static_cast<int>(number("--queue", value()));
    } else if (a == "--loss") {
      p.loss = number("--loss", value());
    } else if (a == "--loss-burst") {
      p.loss_burst = number("--loss-burst", value());
    } else if (a == "--delay-ms") {
      p.delay_ms = number("--delay-ms", value());
    } else if (a == "--jitter-ms") {
      p.jitter_ms = number("--jitter-ms", value());
    } else if (a == "--in-order") {
      p.reorder = false;
    } else if (a == "--seed") {
      p.seed = static_cast<std::uint64_t>(number("--seed", value()));
    } else if (a == "--max-held") {
      max_held = static_cast<std::size_t>(number("--max-held", value()));
    } else {
      usage(("unknown option " + a).c_str());
    }
  }
  if (const char* bad = coflow::netem::validate(p))
    usage((std::string(bad) + " is out of range").c_str());
  if (queue_num < 0 || queue_num > 65535 || max_held == 0)
    usage("--queue or --max-held out of range");

  sigset_t stop_set;
  sigemptyset(&stop_set);
  sigaddset(&stop_set, SIGTERM);
  sigaddset(&stop_set, SIGINT);
  sigprocmask(SIG_BLOCK, &stop_set, nullptr);
  const int stop_fd = signalfd(-1, &stop_set, SFD_CLOEXEC);

  Delayer d(p);
  d.max_held = max_held;
  nfq_handle* h = nfq_open();
  if (h == nullptr) {
    std::fprintf(stderr, "coflow_netem: nfq_open: %s (needs CAP_NET_ADMIN)\n",
                 std::strerror(errno));
    return 1;
  }
  nfq_unbind_pf(h, AF_INET);  // an older kernel's binding, if any; failing is fine
  if (nfq_bind_pf(h, AF_INET) < 0) {
    std::fprintf(stderr, "coflow_netem: nfq_bind_pf: %s\n", std::strerror(errno));
    return 1;
  }
  d.queue = nfq_create_queue(h, static_cast<std::uint16_t>(queue_num), &on_packet, &d);
  if (d.queue == nullptr) {
    std::fprintf(stderr, "coflow_netem: queue %d: %s (already taken?)\n", queue_num,
                 std::strerror(errno));
    return 1;
  }
  // Only the packet id is needed: no payload is copied to us.
  if (nfq_set_mode(d.queue, NFQNL_COPY_META, 0) < 0 ||
      nfq_set_queue_maxlen(d.queue, static_cast<std::uint32_t>(2 * max_held)) < 0) {
    std::fprintf(stderr, "coflow_netem: cannot configure queue %d\n", queue_num);
    return 1;
  }
  const int fd = nfq_fd(h);
  nfnl_rcvbufsiz(nfq_nfnlh(h), 8u << 20);
  const int on = 1;
  setsockopt(fd, SOL_NETLINK, NETLINK_NO_ENOBUFS, &on, sizeof on);
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
  std::printf("coflow_netem: ready on queue %d: %s\n", queue_num,
              coflow::netem::describe(p).c_str());
  std::fflush(stdout);

  std::vector<char> buf(1 << 16);
  for (;;) {
    int timeout_ms = -1;
    if (!d.held.empty()) {
      const std::int64_t wait_ns = d.held.top().release_ns - now_ns();
      timeout_ms = wait_ns <= 0 ? 0 : static_cast<int>((wait_ns + 999'999) / 1'000'000);
    }
    pollfd fds[2] = {{fd, POLLIN, 0}, {stop_fd, POLLIN, 0}};
    // poll() has millisecond resolution: release a little early rather than late.
    if (poll(fds, 2, timeout_ms) < 0 && errno != EINTR) break;
    if ((fds[1].revents & POLLIN) != 0) break;
    if ((fds[0].revents & POLLIN) != 0) {
      for (;;) {
        const ssize_t n = recv(fd, buf.data(), buf.size(), 0);
        if (n <= 0) break;
        nfq_handle_packet(h, buf.data(), static_cast<int>(n));
      }
    }
    d.release_due(now_ns() + 500'000);
  }
  d.release_due(INT64_MAX);
  const auto& s = d.model.stats();
  std::printf(
      "{\"packets\": %llu, \"dropped\": %llu, \"dropped_queue_full\": %llu, \"delayed\": %llu, "
      "\"reordered\": %llu, \"max_delay_ms\": %.3f, \"peak_held\": %zu, \"verdict_errors\": "
      "%llu}\n",
      static_cast<unsigned long long>(s.packets), static_cast<unsigned long long>(s.dropped),
      static_cast<unsigned long long>(d.dropped_full), static_cast<unsigned long long>(s.delayed),
      static_cast<unsigned long long>(s.reordered), 1e-6 * static_cast<double>(s.max_delay_ns),
      d.peak_held, static_cast<unsigned long long>(d.verdict_errors));
  std::fflush(stdout);
  nfq_destroy_queue(d.queue);
  nfq_close(h);
  return 0;
}
