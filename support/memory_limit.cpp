#include "support/memory_limit.hpp"

#include "support/diagnostic.hpp"

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <unistd.h>

namespace passplan {

namespace {

std::uint64_t physical_memory() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page_size = ::sysconf(_SC_PAGESIZE);
    if (pages <= 0 || page_size <= 0) return std::numeric_limits<std::uint64_t>::max();
    return std::uint64_t(pages) * std::uint64_t(page_size);
}

// PASSPLAN_MEMORY_LIMIT's value in bytes.
std::uint64_t parse_limit(const std::string& text) {
    const std::string wrong = "PASSPLAN_MEMORY_LIMIT must be a number of bytes, with an optional K, M, G or T suffix (got '" +
                              text + "')";
    std::uint64_t value = 0;
    std::size_t i = 0;
    for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i) {
        if (value > (std::numeric_limits<std::uint64_t>::max() - 9) / 10) throw InputError(wrong);
        value = value * 10 + std::uint64_t(text[i] - '0');
    }
    if (i == 0) throw InputError(wrong);
    int shift = 0;
    if (i < text.size()) {
        const std::string suffixes = "KMGT";
        const std::size_t found = suffixes.find(char(text[i] & ~0x20));
        if (found == std::string::npos || i + 1 != text.size()) throw InputError(wrong);
        shift = 10 * int(found + 1);
    }
    if (shift > 0 && value > (std::numeric_limits<std::uint64_t>::max() >> shift)) throw InputError(wrong);
    if (value << shift == 0) throw InputError(wrong);
    return value << shift;
}

const char* limit_variable() { return std::getenv("PASSPLAN_MEMORY_LIMIT"); }

} // namespace

void MemoryEstimate::add(std::string what, std::uint64_t bytes) {
    if (bytes > 0) parts_.emplace_back(std::move(what), bytes);
}

std::uint64_t MemoryEstimate::total() const {
    std::uint64_t sum = 0;
    for (const auto& part : parts_) sum += part.second;
    return sum;
}

std::uint64_t memory_limit() {
    if (const char* variable = limit_variable(); variable && *variable) return parse_limit(variable);
    return physical_memory() / 4 * 3;
}

std::string memory_limit_source() {
    if (const char* variable = limit_variable(); variable && *variable) return "PASSPLAN_MEMORY_LIMIT";
    return "3/4 of this machine's " + byte_size_text(physical_memory()) + "; PASSPLAN_MEMORY_LIMIT sets another";
}

void check_memory(const MemoryEstimate& estimate, const std::string& work) {
    const std::uint64_t limit = memory_limit();
    if (estimate.total() <= limit) return;
    std::string parts;
    for (const auto& [what, bytes] : estimate.parts()) parts += (parts.empty() ? "" : ", ") + what + " " + byte_size_text(bytes);
    throw InputError(work + " would take about " + byte_size_text(estimate.total()) + " (" + parts + "), more than the " +
                     byte_size_text(limit) + " allowed (" + memory_limit_source() + ")");
}

std::string byte_size_text(std::uint64_t bytes) {
    if (bytes < 1024) return std::to_string(bytes) + (bytes == 1 ? " byte" : " bytes");
    static const char* const units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    double value = double(bytes) / 1024;
    int unit = 0;
    while (value >= 1024 && unit < 5) value /= 1024, ++unit;
    char text[32];
    std::snprintf(text, sizeof text, "%.1f %s", value, units[unit]);
    return text;
}

} // namespace passplan
