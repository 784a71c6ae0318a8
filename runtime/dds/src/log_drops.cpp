#include "coflow/dds/log_drops.hpp"

#include "coflow/dds/endpoints.hpp"
#include "coflow/runtime/process.hpp"

namespace coflow::dds {

namespace {
runtime::RateLimitedLog g_drop_log(std::chrono::milliseconds(1000));
void drop_hook(const std::string& topic, const char* why) {
  g_drop_log.warn("dropped a sample on " + topic + ": " + why);
}
}  // namespace

void log_dropped_samples() { set_drop_hook(&drop_hook); }

}  // namespace coflow::dds
