#pragma once
// Where the simulator's emulated cameras send their frames, picked once from the run layout
// (run_layout.hpp): on the pose topic (the simulator is the motion capture), as NatNet over
// UDP like Motive (coflow_mocap_bridge reads it and publishes the poses), or nowhere (the
// bridge replays a recording or reads a real Motive: one source of poses, never two).
#include <memory>

#include "coflow/node/context.hpp"
#include "coflow/sim/node/sim_settings.hpp"
#include "coflow/sim/simulator.hpp"

namespace coflow::sim {

class PoseOutput {
 public:
  virtual ~PoseOutput() = default;
  // One new frame of the emulated cameras.
  virtual void frame(const MocapFrame& frame) = 0;
  // Between frames: a NatNet server answers its clients' requests.
  virtual void service() {}
  // On the stand (waiting for PX4 to arm, the dynamics and the emulator's clock wait): the
  // resting team's poses of tick k, stamped now, so that the agents are healthy enough for the
  // bridges to arm. Only where the simulator publishes the poses on the wall clock.
  virtual void standing(const Simulator& /*sim*/, std::uint64_t /*k*/) {}
};

std::unique_ptr<PoseOutput> make_pose_output(node::NodeContext& ctx, const SimSettings& settings,
                                             int agents);

}  // namespace coflow::sim
