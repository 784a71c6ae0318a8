#include "coflow/node/tick_source.hpp"

#include <algorithm>
#include <cmath>

namespace coflow::node {

namespace {
using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

std::vector<std::unique_ptr<dds::Reader<CommandTopic>>> command_readers(
    NodeContext& ctx, const std::vector<std::uint32_t>& ids) {
  std::vector<std::unique_ptr<dds::Reader<CommandTopic>>> v;
  v.reserve(ids.size());
  for (std::uint32_t id : ids) {
    // The flight-controller side (NodeContext): the agents' commands to their aircraft.
    v.push_back(std::make_unique<dds::Reader<CommandTopic>>(
        ctx.flight_controller_participant(), dds::kCommandTopic.of(static_cast<int>(id)),
        &ctx.waiter()));
  }
  return v;
}

SteadyClock::duration seconds(double s) {
  return std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

// How the ticks are timed, picked once in the constructor from the run layout.
class TickSource::Timing {
 public:
  virtual ~Timing() = default;
  // The samples' lockstep flag (idl/clock.idl).
  virtual bool lockstep() const = 0;
  virtual void wait_for_tick() = 0;
  // Whether the sample of tick `step` goes out.
  virtual bool publishes(std::uint64_t step) const = 0;
  virtual Collected collect(std::uint64_t k,
                            const std::function<void(const msg::ActuatorCommand&)>& on_command,
                            const std::function<void()>& stream) = 0;
  virtual void tick_done() = 0;
};

// Lockstep: a tick at once, every sample out, and every expected id's command of tick k (the
// barrier) before the next.
class TickSource::LockstepTiming final : public TickSource::Timing {
 public:
  explicit LockstepTiming(TickSource& src) : src_(src) {}
  bool lockstep() const override { return true; }
  void wait_for_tick() override {}
  bool publishes(std::uint64_t /*step*/) const override { return true; }
  Collected collect(std::uint64_t k,
                    const std::function<void(const msg::ActuatorCommand&)>& on_command,
                    const std::function<void()>& stream) override {
    return src_.collect_lockstep(k, on_command, stream);
  }
  void tick_done() override {}

 private:
  TickSource& src_;
};

// Wall clock: a tick at its deadline, a sample once in wall_clock_period_s, the commands there
// (or within the answer window), and the loop's timing kept.
class TickSource::WallTiming final : public TickSource::Timing {
 public:
  explicit WallTiming(TickSource& src) : src_(src) {}
  bool lockstep() const override { return false; }
  void wait_for_tick() override { src_.wait_for_deadline(); }
  bool publishes(std::uint64_t step) const override {
    const auto every = static_cast<std::uint64_t>(
        std::max(1.0, std::round(src_.s_.wall_clock_period_s / std::max(src_.s_.tick_s, 1e-9))));
    return step % every == 0;
  }
  Collected collect(std::uint64_t k,
                    const std::function<void(const msg::ActuatorCommand&)>& on_command,
                    const std::function<void()>& /*stream*/) override {
    return src_.collect_wall(k, on_command);
  }
  void tick_done() override { src_.schedule_.cycle_finished(src_.wall_.now_ns()); }

 private:
  TickSource& src_;
};

std::unique_ptr<TickSource::Timing> TickSource::make_timing(const NodeContext& ctx) {
  if (ctx.layout().lockstep()) return std::make_unique<LockstepTiming>(*this);
  return std::make_unique<WallTiming>(*this);
}

TickSource::TickSource(NodeContext& ctx, SourceSettings settings)
    : ctx_(ctx),
      s_(std::move(settings)),
      clock_w_(ctx.participant(), dds::kClockTopic),
      command_r_(command_readers(ctx, s_.ids)),
      barrier_(s_.ids),
      wall_start_ns_(wall_.now_ns()),
      schedule_(make_schedule(wall_start_ns_)),
      answered_step_(s_.ids.size(), -1),
      timing_(make_timing(ctx)) {}

TickSource::~TickSource() = default;

bool TickSource::take_command(msg::ActuatorCommand& out) {
  for (auto& r : command_r_) {
    if (r->take(out)) return true;
  }
  return false;
}

int TickSource::commands_matched() const {
  return static_cast<int>(std::count_if(command_r_.begin(), command_r_.end(),
                                        [](const auto& r) { return r->matched() >= 1; }));
}

int TickSource::commands_alive() const {
  return static_cast<int>(std::count_if(command_r_.begin(), command_r_.end(),
                                        [](const auto& r) { return r->alive_writers() >= 1; }));
}

std::uint64_t TickSource::liveliness_lost() const {
  std::uint64_t n = 0;
  for (const auto& r : command_r_) n += r->stats().liveliness_lost.load();
  return n;
}

std::uint64_t TickSource::deadline_misses() const {
  std::uint64_t n = 0;
  for (const auto& r : command_r_) n += r->stats().deadline_missed.load();
  return n;
}

std::uint64_t TickSource::dropped_invalid() const {
  std::uint64_t n = 0;
  for (const auto& r : command_r_) n += r->stats().dropped_invalid.load();
  return n;
}

runtime::LoopSchedule TickSource::make_schedule(std::int64_t start_ns) const {
  return runtime::LoopSchedule(start_ns, static_cast<std::int64_t>(s_.tick_s * 1e9),
                               static_cast<std::int64_t>(s_.catch_up_s * 1e9));
}

bool TickSource::wait_discovery(int clock_readers, const std::function<bool()>& ready,
                                const std::function<std::string()>& describe) {
  dds::Waiter& w = ctx_.waiter();
  const int n = static_cast<int>(s_.ids.size());
  const auto until = SteadyClock::now() + seconds(s_.discovery_timeout_s);
  while (commands_matched() < n || clock_w_.matched() < clock_readers || !ready()) {
    const auto seen = w.generation();
    if (ctx_.stop_requested()) return false;
    if (SteadyClock::now() > until) {
      spdlog::error("discovery: {} of {} answerers' commands, {} of {} clock readers{} after {} s",
                    commands_matched(), n, clock_w_.matched(), clock_readers, describe(),
                    s_.discovery_timeout_s);
      return false;
    }
    clock_w_.wait_matched(clock_readers, 100ms, w);
    w.wait_for(seen, 50ms);
  }
  // Wall clock: time starts now, with everyone listening.
  wall_start_ns_ = wall_.now_ns();
  schedule_ = make_schedule(wall_start_ns_);
  return true;
}

void TickSource::publish(const msg::Clock& tick) {
  if (timing_->publishes(tick.step())) clock_w_.write(tick);
}

void TickSource::wait_for_tick() { timing_->wait_for_tick(); }

void TickSource::wait_for_deadline() {
  // CLOCK_MONOTONIC is steady_clock on Linux: the deadline is absolute.
  const auto deadline = runtime::WallClock::to_steady(schedule_.deadline_ns());
  dds::Waiter& w = ctx_.waiter();
  while (SteadyClock::now() < deadline && !ctx_.stop_requested())
    w.wait_until(w.generation(), deadline);
  schedule_.cycle_started(wall_.now_ns());
}

Collected TickSource::collect(std::uint64_t k,
                              const std::function<void(const msg::ActuatorCommand&)>& on_command,
                              const std::function<void()>& stream) {
  return timing_->collect(k, on_command, stream);
}

Collected TickSource::collect_lockstep(
    std::uint64_t k, const std::function<void(const msg::ActuatorCommand&)>& on_command,
    const std::function<void()>& stream) {
  barrier_.begin(k);
  dds::Waiter& w = ctx_.waiter();
  const int n = static_cast<int>(s_.ids.size());
  const auto until = SteadyClock::now() + seconds(s_.timeout_s);
  SteadyClock::time_point lost_since{};
  const auto slow_at = SteadyClock::now() + std::chrono::milliseconds(250);
  constexpr auto kStreamPeriod = std::chrono::milliseconds(100);
  auto stream_at = SteadyClock::now() + kStreamPeriod;
  bool said_slow = false;
  for (;;) {
    const auto seen = w.generation();
    while (take_command(cmd_)) {
      if (barrier_.arrive(cmd_.agent_id(), cmd_.step()) == runtime::Arrival::kAccepted)
        on_command(cmd_);
    }
    if (barrier_.complete()) return Collected::kComplete;
    if (ctx_.stop_requested()) return Collected::kStopped;
    // Every answerer asserts its liveliness while it waits; one whose liveliness stays
    // lost is gone (Reader::alive_writers also counts a writer heard since the loss).
    const auto now = SteadyClock::now();
    if (stream && now >= stream_at) {
      stream();
      stream_at = now + kStreamPeriod;
    }
    if (!said_slow && now >= slow_at) {
      said_slow = true;  // once a tick: a diagnosis, not a flood
      spdlog::info(
          "tick {}: still waiting after 250 ms for agent(s) {} (command writers alive: {} of {})",
          k, missing(), commands_alive(), n);
    }
    if (commands_alive() < n && liveliness_lost() > 0) {
      if (lost_since == SteadyClock::time_point{}) lost_since = now;
      if (now - lost_since >= seconds(s_.peer_loss_s)) {
        ++peers_lost_;
        return Collected::kPeerLost;
      }
    } else {
      lost_since = {};
    }
    if (now >= until) {
      ++timeouts_;
      return Collected::kTimedOut;
    }
    auto wake = std::min(until, said_slow ? until : slow_at);
    if (stream) wake = std::min(wake, stream_at);
    if (lost_since != SteadyClock::time_point{})
      wake = std::min(wake, lost_since + seconds(s_.peer_loss_s));
    w.wait_until(seen, wake);
  }
}

Collected TickSource::collect_wall(
    std::uint64_t k, const std::function<void(const msg::ActuatorCommand&)>& on_command) {
  const bool windowed = s_.answer_window_s > 0.0;
  const auto until = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                              std::chrono::duration<double>(s_.answer_window_s));
  answered_.assign(s_.ids.size(), 0);
  std::size_t answered = 0;
  dds::Waiter& w = ctx_.waiter();
  for (;;) {
    const auto seen = w.generation();
    while (take_command(cmd_)) {
      on_command(cmd_);
      // Which tick's state it answers (an agent cycling on a timer may answer an older one).
      const auto it = std::find(s_.ids.begin(), s_.ids.end(), cmd_.agent_id());
      if (it == s_.ids.end()) continue;
      const auto idx = static_cast<std::size_t>(it - s_.ids.begin());
      answered_step_[idx] = static_cast<std::int64_t>(cmd_.onboard_step());
      if (cmd_.onboard_step() < k) continue;
      char& a = answered_[idx];
      if (a == 0) ++answered;
      a = 1;
    }
    if (!windowed) return Collected::kComplete;
    if (answered == s_.ids.size()) {
      ++answered_in_window_;
      return Collected::kComplete;
    }
    if (ctx_.stop_requested()) return Collected::kStopped;
    if (SteadyClock::now() >= until) {
      ++window_expired_;
      return Collected::kComplete;
    }
    w.wait_until(seen, until);
  }
}

std::int64_t TickSource::answer_age(std::size_t i, std::uint64_t k) const {
  if (i >= answered_step_.size() || answered_step_[i] < 0) return -1;
  return std::max<std::int64_t>(0, static_cast<std::int64_t>(k) - answered_step_[i]);
}

void TickSource::tick_done() { timing_->tick_done(); }

void TickSource::finish(std::uint64_t k, std::uint64_t t_ns) {
  msg::Clock done;
  done.step(k);
  done.sample_time_ns(t_ns);
  done.lockstep(timing_->lockstep());
  done.finished(true);
  clock_w_.write(done);
  clock_w_.wait_acked(2s);  // the others stop on it: make sure they have it
}

std::string TickSource::missing() const {
  std::string s;
  for (auto id : barrier_.missing()) s += (s.empty() ? "" : " ") + std::to_string(id);
  return s;
}

const char* TickSource::why(Collected c) const {
  switch (c) {
    case Collected::kComplete:
      return "complete";
    case Collected::kStopped:
      return "stopped by a signal";
    case Collected::kPeerLost:
      return "liveliness lost";
    case Collected::kTimedOut:
      return "time-out";
  }
  return "?";
}

}  // namespace coflow::node
