// The table of `herd` subcommands. Each command lives in its own command_NAME.cpp and
// exposes a `const Command& NAME_command()` declared in commands.hpp; add it here to plug it in.
#include <vector>

#include "commands.hpp"

namespace herd::cli {

std::span<const Command> commands() {
  static const std::vector<Command> table = {
      horse_command(), info_command(), vary_command(), parade_command(), soak_command(), studio_command(),
  };
  return table;
}

}  // namespace herd::cli
