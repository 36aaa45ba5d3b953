// The command itself: no command, an unknown one (with the nearest), and --version.

#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace passplan::cli {
namespace {

using passplan::testing::run_passplan;

const std::string commands = "(commands: parse, compile, run, analyze, bench, stress, render, check or target)\n";
const std::string hint = "Run 'passplan --help' for the commands and their flags.\n";

TEST(Main, AnUnknownCommandIsNamedWithTheCommands) {
    const auto unknown = run_passplan("frobnicate AB");
    EXPECT_EQ(unknown.exit_status, 2);
    EXPECT_EQ(unknown.out, "");
    EXPECT_EQ(unknown.err, "passplan: unknown command 'frobnicate' " + commands + hint);

    const auto misspelt = run_passplan("complie AB");
    EXPECT_EQ(misspelt.exit_status, 2);
    EXPECT_EQ(misspelt.err, "passplan: unknown command 'complie'; did you mean 'compile'? " + commands + hint);

    const auto none = run_passplan("");
    EXPECT_EQ(none.exit_status, 2);
    EXPECT_EQ(none.err, "passplan: no command given " + commands + hint);
}

TEST(Main, VersionAndHelpNeedNoCommand) {
    const auto version = run_passplan("--version");
    EXPECT_EQ(version.exit_status, 0);
    EXPECT_TRUE(std::regex_match(version.out, std::regex("[0-9]+\\.[0-9]+\\.[0-9]+\n"))) << version.out;
    const auto help = run_passplan("--help");
    EXPECT_EQ(help.exit_status, 0);
    EXPECT_NE(help.out.find("compile"), std::string::npos);
}

} // namespace
} // namespace passplan::cli
