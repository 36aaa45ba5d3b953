#pragma once
// Memory taken on the word of a request: a command works out what it would hold at once for
// the image size it was asked for, before it allocates any of it, and refuses a request
// beyond the limit with what it would take and what is allowed (exit status 2), rather than
// growing until the allocator fails.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace passplan {

// What a piece of work would hold at once, part by part.
class MemoryEstimate {
public:
    // Adds `bytes` for `what` ("the framebuffer", "2 textures"); nothing when bytes is 0.
    void add(std::string what, std::uint64_t bytes);
    std::uint64_t total() const;
    const std::vector<std::pair<std::string, std::uint64_t>>& parts() const { return parts_; }

private:
    std::vector<std::pair<std::string, std::uint64_t>> parts_;
};

// The most a command may hold: PASSPLAN_MEMORY_LIMIT (bytes, or with a K, M, G or T suffix
// in powers of 1024), else three quarters of the machine's physical memory. A malformed
// value is an InputError.
std::uint64_t memory_limit();

// Where the limit comes from, for messages: "3/4 of this machine's 23.4 GiB" or
// "PASSPLAN_MEMORY_LIMIT".
std::string memory_limit_source();

// Throws an InputError when `estimate` exceeds memory_limit():
//   run at 16384x16384 would take about 21.3 GiB (the framebuffer 2.0 GiB, ...), more than
//   the 17.6 GiB allowed (3/4 of this machine's 23.4 GiB; PASSPLAN_MEMORY_LIMIT sets another)
void check_memory(const MemoryEstimate& estimate, const std::string& work);

// "1.5 GiB", "640 KiB", "12 bytes".
std::string byte_size_text(std::uint64_t bytes);

} // namespace passplan
