// The lines `coflow demo` ends with, from a run's summary.json.
#include "demo_summary.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using coflow::tools::demo_summary_text;
using coflow::tools::DemoSummaryContext;
using nlohmann::json;

json fixture() {
  std::ifstream in(std::string(COFLOW_SOURCE_DIR) + "/tests/tools/data/demo_summary.json");
  return json::parse(in);
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// The line whose label (after two spaces) is `label`, or "" when there is none.
std::string line_with(const std::vector<std::string>& lines, const std::string& label) {
  for (const std::string& l : lines)
    if (l.rfind("  " + label, 0) == 0) return l;
  return "";
}

// GIVEN a reached run's summary.json WHEN it is formatted THEN each number a person asks for
// is on its own line, with its unit, and the folder's files are named.
TEST(DemoSummary, ReachedRunReadsAsLines) {
  DemoSummaryContext ctx;
  ctx.out_dir = "runs/demo";
  ctx.has_figure = true;
  const std::string text = demo_summary_text(fixture(), ctx);
  const auto lines = lines_of(text);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "coflow demo: single-obstacle, 2 agents, clock lockstep");
  EXPECT_EQ(line_with(lines, "reached the goal"),
            "  reached the goal     yes, at 12.35 s (6.5 s of wall time)");
  EXPECT_EQ(line_with(lines, "min clearance"),
            "  min clearance        0.212 m (aircraft or payload to obstacle)");
  EXPECT_EQ(line_with(lines, "peak internal force"), "  peak internal force  1.83 N");
  EXPECT_EQ(line_with(lines, "rotor margin"),
            "  rotor margin         31 % (peak rotor speed 69 % of omega_max)");
  EXPECT_EQ(line_with(lines, "tracking error"), "  tracking error       0.041 m (max)");
  EXPECT_EQ(line_with(lines, "speed, curvature"),
            "  speed, curvature     0.80 m/s, 1.92 1/m (max)");
  EXPECT_EQ(line_with(lines, "figure"), "  figure               runs/demo/run.png");
  EXPECT_EQ(line_with(lines, "every number"),
            "  every number         runs/demo/summary.json; truth.csv, logs/ beside it");
  // A screenful, not the JSON: no brace, at most a dozen lines.
  EXPECT_EQ(text.find('{'), std::string::npos);
  EXPECT_LE(lines.size(), 12u);
}

// GIVEN a run whose team landed before the goal (a person's LAND, a failsafe) WHEN formatted
// THEN the "reached" line says so and when.
TEST(DemoSummary, LandedRunSaysWhen) {
  json s = fixture();
  s["reached"] = false;
  s["end"] = "landed";
  s["landed_at_s"] = 9.94;
  const auto lines = lines_of(demo_summary_text(s, DemoSummaryContext{}));
  EXPECT_EQ(line_with(lines, "reached the goal"),
            "  reached the goal     no: the team landed at 9.9 s");
}

// GIVEN a run that failed WHEN formatted THEN the reason is on the "reached" line, and no
// figure is claimed.
TEST(DemoSummary, FailedRunSaysWhy) {
  json s = fixture();
  s["reached"] = false;
  s["failure"] = "coflow_agent_2 exited with status 1";
  DemoSummaryContext ctx;
  ctx.out_dir = "/tmp/x/";
  const auto lines = lines_of(demo_summary_text(s, ctx));
  EXPECT_EQ(line_with(lines, "reached the goal"),
            "  reached the goal     no: coflow_agent_2 exited with status 1");
  EXPECT_EQ(line_with(lines, "figure"), "  figure               none (coflow plot /tmp/x/)");
  EXPECT_EQ(line_with(lines, "every number"),
            "  every number         /tmp/x/summary.json; truth.csv, logs/ beside it");
}

// GIVEN a summary with numbers missing, null or of the wrong type (a process that died
// before writing its own) WHEN formatted THEN those read n/a and nothing throws.
TEST(DemoSummary, MissingOrWrongFieldsReadNotAvailable) {
  json s = fixture();
  s.erase("max_internal_force_n");
  s["max_rotor_speed_ratio"] = "fast";
  s["min_clearance_m"] = nullptr;
  const auto lines = lines_of(demo_summary_text(s, {}));
  EXPECT_EQ(line_with(lines, "peak internal force"), "  peak internal force  n/a N");
  EXPECT_EQ(line_with(lines, "rotor margin"),
            "  rotor margin         n/a % (peak rotor speed n/a % of omega_max)");
  EXPECT_EQ(line_with(lines, "min clearance"),
            "  min clearance        n/a m (aircraft or payload to obstacle)");
  EXPECT_NO_THROW(demo_summary_text(json(), {}));
  EXPECT_NO_THROW(demo_summary_text(json::array(), {}));
  EXPECT_EQ(lines_of(demo_summary_text(json(), {}))[0], "coflow demo: ?, 0 agents, clock ?");
}

}  // namespace
