#pragma once
// A plan: the ordered steps that evaluate an expression on fixed-function hardware.
//
// The framebuffer is the accumulator, textures are read-only registers and a copy to a
// temporary texture is a spill. Every field mirrors a piece of GL ES 1.1 state, with GL's
// defaults, so that a plan reads like the calls that set it up (the C emitter issues exactly
// those calls). Plans serialise to versioned JSON (docs/plan-format.md), the contract that
// other tools read.

#include "compiler/gl_enums.hpp"
#include "compiler/pixel_format.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace passplan::plan {

// An 8-bit RGBA value; k stands for k/255.
using Rgba8 = std::array<std::uint8_t, 4>;

inline constexpr int format_version = 1;

// One argument of a combiner: SRCn_* and OPERANDn_*.
struct CombineArgument {
    CombineSource source = CombineSource::Texture;
    int unit = 0; // the k of TEXTUREk, when source is TextureUnit
    CombineOperand operand = CombineOperand::SrcColor;

    friend bool operator==(const CombineArgument&, const CombineArgument&) = default;
};

// One half of a GL_COMBINE stage, RGB or alpha: F(arg0, arg1, arg2), times scale, clamped to
// [0,1] and rounded once at the unit's output. Defaults are GL's (§3.7.12).
struct Combiner {
    CombineFunction function = CombineFunction::Modulate;
    std::array<CombineArgument, 3> arguments{
        CombineArgument{CombineSource::Texture, 0, CombineOperand::SrcColor},
        CombineArgument{CombineSource::Previous, 0, CombineOperand::SrcColor},
        CombineArgument{CombineSource::Constant, 0, CombineOperand::SrcAlpha}};
    int scale = 1; // RGB_SCALE or ALPHA_SCALE: 1, 2 or 4

    friend bool operator==(const Combiner&, const Combiner&) = default;
};

// GL's default alpha combiner: every operand SRC_ALPHA.
inline Combiner default_alpha_combiner() {
    Combiner combiner;
    for (auto& argument : combiner.arguments) argument.operand = CombineOperand::SrcAlpha;
    return combiner;
}

// One texture unit of a pass.
struct TextureStage {
    std::string texture;                    // bound input or temporary; empty: no texture read
    TexEnvMode mode = TexEnvMode::Modulate; // classic mode, or Combine to use rgb/alpha
    Combiner rgb;
    Combiner alpha = default_alpha_combiner();
    Rgba8 constant{0, 0, 0, 0}; // TEXTURE_ENV_COLOR

    friend bool operator==(const TextureStage&, const TextureStage&) = default;
};

// result = equation(source·S, destination·D), per channel; RGB and alpha may differ.
struct BlendState {
    bool enabled = false;
    BlendFactor source_rgb = BlendFactor::One;
    BlendFactor destination_rgb = BlendFactor::Zero;
    BlendFactor source_alpha = BlendFactor::One;
    BlendFactor destination_alpha = BlendFactor::Zero;
    BlendEquation equation_rgb = BlendEquation::Add;
    BlendEquation equation_alpha = BlendEquation::Add;
    Rgba8 constant{0, 0, 0, 0}; // BLEND_COLOR (GL 1.4 targets)

    friend bool operator==(const BlendState&, const BlendState&) = default;
};

struct AlphaTest {
    bool enabled = false;
    CompareFunction function = CompareFunction::Always;
    std::uint8_t reference = 0; // k/255

    friend bool operator==(const AlphaTest&, const AlphaTest&) = default;
};

struct StencilState {
    bool enabled = false;
    CompareFunction function = CompareFunction::Always;
    std::uint32_t reference = 0;
    std::uint32_t value_mask = 0xFFFFFFFFu;
    std::uint32_t write_mask = 0xFFFFFFFFu;
    StencilOp fail = StencilOp::Keep;       // stencil test failed
    StencilOp depth_fail = StencilOp::Keep; // stencil passed, depth failed
    StencilOp depth_pass = StencilOp::Keep; // both passed (or no depth test)

    friend bool operator==(const StencilState&, const StencilState&) = default;
};

struct DepthState {
    bool enabled = false;
    CompareFunction function = CompareFunction::Less;
    bool write = true;           // DepthMask
    double offset_factor = 0.0;  // polygon offset: d' = d + m·factor + r·units
    double offset_units = 0.0;
    double quad_depth = 0.0;     // window z of a full-screen pass, in [0,1]

    friend bool operator==(const DepthState&, const DepthState&) = default;
};

struct Scissor {
    int x = 0, y = 0, width = 0, height = 0; // window coordinates, origin bottom-left

    friend bool operator==(const Scissor&, const Scissor&) = default;
};

