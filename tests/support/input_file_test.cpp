// read_file and check_input_file: regular files are read whole; FIFOs, directories and
// devices are refused before they are opened; sizes are capped; inputs are remembered.

#include "support/input_file.hpp"

#include "support/diagnostic.hpp"
#include "support/output_files.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>

#include <string>
#include <sys/stat.h>

namespace passplan {
namespace {

using passplan::testing::scratch_directory;

std::string read_error(const std::string& path, std::size_t max_bytes = max_input_bytes) {
    try {
        read_file(path, max_bytes);
    } catch (const InputError& error) {
        return error.diagnostic().message;
    }
    return "";
}

TEST(InputFile, ReadsARegularFileWholeAndRemembersIt) {
    const std::string folder = scratch_directory("input-regular");
    const std::string path = folder + "/p.pp";
    const std::string content = std::string("A\0B", 3) + std::string(200000, 'x');
    write_file_atomically(path, content);
    EXPECT_EQ(read_file(path), content);
    struct stat status {};
    ASSERT_EQ(::stat(path.c_str(), &status), 0);
    EXPECT_TRUE(is_input_file(status.st_dev, status.st_ino));
}

TEST(InputFile, RefusesWhatIsNotARegularFile) {
    const std::string folder = scratch_directory("input-special");
    const std::string fifo = folder + "/fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(read_error(fifo), fifo + ": is not a regular file (a FIFO)");
    EXPECT_EQ(read_error(folder), folder + ": is a directory");
    EXPECT_EQ(read_error("/dev/zero"), "/dev/zero: is not a regular file (a character device)");
    EXPECT_EQ(read_error(folder + "/missing.json"), folder + "/missing.json: no such file");
    EXPECT_EQ(read_error(folder + "/fifo/below"), folder + "/fifo/below: no such file");
    EXPECT_THROW(check_input_file(fifo), InputError);
}

TEST(InputFile, RefusesAFileLargerThanTheLimit) {
    const std::string folder = scratch_directory("input-large");
    write_file_atomically(folder + "/big", std::string((3 << 20) + 1, ' '));
    EXPECT_EQ(read_error(folder + "/big", std::size_t(3) << 20), folder + "/big: larger than the 3 MiB an input may have");
    EXPECT_EQ(read_file(folder + "/big", std::size_t(4) << 20).size(), std::size_t(3 << 20) + 1);
}

} // namespace
} // namespace passplan
