// The stencil test of an object's later passes: the first pass's own test when its ops keep
// what it tests, EQUAL against the value it writes where that tells its pixels apart from
// the values the buffer can hold, no test after a first test that refuses nothing, and none
// at all (with the value that makes it impossible) where the first pass leaves one value both
// where it drew and where it refused. What the pass can leave is followed from the values the
// buffer can hold before, through one fragment a pixel or any number of them.

#include "scene/later_pass_stencil.hpp"

#include <gtest/gtest.h>

namespace passplan::scene {
namespace {

plan::StencilState first_test(CompareFunction function, std::uint32_t reference, StencilOp depth_pass,
                              StencilOp fail = StencilOp::Keep) {
    return {.enabled = true, .function = function, .reference = reference, .fail = fail, .depth_pass = depth_pass};
}

// What the later passes test: ops KEEP.
plan::StencilState expected_test(CompareFunction function, std::uint32_t reference, std::uint32_t value_mask) {
    return {.enabled = true, .function = function, .reference = reference, .value_mask = value_mask};
}

const StencilValues any_value(256, true);

StencilValues values_of(std::initializer_list<std::uint32_t> values) {
    StencilValues out(256, false);
    for (std::uint32_t value : values) out[value] = true;
    return out;
}

TEST(LaterPassStencil, WithoutAStencilTestThereIsNone) {
    EXPECT_EQ(later_pass_stencil(plan::StencilState{}, 8, any_value, false).state, plan::StencilState{});
    EXPECT_EQ(later_pass_stencil(first_test(CompareFunction::Equal, 1, StencilOp::Keep), 0, {true}, false).state,
              plan::StencilState{});
}

TEST(LaterPassStencil, OpsThatKeepTheValueKeepTheTest) {
    EXPECT_EQ(later_pass_stencil(first_test(CompareFunction::Equal, 1, StencilOp::Keep), 8, any_value, false).state,
              expected_test(CompareFunction::Equal, 1, 0xFFFFFFFFu));
    // REPLACE with the reference it tests EQUAL against leaves 1 where it drew: the same test.
    EXPECT_EQ(later_pass_stencil(first_test(CompareFunction::Equal, 1, StencilOp::Replace), 8, any_value, false).state,
              expected_test(CompareFunction::Equal, 1, 0xFFFFFFFFu));
}

TEST(LaterPassStencil, AValueWrittenWhereItDrewIsTestedEqualWhenNoRefusedPixelHoldsIt) {
    const plan::StencilState first = first_test(CompareFunction::Equal, 1, StencilOp::Incr);
    // Cleared to 0 and masked with 1: drawn pixels hold 2, refused ones 0.
    EXPECT_EQ(later_pass_stencil(first, 8, values_of({0, 1}), false).state, expected_test(CompareFunction::Equal, 2, 0xFF));
    // If the buffer may hold 2 already, a refused pixel may hold it too.
    const LaterPassStencil any = later_pass_stencil(first, 8, any_value, false);
    EXPECT_EQ(any.state, std::nullopt);
    EXPECT_EQ(any.witness, 2u);
    // Left: 0 where it refused, 2 where it drew, 1 where its fragment failed the depth test.
    EXPECT_EQ(stencil_values_after(first, 8, values_of({0, 1}), false), values_of({0, 1, 2}));
}

TEST(LaterPassStencil, OnlyTheBitsEveryDrawnPixelShares) {
    // EQUAL 0 on the low bit, INVERT where it drew and ZERO where it refused, through write
    // mask 1: drawn pixels hold an odd value, refused ones an even one.
    plan::StencilState first = first_test(CompareFunction::Equal, 0, StencilOp::Invert, StencilOp::Zero);
    first.value_mask = 1;
    first.write_mask = 1;
    EXPECT_EQ(later_pass_stencil(first, 8, any_value, true).state, expected_test(CompareFunction::Equal, 1, 1));
    // A second fragment at a drawn pixel fails (odd) and makes it even again: no test is left.
    const LaterPassStencil overlapping = later_pass_stencil(first, 8, any_value, false);
    EXPECT_EQ(overlapping.state, std::nullopt);
    EXPECT_EQ(overlapping.witness, 0u);
}

TEST(LaterPassStencil, AfterATestThatRefusesNothingAnyTestThatPassesWhereItDrew) {
    EXPECT_EQ(later_pass_stencil(first_test(CompareFunction::Always, 0, StencilOp::Incr), 8, any_value, false).state,
              plan::StencilState{});
    // EQUAL 0 over a buffer that holds only 0 refuses nothing either; EQUAL on what it wrote,
    // the earlier candidate, is as exact.
    EXPECT_EQ(later_pass_stencil(first_test(CompareFunction::Equal, 0, StencilOp::Incr), 8, values_of({0}), true).state,
              expected_test(CompareFunction::Equal, 1, 0xFF));
}

TEST(LaterPassStencil, AValueLeftBothWhereItDrewAndWhereItRefusedHasNoTest) {
    // Refused pixels are set to the reference they failed to equal: they hold 1 as drawn ones do.
    const LaterPassStencil replaced = later_pass_stencil(
        first_test(CompareFunction::Equal, 1, StencilOp::Keep, StencilOp::Replace), 8, any_value, true);
    EXPECT_EQ(replaced.state, std::nullopt);
    EXPECT_EQ(replaced.witness, 1u);
    // INVERT where a 0 passed gives 255, which a refused pixel may hold already.
    const LaterPassStencil inverted =
        later_pass_stencil(first_test(CompareFunction::Equal, 0, StencilOp::Invert), 8, any_value, true);
    EXPECT_EQ(inverted.state, std::nullopt);
    EXPECT_EQ(inverted.witness, 255u);
}

TEST(LaterPassStencil, WhatAnObjectLeavesFollowsEveryFragment) {
    // A mask drawn with REPLACE 1 over a cleared buffer: 0 where it did not reach, 1 where it did.
    EXPECT_EQ(stencil_values_after(first_test(CompareFunction::Always, 1, StencilOp::Replace), 8, values_of({0}), false),
              values_of({0, 1}));
    // INCR on every fragment: one fragment a pixel makes 0 into 1, more make 2, 3, …, 255.
    const plan::StencilState counting = first_test(CompareFunction::Always, 0, StencilOp::Incr);
    EXPECT_EQ(stencil_values_after(counting, 8, values_of({0}), true), values_of({0, 1}));
    EXPECT_EQ(stencil_values_after(counting, 8, values_of({0}), false), any_value);
    // No stencil test: nothing changes.
    EXPECT_EQ(stencil_values_after(plan::StencilState{}, 8, values_of({3}), false), values_of({3}));
}

} // namespace
} // namespace passplan::scene