// GL_FOG (ES 1.1 §3.8), applied to the fragment colour after the last texture unit and before
// the alpha test: C' = f·C + (1 − f)·Cf for r, g, b with f = the mode's factor of the
// fragment's fog coordinate, clamped to [0,1]; alpha is unchanged. Defaults are GL's.
struct FogState {
    FogMode mode = FogMode::Exp;
    double start = 0.0;   // LINEAR: where f = 1
    double end = 1.0;     // LINEAR: where f = 0
    double density = 1.0; // EXP, EXP2; ≥ 0
    Rgba8 color{0, 0, 0, 0}; // Cf

    friend bool operator==(const FogState&, const FogState&) = default;
};

// The fog factor f at fog coordinate c in real arithmetic (double), clamped to [0,1]: LINEAR
// (end − c)/(end − start), EXP exp(−density·c), EXP2 exp(−(density·c)²). The exact model
// blends by it, and the bound ranges over it.
inline double fog_factor(const FogState& fog, double c) {
    double f = 1.0;
    switch (fog.mode) {
    case FogMode::Linear: f = (fog.end - c) / (fog.end - fog.start); break;
    case FogMode::Exp: f = std::exp(-(fog.density * c)); break;
    case FogMode::Exp2: {
        const double t = fog.density * c;
        f = std::exp(-(t * t));
        break;
    }
    }
    return std::clamp(f, 0.0, 1.0);
}

// One full-screen multitextured pass through the per-fragment pipeline.
struct Pass {
    std::vector<TextureStage> stages;         // unit 0 first
    std::optional<Rgba8> primary_color;       // glColor4ub for this pass; empty: the bound `color`
    BlendState blend;
    AlphaTest alpha_test;
    StencilState stencil;
    DepthState depth;
    std::optional<Scissor> scissor;
    std::optional<FogState> fog;              // empty: GL_FOG off
    bool dither = false;
    std::optional<LogicOp> logic_op;          // replaces blending when set
    std::array<bool, 4> color_mask{true, true, true, true};
    std::string result;                       // what the framebuffer holds afterwards (exact meaning)

    friend bool operator==(const Pass&, const Pass&) = default;
};

// Copies the whole framebuffer into a temporary texture (CopyTexSubImage2D): the spill.
struct Copy {
    std::string temporary;
    TextureFormat format = TextureFormat::Rgba;
    std::string result; // what the temporary holds

    friend bool operator==(const Copy&, const Copy&) = default;
};

// Clears buffers (only scissor, dithering and the masks apply, §4.2.3).
struct Clear {
    std::optional<Rgba8> color;
    std::optional<double> depth;
    std::optional<std::uint32_t> stencil;

    friend bool operator==(const Clear&, const Clear&) = default;
};

using Step = std::variant<Pass, Copy, Clear>;

// The most steps a plan may have, compiled or loaded: far above what any effect needs, and a
// bound on the work a plan file can ask for.
inline constexpr std::size_t max_plan_steps = 10000;

struct Plan {
    int version = format_version;
    std::string target;                         // the target's name
    std::string expression;                     // canonical text of what the plan computes
    PixelFormat framebuffer = PixelFormat::Rgba8888;
    RoundingModel rounding = RoundingModel::Exact;
    int depth_bits = 0;                         // 0: no depth buffer
    int stencil_bits = 0;                       // 0: no stencil buffer
    std::vector<std::string> textures;          // inputs the caller binds, by name
    bool uses_primary_color = false;            // whether `color` must be bound
    // Inputs bound with another base format than RGBA, by name: an input whose alpha the
    // expression never reads may be bound RGB, so that classic modes pass alpha through.
    std::map<std::string, TextureFormat> texture_formats;
    std::vector<Step> steps;

    friend bool operator==(const Plan&, const Plan&) = default;
};

// Whether some pass has fog, and so reads the fog coordinate.
inline bool uses_fog(const Plan& plan) {
    for (const auto& step : plan.steps)
        if (const auto* pass = std::get_if<Pass>(&step); pass && pass->fog) return true;
    return false;
}

struct PlanSummary {
    int passes = 0;
    int copies = 0;
    int stages = 0; // texture stages over all passes
    // Where a GPU must finish drawing before it goes on: each copy to a temporary (a later
    // pass reads what was rendered) and the read-back of the result.
    int sync_points = 0;
};

// The sync points of a plan with `copies` copies: those and the read-back of the result.
constexpr int sync_points_of(int copies) { return copies + 1; }

inline PlanSummary summarize(const Plan& plan) {
    PlanSummary summary;
    for (const auto& step : plan.steps) {
        if (const auto* pass = std::get_if<Pass>(&step)) {
            ++summary.passes;
            summary.stages += int(pass->stages.size());
        } else if (std::holds_alternative<Copy>(step)) {
            ++summary.copies;
        }
    }
    summary.sync_points = sync_points_of(summary.copies);
    return summary;
}

} // namespace passplan::plan
