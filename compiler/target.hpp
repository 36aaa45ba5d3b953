#pragma once
// A target: what one class of fixed-function hardware can do, as data. Selection and
// scheduling read it to decide which combiner stages and blend passes an expression may use;
// the runtime reads its rounding model and framebuffer format to compute as that hardware
// does.
//
// Targets are JSON files (docs/targets.md documents every field). The built-ins
// (compiler/targets/*.json) are compiled into the library, so the binary needs no data files
// at run time; `--target FILE.json` loads a user's own. Every error in a target file is an
// InputError located at the offending value.

#include "compiler/gl_enums.hpp"
#include "compiler/pixel_format.hpp"

#include <algorithm>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace passplan {
class JsonDocument;
}

namespace passplan::compiler {

// How the texture units combine their inputs.
enum class CombinerKind : std::uint8_t {
    TexEnv,          // classic TEXTURE_ENV_MODEs only (GL 1.1)
    Combine,         // GL_COMBINE; a unit reads its own texture, the constant, colour, previous
    CombineCrossbar, // GL_COMBINE plus TEXTUREk sources: any unit may read any unit's texture
};

// "texenv", "combine", "combine+crossbar": the names target files use.
std::string_view name_of(CombinerKind kind);

// The texture units' capabilities.
struct CombinerCaps {
    CombinerKind kind = CombinerKind::TexEnv;
    std::vector<TexEnvMode> texenv_modes;             // classic modes (COMBINE is not listed)
    std::vector<CombineFunction> rgb_functions;       // COMBINE_RGB; DOT3 lives here
    std::vector<CombineFunction> alpha_functions;     // COMBINE_ALPHA (never DOT3)
    std::vector<CombineOperand> rgb_operands;         // OPERANDn_RGB
    std::vector<CombineOperand> alpha_operands;       // OPERANDn_ALPHA (SRC_ALPHA, ONE_MINUS_SRC_ALPHA)
    std::vector<CombineSource> sources;               // SRCn_*; TEXTURE_UNIT iff crossbar
    std::vector<int> scales;                          // RGB_SCALE / ALPHA_SCALE values: 1, 2, 4
    bool constant_color_per_unit = false;             // each unit has its own TEXTURE_ENV_COLOR

    friend bool operator==(const CombinerCaps&, const CombinerCaps&) = default;
};

// Framebuffer blending's capabilities.
struct BlendCaps {
    std::vector<BlendFactor> source_factors;      // allowed as sfactor
    std::vector<BlendFactor> destination_factors; // allowed as dfactor
    std::vector<BlendEquation> equations;
    bool separate_func = false;     // BlendFuncSeparate: RGB and alpha factors apart
    bool separate_equation = false; // BlendEquationSeparate: RGB and alpha equations apart
    bool constant_color = false;    // BlendColor and the CONSTANT_* factors
    // Empty: any listed source factor with any listed destination factor. Otherwise only
    // these (source, destination) pairs, as hardware with fixed blend presets offers (M3G's
    // CompositingMode: ALPHA is (SRC_ALPHA, ONE_MINUS_SRC_ALPHA), and no ONE, ONE).
    std::vector<std::pair<BlendFactor, BlendFactor>> pairs;

    friend bool operator==(const BlendCaps&, const BlendCaps&) = default;
};

struct FramebufferCaps {
    PixelFormat format = PixelFormat::Rgba8888;
    int destination_alpha_bits = 8; // alpha bits stored (0: destination alpha reads as 1)
    int depth_bits = 0;             // 0: no depth buffer
    int stencil_bits = 0;           // 0: no stencil buffer

    friend bool operator==(const FramebufferCaps&, const FramebufferCaps&) = default;
};

// Where intermediate results can be kept between passes.
struct TemporaryCaps {
    bool copy_to_texture = false;   // CopyTexSubImage2D from the framebuffer
    bool render_to_texture = false; // rendering into a texture (OES_framebuffer_object)
    int max_temporaries = 0;        // how many temporary textures a plan may use at once

    friend bool operator==(const TemporaryCaps&, const TemporaryCaps&) = default;
};

struct Target {
    std::string name;
    std::string description;
    int texture_units = 1;
    CombinerCaps combiner;
    BlendCaps blend;
    FramebufferCaps framebuffer;
    TemporaryCaps temporaries;
    RoundingModel rounding = RoundingModel::Exact;

    bool has_texenv_mode(TexEnvMode mode) const { return contains(combiner.texenv_modes, mode); }
    bool has_rgb_function(CombineFunction function) const { return contains(combiner.rgb_functions, function); }
    bool has_alpha_function(CombineFunction function) const { return contains(combiner.alpha_functions, function); }
    bool has_rgb_operand(CombineOperand operand) const { return contains(combiner.rgb_operands, operand); }
    bool has_alpha_operand(CombineOperand operand) const { return contains(combiner.alpha_operands, operand); }
    bool has_source(CombineSource source) const { return contains(combiner.sources, source); }
    bool has_scale(int scale) const { return contains(combiner.scales, scale); }
    bool has_combine() const { return combiner.kind != CombinerKind::TexEnv; }
    bool has_crossbar() const { return combiner.kind == CombinerKind::CombineCrossbar; }
    bool has_dot3() const {
        return has_rgb_function(CombineFunction::Dot3Rgb) || has_rgb_function(CombineFunction::Dot3Rgba);
    }
    bool has_source_factor(BlendFactor factor) const { return contains(blend.source_factors, factor); }
    bool has_destination_factor(BlendFactor factor) const { return contains(blend.destination_factors, factor); }
    bool has_equation(BlendEquation equation) const { return contains(blend.equations, equation); }
    // Whether one blend (of RGB, or of alpha) may use these factors and this equation.
    bool allows_blend(BlendFactor source, BlendFactor destination, BlendEquation equation) const {
        return has_source_factor(source) && has_destination_factor(destination) && has_equation(equation) &&
               (blend.pairs.empty() || contains(blend.pairs, std::pair(source, destination)));
    }

    friend bool operator==(const Target&, const Target&) = default;

private:
    template <class T> static bool contains(const std::vector<T>& list, T value) {
        return std::find(list.begin(), list.end(), value) != list.end();
    }
};

// The most texture units a target may declare.
inline constexpr int max_texture_units = 8;

// `target` drawing into `format` instead of its own framebuffer format (a command's
// --framebuffer, a candidate format, a scene's framebuffer): the destination alpha it can
// store follows the format.
void use_framebuffer_format(Target& target, PixelFormat format);

// Reads a target from a parsed JSON document; every error is located in it.
Target load_target(const JsonDocument& document);

// Reads a target file (InputError when it cannot be read, parsed or validated).
Target load_target_file(const std::string& path);

// A built-in target by name ("gles11"); InputError listing the built-ins when unknown.
Target builtin_target(std::string_view name);

// The built-in targets' names, sorted.
std::vector<std::string> builtin_target_names();

// A name ending in ".json" is a file; anything else is a built-in.
Target resolve_target(std::string_view name_or_path);

} // namespace passplan::compiler
