#pragma once
// `coflow mocap decode FILE [--up-axis y|z]`: prints the rigid bodies of a raw NatNet
// packet file (one or more packets back to back) or of a pcap/pcapng capture as CSV
//   frame,timestamp_s,body_id,x,y,z,qx,qy,qz,qw,valid,latency_ms
// one row per rigid body per frame, in coflow's world (Z-up, metres). `up_axis` names the
// stream's up axis ('y', Motive's default, or 'z'). latency_ms is Motive's system
// latency (mid-exposure -> transmit) from its own clocks; "nan" when the file has no
// server info (clock frequency unknown). Exit status 0, or 2 with one line on `err` (and
// nothing on `out`) for a file that cannot be read or decoded.

#include <iosfwd>
#include <string>

namespace coflow::mocap {

int run_mocap_decode(const std::string& file, char up_axis, std::ostream& out, std::ostream& err);

// Same, from a command line: argv[1] = FILE, then optionally `--up-axis y|z`
// (argv[0] is the subcommand name and is ignored). Prints to std::cout / std::cerr.
int run_mocap_decode(int argc, char** argv);

}  // namespace coflow::mocap
