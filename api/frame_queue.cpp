#include "api/frame_queue.hpp"

#include "support/diagnostic.hpp"

#include <string>
#include <utility>

namespace passplan::api {

FrameQueue::FrameQueue(int frames_in_flight) : limit_(frames_in_flight) {
    if (frames_in_flight < 1)
        throw InputError("a frame queue needs at least 1 frame in flight, not " + std::to_string(frames_in_flight));
    worker_ = std::thread([this] { work(); });
}

FrameQueue::~FrameQueue() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    changed_.notify_all();
    worker_.join(); // the worker drains the queue first
}

std::future<RunResult> FrameQueue::submit(Program program, Inputs inputs, std::span<std::uint8_t> rgba8_out,
                                          RunOptions options) {
    std::packaged_task<RunResult()> task(
        [program = std::move(program), inputs = std::move(inputs), rgba8_out, options]() {
            return execute(program, inputs, rgba8_out, options);
        });
    std::future<RunResult> future = task.get_future();
    {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return in_flight_ < limit_; });
        queued_.push_back(std::move(task));
        ++in_flight_;
    }
    changed_.notify_all();
    return future;
}

void FrameQueue::wait_all() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return in_flight_ == 0; });
}

void FrameQueue::work() {
    for (;;) {
        std::packaged_task<RunResult()> task;
        {
            std::unique_lock lock(mutex_);
            changed_.wait(lock, [&] { return stopping_ || !queued_.empty(); });
            if (queued_.empty()) return; // stopping, and nothing left
            task = std::move(queued_.front());
            queued_.pop_front();
        }
        task(); // a frame's exception goes into its future
        {
            std::lock_guard lock(mutex_);
            --in_flight_;
        }
        changed_.notify_all();
    }
}

} // namespace passplan::api
