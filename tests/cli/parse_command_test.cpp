// passplan parse: canonical text, JSON, files, and the exit status and message of each error.

#include "grammar/ast_json.hpp"
#include "grammar/parse.hpp"
#include "support/output_files.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>

namespace passplan::cli {
namespace {

using passplan::testing::run_passplan;
using passplan::testing::scratch_directory;
using passplan::testing::shell_quote;

TEST(ParseCommand, PrintsTheCanonicalForm) {
    auto result = run_passplan("parse " + shell_quote("AB + CD"));
    EXPECT_EQ(result.exit_status, 0);
    EXPECT_EQ(result.out, "((A * B) + (C * D))\n");
    EXPECT_EQ(result.err, "");
}

TEST(ParseCommand, ExpressionStartingWithMinusFollowsDoubleDash) {
    auto result = run_passplan("parse -- " + shell_quote("-A.a + 2B"));
    EXPECT_EQ(result.exit_status, 0);
    EXPECT_EQ(result.out, "((-A.a) + (2 * B))\n");
}

TEST(ParseCommand, MissingOperandExitsTwoWithTheDiagnostic) {
    auto result = run_passplan("parse " + shell_quote("A +"));
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_EQ(result.out, "");
    EXPECT_EQ(result.err, "<expr>:1:4: error: expected an operand after '+'\n"
                          "A +\n"
                          "   ^\n");
}

TEST(ParseCommand, ReadsAFileAndNamesItInDiagnostics) {
    std::string folder = scratch_directory("parse-command-file");
    std::string good = folder + "/shader.pp";
    write_file_atomically(
        good, "texture diffuse;\n// modulate\nlet lit = diffuse T1;\nout = lit + color;\n");
    auto result = run_passplan("parse -f " + shell_quote(good));
    EXPECT_EQ(result.exit_status, 0);
    EXPECT_EQ(result.out, "texture diffuse;\nlet lit = (diffuse * T1);\nout = (lit + color);\n");

    std::string bad = folder + "/bad.pp";
    write_file_atomically(bad, "let x = A;\nout = x $ B;\n");
    result = run_passplan("parse --file " + shell_quote(bad));
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_EQ(result.err, bad + ":2:9: error: unexpected character '$'\n"
                                "out = x $ B;\n"
                                "        ^\n");
}

TEST(ParseCommand, MissingFileIsACleanError) {
    std::string missing = scratch_directory("parse-command-missing") + "/absent.pp";
    auto result = run_passplan("parse -f " + shell_quote(missing));
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_EQ(result.out, "");
    EXPECT_EQ(result.err,
              "passplan: error: " + missing + ": no such file\n");
}

TEST(ParseCommand, JsonFormatPrintsTheAst) {
    std::string source = "let x = lerp(A, B, 0.5); out.rgb = x; out.a = A.a;";
    auto result = run_passplan("parse --format json " + shell_quote(source));
    EXPECT_EQ(result.exit_status, 0);
    EXPECT_EQ(result.out, grammar::program_to_json(grammar::parse_program(source)));
    EXPECT_EQ(result.out.substr(0, 44), "{\n  \"format\": \"passplan-ast\",\n  \"statements\"");
}

TEST(ParseCommand, TextIsTheDefaultFormat) {
    auto result = run_passplan("parse --format text " + shell_quote("A(B + C)"));
    EXPECT_EQ(result.exit_status, 0);
    EXPECT_EQ(result.out, "(A * (B + C))\n");
}

TEST(ParseCommand, UnknownFormatExitsTwo) {
    auto result = run_passplan("parse --format xml A");
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_EQ(result.out, "");
    EXPECT_NE(result.err.find("--format: xml not in {text,json}"), std::string::npos) << result.err;
}

TEST(ParseCommand, UnknownFlagExitsTwo) {
    auto result = run_passplan("parse --bogus A");
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_EQ(result.out, "");
    EXPECT_EQ(result.err, "passplan: The following argument was not expected: --bogus\n"
                          "Run 'passplan --help' for the commands and their flags.\n");
}

TEST(ParseCommand, NeedsExactlyOneSource) {
    auto neither = run_passplan("parse");
    EXPECT_EQ(neither.exit_status, 2);
    EXPECT_EQ(neither.err, "passplan: error: no expression given (pass one, or -f FILE)\n");

    std::string file = scratch_directory("parse-command-both") + "/a.pp";
    write_file_atomically(file, "A");
    auto both = run_passplan("parse A -f " + shell_quote(file));
    EXPECT_EQ(both.exit_status, 2);
    EXPECT_EQ(both.err, "passplan: error: give either an expression or -f FILE, not both\n");
}

TEST(ParseCommand, HelpListsTheFlags) {
    auto result = run_passplan("parse --help");
    EXPECT_EQ(result.exit_status, 0);
    EXPECT_NE(result.out.find("-f,--file"), std::string::npos) << result.out;
    EXPECT_NE(result.out.find("--format"), std::string::npos);
    EXPECT_NE(result.out.find("expression"), std::string::npos);
    EXPECT_NE(passplan::testing::run_passplan("--help").out.find("parse"), std::string::npos);
}

TEST(ParseCommand, DeepNestingFromAFileExitsTwoWithoutCrashing) {
    std::string file = scratch_directory("parse-command-deep") + "/deep.pp";
    write_file_atomically(file, std::string(100000, '(') + "A" + std::string(100000, ')'));
    auto result = run_passplan("parse -f " + shell_quote(file));
    EXPECT_EQ(result.exit_status, 2);
    std::string header = file + ":1:513: error: expression nests more than 512 brackets deep "
                                "(counting unary minuses and calls)\n";
    EXPECT_EQ(result.err.substr(0, header.size()), header);
}

TEST(ParseCommand, OversizedInputExitsTwo) {
    std::string file = scratch_directory("parse-command-large") + "/large.pp";
    write_file_atomically(file, std::string(1048577, ' '));
    auto result = run_passplan("parse -f " + shell_quote(file));
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_EQ(result.err, file + ": error: input is 1048577 bytes, more than the limit of 1048576 "
                                 "bytes (1 MiB)\n");
}

// Commands that read and write no image start without the image library (runtime/image_codec.hpp);
// the first image loads it.
TEST(ParseCommand, StartsWithoutTheImageLibrary) {
    using passplan::testing::run_shell;
    const auto parse = run_shell("LD_DEBUG=libs \"$PASSPLAN\" parse AB 2>&1 >/dev/null | grep -c 'libOpenImageIO.so'");
    EXPECT_EQ(parse.out, "0\n");
    const auto version = run_shell("LD_DEBUG=libs \"$PASSPLAN\" --version 2>&1 >/dev/null | grep -c 'libOpenImageIO.so'");
    EXPECT_EQ(version.out, "0\n");
    const std::string image = scratch_directory("parse-command-codec") + "/ab.png";
    const auto run = run_shell("LD_DEBUG=libs \"$PASSPLAN\" run AB -b A=gradient:x -b B=gradient:y -q -o " +
                               shell_quote(image) + " 2>&1 >/dev/null | grep -c 'calling init: .*libOpenImageIO.so'");
    EXPECT_EQ(run.out, "1\n");
}

} // namespace
} // namespace passplan::cli
