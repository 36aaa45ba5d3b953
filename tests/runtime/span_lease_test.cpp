// A thread's span is kept between leases; a lease nested in another, or on another thread,
// gets a span of its own.
#include "runtime/span.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace passplan::runtime {
namespace {

TEST(SpanLease, AThreadKeepsItsSpanAndANestedLeaseGetsItsOwn) {
    const SpanState* kept = nullptr;
    {
        const SpanLease outer;
        kept = &outer.span();
        const SpanLease nested;
        EXPECT_NE(&nested.span(), kept);
    }
    {
        const SpanLease again;
        EXPECT_EQ(&again.span(), kept);
    }
    const SpanState* other = nullptr;
    std::thread([&] {
        const SpanLease elsewhere;
        other = &elsewhere.span();
    }).join();
    EXPECT_NE(other, kept);
}

} // namespace
} // namespace passplan::runtime
