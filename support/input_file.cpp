#include "support/input_file.hpp"

#include "support/diagnostic.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <mutex>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>
#include <vector>

namespace passplan {

namespace {

struct FileIdentity {
    unsigned long long device;
    unsigned long long inode;
    friend bool operator==(const FileIdentity&, const FileIdentity&) = default;
};

std::mutex inputs_mutex;
std::vector<FileIdentity> inputs_read;
bool standard_input_read = false;

void remember(const struct stat& status) {
    std::lock_guard lock(inputs_mutex);
    const FileIdentity identity{static_cast<unsigned long long>(status.st_dev),
                                static_cast<unsigned long long>(status.st_ino)};
    if (std::find(inputs_read.begin(), inputs_read.end(), identity) == inputs_read.end())
        inputs_read.push_back(identity);
}

// What a file that is not regular is, for the message.
const char* kind_of(mode_t mode) {
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a file";
}

void check_status(const std::string& path, const struct stat& status) {
    if (S_ISDIR(status.st_mode)) throw InputError(path + ": is a directory");
    if (!S_ISREG(status.st_mode)) throw InputError(path + ": is not a regular file (" + kind_of(status.st_mode) + ")");
}

std::string too_large(const std::string& path, std::size_t max_bytes) {
    return path + ": larger than the " + std::to_string(max_bytes >> 20) + " MiB an input may have";
}

// Reads `fd` to its end, at most `max_bytes`.
std::string read_all(int fd, const std::string& path, std::size_t max_bytes) {
    std::string content;
    char buffer[1 << 16];
    for (;;) {
        const ssize_t got = ::read(fd, buffer, sizeof buffer);
        if (got < 0) {
            if (errno == EINTR) continue;
            throw InputError(path + ": cannot read: " + std::strerror(errno));
        }
        if (got == 0) return content;
        if (content.size() + std::size_t(got) > max_bytes) throw InputError(too_large(path, max_bytes));
        content.append(buffer, std::size_t(got));
    }
}

std::string read_standard_input(std::size_t max_bytes) {
    {
        std::lock_guard lock(inputs_mutex);
        if (standard_input_read) throw InputError("-: standard input is already read by another input of this command");
        standard_input_read = true;
    }
    struct stat status {};
    if (::fstat(STDIN_FILENO, &status) == 0 && S_ISREG(status.st_mode)) remember(status);
    return read_all(STDIN_FILENO, "<stdin>", max_bytes);
}

// Closes a descriptor when it leaves scope.
struct FileDescriptor {
    int fd;
    ~FileDescriptor() {
        if (fd >= 0) ::close(fd);
    }
};

} // namespace

void check_input_file(const std::string& path) {
    struct stat status {};
    if (::stat(path.c_str(), &status) != 0) {
        if (errno == ENOENT || errno == ENOTDIR) throw InputError(path + ": no such file");
        throw InputError(path + ": cannot read: " + std::strerror(errno));
    }
    check_status(path, status);
    remember(status);
}

std::string read_file(const std::string& path, std::size_t max_bytes) {
    if (path == "-") return read_standard_input(max_bytes);
    check_input_file(path);
    // O_NONBLOCK: should the file have been swapped for a FIFO since the check, open does not
    // wait for a writer; the check below then refuses it.
    FileDescriptor file{::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK)};
    if (file.fd < 0) throw InputError(path + ": cannot read: " + std::strerror(errno));
    struct stat status {};
    if (::fstat(file.fd, &status) != 0) throw InputError(path + ": cannot read: " + std::strerror(errno));
    check_status(path, status);
    if (std::size_t(status.st_size) > max_bytes) throw InputError(too_large(path, max_bytes));
    return read_all(file.fd, path, max_bytes);
}

bool is_input_file(unsigned long long device, unsigned long long inode) {
    std::lock_guard lock(inputs_mutex);
    return std::find(inputs_read.begin(), inputs_read.end(), FileIdentity{device, inode}) != inputs_read.end();
}

} // namespace passplan
