#include "grammar/deep_stack.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>

namespace passplan::grammar {
namespace {

TEST(DeepStack, RunsTheWorkOnAnotherThreadAndWaits) {
    std::thread::id worker;
    run_on_deep_stack([&] { worker = std::this_thread::get_id(); });
    EXPECT_NE(worker, std::thread::id());
    EXPECT_NE(worker, std::this_thread::get_id());
}

TEST(DeepStack, RethrowsWhatTheWorkThrows) {
    EXPECT_THROW(run_on_deep_stack([] { throw std::invalid_argument("bad"); }),
                 std::invalid_argument);
}

// Recursion that needs far more than an 8 MiB main-thread stack: 16 MiB of frames.
int recurse(int levels) {
    volatile char frame[4096];
    frame[0] = char(levels);
    return levels == 0 ? frame[0] : recurse(levels - 1) + frame[0] - char(levels);
}

TEST(DeepStack, HoldsSixteenMebibytesOfFrames) {
    int result = -1;
    run_on_deep_stack([&] { result = recurse(4096); });
    EXPECT_EQ(result, 0);
}

} // namespace
} // namespace passplan::grammar
