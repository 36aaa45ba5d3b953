#include "support/output_files.hpp"

#include "support/diagnostic.hpp"
#include "support/input_file.hpp"

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <pthread.h>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace passplan {

namespace {

// --- temporaries a signal must not leave behind -------------------------------------------
//
// A fixed table that the handler reads without allocating: it unlinks every temporary of the
// commit in progress, then lets the signal do what it would have done.

constexpr int max_temporaries = 64;
char temporary_paths[max_temporaries][PATH_MAX];
volatile std::sig_atomic_t temporary_count = 0;

constexpr int cleaned_signals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE};

extern "C" void remove_temporaries_and_reraise(int signal_number) {
    for (int i = 0; i < temporary_count; ++i) ::unlink(temporary_paths[i]);
    temporary_count = 0;
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
}

// Installed once, and only where the program has not chosen a handler of its own. A file
// size limit (ulimit -f) then fails the write with EFBIG instead of killing the process
// with the temporary left behind.
void install_signal_handlers() {
    static std::once_flag once;
    std::call_once(once, [] {
        for (int signal_number : cleaned_signals) {
            struct sigaction current {};
            if (::sigaction(signal_number, nullptr, &current) == 0 && current.sa_handler == SIG_DFL) {
                struct sigaction action {};
                action.sa_handler = remove_temporaries_and_reraise;
                sigemptyset(&action.sa_mask);
                ::sigaction(signal_number, &action, nullptr);
            }
        }
        struct sigaction current {};
        if (::sigaction(SIGXFSZ, nullptr, &current) == 0 && current.sa_handler == SIG_DFL) std::signal(SIGXFSZ, SIG_IGN);
    });
}

void register_temporary(const std::string& path) {
    if (temporary_count >= max_temporaries) throw std::length_error("OutputFiles: more than 64 outputs in one commit");
    std::memcpy(temporary_paths[temporary_count], path.c_str(), path.size() + 1);
    std::atomic_signal_fence(std::memory_order_seq_cst);
    temporary_count = temporary_count + 1;
}

// Runs `run` with the cleaned signals blocked; a signal that arrived meanwhile is handled as
// they are unblocked, after `run` has registered what it created. errno is `run`'s.
template <class Run> auto with_cleaned_signals_blocked(Run run) {
    sigset_t cleaned, previous;
    sigemptyset(&cleaned);
    for (int signal_number : cleaned_signals) sigaddset(&cleaned, signal_number);
    ::pthread_sigmask(SIG_BLOCK, &cleaned, &previous);
    struct Restore {
        sigset_t* previous;
        ~Restore() {
            const int saved = errno;
            ::pthread_sigmask(SIG_SETMASK, previous, nullptr);
            errno = saved;
        }
    } restore{&previous};
    return run();
}

// --- destinations -------------------------------------------------------------------------

enum class Placement { Replace, InPlace };

struct Destination {
    std::string resolved; // the file written: symbolic links followed
    Placement placement = Placement::Replace;
    std::optional<struct stat> existing;
};

[[noreturn]] void refuse(const std::string& path, const std::string& why) { throw InputError(path + ": " + why); }

std::string cannot_write(int error) { return std::string("cannot write: ") + std::strerror(error); }

const char* kind_of(mode_t mode) {
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a file";
}

Destination examine(const std::string& path) {
    if (path.empty()) throw InputError("an output file name is empty");
    if (path.size() >= PATH_MAX - 16) refuse(path, "the file name is too long");
    Destination destination;
    struct stat status {};
    if (::stat(path.c_str(), &status) == 0) {
        if (S_ISDIR(status.st_mode)) refuse(path, "is a directory");
        if (S_ISCHR(status.st_mode) || S_ISFIFO(status.st_mode)) {
            destination.resolved = path;
            destination.placement = Placement::InPlace;
        } else if (S_ISREG(status.st_mode)) {
            if (is_input_file(static_cast<unsigned long long>(status.st_dev), static_cast<unsigned long long>(status.st_ino)))
                refuse(path, "is an input of this command; write the output to another file");
            std::error_code error;
            destination.resolved = std::filesystem::canonical(path, error).string();
            if (error) refuse(path, cannot_write(error.value()));
        } else {
            refuse(path, std::string("is not a regular file (") + kind_of(status.st_mode) + "); refused as an output");
        }
        destination.existing = status;
        return destination;
    }
    if (errno != ENOENT) refuse(path, cannot_write(errno));
    struct stat link {};
    if (::lstat(path.c_str(), &link) == 0) refuse(path, "is a symbolic link to a missing file");
    destination.resolved = path;
    std::filesystem::path folder = std::filesystem::path(path).parent_path();
    if (folder.empty()) folder = ".";
    struct stat folder_status {};
    if (::stat(folder.c_str(), &folder_status) != 0 || !S_ISDIR(folder_status.st_mode))
        refuse(path, "no such folder '" + folder.string() + "'");
    if (::access(folder.c_str(), W_OK) != 0) refuse(path, cannot_write(errno));
    return destination;
}

// Two outputs that would replace one file. A device may take several (/dev/null).
bool same_file(const Destination& a, const Destination& b) {
    if (a.placement == Placement::InPlace || b.placement == Placement::InPlace) return false;
    if (a.existing && b.existing) return a.existing->st_dev == b.existing->st_dev && a.existing->st_ino == b.existing->st_ino;
    if (a.existing || b.existing) return false;
    std::error_code error;
    return std::filesystem::weakly_canonical(a.resolved, error) == std::filesystem::weakly_canonical(b.resolved, error);
}

// --- writing ------------------------------------------------------------------------------

// Writes all of `content` to `fd`; returns 0 or the errno of the failure.
int write_all(int fd, std::string_view content) {
    while (!content.empty()) {
        const ssize_t wrote = ::write(fd, content.data(), content.size());
        if (wrote < 0) {
            if (errno == EINTR) continue;
            return errno;
        }
        content.remove_prefix(std::size_t(wrote));
    }
    return 0;
}

mode_t new_file_mode() {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    return 0666 & ~mask;
}

// A temporary beside the destination, written, flushed to disk and closed. Returns its path.
std::string write_temporary(const std::string& path, const Destination& destination, std::string_view content) {
    const std::filesystem::path target(destination.resolved);
    std::string name = (target.parent_path() / ("." + target.filename().string() + ".XXXXXX")).string();
    std::vector<char> pattern(name.begin(), name.end());
    pattern.push_back('\0');
    // The cleaned signals wait while the file is created and registered: one arriving in
    // between would find nothing to remove and leave the file behind.
    const int fd = with_cleaned_signals_blocked([&] {
        const int created = ::mkstemp(pattern.data());
        if (created < 0) return created;
        try {
            register_temporary(pattern.data());
        } catch (...) {
            ::close(created);
            ::unlink(pattern.data());
            throw;
        }
        return created;
    });
    if (fd < 0) refuse(path, cannot_write(errno));
    const std::string temporary(pattern.data());
    const mode_t mode = destination.existing ? (destination.existing->st_mode & 07777) : new_file_mode();
    int error = ::fchmod(fd, mode) != 0 ? errno : 0;
    if (!error) error = write_all(fd, content);
    if (!error && ::fsync(fd) != 0) error = errno;
    if (::close(fd) != 0 && !error) error = errno;
    if (error) {
        ::unlink(temporary.c_str());
        refuse(path, cannot_write(error));
    }
    return temporary;
}

void write_in_place(const std::string& path, std::string_view content) {
    // O_NONBLOCK so that a FIFO without a reader is refused instead of waited on.
    const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
        if (errno == ENXIO) refuse(path, "cannot write: a FIFO with no reader");
        refuse(path, cannot_write(errno));
    }
    const int flags = ::fcntl(fd, F_GETFL);
    int error = flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0 ? errno : 0;
    if (!error) error = write_all(fd, content);
    if (::close(fd) != 0 && !error) error = errno;
    if (error) refuse(path, cannot_write(error));
}

