#include "support/thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <map>
#include <memory>

namespace passplan {

namespace {
// Set on a thread while it runs a loop's body: a loop started from inside one runs inline.
thread_local bool inside_loop = false;

struct InsideLoop {
    bool was = inside_loop;
    InsideLoop() { inside_loop = true; }
    ~InsideLoop() { inside_loop = was; }
};
} // namespace

int hardware_thread_count() { return std::max(1, int(std::thread::hardware_concurrency())); }

namespace {
std::atomic<int> default_threads{0}; // 0: the hardware's
} // namespace

int default_thread_count() {
    const int threads = default_threads.load();
    return threads > 0 ? threads : std::min(hardware_thread_count(), max_thread_count);
}

void set_default_thread_count(int threads) { default_threads.store(std::clamp(threads, 0, max_thread_count)); }

ThreadPool::ThreadPool(int threads) {
    for (int worker = 1; worker < threads; ++worker) workers_.emplace_back([this, worker] { work(worker); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    start_.notify_all();
    for (std::thread& worker : workers_) worker.join();
}

bool ThreadPool::take(int worker, std::size_t& index) {
    Share& own = shares_[std::size_t(worker)];
    if (own.next < own.end) {
        index = own.next++;
        return true;
    }
    Share* largest = nullptr;
    for (Share& share : shares_)
        if (share.next < share.end && (!largest || share.end - share.next > largest->end - largest->next))
            largest = &share;
    if (!largest) return false;
    index = --largest->end; // from the back: its owner keeps streaming from the front
    return true;
}

void ThreadPool::run_indices(const std::function<void(std::size_t, int)>& body, int worker) {
    const InsideLoop inside;
    for (;;) {
        std::size_t index = 0;
        {
            std::lock_guard lock(mutex_);
            if (!take(worker, index)) return;
        }
        try {
            body(index, worker);
        } catch (...) {
            std::lock_guard lock(mutex_);
            if (!failure_) failure_ = std::current_exception();
            for (Share& share : shares_) share.next = share.end; // start nothing more
        }
    }
}

void ThreadPool::work(int worker) {
    std::size_t seen = 0;
    for (;;) {
        const std::function<void(std::size_t, int)>* body = nullptr;
        {
            std::unique_lock lock(mutex_);
            start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
            if (stopping_) return;
            seen = generation_;
            if (!body_) continue; // the loop ended before this worker woke
            body = body_;
            ++busy_;
        }
        run_indices(*body, worker);
        {
            std::lock_guard lock(mutex_);
            --busy_;
        }
        done_.notify_all();
    }
}

void ThreadPool::parallel_for(std::size_t count, const std::function<void(std::size_t, int)>& body) {
    if (count == 0) return;
    if (workers_.empty() || count == 1 || inside_loop) {
        for (std::size_t index = 0; index < count; ++index) body(index, 0);
        return;
    }
    std::lock_guard loop(loop_mutex_);
    {
        std::lock_guard lock(mutex_);
        body_ = &body;
        // Thread t's share is [count·t/n, count·(t + 1)/n).
        const std::size_t threads = std::size_t(size());
        shares_.resize(threads);
        for (std::size_t t = 0; t < threads; ++t) shares_[t] = {count * t / threads, count * (t + 1) / threads};
        failure_ = nullptr;
        ++generation_;
    }
    start_.notify_all();
    run_indices(body, 0);
    std::exception_ptr failure;
    {
        std::unique_lock lock(mutex_);
        body_ = nullptr; // workers that wake from now on skip this loop
        done_.wait(lock, [&] { return busy_ == 0; });
        failure = failure_;
        failure_ = nullptr;
    }
    if (failure) std::rethrow_exception(failure);
}

ThreadPool& shared_pool(int threads) {
    threads = std::clamp(threads, 1, max_thread_count);
    static std::mutex mutex;
    static std::map<int, std::unique_ptr<ThreadPool>> pools;
    std::lock_guard lock(mutex);
    auto& pool = pools[threads];
    if (!pool) pool = std::make_unique<ThreadPool>(threads);
    return *pool;
}

} // namespace passplan
