#pragma once
// The motor mixer the agent core uses (paper (9)-(11), erratum 8): coflow's rotor model's
// (coflow/vehicle/mixer.hpp), shared with the PX4 core.
#include "coflow/agent/params.hpp"
#include "coflow/vehicle/mixer.hpp"

namespace coflow::agent {
using vehicle::Mixer;
using vehicle::MixerOutput;
}  // namespace coflow::agent
