#include "compiler/bound_interpreter.hpp"

#include "compiler/base_format.hpp"
#include "compiler/bound_rules.hpp"
#include "compiler/classic_modes.hpp"
#include "compiler/rounding_error.hpp"
#include "support/diagnostic.hpp"

#include <algorithm>
#include <iterator>
#include <string>

namespace passplan::compiler::bound_interpreter {

using namespace bound_domain;

namespace {

constexpr TextureFormat all_base_formats[] = {TextureFormat::Rgba, TextureFormat::Rgb, TextureFormat::Alpha,
                                              TextureFormat::Luminance, TextureFormat::LuminanceAlpha};

Pixel either(const Pixel& a, const Pixel& b) {
    Pixel merged;
    for (std::size_t k = 0; k < 4; ++k) merged[k] = bound_domain::either(a[k], b[k]);
    return merged;
}

int argument_count(CombineFunction function) {
    switch (function) {
    case CombineFunction::Replace: return 1;
    case CombineFunction::Interpolate: return 3;
    default: return 2;
    }
}

bool is_dot3(CombineFunction function) {
    return function == CombineFunction::Dot3Rgb || function == CombineFunction::Dot3Rgba;
}

} // namespace

// What a stage samples from a texel of `format`.
Pixel sampled(const Pixel& texel, TextureFormat format) {
    return texel_as_read(format, texel, exact_value(point(0)), exact_value(point(1)));
}

// The base formats a texture may have: its own for a temporary or a known input, else all.
std::vector<TextureFormat> Interpreter::formats_of(const std::string& name) const {
    if (auto temporary = temporaries_.find(name); temporary != temporaries_.end()) return {temporary->second.second};
    if (auto known = facts_.texture_formats.find(name); known != facts_.texture_formats.end()) return {known->second};
    return {std::begin(all_base_formats), std::end(all_base_formats)};
}

Pixel Interpreter::raw_texels(const std::string& name) const {
    if (auto temporary = temporaries_.find(name); temporary != temporaries_.end()) return temporary->second.first;
    return input_pixel(name);
}

// What a texture stage reads from `name`, over every format it may have.
Pixel Interpreter::sampled_texels(const std::string& name) const {
    const Pixel raw = raw_texels(name);
    std::optional<Pixel> merged;
    for (TextureFormat format : formats_of(name)) {
        const Pixel one = sampled(raw, format);
        merged = merged ? either(*merged, one) : one;
    }
    return *merged;
}

Value Interpreter::argument_value(const plan::CombineArgument& argument, int unit, int channel, const UnitInputs& inputs) {
    const Pixel* pixel = nullptr;
    const std::string prefix = where_ + ", unit " + std::to_string(unit);
    switch (argument.source) {
    case CombineSource::Texture:
        if (!inputs.texels[std::size_t(unit)]) throw InputError(prefix + ": reads TEXTURE but the stage names no texture");
        pixel = &*inputs.texels[std::size_t(unit)];
        break;
    case CombineSource::TextureUnit:
        if (argument.unit < 0 || std::size_t(argument.unit) >= inputs.texels.size() ||
            !inputs.texels[std::size_t(argument.unit)])
            throw InputError(prefix + ": reads TEXTURE" + std::to_string(argument.unit) +
                             " but that unit has no texture");
        pixel = &*inputs.texels[std::size_t(argument.unit)];
        break;
    case CombineSource::Constant: pixel = &inputs.constant; break;
    case CombineSource::PrimaryColor: pixel = &inputs.primary; break;
    case CombineSource::Previous: pixel = &inputs.previous; break;
    }
    const bool reads_alpha =
        argument.operand == CombineOperand::SrcAlpha || argument.operand == CombineOperand::OneMinusSrcAlpha;
    const Value& value = (*pixel)[std::size_t(reads_alpha ? 3 : channel)];
    const bool complemented =
        argument.operand == CombineOperand::OneMinusSrcColor || argument.operand == CombineOperand::OneMinusSrcAlpha;
    return complemented ? complement(value) : value;
}

// One channel of a non-DOT3 function.
Value Interpreter::combine_channel(const plan::Combiner& combiner, int unit, int channel, const UnitInputs& inputs,
                                   std::size_t rounding_source, double q, const std::string& what) {
    std::array<Value, 3> a;
    for (int i = 0; i < argument_count(combiner.function); ++i)
        a[std::size_t(i)] = argument_value(combiner.arguments[std::size_t(i)], unit, channel, inputs);
    const double scale = combiner.scale;
    Ranges3 ranges;
    ErrorForm rounding, clamped_gap;
    using enum CombineFunction;
    switch (combiner.function) {
    case Replace:
    case Add:
    case Subtract:
    case AddSigned: {
        std::vector<SignedOperand> terms{{&a[0], false}};
        if (combiner.function != Replace) terms.push_back({&a[1], combiner.function == Subtract});
        ranges = ranges_of_sum(terms, combiner.function == AddSigned ? -0.5 : 0.0);
        rounding = sum_rounding(terms);
        clamped_gap = combiner.function != AddSigned && clamps_commute(terms) ? sum_clamped_gap(terms) : sum_exact_gap(terms);
        break;
    }
    case Modulate:
        ranges = ranges_of_product(a[0], a[1]);
        rounding = product_error(rounding_pair(a[0]), rounding_pair(a[1]));
        clamped_gap = product_clamps_commute(a[0], a[1]) ? product_error(clamped_pair(a[0]), clamped_pair(a[1]))
                                                          : product_error(gap_pair(a[0]), gap_pair(a[1]));
        break;
    case Interpolate:
        ranges = ranges_of_interpolate(a[0], a[1], a[2]);
        rounding = interpolate_error(rounding_pair(a[0]), rounding_pair(a[1]), rounding_pair(a[2]));
        clamped_gap = interpolate_error(gap_pair(a[0]), gap_pair(a[1]), gap_pair(a[2]));
        break;
    case Dot3Rgb:
    case Dot3Rgba: break; // dot3_unit
    }
    const Interval exact = scaled(ranges.exact, scale);
    const std::size_t saturation = saturation_source(unit, channel, saturation_distance(exact), what);
    return unit_result(exact, scaled(ranges.clamped, scale), scaled(ranges.pipeline, scale), rounding * scale,
                       clamped_gap * scale, q, rounding_source, saturation);
}

// DOT3: 4·Σ (a0 − ½)(a1 − ½) over r, g, b, the same in every channel it writes.
Value Interpreter::dot3_value(const plan::Combiner& combiner, int unit, const UnitInputs& inputs, std::size_t rounding_source,
                              double q, const std::string& what) {
    Ranges3 sum{point(0), point(0), point(0)};
    ErrorForm rounding, clamped_gap;
    for (int channel = 0; channel < 3; ++channel) {
        const Value a0 = argument_value(combiner.arguments[0], unit, channel, inputs);
        const Value a1 = argument_value(combiner.arguments[1], unit, channel, inputs);
        const Interval half = point(-0.5);
        sum.pipeline = sum.pipeline + (a0.pipeline + half) * (a1.pipeline + half);
        sum.clamped = sum.clamped + (a0.clamped + half) * (a1.clamped + half);
        sum.exact = sum.exact + (a0.exact + half) * (a1.exact + half);
        rounding = rounding + product_error(shifted(rounding_pair(a0), -0.5), shifted(rounding_pair(a1), -0.5));
        clamped_gap = clamped_gap + product_error(shifted(gap_pair(a0), -0.5), shifted(gap_pair(a1), -0.5));
    }
    const double factor = 4.0 * combiner.scale;
    const Interval exact = scaled(sum.exact, factor);
    const std::size_t saturation = saturation_source(unit, 0, saturation_distance(exact), what);
    if (saturation_distance(exact) > 0) saturation_source(unit, 1, saturation_distance(exact), what);
    if (saturation_distance(exact) > 0) saturation_source(unit, 2, saturation_distance(exact), what);
    return unit_result(exact, scaled(sum.clamped, factor), scaled(sum.pipeline, factor), rounding * factor,
                       clamped_gap * factor, q, rounding_source, saturation);
}

Pixel Interpreter::run_combine_unit(const plan::TextureStage& stage, int unit, const UnitInputs& inputs) {
    const std::string unit_name = "unit " + std::to_string(unit);
    auto rounding_source_for = [&](const plan::Combiner& combiner, double q) -> std::size_t {
        if (q <= 0) return 0;
        return source(unit, ErrorSourceKind::Stage,
                      unit_name + ": " + std::string(name_of(combiner.function)) + " rounds", q * 255.0);
    };
    Pixel out;
    const double rgb_q = combine_error_lsb(model_, stage.rgb.function, stage.rgb.scale) / 255.0;
    const std::size_t rgb_source = rounding_source_for(stage.rgb, rgb_q);
    const std::string rgb_what = unit_name + " (" + std::string(name_of(stage.rgb.function)) + ")";
    bool rounds = rgb_q > 0;
    if (is_dot3(stage.rgb.function)) {
        const Value d = dot3_value(stage.rgb, unit, inputs, rgb_source, rgb_q, rgb_what);
        out[0] = out[1] = out[2] = d;
        if (stage.rgb.function == CombineFunction::Dot3Rgba) out[3] = d;
    } else {
        for (int channel = 0; channel < 3; ++channel)
            out[std::size_t(channel)] = combine_channel(stage.rgb, unit, channel, inputs, rgb_source, rgb_q, rgb_what);
    }
    if (stage.rgb.function != CombineFunction::Dot3Rgba) {
        if (is_dot3(stage.alpha.function))
            throw InputError(where_ + ", " + unit_name + ": " + std::string(name_of(stage.alpha.function)) +
                             " is not an alpha function");
        const double alpha_q = combine_error_lsb(model_, stage.alpha.function, stage.alpha.scale) / 255.0;
        rounds = rounds || alpha_q > 0;
        out[3] = combine_channel(stage.alpha, unit, 3, inputs, rounding_source_for(stage.alpha, alpha_q), alpha_q,
                                 unit_name + " (alpha " + std::string(name_of(stage.alpha.function)) + ")");
    }
    if (rounds) ++step_rounding_steps_;
    return out;
}

Pixel Interpreter::run_unit(const plan::TextureStage& stage, int unit, const UnitInputs& inputs) {
    if (stage.mode == TexEnvMode::Combine) return run_combine_unit(stage, unit, inputs);
    if (stage.texture.empty())
        throw InputError(where_ + ", unit " + std::to_string(unit) + ": TEXTURE_ENV_MODE " +
                         std::string(name_of(stage.mode)) + " needs a texture but the stage names none");
    // A classic mode computes a different function per base format: every possible one.
    const int rounding_steps_before = step_rounding_steps_;
    std::optional<Pixel> merged;
    int most_rounding_steps = 0;
    for (TextureFormat format : formats_of(stage.texture)) {
        UnitInputs with_format = inputs;
        with_format.texels[std::size_t(unit)] = sampled(raw_texels(stage.texture), format);
        step_rounding_steps_ = rounding_steps_before;
        const Pixel one = run_combine_unit(classic_as_combine(stage, format), unit, with_format);
        most_rounding_steps = std::max(most_rounding_steps, step_rounding_steps_);
        merged = merged ? either(*merged, one) : one;
    }
    step_rounding_steps_ = most_rounding_steps;
    return *merged;
}

} // namespace passplan::compiler::bound_interpreter
