// Frames in the background (<passplan/frame_queue.hpp>): each frame's image and result are
// what execute gives, frames finish in submission order, the queue's copies let the caller
// change its inputs at once, an error reaches the frame's future, and the destructor waits.
#include <passplan/passplan.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <future>
#include <string>
#include <vector>

namespace passplan::api {
namespace {

Inputs noise_inputs(int seed) {
    Inputs inputs(96, 64);
    inputs.bind("A", "noise:" + std::to_string(seed)).bind("B", "gradient:x");
    inputs.bind("C", "noise:" + std::to_string(seed + 1)).bind("D", "gradient:y");
    return inputs;
}

TEST(FrameQueue, EveryFrameIsWhatExecuteGives) {
    const Program program = compile("AB + CD");
    for (int in_flight : {1, 2, 3}) {
        FrameQueue queue(in_flight);
        EXPECT_EQ(queue.frames_in_flight(), in_flight);
        constexpr int frames = 6;
        // Double buffering generalised: one output buffer per frame in flight, used in turn.
        std::vector<std::vector<std::uint8_t>> outputs(frames, std::vector<std::uint8_t>(96 * 64 * 4));
        std::vector<std::future<RunResult>> results;
        for (int frame = 0; frame < frames; ++frame) {
            Inputs inputs = noise_inputs(frame);
            results.push_back(queue.submit(program, inputs, outputs[std::size_t(frame)]));
            inputs.bind("A", "const:0,0,0"); // the queue has its own copy
        }
        for (int frame = 0; frame < frames; ++frame) {
            const RunResult result = results[std::size_t(frame)].get();
            std::vector<std::uint8_t> expected(96 * 64 * 4);
            const RunResult direct = execute(program, noise_inputs(frame), expected);
            EXPECT_EQ(outputs[std::size_t(frame)], expected) << "frame " << frame;
            EXPECT_EQ(result.counters.passes_run, direct.counters.passes_run);
            EXPECT_EQ(result.counters.fragments, direct.counters.fragments);
            ASSERT_TRUE(result.error && direct.error);
            EXPECT_EQ(result.error->max_lsb, direct.error->max_lsb);
        }
    }
}

TEST(FrameQueue, FramesFinishInSubmissionOrder) {
    const Program slow = compile("AB + CD");
    const Program fast = compile("A");
    FrameQueue queue(4);
    Inputs big(512, 512);
    big.bind("A", "noise:1").bind("B", "noise:2").bind("C", "noise:3").bind("D", "noise:4");
    Inputs small(4, 4);
    small.bind("A", "noise:5");
    std::vector<std::uint8_t> big_out(output_bytes(big)), small_out(output_bytes(small));
    auto first = queue.submit(slow, big, big_out);
    auto second = queue.submit(fast, small, small_out);
    second.wait();
    // The small frame was queued behind the big one, so the big one is done too.
    EXPECT_EQ(first.wait_for(std::chrono::seconds(0)), std::future_status::ready);
    EXPECT_EQ(first.get().counters.passes_run, 2);
}

TEST(FrameQueue, AFramesErrorReachesItsFutureAndTheQueueGoesOn) {
    const Program program = compile("AB");
    FrameQueue queue;
    Inputs unbound(8, 8);
    unbound.bind("A", "noise:1");
    std::vector<std::uint8_t> out(output_bytes(unbound));
    auto failing = queue.submit(program, unbound, out);
    EXPECT_THROW(failing.get(), InputError);
    Inputs bound = unbound;
    bound.bind("B", "noise:2");
    EXPECT_EQ(queue.submit(program, bound, out).get().counters.passes_run, 1);

    EXPECT_THROW(FrameQueue(0), InputError);
}

TEST(FrameQueue, WaitAllAndTheDestructorWaitForEveryFrame) {
    const Program program = compile("AB");
    Inputs inputs(128, 128);
    inputs.bind("A", "noise:1").bind("B", "noise:2");
    std::vector<std::uint8_t> expected(output_bytes(inputs));
    execute(program, inputs, expected);
    std::vector<std::uint8_t> first(output_bytes(inputs)), second(output_bytes(inputs));
    {
        FrameQueue queue;
        (void)queue.submit(program, inputs, first);
        queue.wait_all();
        EXPECT_EQ(first, expected);
        (void)queue.submit(program, inputs, second);
    } // the destructor waits for the second frame
    EXPECT_EQ(second, expected);
}

} // namespace
} // namespace passplan::api
