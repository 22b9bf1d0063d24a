#include "cli.hpp"

#include <algorithm>
#include <charconv>
#include <ostream>

#include "version.hpp"

namespace herd::cli {

std::string UsageError::one_line(const std::string& text) {
  std::string line;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n') {
      line += "\\n";
    } else if (c == '\t') {
      line += "\\t";
    } else if (byte < 0x20 || byte == 0x7f) {
      static constexpr char hex[] = "0123456789abcdef";
      line += "\\x";
      line += hex[byte >> 4];
      line += hex[byte & 15];
    } else {
      line += c;
    }
  }
  return line;
}

namespace {

const OptionSpec* find_spec(std::span<const OptionSpec> specs, std::string_view name) {
  auto it = std::ranges::find(specs, name, &OptionSpec::name);
  return it == specs.end() ? nullptr : &*it;
}

const Command* find_command(std::string_view name) {
  auto all = commands();
  auto it = std::ranges::find(all, name, &Command::name);
  return it == all.end() ? nullptr : &*it;
}

void print_program_help(std::ostream& out) {
  out << "herd " << version_string << " — entity-component crowds with procedural variations\n\n"
      << "usage: herd COMMAND [OPTIONS]\n"
      << "       herd --help | --version\n\n"
      << "commands:\n";
  for (const Command& command : commands()) {
    out << "  " << command.name << std::string(10 - std::min<std::size_t>(command.name.size(), 9), ' ')
        << command.summary << '\n';
  }
  out << "\n'herd COMMAND --help' describes one command.\n";
}

}  // namespace

bool ParsedArgs::has(std::string_view name) const { return options_.contains(name); }

std::optional<std::string> ParsedArgs::value(std::string_view name) const {
  auto it = options_.find(name);
  if (it == options_.end()) return std::nullopt;
  return it->second;
}

std::string ParsedArgs::required(std::string_view name) const {
  auto found = value(name);
  if (!found) throw UsageError(std::string(name) + " is required");
  return *found;
}

std::int64_t ParsedArgs::integer(std::string_view name, std::int64_t fallback, std::int64_t min,
                                 std::int64_t max) const {
  auto text = value(name);
  if (!text) return fallback;
  std::int64_t parsed = 0;
  auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), parsed);
  if (error != std::errc{} || end != text->data() + text->size() || parsed < min || parsed > max) {
    throw UsageError(std::string(name) + ": expected an integer from " + std::to_string(min) + " to " +
                     std::to_string(max) + ", got '" + *text + "'");
  }
  return parsed;
}

std::string path_option(const ParsedArgs& args, std::string_view name, std::string_view what) {
  const auto text = args.value(name);
  if (!text) return {};
  if (text->empty()) throw UsageError(std::string(name) + ": expected a " + std::string(what) + " name");
  return std::string(*text);
}

std::optional<scenes::FrameSize> frame_size(const ParsedArgs& args) {
  const auto text = args.value("--size");
  if (!text) return std::nullopt;
  Result<scenes::FrameSize> parsed = scenes::parse_frame_size(*text);
  if (!parsed) throw UsageError("--size: " + parsed.error().message);
  if (Status fits = scenes::check_frame_size(*parsed); !fits) throw UsageError("--size: " + fits.error().message);
  return *parsed;
}

std::string clip_name(const ParsedArgs& args) {
  const auto text = args.value(clip_option.name);
  if (!text) return {};
  if (text->empty()) throw UsageError(std::string(clip_option.name) + ": expected a clip name");
  return std::string(*text);
}

render::CoatFormat coat_format(const ParsedArgs& args) {
  const auto text = args.value(coat_format_option.name);
  if (!text) return render::CoatFormat::rgba8;
  const std::optional<render::CoatFormat> format = render::coat_format_named(*text);
  if (!format) {
    throw UsageError(std::string(coat_format_option.name) + ": expected rgba8, bc1 or bc7, got '" + *text +
                     "'");
  }
  return *format;
}

int mask_scale(const ParsedArgs& args) {
  const auto text = args.value(mask_scale_option.name);
  if (!text) return 1;
  if (*text != "1" && *text != "2" && *text != "4") {
    throw UsageError(std::string(mask_scale_option.name) + ": expected 1, 2 or 4, got '" + *text + "'");
  }
  return (*text)[0] - '0';
}

