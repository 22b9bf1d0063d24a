#pragma once
// Runs the `herd` front end in-process, as `herd ARGS...` would, and keeps what it printed.

#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"

namespace herd::cli::test_support {

/// Exit status and both streams of one run.
struct Outcome {
  int status;
  std::string out;
  std::string err;
};

/// Runs `herd` with `args` (the command line after the program name).
inline Outcome run_herd(const std::vector<std::string>& args) {
  std::ostringstream out;
  std::ostringstream err;
  const int status = run(args, out, err);
  return {status, out.str(), err.str()};
}

}  // namespace herd::cli::test_support
