#pragma once
// <passplan/frame_queue.hpp>: frames executed in the background, in the order they were
// submitted, so that a program prepares its next frame while this one runs (a frame's life
// cycle: submit, then wait).
//
//   api::FrameQueue queue;                       // two frames in flight
//   std::vector<std::uint8_t> front(bytes), back(bytes);
//   auto first = queue.submit(program, inputs_1, front);
//   auto second = queue.submit(program, inputs_2, back); // queued behind the first
//   api::RunResult result = first.get();         // front holds frame 1; frame 2 runs on
//
// With two output buffers used in turn (double buffering), the caller reads one frame's image
// while the next is drawn into the other.

#include <passplan/session.hpp>

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <span>
#include <thread>

namespace passplan::api {

class FrameQueue {
public:
    // At most `frames_in_flight` (≥ 1) frames queued or running; submit waits for room.
    explicit FrameQueue(int frames_in_flight = 2);
    // Waits for every submitted frame.
    ~FrameQueue();
    FrameQueue(const FrameQueue&) = delete;
    FrameQueue& operator=(const FrameQueue&) = delete;

    // Queues `program` on `inputs` into `rgba8_out` (as execute does) and returns at once,
    // or as soon as a frame ahead of it finishes when the queue is full. The queue keeps its
    // own copies of the program and the inputs (move them in to save the copy), so the caller
    // may change its own at once; `rgba8_out` must stay valid, and unread, until the future
    // is ready. An error of the frame (an InputError, say) is thrown by the future's get().
    std::future<RunResult> submit(Program program, Inputs inputs, std::span<std::uint8_t> rgba8_out,
                                  RunOptions options = {});

    // Waits until every frame submitted so far has finished.
    void wait_all();

    int frames_in_flight() const { return limit_; }

private:
    void work();

    const int limit_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<std::packaged_task<RunResult()>> queued_;
    int in_flight_ = 0; // queued or running
    bool stopping_ = false;
    std::thread worker_;
};

} // namespace passplan::api
