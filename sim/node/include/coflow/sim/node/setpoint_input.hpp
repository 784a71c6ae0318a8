#pragma once
// The leader's setpoint that the simulator records and senses from, picked once from the run
// layout (run_layout.hpp), so that its tick takes it the same way on either clock:
//   ExactSetpoint (lockstep): exactly the setpoint of tick k, the one the agents flew (a later
//     step is not this tick's); while the planner is matched the tick waits for it, at most 1 s.
//   NewestSetpoint (wall clock): the newest there is, at once.
#include <cstdint>
#include <memory>

#include "coflow/dds/endpoints.hpp"
#include "coflow/node/context.hpp"

namespace coflow::sim {

using SetpointReader = dds::Reader<decltype(dds::kSetpointTopic)>;

class SetpointInput {
 public:
  virtual ~SetpointInput() = default;
  // After tick k's answers are in.
  virtual void take(std::uint64_t k) = 0;
  bool have() const { return have_; }
  const msg::CentroidSetpoint& setpoint() const { return sp_; }

 protected:
  void keep(const msg::CentroidSetpoint& sp) {
    sp_ = sp;
    have_ = true;
  }

 private:
  msg::CentroidSetpoint sp_;
  bool have_{false};
};

// Reads `reader` (the simulator's, which it also matches and counts by).
std::unique_ptr<SetpointInput> make_setpoint_input(node::NodeContext& ctx, SetpointReader& reader);

}  // namespace coflow::sim
