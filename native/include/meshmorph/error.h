#pragma once
// The library's error types. Every precondition failure throws one of these with a sentence a user
// understands; the CLI turns them into one-line messages and exit codes, the Python module into
// exception classes of its own.

#include <sstream>
#include <stdexcept>
#include <string>

namespace meshmorph {

// Base of all library errors.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file could not be opened, parsed or written.
class IoError : public Error {
 public:
  using Error::Error;
};

// The mesh is of a kind the pipeline does not accept (wrong topology, broken geometry, bad indices).
class InvalidMeshError : public Error {
 public:
  using Error::Error;
};

// Feature pairs that cannot be used: out of range, repeated, or not alignable without folding.
class InvalidPairsError : public Error {
 public:
  using Error::Error;
};

// A progress callback asked to stop.
class CancelledError : public Error {
 public:
  using Error::Error;
};

namespace detail {
template <typename... Parts>
std::string concat(const Parts&... parts) {
  std::ostringstream out;
  (out << ... << parts);
  return out.str();
}
}  // namespace detail

}  // namespace meshmorph

// Throws ErrorType with the streamed message parts when the condition fails.
#define MESHMORPH_REQUIRE(condition, ErrorType, ...)                  \
  do {                                                                 \
    if (!(condition)) throw ErrorType(::meshmorph::detail::concat(__VA_ARGS__)); \
  } while (false)
