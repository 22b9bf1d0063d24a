#pragma once
// Where herd::render reports what it has to say (GL debug output, leaks, skipped operations):
// an injected Logger object, never a global.

#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace herd::render {

/// How much a log message matters.
enum class LogLevel : std::uint8_t { debug, info, warning, error };

/// "debug", "info", "warning" or "error".
[[nodiscard]] std::string_view to_string(LogLevel level);

/// Receives log messages; implementations must be callable from the thread that owns the GL
/// context (GL debug output arrives there, synchronously).
class Logger {
 public:
  virtual ~Logger() = default;
  /// One message, one line, no trailing newline.
  virtual void log(LogLevel level, std::string_view message) = 0;
};

/// Drops everything.
class NullLogger final : public Logger {
 public:
  void log(LogLevel, std::string_view) override {}
};

/// Writes "herd [level] message" lines to stderr for messages at or above a threshold.
class StderrLogger final : public Logger {
 public:
  explicit StderrLogger(LogLevel threshold = LogLevel::info) : threshold_(threshold) {}
  void log(LogLevel level, std::string_view message) override;

 private:
  LogLevel threshold_;
};

/// Keeps every message in memory (tests assert on them; tools print them later). Thread-safe.
class MemoryLogger final : public Logger {
 public:
  /// One recorded message.
  struct Entry {
    LogLevel level;
    std::string message;
  };
  void log(LogLevel level, std::string_view message) override;
  /// A copy of every message so far, oldest first.
  [[nodiscard]] std::vector<Entry> entries() const;
  /// How many messages at `level` or above contain `needle` (empty needle: all of them).
  [[nodiscard]] std::size_t count(LogLevel level, std::string_view needle = {}) const;
  /// Forgets every message.
  void clear();

 private:
  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
};

/// Sends every message to two loggers (e.g. stderr and a file or a MemoryLogger).
class TeeLogger final : public Logger {
 public:
  TeeLogger(Logger& first, Logger& second) : first_(first), second_(second) {}
  void log(LogLevel level, std::string_view message) override {
    first_.log(level, message);
    second_.log(level, message);
  }

 private:
  Logger& first_;
  Logger& second_;
};

}  // namespace herd::render
