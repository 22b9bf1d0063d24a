#pragma once
// SIGINT and SIGTERM as a request to stop, for the scenes that run long (the parade, vary).

#include <csignal>

namespace herd::scenes {

/// Installs stop handlers for SIGINT and SIGTERM while it lives and puts the previous ones back.
class StopOnSignal {
 public:
  StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  ~StopOnSignal();
  /// True once either signal arrived.
  [[nodiscard]] bool stopped() const;

 private:
  void (*previous_int_)(int) = SIG_DFL;
  void (*previous_term_)(int) = SIG_DFL;
};

}  // namespace herd::scenes
