#include "coflow/sim/node/setpoint_input.hpp"

#include <chrono>

namespace coflow::sim {

namespace {

class ExactSetpoint final : public SetpointInput {
 public:
  ExactSetpoint(node::NodeContext& ctx, SetpointReader& reader) : ctx_(ctx), r_(reader) {}

  void take(std::uint64_t k) override {
    msg::CentroidSetpoint got;
    drain(k, got);
    if (r_.matched() == 0) return;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    dds::Waiter& w = ctx_.waiter();
    while ((!have() || setpoint().step() < k) && std::chrono::steady_clock::now() < until &&
           !ctx_.stop_requested()) {
      const auto seen = w.generation();
      drain(k, got);
      if (have() && setpoint().step() >= k) break;
      w.wait_until(seen, until);
    }
  }

 private:
  void drain(std::uint64_t k, msg::CentroidSetpoint& got) {
    while (r_.take(got)) {
      if (got.step() <= k) keep(got);
    }
  }

  node::NodeContext& ctx_;
  SetpointReader& r_;
};

class NewestSetpoint final : public SetpointInput {
 public:
  explicit NewestSetpoint(SetpointReader& reader) : r_(reader) {}

  void take(std::uint64_t /*k*/) override {
    msg::CentroidSetpoint got;
    while (r_.take(got)) keep(got);
  }

 private:
  SetpointReader& r_;
};

}  // namespace

std::unique_ptr<SetpointInput> make_setpoint_input(node::NodeContext& ctx, SetpointReader& reader) {
  if (ctx.layout().lockstep()) return std::make_unique<ExactSetpoint>(ctx, reader);
  return std::make_unique<NewestSetpoint>(reader);
}

}  // namespace coflow::sim
