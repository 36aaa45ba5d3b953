// The SIMD kernels against the scalar formulas of runtime/rounding.hpp, on every instruction
// set this machine runs (the portable fallback included): every pair of codes for the
// two-argument functions and the blender, every scale, every model, and the three-argument
// and DOT3 spaces on a dense grid.

#include "runtime/lane_kernels.hpp"
#include "runtime/pixel_convert.hpp"
#include "runtime/rounding.hpp"
#include "runtime/span.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace passplan::runtime {
namespace {

using Block = std::array<std::uint16_t, span_capacity>;
constexpr int codes = 256; // lanes a block of every code uses (the kernels' count)

// Runs `check` once per instruction set, with the kernels dispatched to it.
template <class Check> void on_every_instruction_set(Check check) {
    const std::vector<std::string> sets = lanes::instruction_sets();
    ASSERT_FALSE(sets.empty());
    for (int index = 0; index < int(sets.size()); ++index) {
        lanes::use_instruction_set(index);
        SCOPED_TRACE(sets[std::size_t(index)]);
        EXPECT_EQ(lanes::instruction_set(), sets[std::size_t(index)]);
        check();
    }
    lanes::use_instruction_set(-1);
}

template <RoundingModel model>
std::uint32_t scalar_combine(CombineFunction function, std::uint32_t a0, std::uint32_t a1, std::uint32_t a2, int shift) {
    using A = CombineArithmetic<model>;
    switch (function) {
    case CombineFunction::Replace: return A::replace(a0, shift);
    case CombineFunction::Modulate: return A::modulate(a0, a1, shift);
    case CombineFunction::Add: return A::add(a0, a1, shift);
    case CombineFunction::AddSigned: return A::add_signed(a0, a1, shift);
    case CombineFunction::Subtract: return A::subtract(a0, a1, shift);
    case CombineFunction::Interpolate: return A::interpolate(a0, a1, a2, shift);
    default: return 0;
    }
}

template <RoundingModel model> void check_combine_model() {
    const CombineFunction functions[] = {CombineFunction::Replace,   CombineFunction::Modulate,
                                         CombineFunction::Add,       CombineFunction::AddSigned,
                                         CombineFunction::Subtract,  CombineFunction::Interpolate};
    int mismatches = 0;
    for (CombineFunction function : functions)
        for (int shift = 0; shift <= 2; ++shift)
            // a0 runs over every code; a1 over every code one block at a time; a2 over a
            // grid with the extremes (every code for the two-argument functions is a1's).
            for (std::uint32_t a2 = 0; a2 < 256; a2 += function == CombineFunction::Interpolate ? 5 : 256)
                for (std::uint32_t a0 = 0; a0 < 256; ++a0)
                    for (std::uint32_t first_a1 = 0; first_a1 < 256; first_a1 += codes) {
                        Block in0, in1, in2, out;
                        for (int i = 0; i < codes; ++i) {
                            in0[std::size_t(i)] = std::uint16_t(a0);
                            in1[std::size_t(i)] = std::uint16_t(first_a1 + std::uint32_t(i));
                            in2[std::size_t(i)] = std::uint16_t(a2);
                        }
                        lanes::combine(model, function, shift, in0.data(), in1.data(), in2.data(), out.data(), codes);
                        for (int i = 0; i < codes; ++i) {
                            const std::uint32_t expected =
                                scalar_combine<model>(function, a0, in1[std::size_t(i)], in2[std::size_t(i)], shift);
                            if (out[std::size_t(i)] != expected && ++mismatches <= 5)
                                ADD_FAILURE() << name_of(function) << " shift " << shift << " (" << a0 << ", "
                                              << in1[std::size_t(i)] << ", " << in2[std::size_t(i)] << "): kernel "
                                              << out[std::size_t(i)] << ", scalar " << expected;
                        }
                    }
    EXPECT_EQ(mismatches, 0);
}

TEST(LaneKernels, CombineMatchesTheScalarFormulas) {
    on_every_instruction_set([] {
        check_combine_model<RoundingModel::Exact>();
        check_combine_model<RoundingModel::Truncate>();
        check_combine_model<RoundingModel::Swrast>();
    });
}

template <RoundingModel model> void check_dot3_model() {
    // (r0, g0, b0) over a grid, (r1, g1, b1) = lane-varying red with fixed green and blue.
    int mismatches = 0;
    for (int shift = 0; shift <= 2; ++shift)
        for (std::uint32_t r0 = 0; r0 < 256; r0 += 15)
            for (std::uint32_t g0 = 0; g0 < 256; g0 += 51)
                for (std::uint32_t b0 = 0; b0 < 256; b0 += 85)
                    for (std::uint32_t g1 : {0u, 100u, 128u, 255u})
                        for (std::uint32_t b1 : {0u, 127u, 200u, 255u})
                            for (std::uint32_t first_r1 = 0; first_r1 < 256; first_r1 += codes) {
                                Block first[3], second[3], out;
                                for (int i = 0; i < codes; ++i) {
                                    first[0][std::size_t(i)] = std::uint16_t(r0);
                                    first[1][std::size_t(i)] = std::uint16_t(g0);
                                    first[2][std::size_t(i)] = std::uint16_t(b0);
                                    second[0][std::size_t(i)] = std::uint16_t(first_r1 + std::uint32_t(i));
                                    second[1][std::size_t(i)] = std::uint16_t(g1);
                                    second[2][std::size_t(i)] = std::uint16_t(b1);
                                }
                                const std::uint16_t* const a0[3] = {first[0].data(), first[1].data(), first[2].data()};
                                const std::uint16_t* const a1[3] = {second[0].data(), second[1].data(), second[2].data()};
                                lanes::dot3(model, shift, a0, a1, out.data(), codes);
                                for (int i = 0; i < codes; ++i) {
                                    const std::uint32_t expected = CombineArithmetic<model>::dot3_channels(
                                        std::int32_t(r0), std::int32_t(g0), std::int32_t(b0),
                                        second[0][std::size_t(i)], std::int32_t(g1), std::int32_t(b1), shift);
                                    if (out[std::size_t(i)] != expected && ++mismatches <= 5)
                                        ADD_FAILURE() << "DOT3 shift " << shift << ": kernel " << out[std::size_t(i)]
                                                      << ", scalar " << expected;
                                }
                            }
    EXPECT_EQ(mismatches, 0);
}

TEST(LaneKernels, Dot3MatchesTheScalarFormulas) {
    on_every_instruction_set([] {
        check_dot3_model<RoundingModel::Exact>();
        check_dot3_model<RoundingModel::Truncate>();
        check_dot3_model<RoundingModel::Swrast>();
    });
}

TEST(LaneKernels, SeveralChannelsAreEachChannelAlone) {
    // Three channels of colour operands (stride span_capacity) and one alpha operand read by
    // every channel (stride 0), against one call per channel.
    std::array<std::uint16_t, 4 * span_capacity> colour{}, other{}, alpha{};
    for (int i = 0; i < 4 * span_capacity; ++i) {
        colour[std::size_t(i)] = std::uint16_t((i * 37) % 256);
        other[std::size_t(i)] = std::uint16_t((i * 91 + 5) % 256);
        alpha[std::size_t(i)] = std::uint16_t((i * 13 + 200) % 256);
    }
    on_every_instruction_set([&] {
        for (CombineFunction function : {CombineFunction::Modulate, CombineFunction::Interpolate, CombineFunction::AddSigned})
            for (int shift = 0; shift <= 2; ++shift) {
                lanes::Operands operands;
                operands.lanes[0] = colour.data();
                operands.stride[0] = span_capacity;
                operands.lanes[1] = other.data();
                operands.stride[1] = span_capacity;
                operands.lanes[2] = alpha.data() + 3 * span_capacity;
                operands.stride[2] = 0;
                std::array<std::uint16_t, 3 * span_capacity> together{};
                lanes::combine(RoundingModel::Exact, function, shift, operands, together.data(), 3, span_capacity);
                for (int channel = 0; channel < 3; ++channel) {
                    Block alone;
                    lanes::combine(RoundingModel::Exact, function, shift, colour.data() + channel * span_capacity,
                                   other.data() + channel * span_capacity, alpha.data() + 3 * span_capacity, alone.data(),
                                   span_capacity);
                    for (int i = 0; i < span_capacity; ++i)
                        EXPECT_EQ(together[std::size_t(channel * span_capacity + i)], alone[std::size_t(i)])
                            << name_of(function) << " channel " << channel << " lane " << i;
                }
            }
        std::array<std::uint16_t, 3 * span_capacity> complemented{};
        lanes::complement(colour.data(), complemented.data(), 3, span_capacity);
        for (int i = 0; i < 3 * span_capacity; ++i) EXPECT_EQ(complemented[std::size_t(i)], 255 - colour[std::size_t(i)]);
    });
}

TEST(LaneKernels, ComplementOfEveryCode) {
    on_every_instruction_set([] {
        for (std::uint32_t first = 0; first < 256; first += codes) {
            Block in, out;
            for (int i = 0; i < codes; ++i) in[std::size_t(i)] = std::uint16_t(first + std::uint32_t(i));
            lanes::complement(in.data(), out.data(), 1, codes);
            for (int i = 0; i < codes; ++i) EXPECT_EQ(out[std::size_t(i)], 255 - in[std::size_t(i)]);
        }
    });
}

TEST(LaneKernels, ASpanOfFewLanesWritesNoLaneBeyondItsBlocks) {
    // A short span costs its own lanes, not span_capacity's: every kernel stops within
    // lanes_in_use(count), and what it writes below count is right.
    on_every_instruction_set([] {
        constexpr std::uint16_t untouched = 0xBEEF;
        for (int count : {1, 3, 64, 65, 200}) {
            SCOPED_TRACE(count);
            const int used = lanes_in_use(count);
            std::array<std::uint16_t, 4 * span_capacity> in{};
            for (int i = 0; i < 4 * span_capacity; ++i) in[std::size_t(i)] = std::uint16_t(i % 256);
            auto check = [&](const std::array<std::uint16_t, 4 * span_capacity>& out, int channels, auto expected) {
                for (int channel = 0; channel < channels; ++channel)
                    for (int i = 0; i < span_capacity; ++i) {
                        const std::size_t at = std::size_t(channel * span_capacity + i);
                        if (i < count) {
                            EXPECT_EQ(out[at], expected(at)) << "lane " << i;
                        } else if (i >= used) {
                            EXPECT_EQ(out[at], untouched) << "lane " << i;
                        }
                    }
            };
            std::array<std::uint16_t, 4 * span_capacity> out;
            out.fill(untouched);
            lanes::complement(in.data(), out.data(), 3, count);
            check(out, 3, [&](std::size_t at) { return std::uint16_t(255 - in[at]); });
            out.fill(untouched);
            lanes::Operands operands;
            operands.lanes[0] = in.data();
            operands.stride[0] = span_capacity;
            operands.lanes[1] = in.data();
            operands.stride[1] = span_capacity;
            lanes::combine(RoundingModel::Exact, CombineFunction::Add, 0, operands, out.data(), 3, count);
            check(out, 3, [&](std::size_t at) { return std::uint16_t(std::min(2 * in[at], 255)); });
            out.fill(untouched);
            const std::uint16_t* const triple[3] = {in.data(), in.data(), in.data()};
            lanes::dot3(RoundingModel::Exact, 0, triple, triple, out.data(), count);
            check(out, 1, [&](std::size_t at) {
                const std::int32_t v = in[at];
                return std::uint16_t(CombineArithmetic<RoundingModel::Exact>::dot3_channels(v, v, v, v, v, v, 0));
            });
            out.fill(untouched);
            lanes::blend_channel(RoundingModel::Exact, false, BlendEquation::Max, in.data(), in.data(), in.data(),
                                 in.data(), in.data(), out.data(), count);
            check(out, 1, [&](std::size_t at) { return in[at]; });
        }
    });
}

template <RoundingModel model, bool dithered>
std::uint32_t scalar_blend(BlendEquation equation, std::uint32_t s, std::uint32_t S, std::uint32_t d, std::uint32_t D,
                           std::uint32_t threshold) {
    using A = BlendArithmetic<model>;
    auto finish = [&](std::uint32_t combined) {
        if constexpr (dithered) return A::finish_dithered(combined, threshold);
        else return A::finish(combined);
    };
    switch (equation) {
    case BlendEquation::Add: return finish(A::add(A::term(s, S), A::term(d, D)));
    case BlendEquation::Subtract: return finish(A::subtract(A::term(s, S), A::term(d, D)));
    case BlendEquation::ReverseSubtract: return finish(A::subtract(A::term(d, D), A::term(s, S)));
    case BlendEquation::Min: return std::min(s, d);
    case BlendEquation::Max: return std::max(s, d);
    }
    return 0;
}

template <RoundingModel model, bool dithered> void check_blend_model() {
    // Every (s, d) pair; the factors S and D over a grid with the extremes; thresholds cycle.
    const BlendEquation equations[] = {BlendEquation::Add, BlendEquation::Subtract, BlendEquation::ReverseSubtract,
                                       BlendEquation::Min, BlendEquation::Max};
    int mismatches = 0;
    for (BlendEquation equation : equations)
        for (std::uint32_t S : {0u, 1u, 77u, 128u, 200u, 254u, 255u})
            for (std::uint32_t D : {0u, 1u, 100u, 127u, 255u})
                for (std::uint32_t s = 0; s < 256; ++s)
                    for (std::uint32_t first_d = 0; first_d < 256; first_d += codes) {
                        Block sv, Sv, dv, Dv, tv, out;
                        for (int i = 0; i < codes; ++i) {
                            sv[std::size_t(i)] = std::uint16_t(s);
                            Sv[std::size_t(i)] = std::uint16_t(S);
                            dv[std::size_t(i)] = std::uint16_t(first_d + std::uint32_t(i));
                            Dv[std::size_t(i)] = std::uint16_t(D);
                            tv[std::size_t(i)] = std::uint16_t((s + std::uint32_t(i)) % 16);
                        }
                        lanes::blend_channel(model, dithered, equation, sv.data(), Sv.data(), dv.data(), Dv.data(),
                                             tv.data(), out.data(), codes);
                        for (int i = 0; i < codes; ++i) {
                            const std::uint32_t expected = scalar_blend<model, dithered>(
                                equation, s, S, dv[std::size_t(i)], D, tv[std::size_t(i)]);
                            if (out[std::size_t(i)] != expected && ++mismatches <= 5)
                                ADD_FAILURE() << name_of(equation) << " s " << s << " S " << S << " d "
                                              << dv[std::size_t(i)] << " D " << D << ": kernel "
                                              << out[std::size_t(i)] << ", scalar " << expected;
                        }
                    }
    EXPECT_EQ(mismatches, 0);
}

TEST(LaneKernels, BlendMatchesTheScalarFormulas) {
    on_every_instruction_set([] {
        check_blend_model<RoundingModel::Exact, false>();
        check_blend_model<RoundingModel::Exact, true>();
        check_blend_model<RoundingModel::Truncate, false>();
        check_blend_model<RoundingModel::Truncate, true>();
        check_blend_model<RoundingModel::Llvmpipe, false>();
        check_blend_model<RoundingModel::Swrast, false>();
    });
}

TEST(LaneKernels, StoreFrom8MatchesTheScalarConversion) {
    // Every 8-bit value into every width a format has, under every model, with and without
    // dithering, each value against all 16 thresholds.
    on_every_instruction_set([] {
        int mismatches = 0;
        for (RoundingModel model : {RoundingModel::Exact, RoundingModel::Truncate, RoundingModel::Llvmpipe,
                                    RoundingModel::Softpipe, RoundingModel::Swrast})
            for (bool dither : {false, true})
                for (int bits : {1, 2, 3, 4, 5, 6, 8, 16})
                    for (int offset = 0; offset < 16; ++offset) {
                        Block values, thresholds, out;
                        for (int i = 0; i < codes; ++i) {
                            values[std::size_t(i)] = std::uint16_t(i);
                            thresholds[std::size_t(i)] = std::uint16_t((i + offset) % 16);
                        }
                        lanes::store_from_8(model, dither, bits, values.data(), thresholds.data(), out.data(), codes);
                        for (int i = 0; i < codes; ++i) {
                            const std::uint32_t expected =
                                store_from_8(model, std::uint32_t(i), bits, dither, thresholds[std::size_t(i)]);
                            if (out[std::size_t(i)] != expected && ++mismatches <= 5)
                                ADD_FAILURE() << name_of(model) << " dither " << dither << " bits " << bits
                                              << " value " << i << ": kernel " << out[std::size_t(i)] << ", scalar "
                                              << expected;
                        }
                    }
        EXPECT_EQ(mismatches, 0);
    });
}

TEST(LaneKernels, IntegerBlendsMatchTheScalarFormulas) {
    // ONE + ONE and DST_COLOR·s on every (s, d) pair of each narrow width (16 bits: a grid of
    // d, accumulating only), every quantisation, the thresholds cycling with d.
    on_every_instruction_set([] {
        int mismatches = 0;
        for (Quantization quantization : {Quantization::Nearest, Quantization::Floor, Quantization::Dither})
            for (bool accumulate : {true, false})
                for (int bits : {1, 2, 4, 5, 6, 8, 16}) {
                    if (bits == 16 && !accumulate) continue;
                    const std::uint32_t max = code_max(bits);
                    const std::uint32_t step = bits == 16 ? 257 : 1;
                    for (std::uint32_t d = 0; d <= max; d += step) {
                        Block s, destination, thresholds, out;
                        for (int i = 0; i < codes; ++i) {
                            s[std::size_t(i)] = std::uint16_t(i);
                            destination[std::size_t(i)] = std::uint16_t(d);
                            thresholds[std::size_t(i)] = std::uint16_t((std::uint32_t(i) + d) % 16);
                        }
                        lanes::blend_integer(accumulate, quantization, bits, s.data(), destination.data(),
                                             thresholds.data(), out.data(), codes);
                        for (int i = 0; i < codes; ++i) {
                            const std::uint32_t threshold = thresholds[std::size_t(i)];
                            const std::uint32_t expected =
                                accumulate ? std::min(max, d + quantize_over_255(std::uint32_t(i) * max, quantization, threshold))
                                           : quantize_over_255(std::uint32_t(i) * d, quantization, threshold);
                            if (out[std::size_t(i)] != expected && ++mismatches <= 5)
                                ADD_FAILURE() << (accumulate ? "ONE+ONE" : "DST_COLOR") << " bits " << bits << " s "
                                              << i << " d " << d << ": kernel " << out[std::size_t(i)] << ", scalar "
                                              << expected;
                        }
                    }
                }
        EXPECT_EQ(mismatches, 0);
    });
}

TEST(LaneKernels, TheBestInstructionSetIsChosen) {
    const std::vector<std::string> sets = lanes::instruction_sets();
    ASSERT_FALSE(sets.empty());
    EXPECT_EQ(lanes::instruction_set(), sets.front());
}

} // namespace
} // namespace passplan::runtime
