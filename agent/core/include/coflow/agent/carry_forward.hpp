#pragma once
// Wall clock: an input as of now. On the wall clock every input is some time old when a
// cycle uses it (a pose its latency, a peer's target or the leader's setpoint the time
// since it came), and two agents that cycle a fraction of a millisecond apart saw the same
// moving quantity one period apart or not, at random: at 0.8 m/s, 4 mm of a peer's target
// that the formation's distance term turned into a jolt of the velocity reference, which
// the stiff grasp felt (docs/results.md, "Wall clock"). Each is carried to now along its
// velocity. Pure.
#include <Eigen/Core>

namespace coflow::agent {

// `position_m` as of `age_s` later, moving at `velocity_mps`; the age counts up to
// `max_age_s` (the input's timeout: beyond it the input is stale anyway). A NaN or negative
// age, or a NaN velocity, carries nothing.
Eigen::Vector3d carry_forward(const Eigen::Vector3d& position_m,
                              const Eigen::Vector3d& velocity_mps, double age_s, double max_age_s);

}  // namespace coflow::agent
