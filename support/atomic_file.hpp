#pragma once
// Output files appear whole or not at all: content is written to a temporary file in the
// same folder and renamed over the destination, so a failed command leaves nothing behind.

#include <string>
#include <string_view>

namespace passplan {

// Writes `content` to `path` atomically. Throws InputError when the folder is not writable.
void write_file_atomically(const std::string& path, std::string_view content);

// A temporary path beside `path` (same folder, so rename() is atomic) for writers that need
// a file name, such as image libraries; call commit() to rename it into place. The
// destructor removes the temporary if commit() was not reached.
class PendingFile {
public:
    explicit PendingFile(std::string path);
    ~PendingFile();
    PendingFile(const PendingFile&) = delete;
    PendingFile& operator=(const PendingFile&) = delete;

    const std::string& temporary_path() const { return temporary_; }
    void commit();

private:
    std::string path_;
    std::string temporary_;
    bool committed_ = false;
};

// Reads a whole file; throws InputError naming the file when it cannot be read.
std::string read_file(const std::string& path);

} // namespace passplan
