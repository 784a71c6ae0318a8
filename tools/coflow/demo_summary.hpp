#pragma once
// The few lines a person reads at the end of `coflow demo`; every number stays in summary.json.
#include <nlohmann/json.hpp>
#include <string>

namespace coflow::tools {

struct DemoSummaryContext {
  std::string out_dir;     // the run's folder, as the user named it
  bool has_figure{false};  // run.png was drawn
};

// A merged run summary (coflow run's summary.json) as about ten lines ending in '\n'. A
// missing or non-numeric field reads "n/a": a failed run still gets its lines.
std::string demo_summary_text(const nlohmann::json& summary, const DemoSummaryContext& ctx);

}  // namespace coflow::tools
