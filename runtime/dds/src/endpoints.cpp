#include "coflow/dds/endpoints.hpp"

namespace coflow::dds {

namespace {
std::atomic<DropHook> g_drop_hook{nullptr};
}

void set_drop_hook(DropHook hook) { g_drop_hook.store(hook); }

void report_drop(const std::string& topic, const char* why) {
  if (DropHook h = g_drop_hook.load()) h(topic, why);
}

}  // namespace coflow::dds
