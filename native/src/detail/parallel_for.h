#pragma once
// Loops over [0, n) on the machine's cores, in contiguous blocks: for loops whose iterations only
// read shared data and write their own output slots (point location, distances).

#include <algorithm>
#include <cstddef>
#include <future>
#include <thread>
#include <vector>

namespace meshmorph::detail {

// Below this many iterations a loop runs on the calling thread: starting a thread costs more.
constexpr std::size_t kParallelMinimum = 512;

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

}  // namespace meshmorph::detail
