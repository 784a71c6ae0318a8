#pragma once
// `coflow view`: a web page of the flying team, served by coflow itself (docs/view.md).
#include <functional>
#include <string>
#include <vector>

#include "coflow/dds/participant.hpp"

namespace coflow::view {

struct ViewArgs {
  dds::ParticipantOptions participant;   // as the other tools: latest value, identity operator
  std::string described;                 // "run demo, domain 3": for messages
  std::string bind{"127.0.0.1"};         // loopback unless asked
  int port{8765};                        // 0: any free port (the line printed says which)
  std::string scenario;                  // optional: start, goal, omega_max for the page
  double rate_hz{25.0};                  // frames a second to each page
  std::vector<std::string> allow_hosts;  // Host names accepted besides localhost and literals
  // Browser Origins besides the page's own that may read the Foxglove channel (not send
  // missions), e.g. https://app.foxglove.dev.
  std::vector<std::string> allow_origins;
  double duration_s{0.0};  // stop after this long; 0: until SIGINT or SIGTERM
  // Finds the run to watch: "" once found (`participant` and `described` filled in), else
  // why not. Tried every frame until it succeeds or `wait_s` has passed, while the page is
  // already served; empty: `participant` as given.
  std::function<std::string(dds::ParticipantOptions&, std::string&)> find_run;
  double wait_s{0.0};
};

// Serves until stopped: 0; 1 when the run was not found in time; 2 with one line for bad
// input (address in use, bad scenario).
int run_view(const ViewArgs& args);

// The page, embedded at build time from tools/view/page/index.html.
extern const char* const kPageHtml;

}  // namespace coflow::view
