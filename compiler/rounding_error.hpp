#pragma once
// rounding_error: the worst case of every single rounding step, per rounding model.
//
// The static bound (compiler/bound.hpp) charges each unit of a plan the largest error its
// own rounding can add on 8-bit inputs: |computed − clamp(real result)|, the real result
// taken from the unit's exact inputs. Each figure below is derived from the formulas the
// runtime executes (runtime/rounding.hpp, runtime/unorm.hpp, runtime/pixel_convert.cpp) and
// is checked against them over every 8-bit input in tests/runtime/bound_soundness_test.cpp;
// docs/precision.md ("Static bound") lists them with where each comes from.
//
// The compiler cannot call the runtime (the runtime depends on it), so the numbers live
// here as data and the exhaustive test keeps them honest.
//
// Units: LSB of the step's own output — 1/255 for texture stages, blend terms and 8-bit
// codes, 1/(2^b − 1) for a store into a b-bit channel.

#include "compiler/gl_enums.hpp"

namespace passplan::compiler {

// A texture stage computing `function` with RGB_SCALE / ALPHA_SCALE `scale` (1, 2, 4),
// against clamp(scale·F) of its exact 8-bit arguments. 127/255 where a product rounds to
// nearest (255 is odd, so it never ties), 254/255 where it floors, 0.5 for ADD_SIGNED at
// scale 1 (every result is a tie), 0 for REPLACE, ADD and SUBTRACT; swrast rounds each
// product before the scale, so its error grows with the scale.
double combine_error_lsb(RoundingModel model, CombineFunction function, int scale);

// One blend product value × factor in the 8-bit blender, for a factor that is neither 0
// nor 1 (those are exact in every model): llvmpipe's mul_norm is within 128/255, swrast's
// (a·(b+1))>>8 within 254/255; exact and truncate keep the whole product (0).
double blend_term_error_lsb(RoundingModel model);

// The 8-bit blender's final rounding of the combined terms: exact 127/255, truncate
// 254/255, dithered 247/255 (exact and truncate only); llvmpipe and swrast add terms that
// are already 8-bit codes (0).
double blend_finish_error_lsb(RoundingModel model, bool dither);

// An exact rational result stored once into a channel that is not 8 bits (exact and truncate
// blending there, in that channel's LSB): nearest 0.5, floor 1, dithered 31/32. These are
// suprema over every denominator.
double rational_store_error_lsb(RoundingModel model, bool dither);

// An 8-bit code k stored into a b-bit channel (store_from_8), in b-bit LSB: exact and
// truncate convert k/255 to nearest / floor / dithered; llvmpipe, and swrast without
// dithering, keep the top bits (k >> (8 − b)). 0 for 8 bits and for 16 (k·257 is exact).
double store_error_lsb(RoundingModel model, int bits, bool dither);

// A b-bit code read back as an 8-bit code (copies to textures; llvmpipe's and swrast's
// blenders on narrow formats), in 8-bit LSB: round(k·255/(2^b − 1)), floored by truncate.
double read_error_lsb(RoundingModel model, int bits);

// The fog blend f·C + (1 − f)·Cf rounded to an 8-bit code, against its real value (f is not a
// rational of small denominator, so the value may lie as close to a tie as it likes): exact
// 0.5, truncate and swrast 1 (suprema), each with 10⁻⁹ for the double arithmetic before;
// llvmpipe and softpipe 0.5 plus the float arithmetic before the pack (as softpipe's blend).
double fog_error_lsb(RoundingModel model);

// A value in [0,1] stored as float32 (half an ulp at 1), in value units, with room for
// the double arithmetic before it.
inline constexpr double float32_store_error = 0x1p-25 + 1e-12;

// A real constant in [0,1] given to the hardware as an 8-bit code rounds half up (Mesa's
// rule; docs/precision.md): an input error of up to half an LSB.
inline constexpr double constant_error_lsb = 0.5;

} // namespace passplan::compiler
