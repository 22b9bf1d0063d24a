#pragma once
// Progress of a long command for people watching it: a bar redrawn in place on a terminal, one
// line per step otherwise (logs and pipes get readable text, no control characters).

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>

namespace herd::scenes {

/// How a Progress shows itself.
enum class ProgressStyle : std::uint8_t {
  terminal,  ///< one bar line, redrawn with a carriage return after every step
  plain,     ///< one line per step
  none,      ///< nothing
};

/// True when the process's standard error is a terminal.
[[nodiscard]] bool stderr_is_terminal();

/// Columns of the terminal on standard error (COLUMNS, then the tty's size, then 80).
[[nodiscard]] int stderr_columns();

/// The bar for `done` of `total` steps after `elapsed_seconds`, at most `columns` wide:
/// "LABEL [#####-----]  3/10  30%  4.2 s, about 9.8 s left". The bar shrinks to fit; below 20
/// columns only the counts remain.
[[nodiscard]] std::string progress_line(std::string_view label, std::size_t done, std::size_t total,
                                        double elapsed_seconds, int columns);

/// A report of `total` steps on a stream. Not copyable; the stream must outlive it.
class Progress {
 public:
  /// Shows the empty bar at once (terminal style).
  Progress(std::ostream& out, std::string label, std::size_t total, ProgressStyle style, int columns = 80);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  /// Calls finish().
  ~Progress();

  /// One more step done; `note` says what it was (plain style prints it after the count).
  void step(std::string_view note = {});
  /// Ends the report: the terminal bar gets its final newline. Idempotent.
  void finish();

  /// Steps done so far.
  [[nodiscard]] std::size_t done() const { return done_; }

 private:
  void draw();

  std::ostream& out_;
  std::string label_;
  std::size_t total_;
  ProgressStyle style_;
  int columns_;
  std::size_t done_ = 0;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace herd::scenes
