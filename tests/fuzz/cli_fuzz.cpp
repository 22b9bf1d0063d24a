// Fuzz target: the command line of each `herd` command, parsed as the command parses it before it
// runs: parse_args against the command's option specs, every option read as an integer and as a
// number, --mask-scale, --coat-format, --size and --texture-budget's plan. The input is the command's index (first byte) and its
// arguments, separated by NUL bytes. A bad line must be a UsageError of one line.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "cli.hpp"
#include "coat_memory.hpp"
#include "parade.hpp"

namespace {

void expect_one_line(const std::string& message) {
  if (message.empty() || message.find('\n') != std::string::npos) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace herd::cli;
  const std::span<const Command> all = commands();
  if (size == 0 || all.empty()) return 0;
  const Command& command = all[data[0] % all.size()];
  std::vector<std::string> args;
  std::string arg;
  for (std::size_t i = 1; i < size; ++i) {
    if (data[i] == 0) {
      args.push_back(arg);
      arg.clear();
    } else {
      arg.push_back(char(data[i]));
    }
  }
  if (size > 1) args.push_back(arg);
  try {
    const ParsedArgs parsed = parse_args(command.name, command.options, args, command.max_positional);
    for (const OptionSpec& option : command.options) {
      if (option.value_name.empty()) {
        (void)parsed.has(option.name);
        continue;
      }
      try {
        (void)parsed.integer(option.name, 0, std::numeric_limits<std::int64_t>::min(),
                             std::numeric_limits<std::int64_t>::max());
      } catch (const UsageError& error) {
        expect_one_line(error.what());
      }
      try {
        (void)parsed.number(option.name, 0.0, -1e300, 1e300);
      } catch (const UsageError& error) {
        expect_one_line(error.what());
      }
      if (option.name == "--size") {
        if (auto value = parsed.value(option.name)) {
          // As the parade command reports it: a UsageError of the parse's message.
          auto frame = herd::scenes::parse_frame_size(*value);
          if (!frame) expect_one_line(UsageError("--size: " + frame.error().message).what());
        }
      }
    }
    (void)mask_scale(parsed);
    (void)coat_format(parsed);
    if (auto budget = parsed.value("--texture-budget")) {
      // As the parade command checks it: the plan of a budget in MiB, an Error of one line.
      const double mib = parsed.number("--texture-budget", 512.0, 0.0, 1024.0 * 1024.0);
      auto coats = herd::scenes::plan_parade_coats(herd::scenes::auto_texture_size, 9,
                                                   static_cast<std::uint64_t>(mib * 1024.0 * 1024.0),
                                                   coat_format(parsed));
      if (!coats) expect_one_line(coats.error().message);
    }
  } catch (const UsageError& error) {
    expect_one_line(error.what());
  }
  return 0;
}
