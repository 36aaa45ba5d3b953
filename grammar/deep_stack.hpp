#pragma once
// Runs work on a thread with a large stack of its own.
//
// The Spirit X3 parser recurses through about ten rules per bracket level. An optimised
// build needs 2–4 KiB of stack per level, a sanitizer build up to 32 KiB, so 512 levels
// (max_bracket_depth) would not fit the usual 8 MiB main-thread stack under AddressSanitizer.
// parse_program therefore parses on a thread with deep_stack_bytes of stack, and the limits
// of grammar/limits.hpp keep the depth bounded on any build.

#include <cstddef>
#include <functional>

namespace passplan::grammar {

// Enough for max_bracket_depth levels with four times headroom on a sanitizer build. Only
// the pages actually touched are committed.
inline constexpr std::size_t deep_stack_bytes = std::size_t(64) << 20;

// Calls `work` on a new thread with deep_stack_bytes of stack and waits for it. An exception
// thrown by `work` is rethrown in the calling thread.
void run_on_deep_stack(const std::function<void()>& work);

} // namespace passplan::grammar