std::mutex commit_mutex;

} // namespace

void OutputFiles::check_destination(const std::string& path) { examine(path); }

void OutputFiles::add(std::string path, std::string content) { outputs_.push_back({std::move(path), std::move(content)}); }

void OutputFiles::commit() {
    std::vector<Destination> destinations;
    for (const Output& output : outputs_) {
        destinations.push_back(examine(output.path));
        for (std::size_t i = 0; i + 1 < destinations.size(); ++i)
            if (same_file(destinations[i], destinations.back()))
                refuse(output.path, "is named by two outputs of this command (" + outputs_[i].path + " and " + output.path + ")");
    }

    std::lock_guard lock(commit_mutex);
    install_signal_handlers();
    std::vector<std::string> temporaries(outputs_.size());
    auto remove_temporaries = [&] {
        for (const std::string& temporary : temporaries)
            if (!temporary.empty()) ::unlink(temporary.c_str());
        temporary_count = 0;
    };
    try {
        for (std::size_t i = 0; i < outputs_.size(); ++i)
            if (destinations[i].placement == Placement::Replace)
                temporaries[i] = write_temporary(outputs_[i].path, destinations[i], outputs_[i].content);
        for (std::size_t i = 0; i < outputs_.size(); ++i)
            if (destinations[i].placement == Placement::InPlace) write_in_place(outputs_[i].path, outputs_[i].content);
        for (std::size_t i = 0; i < outputs_.size(); ++i) {
            if (temporaries[i].empty()) continue;
            if (std::rename(temporaries[i].c_str(), destinations[i].resolved.c_str()) != 0)
                refuse(outputs_[i].path, cannot_write(errno));
            temporaries[i].clear();
        }
    } catch (...) {
        remove_temporaries();
        throw;
    }
    temporary_count = 0;
    outputs_.clear();
}

void write_file_atomically(const std::string& path, std::string_view content) {
    OutputFiles outputs;
    outputs.add(path, std::string(content));
    outputs.commit();
}

void flush_standard_output() {
    errno = 0;
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        const int error = errno;
        std::clearerr(stdout);
        throw InputError(std::string("standard output: cannot write: ") + (error ? std::strerror(error) : "write error"));
    }
}

} // namespace passplan
