#include "support/thread_pool.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace passplan {
namespace {

TEST(ThreadPool, RunsEveryIndexOnceOnWorkersInRange) {
    for (int threads : {1, 2, 3, 8}) {
        ThreadPool pool(threads);
        EXPECT_EQ(pool.size(), threads);
        for (std::size_t count : {std::size_t(0), std::size_t(1), std::size_t(5), std::size_t(1000)}) {
            std::vector<std::atomic<int>> runs(count);
            std::atomic<bool> worker_in_range{true};
            pool.parallel_for(count, [&](std::size_t index, int worker) {
                runs[index].fetch_add(1);
                if (worker < 0 || worker >= threads) worker_in_range = false;
            });
            for (std::size_t index = 0; index < count; ++index) EXPECT_EQ(runs[index].load(), 1) << index;
            EXPECT_TRUE(worker_in_range.load());
        }
    }
}

// Thread t's share is [count·t/n, count·(t + 1)/n): each thread runs the indices of its own
// share that it gets in increasing order, and takes another share's from its back, so every
// share is started at its front by its owner or finished at its back by the others.
TEST(ThreadPool, EachThreadRunsItsShareInOrderAndOthersTakeFromItsBack) {
    for (int threads : {2, 3, 8}) {
        ThreadPool pool(threads);
        constexpr std::size_t count = 997;
        std::vector<std::vector<std::size_t>> ran(static_cast<std::size_t>(threads)); // by each worker, in order
        pool.parallel_for(count, [&](std::size_t index, int worker) { ran[std::size_t(worker)].push_back(index); });
        auto share_of = [&](std::size_t index) {
            int t = 0;
            while (index >= count * std::size_t(t + 1) / std::size_t(threads)) ++t;
            return t;
        };
        std::size_t total = 0;
        for (int worker = 0; worker < threads; ++worker) {
            std::vector<std::size_t> own;
            std::vector<std::vector<std::size_t>> taken(static_cast<std::size_t>(threads));
            for (std::size_t index : ran[std::size_t(worker)]) {
                const int share = share_of(index);
                (share == worker ? own : taken[std::size_t(share)]).push_back(index);
            }
            EXPECT_TRUE(std::is_sorted(own.begin(), own.end())) << threads << " threads, worker " << worker;
            if (!own.empty()) {
                EXPECT_EQ(own.front(), count * std::size_t(worker) / std::size_t(threads));
            }
            for (const std::vector<std::size_t>& from : taken)
                EXPECT_TRUE(std::is_sorted(from.rbegin(), from.rend())) << threads << " threads, worker " << worker;
            total += ran[std::size_t(worker)].size();
        }
        EXPECT_EQ(total, count);
    }
}

TEST(ThreadPool, RethrowsTheFirstFailureAndStaysUsable) {
    ThreadPool pool(3);
    EXPECT_THROW(pool.parallel_for(100,
                                   [](std::size_t index, int) {
                                       if (index == 10) throw std::runtime_error("index 10");
                                   }),
                 std::runtime_error);
    std::atomic<int> sum{0};
    pool.parallel_for(10, [&](std::size_t index, int) { sum += int(index); });
    EXPECT_EQ(sum.load(), 45);
}

TEST(ThreadPool, ALoopInsideALoopRunsOnItsThread) {
    ThreadPool& pool = shared_pool(2);
    std::atomic<int> inner{0};
    pool.parallel_for(4, [&](std::size_t, int) {
        pool.parallel_for(3, [&](std::size_t, int worker) {
            EXPECT_EQ(worker, 0);
            ++inner;
        });
    });
    EXPECT_EQ(inner.load(), 12);
}

TEST(ThreadPool, DefaultThreadCount) {
    EXPECT_GE(hardware_thread_count(), 1);
    set_default_thread_count(3);
    EXPECT_EQ(default_thread_count(), 3);
    EXPECT_EQ(resolved_thread_count(0), 3);
    EXPECT_EQ(resolved_thread_count(5), 5);
    set_default_thread_count(0);
    EXPECT_EQ(default_thread_count(), std::min(hardware_thread_count(), max_thread_count));
    EXPECT_EQ(&shared_pool(2), &shared_pool(2));
    EXPECT_EQ(shared_pool(-3).size(), 1); // clamped to [1, max_thread_count]
}

} // namespace
} // namespace passplan
