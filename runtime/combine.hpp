#pragma once
// Texture stages: the classic TEXTURE_ENV modes and GL_COMBINE (ES 1.1 §3.7.12), DOT3 and
// the crossbar, evaluated over a span.
//
// A classic mode is first rewritten as the COMBINE stage it is equivalent to for the
// texture's base format (compiler/classic_modes.hpp), so only COMBINE is executed. Every
// unit computes as its rounding model says (runtime/rounding.hpp): the result of F times the
// scale is clamped and rounded once, at the unit's output.
//
// What a plan may not do (each an InputError naming the pass and unit): read TEXTURE on a
// stage that names no texture, read TEXTUREk of a unit that does not exist or has no
// texture, use a colour operand in an alpha combiner, DOT3 as an alpha function, or a
// scale other than 1, 2, 4. A stage without a texture is evaluated like any other (in GL
// it would need some texture bound to be enabled; it just never reads it).

#include "compiler/gl_enums.hpp"
#include "compiler/plan.hpp"
#include "runtime/image.hpp"
#include "runtime/span.hpp"

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace passplan::runtime {

// How many of arg0..arg2 a function reads.
constexpr int argument_count(CombineFunction function) {
    switch (function) {
    case CombineFunction::Replace: return 1;
    case CombineFunction::Interpolate: return 3;
    default: return 2;
    }
}

// The COMBINE stage a classic TEXTURE_ENV mode performs on a texture of `base_format`.
// A COMBINE stage is returned unchanged.
plan::TextureStage as_combine(const plan::TextureStage& stage, TextureFormat base_format);

enum class ArgumentSourceKind : std::uint8_t { Texel, Constant, Primary, Previous };

struct UnitArgument {
    ArgumentSourceKind kind = ArgumentSourceKind::Previous;
    int unit = 0; // whose texel, for Texel
    CombineOperand operand = CombineOperand::SrcColor;
};

struct UnitHalf {
    CombineFunction function = CombineFunction::Modulate;
    std::array<UnitArgument, 3> arguments{};
    int scale_shift = 0; // log2 of RGB_SCALE / ALPHA_SCALE
};

// One texture unit, checked and resolved to span lanes.
struct UnitProgram {
    UnitHalf rgb;
    UnitHalf alpha;
    std::shared_ptr<const Lanes> constant; // TEXTURE_ENV_COLOR in every lane, if an argument reads it
};

// Resolves stage `unit` of a pass. `base_formats[k]` is the base format of unit k's texture,
// empty when unit k names none. `where` prefixes error messages ("pass 1, unit 0").
UnitProgram resolve_unit(const plan::TextureStage& stage, int unit,
                         const std::vector<std::optional<TextureFormat>>& base_formats,
                         std::string_view where);

// Whether a resolved unit reads `kind` in an argument its functions use (the executor skips
// loading the primary colour when no unit needs it); for Texel, unit `unit`'s texel.
bool unit_reads(const UnitProgram& program, ArgumentSourceKind kind, int unit = -1);

// Whether unit 0 is REPLACE of its own texel on both halves at scale 1, so that sampling
// into `previous` is the unit (the identity stage is dropped).
bool replaces_with_own_texel(const UnitProgram& program);

// The stage that evaluates a resolved unit (context: UnitProgram) and makes its result the
// new `previous`.
StageFunction unit_stage(RoundingModel model);

// Sampling: texel (x, y) of the texture for pixel (x, y), mapped by base format
// (Table 3.14: ALPHA reads colour 0; LUMINANCE reads (L, L, L) from the red texel and
// alpha 1; RGB reads alpha 1). Context: SampleContext.
struct SampleContext {
    const Texture* texture = nullptr;
    int unit = 0;
    bool into_previous = false; // unit 0 REPLACEs with its texel: sample straight into `previous`
};
StageFunction sample_stage(TextureFormat base_format);

// Geometry: texel[unit] already holds the unit's sampled RGBA8 texels (raster/sampler.hpp);
// maps them in place by base format as sample_stage does. Context: SampleContext.
StageFunction texel_format_stage(TextureFormat base_format);

// The primary colour Cf, per pixel from an image or one constant; it is also unit 0's
// PREVIOUS. Context: PrimaryContext.
struct PrimaryContext {
    const Texture* image = nullptr; // null: `constant` everywhere
    Rgba8 constant{255, 255, 255, 255};
    bool to_previous = true; // also as `previous` (unit 0 reads PREVIOUS, or there is no unit)
};
void load_primary(SpanState& span, const void* context);

// Geometry: `primary` already holds the interpolated colour; it becomes unit 0's PREVIOUS.
void primary_to_previous(SpanState& span, const void* context);

} // namespace passplan::runtime
