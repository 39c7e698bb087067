#pragma once
// What every fuzz target enforces beyond "no crash" (ASan, UBSan) and "no hang" (libFuzzer's
// -timeout): the memory live during one call stays within a multiple of the input's size, and a
// refusal is one meshmorph::Error with a one-line message. Any breach aborts, which libFuzzer
// reports as a finding with the input saved.

#include <sanitizer/allocator_interface.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "meshmorph/error.h"

namespace meshmorph::fuzz {

// Bytes of heap a call may hold per input byte, plus a fixed allowance for small fixed tables
// (parsers, OpenMesh's reader registry). Readers keep a few copies of the text and a few arrays
// of 24-byte points per short line; 64 leaves room for that and none for a count taken on trust.
constexpr std::size_t kBytesPerInputByte = 64;
constexpr std::size_t kFixedAllowance = std::size_t{1} << 20;

inline std::atomic<bool> tracking{false};
inline std::atomic<long long> live{0};
inline std::atomic<long long> peak{0};

inline void on_malloc(const volatile void*, std::size_t size) {
  if (!tracking.load(std::memory_order_relaxed)) return;
  const long long now = live.fetch_add(static_cast<long long>(size)) + static_cast<long long>(size);
  long long seen = peak.load();
  while (now > seen && !peak.compare_exchange_weak(seen, now)) {
  }
}

inline void on_free(const volatile void* p) {
  if (!tracking.load(std::memory_order_relaxed) || p == nullptr) return;
  live.fetch_sub(static_cast<long long>(__sanitizer_get_allocated_size(const_cast<const void*>(p))));
}

[[noreturn]] inline void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "meshmorph fuzz finding: %s: %s\n", what, detail.c_str());
  std::abort();
}

// Runs `call` under the checks; `size` is the input's size in bytes.
template <typename Call>
void checked(std::size_t size, Call call) {
  static const bool installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free) != 0;
  (void)installed;
  live = 0;
  peak = 0;
  tracking = true;
  try {
    call();
  } catch (const meshmorph::Error& e) {
    tracking = false;
    const std::string message = e.what();
    if (message.empty() || message.find('\n') != std::string::npos || message.find('\r') != std::string::npos)
      finding("an error message that is not one line", message);
  } catch (const std::exception& e) {
    tracking = false;
    finding("an exception that is not a meshmorph::Error (the CLI would say 'internal error')", e.what());
  }
  tracking = false;
  const auto budget = static_cast<long long>(kBytesPerInputByte * size + kFixedAllowance);
  if (peak > budget)
    finding("memory beyond the bound", std::to_string(peak) + " bytes live for " + std::to_string(size) +
                                           " input bytes (bound " + std::to_string(budget) + ")");
}

}  // namespace meshmorph::fuzz
