// OutputFiles: every output of a commit appears whole, or none does; devices and FIFOs are
// written in place and never replaced; inputs, folders and duplicates are refused before
// anything is written; no temporary is left on any path.

#include "support/output_files.hpp"

#include "support/diagnostic.hpp"
#include "support/input_file.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <set>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace passplan {
namespace {

using passplan::testing::files_in;
using passplan::testing::scratch_directory;


std::string message_of(OutputFiles& outputs) {
    try {
        outputs.commit();
    } catch (const InputError& error) {
        return error.diagnostic().message;
    }
    return "";
}

TEST(OutputFiles, WritesEveryOutputAndNoTemporary) {
    const std::string folder = scratch_directory("outputs-all");
    OutputFiles outputs;
    outputs.add(folder + "/a.txt", "alpha\n");
    outputs.add(folder + "/b.txt", std::string(100000, 'b'));
    outputs.commit();
    EXPECT_EQ(read_file(folder + "/a.txt"), "alpha\n");
    EXPECT_EQ(read_file(folder + "/b.txt"), std::string(100000, 'b'));
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"a.txt", "b.txt"}));
}

TEST(OutputFiles, AMissingFolderForOneOutputWritesNone) {
    const std::string folder = scratch_directory("outputs-none");
    write_file_atomically(folder + "/kept.txt", "old\n");
    OutputFiles outputs;
    outputs.add(folder + "/kept.txt", "new\n");
    outputs.add(folder + "/new.txt", "new\n");
    outputs.add(folder + "/nodir/r.json", "{}\n");
    EXPECT_EQ(message_of(outputs), folder + "/nodir/r.json: no such folder '" + folder + "/nodir'");
    EXPECT_EQ(read_file(folder + "/kept.txt"), "old\n");
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"kept.txt"}));
}

TEST(OutputFiles, CheckDestinationRefusesBeforeAnyWork) {
    const std::string folder = scratch_directory("outputs-check");
    EXPECT_NO_THROW(OutputFiles::check_destination(folder + "/fresh.png"));
    EXPECT_THROW(OutputFiles::check_destination(folder), InputError);
    EXPECT_THROW(OutputFiles::check_destination(folder + "/nodir/x.png"), InputError);
    EXPECT_THROW(OutputFiles::check_destination(""), InputError);
    EXPECT_TRUE(files_in(folder).empty());
}

TEST(OutputFiles, AFileReadAsInputIsRefusedAndKept) {
    const std::string folder = scratch_directory("outputs-input");
    const std::string input = folder + "/p.pp";
    write_file_atomically(input, "A\n");
    ASSERT_EQ(read_file(input), "A\n");
    // By its name, through a symbolic link and through a hard link.
    std::filesystem::create_symlink("p.pp", folder + "/link.pp");
    std::filesystem::create_hard_link(input, folder + "/hard.pp");
    for (const std::string& name : {input, folder + "/link.pp", folder + "/hard.pp"}) {
        OutputFiles outputs;
        outputs.add(name, "clobbered\n");
        EXPECT_EQ(message_of(outputs), name + ": is an input of this command; write the output to another file");
    }
    EXPECT_EQ(read_file(input), "A\n");
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"p.pp", "link.pp", "hard.pp"}));
}

TEST(OutputFiles, TwoOutputsNamingOneFileAreRefused) {
    const std::string folder = scratch_directory("outputs-twice");
    OutputFiles outputs;
    outputs.add(folder + "/r.svg", "one");
    outputs.add(folder + "/./r.svg", "two");
    EXPECT_EQ(message_of(outputs), folder + "/./r.svg: is named by two outputs of this command (" + folder +
                                       "/r.svg and " + folder + "/./r.svg)");
    EXPECT_TRUE(files_in(folder).empty());
}

TEST(OutputFiles, ReplacingKeepsTheModeAndFollowsSymbolicLinks) {
    const std::string folder = scratch_directory("outputs-mode");
    const std::string real = folder + "/real.txt";
    write_file_atomically(real, "old\n");
    ASSERT_EQ(::chmod(real.c_str(), 0640), 0);
    std::filesystem::create_symlink("real.txt", folder + "/link.txt");
    write_file_atomically(folder + "/link.txt", "new\n");
    EXPECT_TRUE(std::filesystem::is_symlink(folder + "/link.txt"));
    EXPECT_EQ(read_file(real), "new\n");
    struct stat status {};
    ASSERT_EQ(::stat(real.c_str(), &status), 0);
    EXPECT_EQ(status.st_mode & 07777, 0640u);
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"real.txt", "link.txt"}));
}

TEST(OutputFiles, ANewFileGetsTheUmaskMode) {
    const std::string folder = scratch_directory("outputs-umask");
    const mode_t old_mask = ::umask(027);
    write_file_atomically(folder + "/f.txt", "x");
    ::umask(old_mask);
    struct stat status {};
    ASSERT_EQ(::stat((folder + "/f.txt").c_str(), &status), 0);
    EXPECT_EQ(status.st_mode & 07777, 0640u);
}

