// Files across every command: outputs appear all together or not at all, write errors (a
// full disk, a file size limit, standard output) exit 2 with the file named, devices are
// written in place, an input is never overwritten, no temporary is left behind, and inputs
// that are not regular files are refused instead of read without end.

#include "support/input_file.hpp"
#include "support/output_files.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <sys/stat.h>

namespace passplan::cli {
namespace {

using passplan::testing::CommandResult;
using passplan::testing::run_passplan;
using passplan::testing::run_shell;
using passplan::testing::files_in;
using passplan::testing::scratch_directory;
using passplan::testing::shell_quote;

const std::string noise_pairs = " -b A=noise:1 -b B=noise:2 -s 128x128";


// A one-object scene in `folder`/s.json whose texture A is `source`.
std::string write_scene(const std::string& folder, const std::string& source) {
    const std::string path = folder + "/s.json";
    write_file_atomically(path, R"({"passplan_scene": 1, "framebuffer": {"size": "8x8"}, "target": "gles11",
  "textures": {"A": {"source": ")" + source + R"(", "size": "8x8"}},
  "objects": [{"name": "quad", "material": "A", "rect": [0, 0, 8, 8]}]})");
    return path;
}

bool is_character_device(const char* path) {
    struct stat status {};
    return ::stat(path, &status) == 0 && S_ISCHR(status.st_mode);
}

// --- write errors ---------------------------------------------------------------------------

TEST(FileSafety, AFileSizeLimitFailsEveryImageFormatAndLeavesNothing) {
    for (const std::string extension : {"png", "tga", "bmp", "jpg", "tif", "ppm", "exr"}) {
        const std::string folder = scratch_directory("fsize-" + extension);
        const std::string out = folder + "/out." + extension;
        const CommandResult result =
            run_shell("ulimit -f 4; \"$PASSPLAN\" run AB" + noise_pairs + " -o " + shell_quote(out) + " </dev/null");
        EXPECT_EQ(result.exit_status, 2) << extension;
        EXPECT_EQ(result.err, "passplan: error: " + out + ": cannot write: File too large\n");
        EXPECT_EQ(result.out, "") << "nothing claims the file was written";
        EXPECT_TRUE(files_in(folder).empty()) << extension;
    }
}

// A real full disk: a small tmpfs in a private mount namespace, where the system allows one.
TEST(FileSafety, AFullDiskFailsRunAndRenderAndLeavesNothing) {
    const std::string folder = scratch_directory("full-disk");
    const std::string disk = folder + "/disk";
    std::filesystem::create_directory(disk);
    const std::string scene = write_scene(folder, "noise:3");
    // The 128x128 noise PNG does not fit in 32 KiB; the 8x8 TGA does, once the disk is full.
    const std::string script =
        "mount -t tmpfs -o size=32k tmpfs " + shell_quote(disk) + " || exit 77\n" +
        "\"$PASSPLAN\" run AB" + noise_pairs + " -o " + shell_quote(disk + "/out.png") + " --report " +
        shell_quote(disk + "/r.json") + " </dev/null; echo run=$?\n" +
        "head -c 40000 /dev/urandom > " + shell_quote(disk + "/fill") + " 2>/dev/null\n" +
        "\"$PASSPLAN\" render " + shell_quote(scene) + " -o " + shell_quote(disk + "/big.tga") +
        " </dev/null; echo render=$?\n" +
        "ls -A " + shell_quote(disk) + "; echo listed";
    if (run_shell("unshare -rm true 2>/dev/null").exit_status != 0)
        GTEST_SKIP() << "no private mount namespace here (unshare -rm)";
    const CommandResult result = run_shell("unshare -rm sh -c " + shell_quote(script));
    if (result.exit_status == 77) GTEST_SKIP() << "tmpfs cannot be mounted here";
    EXPECT_EQ(result.out, "run=2\nrender=2\nfill\nlisted\n");
    EXPECT_NE(result.err.find(disk + "/out.png: cannot write: No space left on device"), std::string::npos) << result.err;
    EXPECT_NE(result.err.find(disk + "/big.tga: cannot write: No space left on device"), std::string::npos) << result.err;
}

TEST(FileSafety, DeviceNodesAreWrittenInPlace) {
    const CommandResult discarded = run_passplan("run AB" + noise_pairs + " -o /dev/null --report /dev/null -q");
    EXPECT_EQ(discarded.exit_status, 0) << discarded.err;
    EXPECT_TRUE(is_character_device("/dev/null"));

    const CommandResult full = run_passplan("run AB" + noise_pairs + " -o /dev/full");
    EXPECT_EQ(full.exit_status, 2);
    EXPECT_EQ(full.err, "passplan: error: /dev/full: cannot write: No space left on device\n");
    EXPECT_TRUE(is_character_device("/dev/full"));

    // An image to a pipe, without an extension to name its format, is a PNG.
    const CommandResult piped = run_shell("\"$PASSPLAN\" run AB" + noise_pairs + " -q -o /dev/stdout | head -c 8 | od -An -tx1");
    EXPECT_EQ(piped.exit_status, 0);
    EXPECT_EQ(piped.out, " 89 50 4e 47 0d 0a 1a 0a\n");
}

TEST(FileSafety, WriteErrorsOnStandardOutputExit2) {
    for (const std::string command : {"parse AB", "compile AB", "compile AB --format json"}) {
        const CommandResult result = run_shell("\"$PASSPLAN\" " + command + " </dev/null >/dev/full");
        EXPECT_EQ(result.exit_status, 2) << command;
        EXPECT_EQ(result.err, "passplan: error: standard output: cannot write: No space left on device\n") << command;
    }
}

// --- inputs are never overwritten -----------------------------------------------------------

TEST(FileSafety, AnOutputThatIsAnInputIsRefused) {
    const std::string folder = scratch_directory("input-output");
    const std::string program = folder + "/p.pp";
    write_file_atomically(program, "A\n");
    const CommandResult compile = run_passplan("compile -f " + shell_quote(program) + " -o " + shell_quote(program));
    EXPECT_EQ(compile.exit_status, 2);
    EXPECT_EQ(compile.err, "passplan: error: " + program + ": is an input of this command; write the output to another file\n");
    EXPECT_EQ(read_file(program), "A\n");

    const CommandResult analyze = run_passplan("analyze -f " + shell_quote(program) + " --report " + shell_quote(program));
    EXPECT_EQ(analyze.exit_status, 2);
    EXPECT_EQ(read_file(program), "A\n");

    const std::string image = folder + "/img.png";
    ASSERT_EQ(run_passplan("run AB" + noise_pairs + " -q -o " + shell_quote(image)).exit_status, 0);
    const std::string before = read_file(image);
    const CommandResult run = run_passplan("run AB -b A=" + shell_quote(image) + " -b B=gradient:y -s 128x128 -o " + shell_quote(image));
    EXPECT_EQ(run.exit_status, 2);
    EXPECT_EQ(run.err, "passplan: error: " + image + ": is an input of this command; write the output to another file\n");
    EXPECT_EQ(read_file(image), before);

    // A program on standard input redirected from the file it would write.
    const CommandResult from_stdin =
        run_shell("\"$PASSPLAN\" compile -f - -o " + shell_quote(program) + " < " + shell_quote(program));
    EXPECT_EQ(from_stdin.exit_status, 2);
    EXPECT_EQ(read_file(program), "A\n");

    const std::string scene = write_scene(folder, "checker:2");
    const std::string scene_text = read_file(scene);
    const CommandResult render =
        run_passplan("render " + shell_quote(scene) + " -o " + shell_quote(folder + "/r.png") + " --report " + shell_quote(scene));
    EXPECT_EQ(render.exit_status, 2);
    EXPECT_EQ(render.err, "passplan: error: " + scene + ": is an input of this command; write the output to another file\n");
    EXPECT_EQ(read_file(scene), scene_text);
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"p.pp", "img.png", "s.json"}));
}

