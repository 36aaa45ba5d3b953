#include "runtime/fragment_ops.hpp"

#include "runtime/framebuffer.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <memory>

namespace passplan::runtime {
namespace {

TEST(FragmentOps, CompareAllFunctionsOverAllPairs) {
    const std::pair<CompareFunction, std::function<bool(int, int)>> functions[] = {
        {CompareFunction::Never, [](int, int) { return false; }},
        {CompareFunction::Less, std::less<int>()},
        {CompareFunction::Equal, std::equal_to<int>()},
        {CompareFunction::Lequal, std::less_equal<int>()},
        {CompareFunction::Greater, std::greater<int>()},
        {CompareFunction::Notequal, std::not_equal_to<int>()},
        {CompareFunction::Gequal, std::greater_equal<int>()},
        {CompareFunction::Always, [](int, int) { return true; }},
    };
    for (const auto& [function, reference] : functions)
        for (int a = 0; a < 256; ++a)
            for (int b = 0; b < 256; ++b)
                ASSERT_EQ(compare(function, std::uint32_t(a), std::uint32_t(b)), reference(a, b)) << name_of(function);
}

TEST(FragmentOps, StencilOpsForEveryValueAndWidth) {
    for (int bits = 1; bits <= 8; ++bits) {
        const std::uint32_t max = (1u << bits) - 1;
        for (std::uint32_t old = 0; old <= max; ++old) {
            EXPECT_EQ(stencil_op_result(StencilOp::Keep, old, 3, bits), old);
            EXPECT_EQ(stencil_op_result(StencilOp::Zero, old, 3, bits), 0u);
            EXPECT_EQ(stencil_op_result(StencilOp::Replace, old, 3, bits), std::min(3u, max));
            EXPECT_EQ(stencil_op_result(StencilOp::Incr, old, 3, bits), old == max ? max : old + 1);
            EXPECT_EQ(stencil_op_result(StencilOp::Decr, old, 3, bits), old == 0 ? 0 : old - 1);
            EXPECT_EQ(stencil_op_result(StencilOp::Invert, old, 3, bits), max - old);
            EXPECT_EQ(stencil_op_result(StencilOp::IncrWrap, old, 3, bits), old == max ? 0 : old + 1);
            EXPECT_EQ(stencil_op_result(StencilOp::DecrWrap, old, 3, bits), old == 0 ? max : old - 1);
        }
    }
    EXPECT_EQ(masked_stencil_write(0b1010, 0b0101, 0b0011, 8), 0b1001u);
    EXPECT_EQ(masked_stencil_write(0xFF, 0x00, 0xFFFFFFFF, 4), 0x0u);
    EXPECT_EQ(masked_stencil_write(0x0F, 0x00, 0xFFFFFFF0, 4), 0x0Fu); // mask bits above s ignored
}

TEST(FragmentOps, SixteenLogicOpsOverAllPairs) {
    const std::pair<LogicOp, std::function<std::uint32_t(std::uint32_t, std::uint32_t)>> ops[] = {
        {LogicOp::Clear, [](auto, auto) { return 0u; }},
        {LogicOp::And, [](auto s, auto d) { return s & d; }},
        {LogicOp::AndReverse, [](auto s, auto d) { return s & ~d; }},
        {LogicOp::Copy, [](auto s, auto) { return s; }},
        {LogicOp::AndInverted, [](auto s, auto d) { return ~s & d; }},
        {LogicOp::Noop, [](auto, auto d) { return d; }},
        {LogicOp::Xor, [](auto s, auto d) { return s ^ d; }},
        {LogicOp::Or, [](auto s, auto d) { return s | d; }},
        {LogicOp::Nor, [](auto s, auto d) { return ~(s | d); }},
        {LogicOp::Equiv, [](auto s, auto d) { return ~(s ^ d); }},
        {LogicOp::Invert, [](auto, auto d) { return ~d; }},
        {LogicOp::OrReverse, [](auto s, auto d) { return s | ~d; }},
        {LogicOp::CopyInverted, [](auto s, auto) { return ~s; }},
        {LogicOp::OrInverted, [](auto s, auto d) { return ~s | d; }},
        {LogicOp::Nand, [](auto s, auto d) { return ~(s & d); }},
        {LogicOp::Set, [](auto, auto) { return 0xFFFFFFFFu; }},
    };
    for (const auto& [op, reference] : ops) {
        for (std::uint32_t s = 0; s < 256; ++s)
            for (std::uint32_t d = 0; d < 256; ++d)
                ASSERT_EQ(logic_op_result(op, s, d, 255), reference(s, d) & 255u) << name_of(op);
        EXPECT_EQ(logic_op_result(op, 0b10110, 0b01100, 31), reference(0b10110, 0b01100) & 31u); // 5-bit codes
    }
}

TEST(FragmentOps, DepthCodesAndPolygonOffset) {
    EXPECT_EQ(depth_code(0.5, 16), 32768u); // 32767.5 rounds half up
    EXPECT_EQ(depth_code(1.0, 24), 16777215u);
    EXPECT_EQ(depth_code(-0.25, 16), 0u);
    EXPECT_EQ(depth_code(2.0, 16), 65535u);
    plan::DepthState depth;
    depth.quad_depth = 0.5;
    EXPECT_EQ(pass_depth_code(depth, 16), 32768u);
    depth.offset_units = 1;
    EXPECT_EQ(pass_depth_code(depth, 16), 32769u); // r = one code
    depth.offset_units = -2;
    EXPECT_EQ(pass_depth_code(depth, 24), 8388608u - 2);
    depth.offset_factor = 100; // slope 0 on a full-screen pass: no effect
    EXPECT_EQ(pass_depth_code(depth, 24), 8388606u);
    depth.quad_depth = 1.0;
    depth.offset_units = 5;
    EXPECT_EQ(pass_depth_code(depth, 16), 65535u); // clamped to 1
}

std::unique_ptr<SpanState> span_of(int count, int x = 0, int row = 0, int window_y = 0) {
    auto span = std::make_unique<SpanState>();
    span->count = count;
    span->x = x;
    span->row = row;
    span->window_y = window_y;
    std::memset(span->alive, 1, sizeof span->alive);
    return span;
}

TEST(FragmentOps, ScissorUsesWindowCoordinates) {
    ScissorContext scissor{2, 5, 1, 3}; // x in [2,5), window y in [1,3)
    auto span = span_of(8, 0, 0, 1);
    scissor_test(*span, &scissor);
    const std::uint8_t expected[8] = {0, 0, 1, 1, 1, 0, 0, 0};
    for (int i = 0; i < 8; ++i) EXPECT_EQ(span->alive[i], expected[i]) << i;
    auto outside = span_of(8, 0, 0, 3);
    scissor_test(*outside, &scissor);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(outside->alive[i], 0);
}

TEST(FragmentOps, AlphaTestComparesEightBitCodes) {
    auto span = span_of(4);
    const std::uint16_t alphas[4] = {0, 127, 128, 255};
    for (int i = 0; i < 4; ++i) span->previous.channel[3][i] = alphas[i];
    AlphaTestContext test{CompareFunction::Gequal, 128};
    alpha_test(*span, &test);
    EXPECT_EQ(span->alive[0], 0);
    EXPECT_EQ(span->alive[1], 0);
    EXPECT_EQ(span->alive[2], 1);
    EXPECT_EQ(span->alive[3], 1);
}

TEST(FragmentOps, StencilThenDepthPicksTheOpOfEachOutcome) {
    Framebuffer framebuffer = make_framebuffer(4, 1, PixelFormat::Rgba8888, 16, 8);
    framebuffer.stencil = {1, 2, 2, 2};
    framebuffer.depth = {100, 100, 300, 100};
    StencilDepthContext test;
    test.framebuffer = &framebuffer;
    test.stencil_test = true;
    test.stencil_function = CompareFunction::Equal;
    test.stencil_reference = 2;
    test.stencil_value_mask = 0xFF;
    test.stencil_write_mask = 0xFF;
    test.stencil_fail = StencilOp::Zero;
    test.depth_fail = StencilOp::Incr;
    test.depth_pass = StencilOp::Invert;
    test.depth_test = true;
    test.depth_function = CompareFunction::Less;
    test.depth_write = true;
    test.fragment_depth = 200;
    auto span = span_of(4);
    span->alive[3] = 0; // already discarded (e.g. by the alpha test): untouched
    stencil_depth_test(*span, &test);
    // pixel 0: stencil fails → ZERO; 1: depth 200 < 100 fails → INCR; 2: passes → INVERT, depth written.
    EXPECT_EQ(framebuffer.stencil, (std::vector<std::uint8_t>{0, 3, 253, 2}));
    EXPECT_EQ(framebuffer.depth, (std::vector<std::uint32_t>{100, 100, 200, 100}));
    EXPECT_EQ(span->alive[0], 0);
    EXPECT_EQ(span->alive[1], 0);
    EXPECT_EQ(span->alive[2], 1);

    // Value mask: (ref & 0x0F) == (stored & 0x0F); write mask keeps the high bits.
    framebuffer.stencil = {0x12, 0x13, 0x22, 0x02};
    test.stencil_value_mask = 0x0F;
    test.stencil_write_mask = 0x0F;
    test.stencil_fail = StencilOp::Keep;
    test.depth_test = false;
    test.depth_pass = StencilOp::Zero;
    auto second = span_of(4);
    stencil_depth_test(*second, &test);
    EXPECT_EQ(framebuffer.stencil, (std::vector<std::uint8_t>{0x10, 0x13, 0x20, 0x00}));
    EXPECT_EQ(second->alive[0], 1);
    EXPECT_EQ(second->alive[1], 0);
}

TEST(FragmentOps, DitherThresholdsFollowTheBayerMatrix) {
    auto span = span_of(8, 2, 0, 5);
    load_dither_thresholds(*span, nullptr);
    const std::uint16_t expected[8] = {14, 6, 12, 4, 14, 6, 12, 4}; // row 5 & 3 = 1: 12 4 14 6, from x = 2
    for (int i = 0; i < 8; ++i) EXPECT_EQ(span->dither_threshold[i], expected[i]) << i;
}

TEST(FragmentOps, LoadsStoresAndMasks) {
    Framebuffer framebuffer = make_framebuffer(3, 1, PixelFormat::Rgb888);
    auto span = span_of(3);
    for (int i = 0; i < 3; ++i)
        for (int channel = 0; channel < 4; ++channel) span->output.channel[channel][i] = std::uint16_t(10 * i + channel);
    span->alive[1] = 0;
    StoreContext store{&framebuffer, {true, false, true, false}, false};
    store_codes(*span, &store);
    EXPECT_EQ(framebuffer.color.to_words(), (std::vector<std::uint16_t>{0, 0, 2, 0, 0, 0, 0, 0, 20, 0, 22, 0}));
    load_destination_8(*span, &framebuffer);
    EXPECT_EQ(span->destination.channel[3][0], 255); // no alpha storage reads 1
    EXPECT_EQ(span->destination.channel[2][2], 22);

    Framebuffer luminance = make_framebuffer(2, 1, PixelFormat::L8);
    StoreContext luminance_store{&luminance, {true, true, true, false}, true};
    auto both = span_of(2);
    for (int channel = 0; channel < 4; ++channel) both->output.channel[channel][1] = std::uint16_t(50 + channel);
    store_codes(*both, &luminance_store);
    EXPECT_EQ(luminance.color[4], 50);
    EXPECT_EQ(luminance.color[5], 50);
    EXPECT_EQ(luminance.color[6], 50);

    Framebuffer alpha_only = make_framebuffer(1, 1, PixelFormat::A8);
    alpha_only.color.assign({0, 0, 0, 77});
    auto one = span_of(1);
    load_destination_8(*one, &alpha_only);
    EXPECT_EQ(one->destination.channel[0][0], 0);
    EXPECT_EQ(one->destination.channel[3][0], 77);
}

TEST(FragmentOps, LogicOpStageWorksOnStoredCodes) {
    auto span = span_of(1);
    LogicOpContext logic{LogicOp::Xor, {31, 63, 31, 0}};
    span->output.channel[0][0] = 0b10101;
    span->destination.channel[0][0] = 0b11111;
    span->output.channel[1][0] = 0b111111;
    span->destination.channel[1][0] = 0b000001;
    apply_logic_op(*span, &logic);
    EXPECT_EQ(span->output.channel[0][0], 0b01010);
    EXPECT_EQ(span->output.channel[1][0], 0b111110);
    EXPECT_EQ(span->output.channel[3][0], 0);
}

} // namespace
} // namespace passplan::runtime
