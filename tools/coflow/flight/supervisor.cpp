#include "supervisor.hpp"

#include <signal.h>

#include <algorithm>
#include <cstdio>

namespace coflow::tools {

namespace {
std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}
}  // namespace

std::string signal_name(int sig) {
  return sig == SIGHUP ? "SIGHUP" : sig == SIGINT ? "SIGINT" : "SIGTERM";
}

std::size_t master_of(const ProcessBackend& b) {
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.process(i).ends_run()) return i;
  }
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.process(i).role == config::RunProcess::Role::kPlanner) return i;
  }
  return b.size();  // none: no clean end ends the run
}

Supervisor::Supervisor(ProcessBackend& backend, const SupervisorOptions& options)
    : b_(backend), o_(options) {}

FlightResult Supervisor::run(const StopSource& stop) {
  start_s_ = b_.now_s();
  w_.assign(b_.size(), Watch{});
  lives_.assign(b_.size(), 1);
  master_ = master_of(b_);
  if (const std::string why = b_.start(); !why.empty()) begin_stop(why);
  double last_progress_s = 0.0;
  while (!all_ended()) {
    const double until = std::min(next_deadline_s(), start_s_ + last_progress_s + 1.0);
    b_.wait(std::max(0.0, until - b_.now_s()), stop.fd());
    if (const int sig = stop.take(); sig != 0) begin_stop("stopped by " + signal_name(sig));
    take_ends();
    check_deadlines();
    if (elapsed_s() - last_progress_s >= 1.0) {
      last_progress_s = elapsed_s();
      if (o_.progress) o_.progress(last_progress_s);
    }
  }
  return {failure_, elapsed_s(), restarts_};
}

void Supervisor::take_ends() {
  for (std::size_t i = 0; i < w_.size(); ++i) {
    Watch& w = w_[i];
    if (w.ended) continue;
    std::optional<ProcessEnd> e = b_.ended(i);
    if (!e) continue;
    w.ended = true;
    w.ended_at_s = b_.now_s();
    w.end = std::move(*e);
    judge(i);
  }
}

void Supervisor::judge(std::size_t i) {
  Watch& w = w_[i];
  if (stopping_) {
    w.judged = true;  // told to stop: how it went is in its log
    return;
  }
  if (w.end.clean && (i == master_ || master_done_)) {
    if (i == master_) master_done_at_s_ = w.ended_at_s;
    master_done_ = true;
    w.judged = true;
    return;
  }
  if (w.end.clean) return;  // the end of the run seen first? judged after the grace
  if (restarted(i)) return;
  w.judged = true;
  if (covered(i)) return;
  lose(i, w.end.how);
  // Without the master nothing moves, nothing flies without its launcher, and a process that
  // refused its input will not come: the others stop at once rather than wait for the timeout.
  if (o_.stop_on_loss || i == master_ || w.end.link_lost || w.end.refused) begin_stop("");
}

void Supervisor::check_deadlines() {
  const double now = b_.now_s();
  for (std::size_t i = 0; i < w_.size() && !stopping_; ++i) {
    Watch& w = w_[i];
    if (!w.ended || w.judged) continue;
    if (master_done_) {
      w.judged = true;  // the master confirmed it
    } else if (now - w.ended_at_s >= o_.grace_s) {
      w.judged = true;
      if (covered(i)) continue;
      lose(i, "stopped before the run ended");
      if (o_.stop_on_loss) begin_stop("");
    }
  }
  // Whoever lingers after the master's end is stopped, not failed.
  if (!stopping_ && master_done_ && now - master_done_at_s_ >= o_.grace_s) begin_stop("");
  if (!stopping_ && now - start_s_ >= o_.timeout_s)
    begin_stop("the run took longer than " + seconds(o_.timeout_s) + " s");
  if (stopping_ && now >= force_at_s_) {
    for (std::size_t i = 0; i < w_.size(); ++i) {
      if (!w_[i].ended) b_.force_stop(i);
    }
    force_at_s_ = now + o_.grace_s;  // and again, harder, while any is left
  }
}

bool Supervisor::covered(std::size_t i) {
  // A planner with its peer still running: the other one leads (docs/failsafe.md, "A second
  // planner"). Said, not failed.
  if (b_.process(i).role != config::RunProcess::Role::kPlanner) return false;
  for (std::size_t j = 0; j < w_.size(); ++j) {
    if (j == i || w_[j].ended || b_.process(j).role != config::RunProcess::Role::kPlanner) continue;
    if (o_.report)
      o_.report("lost " + b_.label(i) + ": " + w_[i].end.how + "; " + b_.label(j) + " leads on");
    ++covered_;
    return true;
  }
  return false;
}

bool Supervisor::restarted(std::size_t i) {
  const ProcessEnd& e = w_[i].end;
  if (!o_.restartable || i == master_ || master_done_ || e.refused || e.link_lost ||
      lives_[i] > o_.max_restarts || !o_.restartable(i))
    return false;
  const int life = lives_[i] + 1;
  const std::string why = b_.restart(i, life);
  std::string line = "lost " + b_.label(i) + ": " + e.how;
  if (!why.empty()) {
    if (o_.report) o_.report(line + "; not started again: " + why);
    return false;
  }
  lives_[i] = life;
  restarts_.push_back({b_.label(i), e.how, elapsed_s(), life});
  if (o_.report)
    o_.report(line + "; started again (restart " + std::to_string(life - 1) + " of " +
              std::to_string(o_.max_restarts) + ")");
  w_[i] = Watch{};
  return true;
}

void Supervisor::lose(std::size_t i, const std::string& why) {
  ++lost_;
  const std::string last = b_.last_line(i);
  std::string line = "lost " + b_.label(i) + ": " + why;
  if (!last.empty() && why.find(last) == std::string::npos) line += " (last line: " + last + ")";
  if (o_.report) o_.report(line);
  if (failure_.empty()) failure_ = line;
}

void Supervisor::begin_stop(const std::string& why) {
  if (!why.empty() && failure_.empty()) failure_ = why;
  if (stopping_) return;
  stopping_ = true;
  for (std::size_t i = 0; i < w_.size(); ++i) {
    if (!w_[i].ended) b_.tell_stop(i);
  }
  force_at_s_ = b_.now_s() + o_.grace_s + b_.stop_margin_s();
}

double Supervisor::next_deadline_s() const {
  if (stopping_) return force_at_s_;
  double t = start_s_ + o_.timeout_s;
  if (master_done_) t = std::min(t, master_done_at_s_ + o_.grace_s);
  for (const Watch& w : w_) {
    if (w.ended && !w.judged) t = std::min(t, w.ended_at_s + o_.grace_s);
  }
  return t;
}

bool Supervisor::all_ended() const {
  return std::all_of(w_.begin(), w_.end(), [](const Watch& w) { return w.ended; });
}

}  // namespace coflow::tools
