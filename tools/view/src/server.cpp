// `coflow view`'s process side: one thread, poll() over the listening socket, the pages'
// connections and a stop event; the DDS samples taken just before each frame is built.
#include "coflow/view/server.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "coflow/config/scenario_loader.hpp"
#include "coflow/runtime/process.hpp"
#include "coflow/view/foxglove.hpp"
#include "coflow/view/http.hpp"
#include "coflow/view/outbox.hpp"
#include "coflow/view/websocket.hpp"
#include "feed.hpp"

namespace coflow::view {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kMaxClients = 32;
constexpr std::size_t kMaxFrameFromPage = 4096;             // a command is ~20 bytes
constexpr auto kRequestTimeout = std::chrono::seconds(10);  // a request that never ends
// After our answer, how long the peer's unread bytes are drained before the socket closes:
// a close with bytes unread sends a reset, which can destroy the answer before it is read.
constexpr auto kLinger = std::chrono::seconds(2);

struct Counters {
  std::uint64_t connections{0}, refused{0}, bad_requests{0}, bad_frames{0}, bad_commands{0};
  std::uint64_t frames_sent{0}, frames_skipped{0}, missions_sent{0};
};

struct Client {
  int fd{-1};
  std::string in;
  Outbox out;  // latest-value frames, queued answers
  bool websocket{false};
  bool foxglove{false};                 // foxglove.websocket.v1: read only
  std::vector<std::uint32_t> fox_subs;  // its subscriptions to /coflow/view
  bool closing{false};                  // close once `out` is written
  bool half_closed{false};  // our side shut: what the peer still sends is read and dropped
  Clock::time_point since;
};

std::int64_t realtime_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// A listening TCP socket on bind:port (numeric address only), or -1 with `why`.
int listen_on(const std::string& bind, int port, std::string& why) {
  addrinfo hints{};
  hints.ai_flags = AI_NUMERICHOST | AI_NUMERICSERV | AI_PASSIVE;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (const int rc = getaddrinfo(bind.c_str(), std::to_string(port).c_str(), &hints, &found);
      rc != 0) {
    why = "--bind " + bind + ": not a numeric address (" + gai_strerror(rc) + ")";
    return -1;
  }
  const int fd = socket(found->ai_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  const int one = 1;
  const bool ok = fd >= 0 && setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) == 0 &&
                  ::bind(fd, found->ai_addr, found->ai_addrlen) == 0 && listen(fd, 16) == 0;
  const int err = errno;
  freeaddrinfo(found);
  if (!ok) {
    if (fd >= 0) close(fd);
    why = bind + ":" + std::to_string(port) + ": " + std::strerror(err);
    return -1;
  }
  return fd;
}

int bound_port(int fd) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) return -1;
  if (a.ss_family == AF_INET6) return ntohs(reinterpret_cast<sockaddr_in6*>(&a)->sin6_port);
  return ntohs(reinterpret_cast<sockaddr_in*>(&a)->sin_port);
}

ViewSettings settings_of(const std::string& scenario_file) {
  ViewSettings s;
  if (scenario_file.empty()) return s;
  const scenario::Scenario sc = config::load_scenario_file(scenario_file);
  s.scenario_name = sc.name;
  s.agents = sc.team.agents;
  s.start_m = std::array<double, 2>{sc.start_m.x(), sc.start_m.y()};
  s.goal_m = std::array<double, 2>{sc.goal_m.x(), sc.goal_m.y()};
  s.omega_max_rad_s = sc.manipulator.omega_max_rad_s;
  return s;
}

class Server {
 public:
  Server(const ViewArgs& args, int listen_fd, int stop_fd, ViewState& state)
      : args_(args), listen_fd_(listen_fd), stop_fd_(stop_fd), state_(state) {}

