// Fuzz target: a herd studio script from bytes, parsed (parse_studio_script) and run whole on a
// copy of the built-in recipe's state (check_studio_script: every set, drag, press, toggle and
// panel line). Errors must be one line naming the script. load_recipe lines are left out: they
// name files to read, which a fuzzer's input must not.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "studio_script.hpp"
#include "studio_state.hpp"

namespace {

void expect_one_line(const std::string& message) {
  if (message.rfind("fuzz.txt:", 0) != 0 || message.find('\n') != std::string::npos) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const herd::scenes::StudioState state = herd::scenes::StudioState::builtin(130).value();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto actions = herd::scenes::parse_studio_script(text, "fuzz.txt");
  if (!actions) {
    expect_one_line(actions.error().message);
    return 0;
  }
  std::vector<herd::scenes::ScriptAction> safe;
  for (herd::scenes::ScriptAction& action : *actions) {
    if (action.verb != herd::scenes::ScriptVerb::load_recipe) safe.push_back(std::move(action));
  }
  if (auto checked = herd::scenes::check_studio_script(state, safe, "fuzz.txt"); !checked) {
    expect_one_line(checked.error().message);
  }
  return 0;
}
