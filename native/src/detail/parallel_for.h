#pragma once
// Loops over [0, n) on the machine's cores, in contiguous blocks: for loops whose iterations only
// read shared data and write their own output slots (point location, distances).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <future>
#include <thread>
#include <vector>

namespace meshmorph::detail {

// Below this many iterations a loop runs on the calling thread: starting a thread costs more.
constexpr std::size_t kParallelMinimum = 4096;

// Runs block(begin, end) on contiguous blocks that cover [0, n), one block per core.
template <typename Block>
void parallel_blocks(std::size_t n, Block&& run) {
  const std::size_t threads = std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()),
                                                    std::max<std::size_t>(n / kParallelMinimum, 1));
  if (threads <= 1) return run(std::size_t{0}, n);
  std::vector<std::future<void>> blocks;
  const std::size_t block = (n + threads - 1) / threads;
  for (std::size_t t = 1; t < threads; ++t)
    blocks.push_back(std::async(std::launch::async, run, std::min(n, t * block), std::min(n, (t + 1) * block)));
  run(0, std::min(n, block));
  for (auto& b : blocks) b.get();  // rethrows a block's exception, after waiting for it
}

template <typename Body>
void parallel_for(std::size_t n, Body&& body) {
  parallel_blocks(n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) body(i);
  });
}

// parallel_for that stops early once keep_going says stop, for loops long enough that a cancel must
// not wait for them to end. keep_going is asked on the calling thread only (it may be a Python
// callback), about every 20 ms: inside its own block and then while it waits for the others; every
// block checks the shared flag before each iteration. Returns false when stopped: some iterations
// did not run, and the caller must throw away what the loop wrote.
template <typename Body>
bool parallel_for_while(std::size_t n, const std::function<bool()>& keep_going, Body&& body) {
  if (!keep_going) {
    parallel_for(n, body);
    return true;
  }
  using Clock = std::chrono::steady_clock;
  constexpr auto kAskEvery = std::chrono::milliseconds(20);
  std::atomic<bool> stop{false};
  auto asked = Clock::now();
  const auto ask = [&] {
    if (Clock::now() - asked < kAskEvery) return;
    asked = Clock::now();
    if (!keep_going()) stop = true;
  };
  const auto run = [&](std::size_t begin, std::size_t end, bool asks) {
    for (std::size_t i = begin; i < end; ++i) {
      if (asks && (i - begin) % 64 == 0) ask();
      if (stop.load(std::memory_order_relaxed)) return;
      body(i);
    }
  };
  const std::size_t threads = std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()),
                                                    std::max<std::size_t>(n / kParallelMinimum, 1));
  const std::size_t block = (n + threads - 1) / threads;
  std::vector<std::future<void>> blocks;
  for (std::size_t t = 1; t < threads; ++t)
    blocks.push_back(std::async(std::launch::async, run, std::min(n, t * block), std::min(n, (t + 1) * block), false));
  run(0, std::min(n, block), true);
  for (auto& b : blocks) {
    while (b.wait_for(kAskEvery) != std::future_status::ready)
      if (!stop) ask();
    b.get();
  }
  if (!stop) ask();
  return !stop;
}

}  // namespace meshmorph::detail
