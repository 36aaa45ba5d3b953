#pragma once
// The integer arithmetic of the N64 RDP's colour combiner, blender and dither, channel by
// channel, as angrylion's RDP computes it (docs/targets.md, "N64 RDP arithmetic"), for the
// N64 RDP combiner model to compute exactly. The combiner forms (A − B)·C + D once or twice
// (one or two cycles) with 9-bit signed intermediates; the blender forms P·a + M·b over
// 5-bit alphas and divides by their sum as the hardware does, bit by bit.

#include <array>
#include <cstdint>

namespace passplan::runtime::rdp {

// The combiner input 1.0 (A, B and D read it; C has no 1.0).
inline constexpr int one = 256;

// How the combiner reads a 9-bit value as A, B or D: 0..383 as they are, and the values whose
// top two bits are set as −128..−1.
constexpr int extend_9(int value) {
    value &= 0x1FF;
    return (value & 0x180) == 0x180 ? value - 512 : value;
}

// How it reads one as C: two's complement, −256..255.
constexpr int signed_9(int value) {
    value &= 0x1FF;
    return value & 0x100 ? value - 512 : value;
}

// One cycle's 9-bit result: (A − B)·C + D·256, plus 128, in 256ths dropped, its low 9 bits.
// The second cycle reads the first's result as COMBINED.
constexpr int combine(int a, int b, int c, int d) {
    return (((extend_9(a) - extend_9(b)) * signed_9(c) + extend_9(d) * 256 + 128) >> 8) & 0x1FF;
}

// The 8-bit colour a 9-bit result leaves the combiner as: 0..255 as it is, 256..383 as 255
// and the negative values (top two bits set) as 0.
constexpr int clamp_9(int value) {
    value &= 0x1FF;
    return (value & 0x180) == 0x180 ? 0 : value & 0x100 ? 255 : value;
}

// The blender's division, as the hardware performs it: an 8-step non-restoring division of the
// 11-bit n by the 4-bit d that keeps a 3-bit partial remainder, one quotient bit a step. It
// equals ⌊n/d⌋ wherever that fits in 8 bits and d ≤ 8; other inputs give what the hardware's
// narrow remainder gives.
constexpr int divide_bit_serially(int d, int n) {
    d &= 0xF;
    n &= 0x7FF;
    const int minus_d = (~d & 0xF) + 1; // −d in 4 bits, plus a carry into the sum
    int quotient = 0;
    int remainder = (minus_d + (n >> 8)) & 7; // the top three bits of n, less d
    bool last_bit = false; // the first step adds d back
    for (int step = 0; step < 8; ++step) {
        const int next = (n >> (7 - step)) & 1;
        const int sum = (last_bit ? minus_d : d) + (remainder << 1) + next;
        remainder = sum & 7;
        last_bit = (sum & 0x10) != 0;
        if (last_bit) quotient |= 1 << (7 - step);
    }
    return quotient;
}

// One colour channel of the blender, P·a + M·b: the alphas a and b (8-bit; b is 1 − a, the
// memory's alpha or 255) keep their top 5 bits, b one more. With force_blend the sum is
// divided by 32; otherwise by the two alphas' sum, bit by bit.
constexpr int blend(int p, int a, int m, int b, bool force_blend) {
    const int a5 = a >> 3, b5 = b >> 3;
    const int sum = p * a5 + m * (b5 + 1);
    if (force_blend) return (sum >> 5) & 0xFF;
    const int divisor = ((a5 & ~3) + (b5 & ~3) + 4) >> 2;
    return divide_bit_serially(divisor, sum >> 2);
}

// RGB dither before a 16-bit framebuffer keeps 5 bits a channel: a value whose low 3 bits
// exceed the pixel's threshold (0..7) goes up to the next multiple of 8 (255 above 247).
constexpr int dither(int value, int threshold) {
    if ((value & 7) <= threshold) return value;
    return value > 247 ? 255 : (value & 0xF8) + 8;
}

// The thresholds by pixel, index (y mod 4)·4 + (x mod 4): the magic square and the Bayer
// matrix the RDP offers.
inline constexpr std::array<int, 16> magic_square = {0, 6, 1, 7, 4, 2, 5, 3, 3, 5, 2, 4, 7, 1, 6, 0};
inline constexpr std::array<int, 16> bayer_matrix = {0, 4, 1, 5, 4, 0, 5, 1, 3, 7, 2, 6, 7, 3, 6, 2};

} // namespace passplan::runtime::rdp
