#include "progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ostream>

namespace herd::scenes {
namespace {

// Narrowest bar worth drawing; below it the line keeps the counts only.
constexpr int min_bar = 10;
// Columns kept for the elapsed time ("12:34 min") and for ", about 12:34 min left".
constexpr int time_room = 9;
constexpr int eta_room = 22;

std::string duration_text(double seconds) {
  char text[32];
  if (seconds < 60.0) {
    std::snprintf(text, sizeof text, "%.1f s", seconds);
  } else {
    const auto whole = static_cast<long long>(seconds + 0.5);
    std::snprintf(text, sizeof text, "%lld:%02lld min", whole / 60, whole % 60);
  }
  return text;
}

}  // namespace

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

int stderr_columns() {
  if (const char* columns = std::getenv("COLUMNS"); columns != nullptr) {
    int parsed = 0;
    const char* end = columns + std::char_traits<char>::length(columns);
    auto [at, error] = std::from_chars(columns, end, parsed);
    if (error == std::errc{} && at == end && parsed > 0) return parsed;
  }
  winsize size{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  return 80;
}

std::string progress_line(std::string_view label, std::size_t done, std::size_t total, double elapsed_seconds,
                          int columns) {
  done = std::min(done, total);
  const double fraction = total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total);
  char counts[64];
  const int digits = static_cast<int>(std::to_string(total).size());
  std::snprintf(counts, sizeof counts, " %*zu/%zu %3d%%", digits, done, total,
                static_cast<int>(fraction * 100.0));
  const std::string tail = std::string(counts) + "  " + duration_text(elapsed_seconds);
  std::string eta;
  if (done > 0 && done < total) {
    eta = ", about " + duration_text(elapsed_seconds / fraction - elapsed_seconds) + " left";
  }
  // One column is left free: writing the last one makes some terminals wrap. The estimate gets
  // a fixed room, so the bar keeps its width from the first step to the last.
  const int room = columns - 1 - static_cast<int>(label.size()) - 3;
  const int tail_room = static_cast<int>(std::strlen(counts)) + 2 + time_room;
  int bar = room - tail_room - eta_room;
  if (bar < min_bar) {
    eta.clear();
    bar = room - tail_room;
  }
  std::string line(label);
  if (bar >= min_bar) {
    const auto filled = static_cast<int>(fraction * bar);
    line += " [" + std::string(static_cast<std::size_t>(filled), '#') +
            std::string(static_cast<std::size_t>(bar - filled), '-') + "]";
  }
  line += tail + eta;
  if (columns > 1 && line.size() > static_cast<std::size_t>(columns - 1)) {
    line.resize(static_cast<std::size_t>(columns - 1));
  }
  return line;
}

Progress::Progress(std::ostream& out, std::string label, std::size_t total, ProgressStyle style, int columns)
    : out_(out),
      label_(std::move(label)),
      total_(total),
      style_(style),
      columns_(columns),
      start_(std::chrono::steady_clock::now()) {
  if (style_ == ProgressStyle::terminal) draw();
}

Progress::~Progress() { finish(); }

void Progress::draw() {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // Carriage return, the bar, then erase whatever a longer previous line left on the right.
  out_ << '\r' << progress_line(label_, done_, total_, elapsed, columns_) << "\x1b[K" << std::flush;
}

void Progress::step(std::string_view note) {
  if (finished_) return;
  ++done_;
  switch (style_) {
    case ProgressStyle::terminal:
      draw();
      break;
    case ProgressStyle::plain:
      out_ << label_ << ' ' << done_ << '/' << total_;
      if (!note.empty()) out_ << ' ' << note;
      out_ << '\n' << std::flush;
      break;
    case ProgressStyle::none:
      break;
  }
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (style_ == ProgressStyle::terminal) out_ << '\n' << std::flush;
}

}  // namespace herd::scenes