TEST(OutputFiles, DevicesAreWrittenInPlaceNeverReplaced) {
    write_file_atomically("/dev/null", "discarded");
    struct stat status {};
    ASSERT_EQ(::stat("/dev/null", &status), 0);
    EXPECT_TRUE(S_ISCHR(status.st_mode));

    if (::access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no writable /dev/full";
    const std::string folder = scratch_directory("outputs-full");
    OutputFiles outputs;
    outputs.add(folder + "/first.txt", "first");
    outputs.add("/dev/full", "nowhere");
    EXPECT_EQ(message_of(outputs), "/dev/full: cannot write: No space left on device");
    ASSERT_EQ(::stat("/dev/full", &status), 0);
    EXPECT_TRUE(S_ISCHR(status.st_mode));
    EXPECT_TRUE(files_in(folder).empty()); // the file staged beside it is gone too
}

TEST(OutputFiles, AFifoWithoutAReaderIsRefusedAtOnce) {
    const std::string folder = scratch_directory("outputs-fifo");
    const std::string fifo = folder + "/f.png";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    OutputFiles outputs;
    outputs.add(fifo, "bytes");
    EXPECT_EQ(message_of(outputs), fifo + ": cannot write: a FIFO with no reader");
    EXPECT_TRUE(std::filesystem::is_fifo(fifo));
}

TEST(OutputFiles, AFifoWithAReaderReceivesTheBytes) {
    const std::string folder = scratch_directory("outputs-fifo-read");
    const std::string fifo = folder + "/f.png";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string copy = folder + "/copy";
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        ::execl("/bin/sh", "sh", "-c", ("cat " + testing::shell_quote(fifo) + " > " + testing::shell_quote(copy)).c_str(),
                static_cast<char*>(nullptr));
        ::_exit(127);
    }
    // The reader opens the FIFO when it is scheduled; retry until it has.
    bool written = false;
    for (int attempt = 0; attempt < 500 && !written; ++attempt) {
        try {
            write_file_atomically(fifo, "through the pipe");
            written = true;
        } catch (const InputError&) {
            ::usleep(10000);
        }
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(written);
    EXPECT_EQ(read_file(copy), "through the pipe");
    EXPECT_TRUE(std::filesystem::is_fifo(fifo));
}

TEST(OutputFiles, AFileSizeLimitFailsTheWriteAndLeavesNothing) {
    const std::string folder = scratch_directory("outputs-fsize");
    // In a child, so that the limit does not reach the test process.
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        struct rlimit limit {4096, 4096};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        try {
            OutputFiles outputs;
            outputs.add(folder + "/small.txt", "fits");
            outputs.add(folder + "/big.txt", std::string(10000, 'x'));
            outputs.commit();
        } catch (const InputError& error) {
            ::_exit(error.diagnostic().message == folder + "/big.txt: cannot write: File too large" ? 2 : 3);
        }
        ::_exit(0);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2);
    EXPECT_TRUE(files_in(folder).empty());
}

TEST(OutputFiles, ASignalDuringTheCommitRemovesItsTemporaries) {
    const std::string folder = scratch_directory("outputs-signal");
    const std::string fifo = folder + "/pipe";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    // A reader that opens the FIFO and never reads: the in-place write blocks once the pipe
    // is full, after the temporary of the other output is written.
    const pid_t reader = ::fork();
    ASSERT_GE(reader, 0);
    if (reader == 0) {
        ::execl("/bin/sh", "sh", "-c", ("exec sleep 30 < " + testing::shell_quote(fifo)).c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    const pid_t writer = ::fork();
    ASSERT_GE(writer, 0);
    if (writer == 0) {
        for (int attempt = 0; attempt < 500; ++attempt) {
            try {
                OutputFiles outputs;
                outputs.add(folder + "/a.txt", "staged");
                outputs.add(fifo, std::string(std::size_t(4) << 20, 'x'));
                outputs.commit();
                ::_exit(0);
            } catch (const InputError&) {
                ::usleep(10000); // the reader has not opened the FIFO yet
            }
        }
        ::_exit(3);
    }
    bool staged = false;
    for (int attempt = 0; attempt < 500 && !staged; ++attempt) {
        for (const std::string& name : files_in(folder)) staged = staged || name.rfind(".a.txt.", 0) == 0;
        if (!staged) ::usleep(10000);
    }
    ::kill(writer, SIGTERM);
    int status = 0;
    ASSERT_EQ(::waitpid(writer, &status, 0), writer);
    ::kill(reader, SIGKILL);
    ::waitpid(reader, nullptr, 0);
    ASSERT_TRUE(staged);
    ASSERT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(WTERMSIG(status), SIGTERM);
    EXPECT_EQ(files_in(folder), (std::set<std::string>{"pipe"}));
}

} // namespace
} // namespace passplan
