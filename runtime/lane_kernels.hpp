#pragma once
// The span stages' arithmetic on SIMD lanes: texture-combine functions and the 8-bit
// blender, for the integer rounding models, compiled for every instruction set Highway
// targets (SSSE3, SSE4, AVX2, AVX-512 on x86, and a portable 128-bit fallback) and chosen
// at run time for the machine (dynamic dispatch): one binary, the widest lanes it can use.
//
// Every arithmetic kernel works on a span's `count` lanes of 16-bit values rounded up to whole
// vectors, never past lanes_in_use(count) (span.hpp): lanes past the count hold leftovers
// that are computed and never stored, so no kernel has a tail loop or a per-lane branch. Each computes the same codes as the scalar formulas of
// runtime/rounding.hpp: tests/runtime/lane_kernels_test.cpp compares them exhaustively on
// every instruction set the machine runs.

#include "compiler/gl_enums.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace passplan::runtime {
enum class Quantization : std::uint8_t; // pixel_convert.hpp
}

namespace passplan::runtime::lanes {

// The models whose combine and blend arithmetic the kernels do (llvmpipe's and softpipe's
// texture units are float chains, float_chain.hpp; their blending here is llvmpipe's).
constexpr bool has_combine_kernel(RoundingModel model) {
    return model == RoundingModel::Exact || model == RoundingModel::Truncate || model == RoundingModel::Swrast;
}
constexpr bool has_blend_kernel(RoundingModel model) { return model != RoundingModel::Softpipe; }

// The arguments of a combine function over one or more channels: argument k of channel c is
// lanes[k] + c·stride[k] (stride span_capacity for a colour operand, 0 for alpha read by
// every channel); null for an argument the function does not read.
struct Operands {
    const std::uint16_t* lanes[3] = {nullptr, nullptr, nullptr};
    std::size_t stride[3] = {0, 0, 0};
};

// The blend of a fused pass (fast_paths.hpp): none, ONE + ONE, or OVER.
enum class FusedBlend : std::uint8_t { None, Add, Over, General };

// Any blend of 8-bit values (FusedBlend::General, with a FusedUnit): the equation of each half,
// and per factor the source of its colour lanes and of its alpha lane (0 zero, 1 the fragment,
// 2 the destination, 3 the constant, 4 min(As, 1 − Ad)), whether its colour lanes read that
// source's alpha, and the complement of each lane of the pixel.
struct FusedFactors {
    BlendEquation equation[2] = {BlendEquation::Add, BlendEquation::Add}; // RGB, alpha
    std::uint8_t colour_source[2] = {}; // [0] source factor, [1] destination factor
    std::uint8_t alpha_source[2] = {};
    bool broadcast_alpha[2] = {};
    std::uint16_t complement[2][4] = {};
    std::uint16_t constant[2][4] = {}; // per factor, as it reads the constant colour
    bool absent[4] = {}; // the format does not store the channel: it reads as alpha 1, colour 0
};

// Unit 1 of a fused pass when it is not MODULATE(TEXTURE, PREVIOUS): any function on each
// half (DOT3 too) at any scale, each argument's colour lanes and alpha lane read from unit 0's
// texel (0, which is also PREVIOUS), unit 1's texel (1) or a constant (2), each lane of the
// pixel complemented (255) or not. A texel's colour lanes read its own channel; a constant
// argument's lanes are given as read, operand applied.
struct FusedUnit {
    CombineFunction rgb_function = CombineFunction::Modulate;
    CombineFunction alpha_function = CombineFunction::Modulate;
    int rgb_shift = 0;
    int alpha_shift = 0;
    std::uint8_t colour_source[3] = {};
    std::uint8_t alpha_source[3] = {};
    std::uint16_t complement[3][4] = {};
    std::uint16_t constant[3][4] = {};
};

// What a fused pass reads and writes: `count` interleaved RGBA8 pixels of `first` (unit 0's
// texture), of `second` when unit 1 MODULATEs by it, and of the framebuffer's bytes.
struct FusedPixels {
    const std::uint8_t* first = nullptr;
    const std::uint8_t* second = nullptr; // null: no MODULATE
    std::uint8_t* destination = nullptr;
    int count = 0;
    bool previous_first = true; // MODULATE reads PREVIOUS as its first argument (swrast's order)
    unsigned writes = 15;       // bit c: the format stores channel c
    bool luminance = false;     // the red result goes to r, g and b
    // Other formats (no OVER): codes of 2^b − 1 levels per channel in bytes (levels[c], 0 for
    // a channel not stored; exact and truncate), or 16-bit codes (words), or floats (floats),
    // in place of the bytes of 8-bit codes at `destination`.
    const std::uint16_t* levels = nullptr;
    std::uint16_t* words = nullptr;
    float* floats = nullptr;
    // Unit 1 in general (formats of 8-bit channels, exact, truncate and swrast): `second` is
    // its texel, and `previous_first` is not read.
    const FusedUnit* unit = nullptr;
    const FusedFactors* factors = nullptr; // FusedBlend::General
};

// The kernels for the instruction set in use, resolved once (not per call).
struct KernelTable {
    void (*combine)(RoundingModel, CombineFunction, int, const Operands&, std::uint16_t*, int, int);
    void (*dot3)(RoundingModel, int, const std::uint16_t* const (&)[3], const std::uint16_t* const (&)[3],
                 std::uint16_t*, int);
    void (*complement)(const std::uint16_t*, std::uint16_t*, int, int);
    void (*blend_channel)(RoundingModel, bool, BlendEquation, const std::uint16_t*, const std::uint16_t*,
                          const std::uint16_t*, const std::uint16_t*, const std::uint16_t*, std::uint16_t*, int);
    void (*store_from_8)(RoundingModel, bool, int, const std::uint16_t*, const std::uint16_t*, std::uint16_t*, int);
    void (*blend_integer)(bool, Quantization, int, const std::uint16_t*, const std::uint16_t*, const std::uint16_t*,
                          std::uint16_t*, int);
    void (*widen_rgba8)(const std::uint8_t*, std::uint16_t*, int);
    void (*deinterleave_rgba16)(const std::uint16_t*, std::uint16_t*, int);
    void (*interleave_rgba16)(const std::uint16_t*, std::uint16_t*, int);
    void (*store_rgba16_masked)(const std::uint16_t* const (&)[4], std::uint16_t*, int, unsigned,
                                const std::uint8_t*);
    void (*narrow_rgba8)(const std::uint16_t*, std::uint8_t*, int);
    int (*fused_pass)(RoundingModel, FusedBlend, const FusedPixels&);
    void (*store_rgba8_masked)(const std::uint16_t* const (&)[4], std::uint8_t*, int, unsigned, const std::uint8_t*);
};
KernelTable chosen_kernel_table();
inline KernelTable& kernel_table() {
    static KernelTable table = chosen_kernel_table();
    return table;
}

// out = function(a0, a1, a2) scaled by 2^shift, as CombineArithmetic<model> (not DOT3), for
// `channels` channels of `count` lanes: channel c goes to out + c·span_capacity.
inline void combine(RoundingModel model, CombineFunction function, int shift, const Operands& operands,
                    std::uint16_t* out, int channels, int count) {
    kernel_table().combine(model, function, shift, operands, out, channels, count);
}
// One channel; arguments a function does not read may be null.
inline void combine(RoundingModel model, CombineFunction function, int shift, const std::uint16_t* a0,
                    const std::uint16_t* a1, const std::uint16_t* a2, std::uint16_t* out, int count) {
    Operands operands;
    operands.lanes[0] = a0;
    operands.lanes[1] = a1;
    operands.lanes[2] = a2;
    kernel_table().combine(model, function, shift, operands, out, 1, count);
}

// out = DOT3 of the channel triples (r0, g0, b0) and (r1, g1, b1), as
// CombineArithmetic<model>::dot3_channels.
inline void dot3(RoundingModel model, int shift, const std::uint16_t* const (&first)[3],
                 const std::uint16_t* const (&second)[3], std::uint16_t* out, int count) {
    kernel_table().dot3(model, shift, first, second, out, count);
}

// out = 255 − in over `count` lanes of `channels` channels, span_capacity apart.
inline void complement(const std::uint16_t* in, std::uint16_t* out, int channels, int count) {
    kernel_table().complement(in, out, channels, count);
}

// One channel of the 8-bit blender: out = equation(s·S, d·D) finished as
// BlendArithmetic<model> does, dithered by `threshold` when `dithered` (exact, truncate).
inline void blend_channel(RoundingModel model, bool dithered, BlendEquation equation, const std::uint16_t* s,
                          const std::uint16_t* S, const std::uint16_t* d, const std::uint16_t* D,
                          const std::uint16_t* threshold, std::uint16_t* out, int count) {
    kernel_table().blend_channel(model, dithered, equation, s, S, d, D, threshold, out, count);
}

// One channel of 8-bit values stored in a channel of `bits` bits (1..8 or 16), as
// store_from_8(model, value, bits, dither, threshold) (pixel_convert.hpp).
inline void store_from_8(RoundingModel model, bool dither, int bits, const std::uint16_t* values,
                         const std::uint16_t* threshold, std::uint16_t* out, int count) {
    kernel_table().store_from_8(model, dither, bits, values, threshold, out, count);
}

// The integer blends of a channel of `bits` bits (1..8; 16 only accumulating), with M = 2^b − 1:
// accumulate (ONE, ONE): min(M, d + Q(s·M/255)); otherwise (DST_COLOR·s): Q(s·d/255), Q as
// quantize_over_255.
inline void blend_integer(bool accumulate, Quantization quantization, int bits, const std::uint16_t* s,
                          const std::uint16_t* d, const std::uint16_t* threshold, std::uint16_t* out, int count) {
    kernel_table().blend_integer(accumulate, quantization, bits, s, d, threshold, out, count);
}

// `count` interleaved pixels and the four channel arrays of span lanes (lanes[c·span_capacity
// + i]): RGBA8 texels widened to 16 bits, 16-bit framebuffer codes out and back.
inline void widen_rgba8(const std::uint8_t* texels, std::uint16_t* lanes, int count) {
    kernel_table().widen_rgba8(texels, lanes, count);
}
inline void deinterleave_rgba16(const std::uint16_t* pixels, std::uint16_t* lanes, int count) {
    kernel_table().deinterleave_rgba16(pixels, lanes, count);
}
inline void interleave_rgba16(const std::uint16_t* lanes, std::uint16_t* pixels, int count) {
    kernel_table().interleave_rgba16(lanes, pixels, count);
}

// Stores channel c of sources[c] into `count` interleaved pixels where bit c of `channels` is
// set and the lane is alive (alive null: all of them), keeping the rest of each pixel.
inline void store_rgba16_masked(const std::uint16_t* const (&sources)[4], std::uint16_t* pixels, int count,
                                unsigned channels, const std::uint8_t* alive) {
    kernel_table().store_rgba16_masked(sources, pixels, count, channels, alive);
}

// The same for framebuffers of byte codes (every format but rgba16): lanes of codes ≤ 255 to
// `count` interleaved RGBA8 pixels, and the masked store.
inline void narrow_rgba8(const std::uint16_t* lanes, std::uint8_t* pixels, int count) {
    kernel_table().narrow_rgba8(lanes, pixels, count);
}
inline void store_rgba8_masked(const std::uint16_t* const (&sources)[4], std::uint8_t* pixels, int count,
                               unsigned channels, const std::uint8_t* alive) {
    kernel_table().store_rgba8_masked(sources, pixels, count, channels, alive);
}

// A fused pass over whole vectors of its pixels, with the products of `model` (exact,
// truncate or swrast; OVER as exact or truncate round it); returns how many pixels it did,
// the rest (fewer than one vector) being the caller's.
inline int fused_pass(RoundingModel model, FusedBlend blend, const FusedPixels& pixels) {
    return kernel_table().fused_pass(model, blend, pixels);
}

// The instruction set the kernels run on, e.g. "AVX2".
std::string instruction_set();

// For tests: every instruction set compiled in that this machine runs, and a way to run the
// kernels on one of them (index into that list; -1 restores the best).
std::vector<std::string> instruction_sets();
void use_instruction_set(int index);

} // namespace passplan::runtime::lanes
