#pragma once
// Calls a Python progress callback from native code: takes the GIL for the call, turns a false
// answer into a cancel, and keeps an exception the callback raised so it can be re-raised as is.

#include <pybind11/pybind11.h>

#include <exception>
#include <functional>
#include <string>

namespace meshmorph::python {

class PythonProgress {
 public:
  explicit PythonProgress(pybind11::object callback) : callback_(std::move(callback)) {}

  // progress(fraction) for the simplifier, progress(fraction, stage) for the morph.
  template <typename... Args>
  std::function<bool(double, const Args&...)> as_function() {
    if (callback_.is_none()) return {};
    return [this](double fraction, const Args&... more) {
      pybind11::gil_scoped_acquire gil;
      try {
        const pybind11::object answer = callback_(fraction, more...);
        return answer.is_none() || answer.cast<bool>();
      } catch (pybind11::error_already_set&) {
        raised_ = std::current_exception();
        return false;
      }
    };
  }

  void rethrow_if_raised() const {
    if (raised_) std::rethrow_exception(raised_);
  }

 private:
  pybind11::object callback_;
  std::exception_ptr raised_;
};

}  // namespace meshmorph::python
