#pragma once
// Blending (ES 1.1 §4.1.7 with OES_blend_subtract, OES_blend_func_separate,
// OES_blend_equation_separate, EXT_blend_minmax and GL 1.4's constant colour), followed by
// the conversion of the result into framebuffer codes with or without dithering.
//
// result = equation(Cs·S, Cd·D) per channel, clamped to [0,1], stored once (pixel_convert).
// The destination is read back as k/(2^b − 1); a format without alpha reads Ad = 1.
// Which arithmetic runs depends on the format and the rounding model:
//  - formats whose channels are all 8 bits: BlendArithmetic<model> in 16-bit lanes;
//  - exact / truncate on other integer formats: exact rational arithmetic (blend_fraction),
//    except ONE + ONE and DST_COLOR·s, which are integer kernels with the same result;
//  - llvmpipe / swrast on other integer formats: the destination is read as 8 bits, blended
//    by the model's 8-bit arithmetic, and stored back (store_from_8);
//  - float32: double arithmetic, stored as float without rounding.
// Without blending the fragment value is converted the same way (store_from_8).

#include "compiler/gl_enums.hpp"
#include "compiler/plan.hpp"
#include "runtime/image.hpp"
#include "runtime/pixel_convert.hpp"
#include "runtime/span.hpp"

#include <array>
#include <cstdint>
#include <memory>

namespace passplan::runtime {

// A blend factor for 8-bit values: the factor's 8-bit code for `channel` (3 = alpha) given
// the source value s, destination value d (both 8-bit RGBA) and the constant colour.
std::uint32_t blend_factor_8(BlendFactor factor, int channel, const std::array<std::uint32_t, 4>& source,
                             const std::array<std::uint32_t, 4>& destination, const Rgba8& constant);

// An exact fraction numerator/denominator.
struct Fraction {
    std::int64_t numerator = 0;
    std::int64_t denominator = 1;
};

// The exact blend result of one channel, before clamping is applied by the caller's
// quantisation: source 8-bit values, destination as stored fractions (ChannelValue).
struct FractionResult {
    int128 numerator = 0;
    int128 denominator = 1;
};
FractionResult blend_fraction(const plan::BlendState& state, int channel, const std::array<std::uint32_t, 4>& source,
                              const std::array<ChannelValue, 4>& destination);

// Whether RGB and alpha blend alike, by FUNC_ADD with the same two factors: the shape the
// shortcuts of one factor pair for every channel (fast paths, integer blends) look for.
constexpr bool adds_alike_in_every_channel(const plan::BlendState& state) {
    return state.source_rgb == state.source_alpha && state.destination_rgb == state.destination_alpha &&
           state.equation_rgb == BlendEquation::Add && state.equation_alpha == BlendEquation::Add;
}

// The per-pass blend context; blend_stage picks the stage function for it.
struct BlendContext {
    plan::BlendState state;
    bool blending = false; // false: just convert the fragment (logic op or blend disabled)
    bool dither = false;
    RoundingModel model = RoundingModel::Exact;
    FormatLayout layout;
    std::shared_ptr<const Lanes> constant; // BLEND_COLOR in every lane, if a factor reads it
    bool float_source = false; // the fragment is SpanState::previous_float (float-chain models)
    bool integer_shortcuts = true; // false: every blend in exact rationals (the tests' reference)
};

BlendContext make_blend_context(const plan::BlendState& state, bool blending, bool dither, RoundingModel model,
                                PixelFormat format);

// Whether blend_stage(context) only copies `previous` to `output` (8-bit codes, no blending):
// the store can then read `previous` itself.
bool stores_fragment_as_is(const BlendContext& context);

// Reads `previous` (the fragment) and `destination`, writes `output` (or `output_float`).
// The destination must have been loaded by the loader destination_loader returns.
StageFunction blend_stage(const BlendContext& context);

// The exact-rational stage (exact and truncate) whatever the format: what blend_stage uses
// for formats that are not 8 bits, and the reference the 8-bit lanes are tested against.
StageFunction rational_blend_stage();
StageFunction destination_loader(const FormatLayout& layout);

} // namespace passplan::runtime
