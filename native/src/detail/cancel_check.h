#pragma once
// The one way long loops are cancelled: each stage's Options carries a `keep_going` callback (as
// CommonTriangulationOptions does), and its loops poll it through a CancelCheck. The callback may be
// costly (from Python it takes the GIL), so it is called at most every few milliseconds; between
// calls a poll is one clock read.

#include <atomic>
#include <chrono>
#include <functional>
#include <string>

#include "meshmorph/error.h"

namespace meshmorph::detail {

class CancelCheck {
 public:
  // @param keep_going  returns false to cancel; empty: never cancels
  // @param stage       named in the CancelledError's message
  CancelCheck(const std::function<bool()>& keep_going, const char* stage) : keep_going_(keep_going), stage_(stage) {}

  // Throws CancelledError when the callback, polled at most every kInterval, returns false. Safe to
  // call from several threads (the callback must be too; morph's and the bindings' are).
  void operator()() const {
    if (!keep_going_) return;
    const auto now = Clock::now().time_since_epoch().count();
    auto last = last_.load(std::memory_order_relaxed);
    if (now - last < kInterval) return;
    if (!last_.compare_exchange_strong(last, now, std::memory_order_relaxed)) return;  // another thread polls
    if (!keep_going_()) throw CancelledError(std::string("the morph was cancelled (") + stage_ + ")");
  }

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr Clock::rep kInterval =
      std::chrono::duration_cast<Clock::duration>(std::chrono::milliseconds(5)).count();
  const std::function<bool()>& keep_going_;
  const char* stage_;
  mutable std::atomic<Clock::rep> last_{0};
};

}  // namespace meshmorph::detail
