#pragma once
// Integer arithmetic on unsigned normalised values: an 8-bit code k stands for k/255.
//
// Every fixed-function unit of the pipeline is built from these few exact operations, so
// they are checked exhaustively (tests/runtime/unorm_test.cpp) against real arithmetic.
// All of them work on values that fit 16-bit lanes before the final shift.

#include <cstdint>

namespace passplan::runtime {

inline constexpr std::uint32_t unorm8_max = 255;
inline constexpr std::uint32_t unorm8_one_squared = 255 * 255; // 1.0 as a product of two codes

// round(x / 255), ties cannot occur (255 is odd); exact for 0 ≤ x ≤ 65662.
constexpr std::uint32_t div255_round(std::uint32_t x) { return (x + 128 + ((x + 128) >> 8)) >> 8; }

// div255_round on a 16-bit lane, x ≤ 255²: every intermediate fits 16 bits, so the loop
// vectorises as 16-bit arithmetic.
constexpr std::uint16_t div255_round16(std::uint16_t x) {
    const auto biased = std::uint16_t(x + 128);
    return std::uint16_t(std::uint16_t(biased + (biased >> 8)) >> 8);
}

// floor(x / 255); exact for 0 ≤ x ≤ 65789.
constexpr std::uint32_t div255_floor(std::uint32_t x) { return (x + 1 + ((x + 1) >> 8)) >> 8; }

// llvmpipe's lp_build_mul_norm for 8 bits: (ab + (ab >> 8) + 128) >> 8. It equals
// round(ab/255) on all but 24 of the 65,536 pairs.
constexpr std::uint32_t mul_norm(std::uint32_t a, std::uint32_t b) {
    const std::uint32_t product = a * b;
    return (product + (product >> 8) + 128) >> 8;
}

// The product of old software rasterisers: (a·(b+1)) >> 8, exact at b = 255 and at 0.
constexpr std::uint32_t swrast_product(std::uint32_t a, std::uint32_t b) { return (a * (b + 1)) >> 8; }

constexpr std::uint32_t saturate8(std::int32_t value) {
    return value < 0 ? 0u : value > 255 ? 255u : std::uint32_t(value);
}

// The largest code of a b-bit channel, 2^b − 1.
constexpr std::uint32_t code_max(int bits) { return bits >= 32 ? 0xFFFFFFFFu : (1u << bits) - 1u; }

// A b-bit code k read as an 8-bit code: round(k·255 / (2^b − 1)). Ties cannot occur
// because 2^b − 1 is odd.
constexpr std::uint32_t widen_to_8(std::uint32_t code, int bits) {
    if (bits == 8) return code;
    const std::uint64_t max = code_max(bits);
    return std::uint32_t((2 * std::uint64_t(code) * 255 + max) / (2 * max));
}

// The same, floored: floor(k·255 / (2^b − 1)) (the truncate model's conversions).
constexpr std::uint32_t widen_to_8_floor(std::uint32_t code, int bits) {
    if (bits == 8) return code;
    return std::uint32_t(std::uint64_t(code) * 255 / code_max(bits));
}

// An 8-bit code stored in b bits by rounding to nearest: round(k·(2^b − 1) / 255).
constexpr std::uint32_t narrow_from_8(std::uint32_t value, int bits) {
    if (bits == 8) return value;
    return std::uint32_t((2 * std::uint64_t(value) * code_max(bits) + 255) / 510);
}

// The same by truncation: floor(k·(2^b − 1) / 255).
constexpr std::uint32_t narrow_from_8_floor(std::uint32_t value, int bits) {
    if (bits == 8) return value;
    return std::uint32_t(std::uint64_t(value) * code_max(bits) / 255);
}

// Narrowing by dropping low bits, k >> (8 − b), as llvmpipe and old rasterisers store
// rgb565; for b > 8 the code is widened exactly instead (k·(2^b − 1)/255 is an integer
// for b = 16, since 65535 = 255·257).
constexpr std::uint32_t narrow_from_8_shift(std::uint32_t value, int bits) {
    if (bits <= 8) return value >> (8 - bits);
    return std::uint32_t(std::uint64_t(value) * code_max(bits) / 255);
}

} // namespace passplan::runtime
