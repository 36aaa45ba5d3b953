#include "support/atomic_file.hpp"

#include "support/diagnostic.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace passplan {

static std::string temporary_beside(const std::string& path) {
    std::filesystem::path target(path);
    std::string name = "." + target.filename().string() + ".tmp" + std::to_string(::getpid());
    return (target.parent_path() / name).string();
}

PendingFile::PendingFile(std::string path) : path_(std::move(path)), temporary_(temporary_beside(path_)) {}

PendingFile::~PendingFile() {
    if (!committed_) std::remove(temporary_.c_str());
}

void PendingFile::commit() {
    if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
        std::string reason = std::strerror(errno);
        std::remove(temporary_.c_str());
        throw InputError(path_ + ": cannot write: " + reason);
    }
    committed_ = true;
}

void write_file_atomically(const std::string& path, std::string_view content) {
    PendingFile pending(path);
    {
        std::ofstream out(pending.temporary_path(), std::ios::binary | std::ios::trunc);
        if (!out) throw InputError(path + ": cannot write: " + std::strerror(errno));
        out.write(content.data(), std::streamsize(content.size()));
        out.flush();
        if (!out) throw InputError(path + ": cannot write: " + std::strerror(errno));
    }
    pending.commit();
}

std::string read_file(const std::string& path) {
    std::error_code error;
    if (std::filesystem::is_directory(path, error)) throw InputError(path + ": is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot read: " + std::strerror(errno));
    std::ostringstream content;
    content << in.rdbuf();
    return content.str();
}

} // namespace passplan
