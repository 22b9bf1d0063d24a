#include "cli.hpp"
#include "run_herd.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>

namespace herd::cli {
namespace {

using test_support::Outcome;
using test_support::run_herd;

TEST(Cli, HelpListsEveryCommand) {
  Outcome result = run_herd({"--help"});
  EXPECT_EQ(result.status, 0);
  EXPECT_NE(result.out.find("usage: herd COMMAND"), std::string::npos);
  for (const Command& command : commands()) {
    EXPECT_NE(result.out.find(std::string(command.name)), std::string::npos) << command.name;
  }
  EXPECT_TRUE(result.err.empty());
}

TEST(Cli, NoArgumentsPrintsHelp) { EXPECT_EQ(run_herd({}).status, 0); }

TEST(Cli, VersionPrintsProjectVersion) {
  Outcome result = run_herd({"--version"});
  EXPECT_EQ(result.status, 0);
  EXPECT_EQ(result.out.rfind("herd ", 0), 0u);
}

TEST(Cli, UnknownCommandIsOneLineAndExitTwo) {
  Outcome result = run_herd({"gallop"});
  EXPECT_EQ(result.status, 2);
  EXPECT_EQ(result.err, "herd: unknown command 'gallop' (see 'herd --help')\n");
  EXPECT_TRUE(result.out.empty());
}

TEST(Cli, UnknownGlobalFlagIsOneLineAndExitTwo) {
  Outcome result = run_herd({"--gallop"});
  EXPECT_EQ(result.status, 2);
  EXPECT_EQ(result.err, "herd: unknown option '--gallop' (see 'herd --help')\n");
}

const OptionSpec test_options[] = {
    {"--count", "N", "how many"},
    {"--out", "DIR", "where"},
    {"--headless", "", "no window"},
    {"--rate", "R", "how fast"},
};

ParsedArgs parse(std::vector<std::string> args, std::size_t max_positional = 0) {
  return parse_args("test", test_options, args, max_positional);
}

TEST(ParseArgs, ValuesFlagsAndPositionals) {
  ParsedArgs args = parse({"--count", "3", "--headless", "--out=frames", "model.glb"}, 1);
  EXPECT_TRUE(args.has("--headless"));
  EXPECT_FALSE(args.has("--rate"));
  EXPECT_EQ(args.integer("--count", 1, 1, 10), 3);
  EXPECT_EQ(args.required("--out"), "frames");
  EXPECT_EQ(args.number("--rate", 2.5, 0, 10), 2.5);
  ASSERT_EQ(args.positional.size(), 1u);
  EXPECT_EQ(args.positional[0], "model.glb");
}

// Found by the CLI fuzz target: an argument with a newline, echoed in the error, made it two
// lines. Control characters are written as escapes.
TEST(ParseArgs, AnErrorEchoingControlCharactersStaysOneLine) {
  try {
    (void)parse({"----frames\n--horses", "6"});
    FAIL() << "an unknown option must be refused";
  } catch (const UsageError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find("----frames\\n--horses"), std::string::npos) << message;
  }
  EXPECT_EQ(std::string(UsageError("a\tb\x01"
                                   "c")
                            .what()),
            "a\\tb\\x01c");
  Outcome result = run_herd({"parade", "--size", "12\nx4"});
  EXPECT_EQ(result.status, 2);
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
}

TEST(ParseArgs, RejectsBadCommandLines) {
  EXPECT_THROW(parse({"--speed", "3"}), UsageError);                  // unknown option
  EXPECT_THROW(parse({"--count"}), UsageError);                       // missing value
  EXPECT_THROW(parse({"--count", "1", "--count", "2"}), UsageError);  // given twice
  EXPECT_THROW(parse({"--headless=yes"}), UsageError);                // flag with a value
  EXPECT_THROW(parse({"extra"}), UsageError);                         // no positionals allowed
  EXPECT_THROW((void)parse({}).required("--out"), UsageError);
}

TEST(ParseArgs, RejectsOutOfRangeAndMalformedNumbers) {
  EXPECT_THROW((void)parse({"--count", "0"}).integer("--count", 1, 1, 10), UsageError);
  EXPECT_THROW((void)parse({"--count", "11"}).integer("--count", 1, 1, 10), UsageError);
  EXPECT_THROW((void)parse({"--count", "3x"}).integer("--count", 1, 1, 10), UsageError);
  EXPECT_THROW((void)parse({"--rate", "nan"}).number("--rate", 1, 0, 10), UsageError);
  try {
    (void)parse({"--count", "many"}).integer("--count", 1, 1, 10);
    FAIL();
  } catch (const UsageError& error) {
    EXPECT_STREQ(error.what(), "--count: expected an integer from 1 to 10, got 'many'");
  }
}

}  // namespace
}  // namespace herd::cli
