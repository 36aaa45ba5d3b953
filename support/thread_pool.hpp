#pragma once
// A fixed pool of worker threads for data-parallel loops: parallel_for hands out the
// indices [0, count) one at a time to the calling thread and the workers, and returns when
// every index has run. Which thread runs an index varies from run to run, so callers make
// each index's work independent of the others (the executor's tiles are bands of rows) and
// keep per-worker scratch indexed by the `worker` argument.
//
// Each thread starts with its own contiguous share of the indices and runs it in order; a
// thread whose share is done takes the last index of the largest share left. Neighbouring
// indices are neighbouring memory for the executor, so each thread streams through one region
// (which the hardware prefetchers follow) instead of every other band of rows, and a thread
// held up by other work still has its share finished by the others.
//
// shared_pool(n) gives one pool per thread count for the whole process, created on first
// use; a pool of 1 thread runs everything on the caller, with no thread at all.

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace passplan {

// The number of threads the machine runs at once (at least 1).
int hardware_thread_count();

// The largest thread count a command accepts.
inline constexpr int max_thread_count = 256;

// The thread count that work asking for "the default" (0) gets: the hardware's unless a
// program sets it (the CLI's --threads).
int default_thread_count();
void set_default_thread_count(int threads);
// `threads`, or the default for 0.
inline int resolved_thread_count(int threads) { return threads > 0 ? threads : default_thread_count(); }

class ThreadPool {
public:
    // `threads` ≥ 1 threads in all, the caller included: threads − 1 workers are started.
    explicit ThreadPool(int threads);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int size() const { return int(workers_.size()) + 1; }

    // Runs body(index, worker) for every index in [0, count), worker in [0, size()). The
    // first exception thrown by a body is rethrown here after every started index ends;
    // indices not yet started are skipped. One loop runs at a time per pool;
    // a loop started by a body runs on that body's thread alone.
    void parallel_for(std::size_t count, const std::function<void(std::size_t index, int worker)>& body);

private:
    void work(int worker);
    void run_indices(const std::function<void(std::size_t, int)>& body, int worker);
    bool take(int worker, std::size_t& index); // under mutex_

    std::vector<std::thread> workers_;
    std::mutex loop_mutex_; // one parallel_for at a time
    std::mutex mutex_;
    std::condition_variable start_;
    std::condition_variable done_;
    const std::function<void(std::size_t, int)>* body_ = nullptr;
    struct Share {
        std::size_t next = 0, end = 0; // the indices [next, end) not yet started
    };
    std::vector<Share> shares_; // one a thread, worker order
    std::size_t generation_ = 0;
    int busy_ = 0;
    bool stopping_ = false;
    std::exception_ptr failure_;
};

// The process's pool of `threads` threads (clamped to [1, max_thread_count]).
ThreadPool& shared_pool(int threads);

} // namespace passplan
