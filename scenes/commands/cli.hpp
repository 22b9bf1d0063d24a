#pragma once
// Command-line plumbing shared by every `herd` subcommand: option specs, parsing, usage errors.

#include <cstdint>
#include <iosfwd>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "herd/render/coat_encoder.hpp"
#include "parade_options.hpp"

namespace herd::cli {

/// A bad command line; main() prints it as one line and exits with status 2.
class UsageError : public std::runtime_error {
 public:
  /// `message` as one line: control characters (what the user typed may be echoed in it) are
  /// written as escapes, \n, \t or \xNN.
  explicit UsageError(const std::string& message) : std::runtime_error(one_line(message)) {}
  explicit UsageError(const char* message) : UsageError(std::string(message)) {}

 private:
  static std::string one_line(const std::string& text);
};

/// One `--name [VALUE]` option. An empty value_name makes it a flag that takes no value.
struct OptionSpec {
  std::string_view name;
  std::string_view value_name;
  std::string_view help;
};

/// The options and positional arguments of one command line, checked against its specs.
class ParsedArgs {
 public:
  /// True when the flag or option was given.
  [[nodiscard]] bool has(std::string_view name) const;
  /// The option's value, or nullopt when it was not given.
  [[nodiscard]] std::optional<std::string> value(std::string_view name) const;
  /// The option's value, or UsageError naming the option when it was not given.
  [[nodiscard]] std::string required(std::string_view name) const;
  /// The option as an integer in [min, max], fallback when absent; UsageError otherwise.
  [[nodiscard]] std::int64_t integer(std::string_view name, std::int64_t fallback, std::int64_t min,
                                     std::int64_t max) const;
  /// The option as a number in [min, max], fallback when absent; UsageError otherwise.
  [[nodiscard]] double number(std::string_view name, double fallback, double min, double max) const;

  std::vector<std::string> positional;  ///< arguments that are not options, in order

 private:
  friend ParsedArgs parse_args(std::string_view, std::span<const OptionSpec>, std::span<const std::string>,
                               std::size_t);
  std::string command_;
  std::map<std::string, std::string, std::less<>> options_;
};

/// The commands that make coats share this option: procedural masks at 1/N of the coat's size.
inline constexpr OptionSpec mask_scale_option{
    "--mask-scale", "N",
    "procedural masks at 1/N of the coat size: 1 (default), 2 or 4; faster, softer edges"};
/// --mask-scale: 1, 2 or 4 (1 when absent); UsageError otherwise.
[[nodiscard]] int mask_scale(const ParsedArgs& args);

/// --coat-format, shared by the commands that make coats (parade and soak keep their live coats
/// in it; vary, which writes lossless PNG, reports the PSNR it would have).
inline constexpr OptionSpec coat_format_option{
    "--coat-format", "rgba8|bc1|bc7",
    "how a live horse keeps its coat: rgba8 (default, 5.6 MB at 1024px), bc1 (0.7 MB) or bc7 (1.4 MB)"};
/// --coat-format: rgba8 when absent; UsageError for another name.
[[nodiscard]] render::CoatFormat coat_format(const ParsedArgs& args);

/// --clip NAME, shared by the commands that walk a model.
inline constexpr OptionSpec clip_option{
    "--clip", "NAME",
    "the clip to walk (default: the recipe's, else the first named *walk*, else the first)"};

/// The value of a file or folder option (`what`: "file" or "folder", for the message); empty when
/// not given. A usage error when given empty ("--model: expected a file name").
[[nodiscard]] std::string path_option(const ParsedArgs& args, std::string_view name, std::string_view what = "file");

/// --size WxH (parade's frames, the studio's window): nullopt when not given; a usage error for
/// text that is no size or a size out of range (check_frame_size), found before anything is
/// allocated.
[[nodiscard]] std::optional<scenes::FrameSize> frame_size(const ParsedArgs& args);

/// The --clip value; empty when not given. A usage error when given empty.
[[nodiscard]] std::string clip_name(const ParsedArgs& args);

/// --no-foot-lock, shared by the commands that walk a model (anim::lock_walk).
inline constexpr OptionSpec no_foot_lock_option{
    "--no-foot-lock", "", "walk an in-place clip as authored, without holding its feet on the ground"};

/// Coat texture edges the commands take: powers of two, within what every GL 4.5 driver can
/// make (its largest texture is at least 16384), so no command asks the GPU.
inline constexpr int min_texture_size = 16;
inline constexpr int max_texture_size = 4096;
/// --texture-size: a power of two from min_texture_size to max_texture_size (fallback when
/// absent); UsageError otherwise. The one place a coat's size is checked before the variator.
[[nodiscard]] int texture_size(const ParsedArgs& args, int fallback);

/// Parses args against specs; at most max_positional positional arguments. Throws UsageError.
ParsedArgs parse_args(std::string_view command, std::span<const OptionSpec> specs,
                      std::span<const std::string> args, std::size_t max_positional);

/// One `herd` subcommand.
struct Command {
  std::string_view name;
  std::string_view summary;             ///< one line for `herd --help`
  std::string_view synopsis;            ///< positional part of the usage line, e.g. "FILE.glb"
  std::string_view description;         ///< paragraph for `herd NAME --help`
  std::span<const OptionSpec> options;  ///< without --help, which every command has
  std::size_t max_positional = 0;
  int (*run)(const ParsedArgs& args, std::ostream& out, std::ostream& err) = nullptr;
};

/// Every subcommand, in the order `herd --help` lists them.
std::span<const Command> commands();

/// Writes `herd NAME --help`.
void print_command_help(const Command& command, std::ostream& out);

/// The whole program: dispatch, --help, --version, errors to exit codes (0 ok, 1 failure, 2 usage).
int run(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace herd::cli
