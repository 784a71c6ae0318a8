#pragma once
// `coflow launch`: one command flies a team across its onboard computers over OpenSSH.
//   pre-flight: every computer reachable, the same coflow version and IDL hash on each
//   (every process binary asked), the scenario and the computer's DDS profile copied
//   (content-addressed: an unchanged file is not copied again), the scenario checked
//   there (`coflow check`), a DDS discovery probe between all computers with their
//   profiles, clock offsets measured over the ssh round trip;
//   then every process started in its own ssh session under `coflow remote exec`, whose
//   stdin is the launcher's lifeline (closed: the process is stopped), logs streamed back
//   line-prefixed `computer/process`, a lost process reported at once, and on the way out
//   every computer's summaries and recordings collected into --out and merged.
#include <string>

namespace coflow::tools {

struct LaunchArgs {
  std::string team;
  std::string scenario;
  std::string out;
  std::string clock{"lockstep"};
  std::string name;  // the run's name ("" = launch-<pid>)
  bool dry_run{false};
  bool detach{false};
  bool verbose{false};        // every process's lines to the terminal too
  double grace_s{3.0};        // [s] for a process to stop after it was told to
  double timeout_s{1800.0};   // [s] the whole flight
  std::string install_units;  // a folder: write systemd units for the team instead of flying
  // DDS Security: the team's security folder, the same absolute path on every computer
  // (docs/security.md says which files go where); every process gets --security with it and
  // refuses to start without its own valid files. Empty: plain DDS.
  std::string security_dir;
  // An MCAP file of every topic of the flight, on this computer (tools/record): its recorder
  // joins the team from `record_address` (this computer's address on the onboard network),
  // with the first computer's profile rendered for that address.
  std::string record;
  std::string record_compression{"none"};
  std::string record_address;
};

int launch(const LaunchArgs& args);

}  // namespace coflow::tools
