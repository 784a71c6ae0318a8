#include "coflow/sim/node/tick_report.hpp"

#include <string>
#include <vector>

#include "coflow/runtime/csv_recorder.hpp"

namespace coflow::sim {

namespace {

class WallTickReport final : public TickReport {
 public:
  WallTickReport(const node::NodeContext& ctx, const node::TickSource& source, int agents)
      : source_(source), n_(agents) {
    if (!ctx.out_path("truth.csv").empty()) {
      std::vector<std::string> h{"t", "late_ms", "answer_wait_ms"};
      for (int i = 1; i <= n_; ++i) h.push_back("age_" + std::to_string(i));
      csv_ = std::make_unique<runtime::CsvRecorder>(ctx.out_path("ticks.csv"), h);
    }
  }

  void row(std::uint64_t k, double t_s) override {
    if (!csv_) return;
    row_.assign(3, 0.0);
    row_[0] = t_s;
    row_[1] = 1e-6 * static_cast<double>(source_.tick_lateness_ns());
    row_[2] = 1e-6 * static_cast<double>(runtime::WallClock().now_ns() - source_.tick_started_ns());
    for (int i = 0; i < n_; ++i)
      row_.push_back(static_cast<double>(source_.answer_age(static_cast<std::size_t>(i), k)));
    csv_->row(row_);
  }

  void flush() override {
    if (csv_) csv_->flush();
  }

  void summary(nlohmann::json& j) const override {
    j["wall_start_ns"] = source_.wall_start_ns();
    j["answer_window"] = {{"answered", source_.answered_in_window()},
                          {"expired", source_.window_expired()}};
  }

 private:
  const node::TickSource& source_;
  const int n_;
  std::unique_ptr<runtime::CsvRecorder> csv_;
  std::vector<double> row_;
};

class NoTickReport final : public TickReport {
 public:
  void row(std::uint64_t /*k*/, double /*t_s*/) override {}
};

}  // namespace

std::unique_ptr<TickReport> make_tick_report(const node::NodeContext& ctx,
                                             const node::TickSource& source, int agents) {
  if (ctx.layout().lockstep()) return std::make_unique<NoTickReport>();
  return std::make_unique<WallTickReport>(ctx, source, agents);
}

}  // namespace coflow::sim
