#pragma once
namespace coflow::dds {
// Dropped samples are logged as rate-limited warnings (one a second at most).
void log_dropped_samples();
}  // namespace coflow::dds