// --- all outputs or none --------------------------------------------------------------------

TEST(FileSafety, OneOutputThatCannotBeWrittenKeepsTheOthersFromAppearing) {
    const std::string folder = scratch_directory("partial");
    const std::string in = shell_quote(folder);
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"run AB" + noise_pairs + " -o " + in + "/out.png --report " + in + "/nodir/r.json", "nodir/r.json"},
        {"render " + shell_quote(write_scene(folder, "checker:2")) + " -o " + in + "/out.png --report " + in + "/nodir/r.json",
         "nodir/r.json"},
        {"bench --quick -q --report " + in + "/r.csv --plot " + in + "/nodir/p.svg", "nodir/p.svg"},
        {"stress --quick -q --max-passes 2 --report " + in + "/r.csv --plot " + in + "/nodir/p.svg", "nodir/p.svg"},
    };
    for (const auto& [arguments, failing] : cases) {
        const CommandResult result = run_passplan(arguments);
        EXPECT_EQ(result.exit_status, 2) << arguments;
        EXPECT_EQ(result.err, "passplan: error: " + folder + "/" + failing + ": no such folder '" + folder + "/nodir'\n")
            << arguments;
        EXPECT_EQ(files_in(folder), (std::set<std::string>{"s.json"})) << arguments;
    }
    // The report's name is a folder: the heat map beside it is not written either.
    std::filesystem::create_directory(folder + "/a.json");
    const CommandResult analyze = run_passplan("analyze AB --report " + in + "/a.json");
    EXPECT_EQ(analyze.exit_status, 2);
    EXPECT_EQ(analyze.err, "passplan: error: " + folder + "/a.json: is a directory\n");
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"s.json", "a.json"}));
}

