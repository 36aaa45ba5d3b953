#pragma once
// The static bound's interpreter, shared by the files that implement it: bound_steps.cpp
// (the walk over a plan's steps), bound_sources.cpp (error sources, inputs and constants),
// bound_units.cpp (texture units), bound_blend.cpp (blending and storing) and
// bound_report.cpp (the bound per step and at the output). compiler/bound.hpp is the
// interface; this header is internal to the compiler.

#include "compiler/bound.hpp"
#include "compiler/bound_domain.hpp"
#include "compiler/gl_enums.hpp"
#include "compiler/pixel_format.hpp"
#include "compiler/plan.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace passplan::compiler::bound_interpreter {

using bound_domain::ErrorForm;
using bound_domain::Value;

using Pixel = std::array<Value, 4>;

// Value units per LSB of channel k's output (8-bit LSB for float32).
inline double lsb_per_value(const PixelFormatInfo& format, int channel) {
    const int b = format.bits[std::size_t(channel)];
    return format.is_float || b == 0 ? 255.0 : double((std::uint64_t(1) << b) - 1);
}

// What a stage samples from a texel of `format`.
Pixel sampled(const Pixel& texel, TextureFormat format);

// The fog factors f of fog coordinates in [c.lo, c.hi], in real arithmetic.
Interval fog_factor_range(const plan::FogState& fog, Interval coordinate);

// How far the fog factor a float model computes (Mesa's shader) may be from the real one over
// fog coordinates in `coordinate`; 0 for the models that compute it in double.
double fog_factor_error(RoundingModel model, const plan::FogState& fog, Interval coordinate);

// Runs a plan abstractly, one step after the other, and collects its ErrorBound.
class Interpreter {
public:
    Interpreter(const plan::Plan& plan, RoundingModel model, PixelFormat format, const BoundFacts& facts);

    ErrorBound run();

private:
    struct UnitInputs {
        std::vector<std::optional<Pixel>> texels; // per unit; empty: no texture
        Pixel primary;
        Pixel previous;
        Pixel constant;
    };

    // The framebuffer's bound in channel k, in LSB: the total (capped at full scale) and its
    // rounding, constant and saturation parts.
    struct ChannelParts {
        double total = 0, rounding = 0, constant = 0, saturation = 0;
    };

    const plan::Plan& plan_;
    RoundingModel model_;
    const PixelFormatInfo& format_;
    const BoundFacts& facts_;
    ErrorBound result_;
    Pixel framebuffer_;
    std::map<std::string, std::pair<Pixel, TextureFormat>> temporaries_;
    std::map<std::tuple<std::size_t, int, ErrorSourceKind>, std::size_t> source_ids_;
    std::size_t step_ = 0;
    std::string where_;
    int step_rounding_steps_ = 0;
    bool step_may_saturate_ = false;
    bool depth_stencil_history_differs_ = false;
    bool blend_rounds_ = false;
    bool store_rounds_ = false;

    double absent_value(int channel) const { return channel == 3 ? 1.0 : 0.0; }
    bool stored(int channel) const { return format_.bits[std::size_t(channel)] > 0; }

    // Steps (bound_steps.cpp).
    void run_pass(const plan::Pass& pass);
    void run_copy(const plan::Copy& copy);
    void run_clear(const plan::Clear& clear);

    // Error sources, inputs and constants (bound_sources.cpp).
    std::size_t source(int unit, ErrorSourceKind kind, const std::string& description, double own_error_lsb);
    std::size_t saturation_source(int unit, int channel, double distance, const std::string& what);
    Value constant_value(std::uint8_t code, std::size_t constant_source);
    Pixel constant_pixel(const plan::Rgba8& codes, int unit, const std::string& what);
    Pixel input_pixel(const std::string& name) const;

    // Texture units (bound_units.cpp).
    std::vector<TextureFormat> formats_of(const std::string& name) const;
    Pixel raw_texels(const std::string& name) const;
    Pixel sampled_texels(const std::string& name) const;
    Value argument_value(const plan::CombineArgument& argument, int unit, int channel, const UnitInputs& inputs);
    Value combine_channel(const plan::Combiner& combiner, int unit, int channel, const UnitInputs& inputs,
                          std::size_t rounding_source, double q, const std::string& what);
    Value dot3_value(const plan::Combiner& combiner, int unit, const UnitInputs& inputs, std::size_t rounding_source,
                     double q, const std::string& what);
    Pixel run_combine_unit(const plan::TextureStage& stage, int unit, const UnitInputs& inputs);
    Pixel run_unit(const plan::TextureStage& stage, int unit, const UnitInputs& inputs);

    // Fog after the last unit (bound_fog.cpp).
    Pixel fog_fragment(const plan::FogState& fog, const Pixel& fragment);

    // Blending and storing (bound_blend.cpp).
    Value blend_factor(BlendFactor factor, int channel, const Pixel& source, const Pixel& destination,
                       const Pixel& constant) const;
    double store_error(int channel, bool dither) const;
    Value blend_channel(const plan::BlendState& state, int channel, const Pixel& fragment, const Pixel& destination,
                        const Pixel& constant, bool dither);
    Value store_channel(const Value& fragment, int channel, bool dither);
    // `exact` narrowed by what the facts know of this step's exact value in `channel`.
    Interval known_exact(int channel, Interval exact) const;

    // The bound per step and at the output (bound_report.cpp).
    double constant_part(const ErrorForm& form) const;
    ChannelParts channel_parts(int k) const;
    void record_step(const std::string& what);
    void finish_output();
};

} // namespace passplan::compiler::bound_interpreter