  // 0 when stopped, 1 when the run was not found in time.
  int run(const runtime::SignalStop& stop) {
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(1.0 / args_.rate_hz));
    const auto start = Clock::now();
    auto next_frame = start;
    while (!stop.stop_requested()) {
      const auto now = Clock::now();
      if (args_.duration_s > 0.0 && now - start > std::chrono::duration<double>(args_.duration_s))
        return 0;
      if (now >= next_frame) {
        if (!feed_ && !connect(now - start)) return 1;
        push_frame();
        next_frame += period;
        if (next_frame < now) next_frame = now + period;  // late (suspended): no burst
      }
      poll_once(std::chrono::duration_cast<std::chrono::milliseconds>(next_frame - now).count() +
                1);
    }
    return 0;
  }

 private:
  // Joins the run once it is found; false when it was not within --wait.
  bool connect(Clock::duration waited) {
    dds::ParticipantOptions o = args_.participant;
    std::string described = args_.described;
    const std::string why = args_.find_run ? args_.find_run(o, described) : std::string();
    if (!why.empty()) {
      if (waited < std::chrono::duration<double>(args_.wait_s)) return true;  // not yet
      std::cerr << "coflow view: " << why << "\n";
      return false;
    }
    participant_ = std::make_unique<dds::Participant>(o);
    feed_ = std::make_unique<Feed>(*participant_);
    const std::string as = participant_->secure()
                               ? ", DDS Security as " + participant_->security_identity()
                               : std::string();
    std::printf("coflow view: watching %s%s\n", described.c_str(), as.c_str());
    std::fflush(stdout);
    return true;
  }

  void poll_once(long long timeout_ms) {
    std::vector<pollfd> fds;
    fds.push_back({listen_fd_, POLLIN, 0});
    fds.push_back({stop_fd_, POLLIN, 0});
    for (const Client& c : clients_)
      fds.push_back({c.fd, static_cast<short>(POLLIN | (c.out.empty() ? 0 : POLLOUT)), 0});
    if (poll(fds.data(), fds.size(), static_cast<int>(timeout_ms)) <= 0) {
      reap();
      return;
    }
    if ((fds[0].revents & POLLIN) != 0) accept_clients();
    for (std::size_t i = 2; i < fds.size(); ++i) {
      Client& c = clients_[i - 2];
      if ((fds[i].revents & (POLLIN | POLLHUP | POLLERR)) != 0) read_from(c);
      if (!c.out.empty()) write_to(c);
    }
    reap();
  }

  void accept_clients() {
    while (true) {
      const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) return;
      if (clients_.size() >= kMaxClients) {
        ++counters_.refused;
        close(fd);
        continue;
      }
      ++counters_.connections;
      Client c;
      c.fd = fd;
      c.since = Clock::now();
      clients_.push_back(std::move(c));
    }
  }

  void read_from(Client& c) {
    char buf[16384];
    const ssize_t n = recv(c.fd, buf, sizeof buf, 0);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
      drop(c);
      return;
    }
    if (n < 0 || c.closing) return;  // what arrives after our answer is not read
    c.in.append(buf, static_cast<std::size_t>(n));
    if (c.websocket) {
      take_frames(c);
    } else {
      take_request(c);
    }
  }

  void answer(Client& c, int status, const char* reason, const std::string& body) {
    c.out.append(http_response(status, reason, "text/plain; charset=utf-8", body + "\n"));
    c.closing = true;
  }

  void take_request(Client& c) {
    const HttpParse p = parse_request(c.in);
    if (p.status == ParseStatus::kIncomplete) return;
    if (p.status == ParseStatus::kBad) {
      ++counters_.bad_requests;
      answer(c, 400, "Bad Request", "coflow view: " + p.error);
      return;
    }
    const HttpRequest& r = p.request;
    c.in.erase(0, p.consumed);
    const bool fox = foxglove::requested(r) && (r.target == "/" || r.target == "/ws");
    if (!host_allowed(*r.header("host"), args_.allow_hosts) ||
        !(origin_allowed(r) || (fox && origin_listed(r)))) {
      ++counters_.bad_requests;
      answer(c, 403, "Forbidden", "coflow view: Host or Origin not this server (--allow-host)");
      return;
    }
    if (r.method != "GET") {
      ++counters_.bad_requests;
      answer(c, 405, "Method Not Allowed", "coflow view: GET only");
      return;
    }
    if (fox) {
      if (const std::string why = upgrade_problem(r); !why.empty()) {
        ++counters_.bad_requests;
        answer(c, 400, "Bad Request", "coflow view: " + why);
        return;
      }
      c.out.append(upgrade_response(r, foxglove::kSubprotocol));
      c.out.append(encode_frame(Opcode::kText, foxglove::server_info()));
      c.out.append(encode_frame(Opcode::kText, foxglove::advertise()));
      c.websocket = true;
      c.foxglove = true;
      if (!c.in.empty()) take_frames(c);
    } else if (r.target == "/" || r.target == "/index.html") {
      c.out.append(http_response(200, "OK", "text/html; charset=utf-8", kPageHtml));
      c.closing = true;
    } else if (r.target == "/state.json") {
      c.out.append(http_response(200, "OK", "application/json", frame_text(realtime_ns())));
      c.closing = true;
    } else if (r.target == "/ws") {
      if (const std::string why = upgrade_problem(r); !why.empty()) {
        ++counters_.bad_requests;
        answer(c, 400, "Bad Request", "coflow view: " + why);
        return;
      }
      c.out.append(upgrade_response(r));
      c.websocket = true;
      if (!c.in.empty()) take_frames(c);
    } else {
      answer(c, 404, "Not Found", "coflow view: no such page");
    }
  }

  void take_frames(Client& c) {
    while (!c.closing) {
      const FrameParse f = decode_client_frame(c.in, kMaxFrameFromPage);
      if (f.status == ParseStatus::kIncomplete) return;
      if (f.status == ParseStatus::kBad) {
        ++counters_.bad_frames;
        c.out.append(encode_frame(Opcode::kClose, std::string("\x03\xea", 2) + f.error));  // 1002
        c.closing = true;
        return;
      }
      c.in.erase(0, f.consumed);
      switch (f.frame.opcode) {
        case Opcode::kText:
          if (c.foxglove) {
            fox_op(c, f.frame.payload);
          } else {
            command(c, f.frame.payload);
          }
          break;
        case Opcode::kPing:
          c.out.append(encode_frame(Opcode::kPong, f.frame.payload));
          break;
        case Opcode::kClose:
          c.out.append(encode_frame(Opcode::kClose, ""));
          c.closing = true;
          break;
        case Opcode::kPong:
          break;
        default:
          ++counters_.bad_commands;
          c.out.append(encode_frame(Opcode::kText, R"({"type":"error","error":"binary frame"})"));
      }
    }
  }

  bool origin_listed(const HttpRequest& r) const {
    const std::string* origin = r.header("origin");
    return origin != nullptr && std::find(args_.allow_origins.begin(), args_.allow_origins.end(),
                                          *origin) != args_.allow_origins.end();
  }

  // A Foxglove client's subscribe or unsubscribe; anything else is counted and ignored.
  void fox_op(Client& c, const std::string& text) {
    std::string why;
    const auto op = foxglove::parse_client_op(text, why);
    if (!op) {
      ++counters_.bad_commands;
      return;
    }
    for (const auto& [id, channel] : op->subscribe) {
      if (channel != foxglove::kViewChannel || c.fox_subs.size() >= 16) {
        ++counters_.bad_commands;
        continue;
      }
      c.fox_subs.push_back(id);
    }
    for (const std::uint32_t id : op->unsubscribe)
      c.fox_subs.erase(std::remove(c.fox_subs.begin(), c.fox_subs.end(), id), c.fox_subs.end());
  }

  void command(Client& c, const std::string& text) {
    std::string why;
    const auto cmd = parse_page_command(text, why);
    nlohmann::json reply;
    if (!cmd) {
      ++counters_.bad_commands;
      reply = {{"type", "error"}, {"error", why}};
    } else if (!feed_) {
      reply = {{"type", "error"}, {"error", "not watching a run yet: nothing sent"}};
    } else {
      const std::int64_t now = realtime_ns();
      const std::uint32_t seq = feed_->send(*cmd, now);
      if (seq != 0) {
        ++counters_.missions_sent;
        state_.on_mission(*cmd, seq, now);
        std::printf("coflow view: mission %s seq=%u sent to %d readers\n",
                    std::string(to_string(*cmd)).c_str(), seq, feed_->mission_readers());
        std::fflush(stdout);
      }
      reply = {{"type", "ack"},
               {"command", to_string(*cmd)},
               {"seq", seq},
               {"ok", seq != 0},
               {"readers", feed_->mission_readers()}};
    }
    c.out.append(encode_frame(Opcode::kText, reply.dump()));
  }

  void write_to(Client& c) {
    const std::string_view pending = c.out.pending();
    const ssize_t n = send(c.fd, pending.data(), pending.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0) {
      if (errno != EAGAIN && errno != EINTR) drop(c);
      return;
    }
    c.out.written(static_cast<std::size_t>(n));
  }

  std::string frame_text(std::int64_t now_ns) {
    const nlohmann::json counters = {{"clients", clients_.size()},
                                     {"connections", counters_.connections},
                                     {"refused", counters_.refused},
                                     {"bad_requests", counters_.bad_requests},
                                     {"bad_frames", counters_.bad_frames},
                                     {"bad_commands", counters_.bad_commands},
                                     {"frames_sent", counters_.frames_sent},
                                     {"frames_skipped", counters_.frames_skipped},
                                     {"missions_sent", counters_.missions_sent},
                                     {"watching", feed_ != nullptr},
                                     {"mission_readers", feed_ ? feed_->mission_readers() : 0},
                                     {"dropped_invalid", feed_ ? feed_->dropped_invalid() : 0}};
    return state_.frame(seq_, now_ns, counters)
        .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }

  // The newest state to every page whose previous frame has gone out; a page still
  // reading one skips this one (latest value: no queue grows for a slow page).
  void push_frame() {
    if (feed_) feed_->take(state_);
    ++seq_;
    std::string text;  // the frame's JSON, made once for every page and Foxglove client
    std::string frame;
    bool pushed = false;
    const std::int64_t now = realtime_ns();
    for (Client& c : clients_) {
      if (!c.websocket || c.closing || (c.foxglove && c.fox_subs.empty())) continue;
      if (text.empty()) text = frame_text(now);
      std::string fox;
      for (const std::uint32_t id : c.fox_subs) {
        fox += encode_frame(Opcode::kBinary,
                            foxglove::message_data(id, static_cast<std::uint64_t>(now), text));
      }
      if (!c.foxglove && frame.empty()) frame = encode_frame(Opcode::kText, text);
      if (!c.out.offer_frame(c.foxglove ? fox : frame)) {
        ++counters_.frames_skipped;
        continue;
      }
      ++counters_.frames_sent;
      pushed = true;
      write_to(c);
    }
    if (pushed) state_.frame_pushed();
  }

  void drop(Client& c) {
    if (c.fd >= 0) close(c.fd);
    c.fd = -1;
  }

  void reap() {
    const auto now = Clock::now();
    for (Client& c : clients_) {
      if (c.fd < 0) continue;
      if (c.closing && c.out.empty() && !c.half_closed) {
        shutdown(c.fd, SHUT_WR);  // the answer is out: FIN, then drain until the peer's
        c.half_closed = true;
        c.since = now;
      }
      const bool lingered = c.half_closed && now - c.since > kLinger;
      const bool stuck = !c.websocket && !c.closing && now - c.since > kRequestTimeout;
      if (lingered || stuck || c.out.overflowed()) drop(c);
    }
    clients_.erase(
        std::remove_if(clients_.begin(), clients_.end(), [](const Client& c) { return c.fd < 0; }),
        clients_.end());
  }

  const ViewArgs& args_;
  int listen_fd_, stop_fd_;
  ViewState& state_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<Feed> feed_;  // after participant_: destroyed first
  std::vector<Client> clients_;
  Counters counters_;
  std::uint64_t seq_{0};
};

}  // namespace

int run_view(const ViewArgs& args) {
  ViewSettings settings;
  try {
    settings = settings_of(args.scenario);
  } catch (const config::ConfigError& e) {
    return config::report_config_error(e);
  }
  std::string why;
  const int listen_fd = listen_on(args.bind, args.port, why);
  if (listen_fd < 0) {
    std::cerr << "coflow view: " << why << "\n";
    return 2;
  }
  const int stop_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  int rc = 0;
  {
    // Before any DDS thread starts, so that every thread inherits its signal mask; gone
    // (its thread joined) before the event is closed.
    runtime::SignalStop stop([stop_fd] {
      const std::uint64_t one = 1;
      (void)!write(stop_fd, &one, sizeof one);
    });
    ViewState state(settings);
    const std::string host =
        args.bind.find(':') != std::string::npos ? "[" + args.bind + "]" : args.bind;
    std::printf("coflow view: http://%s:%d/\n", host.c_str(), bound_port(listen_fd));
    std::fflush(stdout);
    Server server(args, listen_fd, stop_fd, state);
    rc = server.run(stop);
  }
  close(stop_fd);
  close(listen_fd);
  return rc;
}

}  // namespace coflow::view
