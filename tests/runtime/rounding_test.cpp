// Every binary operation of every rounding model over all 65,536 8-bit pairs (and the lerp
// over all 16,777,216 triples), against double-precision formulas written independently here.
#include "runtime/rounding.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace passplan::runtime {
namespace {

constexpr RoundingModel Exact = RoundingModel::Exact;
constexpr RoundingModel Llvmpipe = RoundingModel::Llvmpipe;
constexpr RoundingModel Truncate = RoundingModel::Truncate;
constexpr RoundingModel Swrast = RoundingModel::Swrast;

// Clamp a value in units of 1/255 and round to nearest, half up.
double nearest(double value) { return std::floor(std::clamp(value, 0.0, 255.0) + 0.5); }
double floored(double value) { return std::floor(std::clamp(value, 0.0, 255.0)); }
double swrast_product_real(double a, double b) { return std::floor(a * (b + 1) / 256.0); }
double mul_norm_real(double a, double b) {
    const double product = a * b;
    return std::floor((product + std::floor(product / 256.0) + 128.0) / 256.0);
}

template <RoundingModel model> double round_model(double value) {
    return model == Truncate ? floored(value) : nearest(value);
}

template <RoundingModel model> void check_pairs() {
    using A = CombineArithmetic<model>;
    for (int shift = 0; shift <= 2; ++shift) {
        const double scale = 1 << shift;
        for (std::uint32_t a = 0; a < 256; ++a) {
            ASSERT_EQ(A::replace(a, shift), round_model<model>(scale * a));
            for (std::uint32_t b = 0; b < 256; ++b) {
                double product = round_model<model>(scale * a * b / 255.0);
                if (model == Swrast) product = std::min(255.0, swrast_product_real(a, b) * scale);
                ASSERT_EQ(A::modulate(a, b, shift), product) << a << " " << b << " scale " << scale;
                ASSERT_EQ(A::add(a, b, shift), round_model<model>(scale * (double(a) + b)));
                ASSERT_EQ(A::subtract(a, b, shift), round_model<model>(scale * (double(a) - b)));
                if (model != Llvmpipe) {
                    // Ties (scale 1): exact rounds half up, truncate and swrast floor.
                    const double signed_sum = scale * (double(a) + b - 127.5);
                    const double expected = model == Exact ? nearest(signed_sum) : floored(signed_sum);
                    ASSERT_EQ(A::add_signed(a, b, shift), expected) << a << " " << b << " scale " << scale;
                }
            }
        }
    }
}

TEST(Rounding, ExactPairs) { check_pairs<Exact>(); }
TEST(Rounding, LlvmpipePairs) { check_pairs<Llvmpipe>(); }
TEST(Rounding, TruncatePairs) { check_pairs<Truncate>(); }
TEST(Rounding, SwrastPairs) { check_pairs<Swrast>(); }

TEST(Rounding, ExactAddSignedTiesRoundHalfUp) {
    EXPECT_EQ(CombineArithmetic<Exact>::add_signed(0, 128, 0), 1u);   // 0.5 → 1
    EXPECT_EQ(CombineArithmetic<Exact>::add_signed(0, 127, 0), 0u);   // −0.5 → 0
    EXPECT_EQ(CombineArithmetic<Exact>::add_signed(100, 100, 0), 73u); // 72.5 → 73
    EXPECT_EQ(CombineArithmetic<Truncate>::add_signed(100, 100, 0), 72u);
    EXPECT_EQ(CombineArithmetic<Exact>::add_signed(255, 255, 0), 255u);
    EXPECT_EQ(CombineArithmetic<Exact>::add_signed(100, 100, 1), 145u); // 2·72.5
}

// llvmpipe's float ADD_SIGNED: at scale 1 every input is a tie and the result is one of
// its two neighbours; at scales 2 and 4 there is no tie and it equals the exact result.
TEST(Rounding, LlvmpipeAddSignedPicksANeighbourOfEveryTie) {
    int ties_up = 0;
    int ties_inside = 0;
    for (std::uint32_t a = 0; a < 256; ++a)
        for (std::uint32_t b = 0; b < 256; ++b) {
            const double value = double(a) + b - 127.5;
            const std::uint32_t result = CombineArithmetic<Llvmpipe>::add_signed(a, b, 0);
            if (value > 0 && value < 255) {
                ++ties_inside;
                ASSERT_TRUE(result == std::floor(value) || result == std::ceil(value)) << a << " " << b;
                if (result == std::ceil(value)) ++ties_up;
            } else {
                ASSERT_EQ(result, nearest(value));
            }
            for (int shift = 1; shift <= 2; ++shift)
                ASSERT_EQ(CombineArithmetic<Llvmpipe>::add_signed(a, b, shift), nearest((1 << shift) * value));
        }
    EXPECT_EQ(ties_inside, 65536 - 8256 - 8256);
    // Measured, and documented in docs/precision.md: most ties go up, not all.
    EXPECT_GT(ties_up, ties_inside / 2);
    EXPECT_LT(ties_up, ties_inside);
    RecordProperty("llvmpipe_add_signed_ties_up", ties_up);
    RecordProperty("llvmpipe_add_signed_ties", ties_inside);
}

template <RoundingModel model> void check_interpolate_triples() {
    using A = CombineArithmetic<model>;
    for (std::uint32_t a0 = 0; a0 < 256; ++a0)
        for (std::uint32_t a1 = 0; a1 < 256; ++a1)
            for (std::uint32_t a2 = 0; a2 < 256; ++a2) {
                double expected = round_model<model>((double(a0) * a2 + double(a1) * (255 - a2)) / 255.0);
                if (model == Swrast)
                    expected = std::min(255.0, swrast_product_real(a0, a2) + swrast_product_real(a1, 255 - a2));
                ASSERT_EQ(A::interpolate(a0, a1, a2, 0), expected) << a0 << " " << a1 << " " << a2;
            }
    for (int shift = 1; shift <= 2; ++shift)
        for (std::uint32_t a0 = 0; a0 < 256; a0 += 3)
            for (std::uint32_t a1 = 0; a1 < 256; a1 += 5)
                for (std::uint32_t a2 = 0; a2 < 256; ++a2) {
                    double expected =
                        round_model<model>((1 << shift) * (double(a0) * a2 + double(a1) * (255 - a2)) / 255.0);
                    if (model == Swrast)
                        expected = std::min(255.0, (swrast_product_real(a0, a2) + swrast_product_real(a1, 255 - a2)) *
                                                       (1 << shift));
                    ASSERT_EQ(A::interpolate(a0, a1, a2, shift), expected);
                }
}

TEST(Rounding, ExactInterpolateAllTriples) { check_interpolate_triples<Exact>(); }
TEST(Rounding, LlvmpipeInterpolateAllTriples) { check_interpolate_triples<Llvmpipe>(); }
TEST(Rounding, TruncateInterpolateAllTriples) { check_interpolate_triples<Truncate>(); }
TEST(Rounding, SwrastInterpolateAllTriples) { check_interpolate_triples<Swrast>(); }

// DOT3 over all pairs with the same value in r, g and b, and hand-computed vectors.
TEST(Rounding, Dot3) {
    for (std::uint32_t a = 0; a < 256; ++a)
        for (std::uint32_t b = 0; b < 256; ++b) {
            const std::uint32_t first[3] = {a, a, a};
            const std::uint32_t second[3] = {b, b, b};
            // 255·4·3·(a/255 − ½)(b/255 − ½) = 3(2a − 255)(2b − 255)/255, one division.
            for (int shift = 0; shift <= 2; ++shift) {
                const double value = (1 << shift) * 3.0 * (2.0 * a - 255) * (2.0 * b - 255) / 255.0;
                ASSERT_EQ(CombineArithmetic<Exact>::dot3(first, second, shift), nearest(value));
                ASSERT_EQ(CombineArithmetic<Llvmpipe>::dot3(first, second, shift), nearest(value));
                ASSERT_EQ(CombineArithmetic<Truncate>::dot3(first, second, shift), floored(value));
                const double term = std::floor((2.0 * a - 255) * (2.0 * b - 255) / 256.0);
                ASSERT_EQ(CombineArithmetic<Swrast>::dot3(first, second, shift), floored(3 * term * (1 << shift)));
            }
        }
    // A normal (255, 128, 128) against a light (255, 128, 128): 4·(0.25 + 2·0.5²/255²) → 1.
    const std::uint32_t normal[3] = {255, 128, 128};
    EXPECT_EQ(CombineArithmetic<Exact>::dot3(normal, normal, 0), 255u);
    const std::uint32_t flat[3] = {128, 128, 128};
    EXPECT_EQ(CombineArithmetic<Exact>::dot3(normal, flat, 0), 1u); // 4·(127.5·0.5 + …)/255² ·255 = 1.0039
    const std::uint32_t opposite[3] = {0, 128, 128};
    EXPECT_EQ(CombineArithmetic<Exact>::dot3(normal, opposite, 0), 0u);
}

template <RoundingModel model> void check_dot3_channels() {
    for (std::uint32_t a = 0; a < 256; ++a)
        for (std::uint32_t b = 0; b < 256; ++b) {
            const std::uint32_t first[3] = {a, b, 255 - a};
            const std::uint32_t second[3] = {b, a, 128};
            for (int shift = 0; shift <= 2; ++shift)
                ASSERT_EQ(CombineArithmetic<model>::dot3_channels(std::int32_t(a), std::int32_t(b), std::int32_t(255 - a),
                                                                  std::int32_t(b), std::int32_t(a), 128, shift),
                          CombineArithmetic<model>::dot3(first, second, shift));
        }
}

TEST(Rounding, Dot3ChannelsEqualsDot3) {
    check_dot3_channels<Exact>();
    check_dot3_channels<Llvmpipe>();
    check_dot3_channels<Truncate>();
    check_dot3_channels<Swrast>();
}

// Blending: one product, and two products summed (OVER: s·α + d·(1 − α)) over all triples.
template <RoundingModel model> double blend_product_real(double value, double factor) {
    switch (model) {
    case Llvmpipe: return mul_norm_real(value, factor);
    case Swrast: return swrast_product_real(value, factor);
    case Truncate: return std::floor(value * factor / 255.0);
    case Exact: break;
    }
    return std::floor(value * factor / 255.0 + 0.5);
}

template <RoundingModel model> void check_blend() {
    using B = BlendArithmetic<model>;
    for (std::uint32_t s = 0; s < 256; ++s)
        for (std::uint32_t f = 0; f < 256; ++f)
            ASSERT_EQ(B::finish(B::term(s, f)), blend_product_real<model>(s, f)) << s << " " << f;
    std::uint64_t off_exact = 0;
    for (std::uint32_t s = 0; s < 256; ++s)
        for (std::uint32_t d = 0; d < 256; ++d)
            for (std::uint32_t alpha = 0; alpha < 256; ++alpha) {
                const double real = (double(s) * alpha + double(d) * (255 - alpha)) / 255.0;
                double expected = round_model<model>(real);
                if (B::rounds_each_product)
                    expected = std::min(255.0, blend_product_real<model>(s, alpha) +
                                                   blend_product_real<model>(d, 255 - alpha));
                const std::uint32_t result = B::finish(B::add(B::term(s, alpha), B::term(d, 255 - alpha)));
                ASSERT_EQ(result, expected) << s << " " << d << " " << alpha;
                if (result != nearest(real)) ++off_exact;
            }
    // Subtraction (Cs·As − Cd·1) over all pairs, for a few source alphas.
    for (std::uint32_t alpha : {0u, 1u, 127u, 128u, 254u, 255u})
        for (std::uint32_t s = 0; s < 256; ++s)
            for (std::uint32_t d = 0; d < 256; ++d) {
                double expected = round_model<model>((double(s) * alpha - double(d) * 255) / 255.0);
                if (B::rounds_each_product)
                    expected = std::max(0.0, blend_product_real<model>(s, alpha) - blend_product_real<model>(d, 255));
                ASSERT_EQ(B::finish(B::subtract(B::term(s, alpha), B::term(d, 255))), expected);
                ASSERT_EQ(B::finish(B::add(B::term(s, 255), B::term(d, 255))), std::min(255u, s + d));
            }
    ::testing::Test::RecordProperty("over_off_exact_triples", std::to_string(off_exact));
    if (model == Exact) {
        EXPECT_EQ(off_exact, 0u);
    }
    if (model == Llvmpipe) {
        // docs/precision.md, llvmpipe: 1 LSB off exact on about a quarter of the triples.
        EXPECT_GT(off_exact, 16777216u / 5);
        EXPECT_LT(off_exact, 16777216u / 3);
    }
}

TEST(Rounding, ExactBlend) { check_blend<Exact>(); }
TEST(Rounding, LlvmpipeBlend) { check_blend<Llvmpipe>(); }
TEST(Rounding, TruncateBlend) { check_blend<Truncate>(); }
TEST(Rounding, SwrastBlend) { check_blend<Swrast>(); }

TEST(Rounding, DitheredFinishPicksFloorOrCeilingByThreshold) {
    for (std::uint32_t combined = 0; combined <= 65025; ++combined) {
        const double c = combined / 255.0;
        for (std::uint32_t threshold = 0; threshold < 16; ++threshold) {
            const double expected = std::floor(c) + ((c - std::floor(c)) > (threshold + 0.5) / 16.0 ? 1 : 0);
            ASSERT_EQ(BlendArithmetic<Exact>::finish_dithered(combined, threshold), expected);
            ASSERT_EQ(BlendArithmetic<Llvmpipe>::finish_dithered(combined / 255, threshold), combined / 255);
        }
    }
}

TEST(Rounding, DispatchReachesEveryModel) {
    for (RoundingModel model : {Exact, Llvmpipe, Truncate, Swrast})
        EXPECT_EQ(with_rounding_model(model, [](auto constant) { return decltype(constant)::value; }), model);
}

} // namespace
} // namespace passplan::runtime