int texture_size(const ParsedArgs& args, int fallback) {
  const auto text = args.value("--texture-size");
  if (!text) return fallback;
  int parsed = 0;
  auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), parsed);
  if (error != std::errc{} || end != text->data() + text->size() || parsed < min_texture_size ||
      parsed > max_texture_size || (parsed & (parsed - 1)) != 0) {
    throw UsageError("--texture-size: expected a power of two from " + std::to_string(min_texture_size) +
                     " to " + std::to_string(max_texture_size) + ", got '" + *text + "'");
  }
  return parsed;
}

double ParsedArgs::number(std::string_view name, double fallback, double min, double max) const {
  auto text = value(name);
  if (!text) return fallback;
  double parsed = 0;
  auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), parsed);
  if (error != std::errc{} || end != text->data() + text->size() || !(parsed >= min && parsed <= max)) {
    throw UsageError(std::string(name) + ": expected a number from " + std::to_string(min) + " to " +
                     std::to_string(max) + ", got '" + *text + "'");
  }
  return parsed;
}

ParsedArgs parse_args(std::string_view command, std::span<const OptionSpec> specs,
                      std::span<const std::string> args, std::size_t max_positional) {
  ParsedArgs parsed;
  parsed.command_ = command;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string_view arg = args[i];
    if (!arg.starts_with("--")) {
      if (parsed.positional.size() == max_positional) {
        throw UsageError("unexpected argument '" + std::string(arg) + "'");
      }
      parsed.positional.emplace_back(arg);
      continue;
    }
    // Both "--name value" and "--name=value" are accepted.
    std::string_view name = arg;
    std::optional<std::string> inline_value;
    if (auto eq = arg.find('='); eq != std::string_view::npos) {
      name = arg.substr(0, eq);
      inline_value = std::string(arg.substr(eq + 1));
    }
    const OptionSpec* spec = find_spec(specs, name);
    if (spec == nullptr) throw UsageError("unknown option '" + std::string(name) + "'");
    if (parsed.options_.contains(name)) throw UsageError(std::string(name) + " given twice");
    if (spec->value_name.empty()) {
      if (inline_value) throw UsageError(std::string(name) + " takes no value");
      parsed.options_.emplace(name, "");
    } else if (inline_value) {
      parsed.options_.emplace(name, *inline_value);
    } else {
      if (i + 1 == args.size())
        throw UsageError(std::string(name) + " needs a value " + std::string(spec->value_name));
      parsed.options_.emplace(name, args[++i]);
    }
  }
  return parsed;
}

void print_command_help(const Command& command, std::ostream& out) {
  out << "usage: herd " << command.name;
  if (!command.options.empty()) out << " [OPTIONS]";
  if (!command.synopsis.empty()) out << ' ' << command.synopsis;
  out << "\n\n" << command.description << "\n\noptions:\n";
  auto print_option = [&out](std::string_view name, std::string_view value_name, std::string_view help) {
    std::string left = "  ";
    left.append(name);
    if (!value_name.empty()) left.append(" ").append(value_name);
    out << left << std::string(left.size() < 24 ? 24 - left.size() : 1, ' ') << help << '\n';
  };
  for (const OptionSpec& spec : command.options) print_option(spec.name, spec.value_name, spec.help);
  print_option("--help", "", "show this help and exit");
}

int run(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_program_help(out);
    return 0;
  }
  if (args[0] == "--version") {
    out << "herd " << version_string << '\n';
    return 0;
  }
  const Command* command = find_command(args[0]);
  if (command == nullptr) {
    err << "herd: unknown " << (args[0].starts_with("-") ? "option" : "command") << " '" << args[0]
        << "' (see 'herd --help')\n";
    return 2;
  }
  auto rest = args.subspan(1);
  if (std::ranges::find(rest, "--help") != rest.end() || std::ranges::find(rest, "-h") != rest.end()) {
    print_command_help(*command, out);
    return 0;
  }
  try {
    ParsedArgs parsed = parse_args(command->name, command->options, rest, command->max_positional);
    return command->run(parsed, out, err);
  } catch (const UsageError& error) {
    err << "herd " << command->name << ": " << error.what() << " (see 'herd " << command->name
        << " --help')\n";
    return 2;
  } catch (const std::exception& error) {
    err << "herd " << command->name << ": " << error.what() << '\n';
    return 1;
  }
}

}  // namespace herd::cli
