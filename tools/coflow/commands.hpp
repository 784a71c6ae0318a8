#pragma once
#include <string>

namespace coflow::tools {

struct RunArgs {
  std::string scenario;
  std::string out;
  std::string clock{"lockstep"};
  int domain_id{-1};         // -1: chosen from the process id
  std::string topic_prefix;  // before every topic name (tests isolate themselves)
  std::string name;          // the run's name for the tools' --run; "" = run-<pid>
  std::string security_dir;  // DDS Security folder (coflow security init); "" = plain DDS
  std::string record;        // an MCAP file of every topic of the flight (coflow record); "" none
  std::string record_compression{"none"};  // its chunks: none, lz4, zstd
  std::string restart{"no"};  // "on-failure": a process that dies is started again (wall clock)
  bool quiet{false};
  bool print_json{true};  // the merged summary on stdout (coflow demo prints its lines instead)
};

// `coflow latency`: each CPU's wake-up lateness (latency_cmd.cpp).
struct LatencyArgs {
  double duration_s{10.0};
  double period_ms{1.0};
  double threshold_ms{2.5};  // half a tick at 200 Hz: the simulator's answer window
};
int latency(const LatencyArgs& args);

int plan(const std::string& scenario, const std::string& out, bool with_plot = true);
int check(const std::string& scenario);
int run(const RunArgs& args);
int demo(const RunArgs& args);
int mocap_decode(const std::string& file, const std::string& up_axis);
int plot(const std::string& dir);

}  // namespace coflow::tools