TEST(FileSafety, TwoOutputsNamingOneFileAreRefused) {
    const std::string folder = scratch_directory("twice");
    const CommandResult result =
        run_passplan("bench --quick -q --report " + shell_quote(folder + "/r.svg") + " --plot " + shell_quote(folder + "/r.svg"));
    EXPECT_EQ(result.exit_status, 2);
    EXPECT_NE(result.err.find("is named by two outputs of this command"), std::string::npos) << result.err;
    EXPECT_TRUE(files_in(folder).empty());
}

// --- inputs that are not regular files ------------------------------------------------------

TEST(FileSafety, AFifoOrADeviceAsAnInputIsRefusedAtOnce) {
    const std::string folder = scratch_directory("fifo-inputs");
    const std::string fifo = folder + "/fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    ASSERT_EQ(::mkfifo((fifo + ".json").c_str(), 0600), 0);
    const std::string f = shell_quote(fifo);
    const std::string refused = fifo + ": is not a regular file (a FIFO)";
    for (const std::string& arguments :
         {"parse -f " + f, "compile -f " + f, "compile AB --target " + shell_quote(fifo + ".json"), "run --plan " + f,
          "run AB -b A=" + f + " -b B=gradient:y", "render " + f + " -o " + shell_quote(folder + "/r.png"), "bench --suite " + f}) {
        // timeout: a regression would block on the FIFO; 124 is timeout's status.
        const CommandResult result = run_shell("timeout 20 \"$PASSPLAN\" " + arguments + " </dev/null");
        EXPECT_EQ(result.exit_status, 2) << arguments;
        const std::string expected = arguments.find("--target") != std::string::npos ? fifo + ".json: is not a regular file (a FIFO)" : refused;
        EXPECT_NE(result.err.find(expected), std::string::npos) << arguments << "\n" << result.err;
    }
    const CommandResult zero = run_shell("timeout 20 \"$PASSPLAN\" run AB -b A=/dev/zero -b B=gradient:y </dev/null");
    EXPECT_EQ(zero.exit_status, 2);
    EXPECT_NE(zero.err.find("/dev/zero: is not a regular file (a character device)"), std::string::npos) << zero.err;
    const CommandResult zero_program = run_shell("timeout 20 \"$PASSPLAN\" parse -f /dev/zero </dev/null");
    EXPECT_EQ(zero_program.exit_status, 2);
    EXPECT_EQ(zero_program.err, "passplan: error: /dev/zero: is not a regular file (a character device)\n");
    const CommandResult folder_texture = run_passplan("run AB -b A=" + shell_quote(folder) + " -b B=gradient:y");
    EXPECT_EQ(folder_texture.exit_status, 2);
    EXPECT_NE(folder_texture.err.find(folder + ": is a directory"), std::string::npos) << folder_texture.err;
}

TEST(FileSafety, DashReadsTheProgramFromStandardInput) {
    const CommandResult parsed = run_shell("printf 'let x = A;\\nout = x*B;' | \"$PASSPLAN\" parse -f -");
    EXPECT_EQ(parsed.exit_status, 0) << parsed.err;
    EXPECT_EQ(parsed.out, "let x = A;\nout = (x * B);\n");
    const CommandResult located = run_shell("printf 'A +' | \"$PASSPLAN\" parse -f -");
    EXPECT_EQ(located.exit_status, 2);
    EXPECT_EQ(located.err.rfind("<stdin>:1:4: error:", 0), 0u) << located.err;
    const CommandResult endless = run_shell("timeout 20 \"$PASSPLAN\" parse -f - </dev/zero");
    EXPECT_EQ(endless.exit_status, 2);
    EXPECT_EQ(endless.err, "passplan: error: <stdin>: larger than the 64 MiB an input may have\n");
}

} // namespace
} // namespace passplan::cli
