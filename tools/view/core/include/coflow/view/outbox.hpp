#pragma once
// What waits to go out to one connection. State frames are latest value: one is queued only
// when nothing is waiting, else it is skipped (the next one is newer anyway), so no queue
// grows for a slow page. Answers (HTTP responses, pongs, acks) always queue, and a peer that
// lets more than `max_bytes` wait is to be dropped.
#include <cstddef>
#include <string>
#include <string_view>

namespace coflow::view {

class Outbox {
 public:
  Outbox() = default;
  explicit Outbox(std::size_t max_bytes) : max_bytes_(max_bytes) {}

  // Queues a state frame when nothing waits; false (skipped) otherwise.
  bool offer_frame(std::string_view frame) {
    if (!buf_.empty()) return false;
    buf_.assign(frame);
    return true;
  }
  void append(std::string_view bytes) { buf_.append(bytes); }
  // `n` bytes of pending() went out.
  void written(std::size_t n) { buf_.erase(0, n); }

  std::string_view pending() const { return buf_; }
  bool empty() const { return buf_.empty(); }
  bool overflowed() const { return buf_.size() > max_bytes_; }

 private:
  std::size_t max_bytes_{std::size_t{4} << 20U};  // a page that reads nothing is dropped
  std::string buf_;
};

}  // namespace coflow::view
