#include "herd/render/log.hpp"

#include <cstdio>

namespace herd::render {

std::string_view to_string(LogLevel level) {
  switch (level) {
    case LogLevel::debug:
      return "debug";
    case LogLevel::info:
      return "info";
    case LogLevel::warning:
      return "warning";
    case LogLevel::error:
      return "error";
  }
  return "unknown";
}

void StderrLogger::log(LogLevel level, std::string_view message) {
  if (level < threshold_) return;
  const std::string_view name = to_string(level);
  // One fprintf per line so lines from several threads don't interleave.
  std::fprintf(stderr, "herd [%.*s] %.*s\n", static_cast<int>(name.size()), name.data(),
               static_cast<int>(message.size()), message.data());
}

void MemoryLogger::log(LogLevel level, std::string_view message) {
  const std::lock_guard lock(mutex_);
  entries_.push_back({level, std::string(message)});
}

std::vector<MemoryLogger::Entry> MemoryLogger::entries() const {
  const std::lock_guard lock(mutex_);
  return entries_;
}

std::size_t MemoryLogger::count(LogLevel level, std::string_view needle) const {
  const std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const Entry& entry : entries_) {
    if (entry.level >= level && entry.message.find(needle) != std::string::npos) ++n;
  }
  return n;
}

void MemoryLogger::clear() {
  const std::lock_guard lock(mutex_);
  entries_.clear();
}

}  // namespace herd::render
