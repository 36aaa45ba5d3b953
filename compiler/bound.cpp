#include "compiler/bound.hpp"

#include "compiler/base_format.hpp"
#include "compiler/classic_modes.hpp"

#include "compiler/bound_rules.hpp"
#include "compiler/rounding_error.hpp"
#include "support/diagnostic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

namespace passplan::compiler {

using namespace bound_domain;

std::string_view name_of(ErrorSourceKind kind) {
    switch (kind) {
    case ErrorSourceKind::Stage: return "stage";
    case ErrorSourceKind::Blend: return "blend";
    case ErrorSourceKind::Store: return "store";
    case ErrorSourceKind::Read: return "read";
    case ErrorSourceKind::Clear: return "clear";
    case ErrorSourceKind::Constant: return "constant";
    case ErrorSourceKind::Saturation: return "saturation";
    case ErrorSourceKind::Decision: return "decision";
    case ErrorSourceKind::LogicOp: return "logic op";
    }
    return "?";
}

namespace {

// Both the framebuffer and the exact value lie in [0,1], so no error exceeds full scale
// (one value unit): a bound past it says nothing more and is capped there.
double full_scale_cap(double bound_lsb, double lsb_per_value) { return std::min(bound_lsb, lsb_per_value); }

using Pixel = std::array<Value, 4>;

constexpr TextureFormat all_base_formats[] = {TextureFormat::Rgba, TextureFormat::Rgb, TextureFormat::Alpha,
                                              TextureFormat::Luminance, TextureFormat::LuminanceAlpha};

// Value units per LSB of channel k's output (8-bit LSB for float32).
double lsb_per_value(const PixelFormatInfo& format, int channel) {
    const int b = format.bits[std::size_t(channel)];
    return format.is_float || b == 0 ? 255.0 : double((std::uint64_t(1) << b) - 1);
}

// What a stage samples from a texel of `format`.
Pixel sampled(const Pixel& texel, TextureFormat format) {
    return texel_as_read(format, texel, exact_value(point(0)), exact_value(point(1)));
}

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

// An alpha test passes for every value of `alpha` (margin: rounding noise of the bounds).
enum class Decision { Pass, Fail, Unknown };
Decision decide(CompareFunction function, Interval alpha, double reference) {
    constexpr double margin = 1e-9;
    auto all = [&](auto predicate) { return predicate(alpha.lo) && predicate(alpha.hi); };
    switch (function) {
    case CompareFunction::Always: return Decision::Pass;
    case CompareFunction::Never: return Decision::Fail;
    case CompareFunction::Less:
    case CompareFunction::Gequal: {
        const bool less = function == CompareFunction::Less;
        if (all([&](double x) { return x < reference - margin; })) return less ? Decision::Pass : Decision::Fail;
        if (all([&](double x) { return x > reference + margin; })) return less ? Decision::Fail : Decision::Pass;
        return Decision::Unknown;
    }
    case CompareFunction::Lequal:
    case CompareFunction::Greater: {
        const bool lequal = function == CompareFunction::Lequal;
        if (all([&](double x) { return x < reference - margin; })) return lequal ? Decision::Pass : Decision::Fail;
        if (all([&](double x) { return x > reference + margin; })) return lequal ? Decision::Fail : Decision::Pass;
        return Decision::Unknown;
    }
    case CompareFunction::Equal:
    case CompareFunction::Notequal: {
        const bool equal = function == CompareFunction::Equal;
        if (alpha.hi < reference - margin || alpha.lo > reference + margin) return equal ? Decision::Fail : Decision::Pass;
        return Decision::Unknown;
    }
    }
    return Decision::Unknown;
}

class Interpreter {
public:
    Interpreter(const plan::Plan& plan, RoundingModel model, PixelFormat format, const BoundFacts& facts)
        : plan_(plan), model_(model), format_(info(format)), facts_(facts) {
        result_.model = model;
        result_.format = format;
        result_.channel_bits = format_.bits;
        // GL's cleared state: colour 0; a format without alpha reads alpha 1.
        for (int k = 0; k < 4; ++k) framebuffer_[std::size_t(k)] = exact_value(point(stored(k) ? 0.0 : absent_value(k)));
    }

    ErrorBound run() {
        int pass_number = 0;
        for (step_ = 0; step_ < plan_.steps.size(); ++step_) {
            step_rounding_steps_ = 0;
            step_may_saturate_ = false;
            std::string what;
            if (const auto* pass = std::get_if<plan::Pass>(&plan_.steps[step_])) {
                what = "pass " + std::to_string(++pass_number);
                where_ = "step " + std::to_string(step_ + 1) + " (" + what + ")";
                run_pass(*pass);
            } else if (const auto* copy = std::get_if<plan::Copy>(&plan_.steps[step_])) {
                what = "copy to " + copy->temporary;
                where_ = "step " + std::to_string(step_ + 1) + " (" + what + ")";
                run_copy(*copy);
            } else {
                what = "clear";
                where_ = "step " + std::to_string(step_ + 1) + " (clear)";
                run_clear(std::get<plan::Clear>(plan_.steps[step_]));
            }
            record_step(what);
        }
        finish_output();
        return std::move(result_);
    }

private:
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

    double absent_value(int channel) const { return channel == 3 ? 1.0 : 0.0; }
    bool stored(int channel) const { return format_.bits[std::size_t(channel)] > 0; }

    std::size_t source(int unit, ErrorSourceKind kind, const std::string& description, double own_error_lsb) {
        const auto key = std::make_tuple(step_, unit, kind);
        if (auto found = source_ids_.find(key); found != source_ids_.end()) {
            auto& existing = result_.sources[found->second];
            existing.own_error_lsb = std::max(existing.own_error_lsb, own_error_lsb);
            return found->second;
        }
        const std::size_t id = result_.sources.size();
        result_.sources.push_back(ErrorSource{step_, unit, kind, where_ + ", " + description, own_error_lsb});
        source_ids_.emplace(key, id);
        return id;
    }

    // A saturation source, created only when something may clamp; records the site.
    std::size_t saturation_source(int unit, int channel, double distance, const std::string& what) {
        if (distance <= 0) return 0; // unused: nothing is charged
        step_may_saturate_ = true;
        auto site = std::find_if(result_.saturation_sites.begin(), result_.saturation_sites.end(),
                                 [&](const SaturationSite& s) { return s.step == step_ && s.unit == unit; });
        if (site == result_.saturation_sites.end()) {
            result_.saturation_sites.push_back(SaturationSite{step_, unit, {}, 0});
            site = std::prev(result_.saturation_sites.end());
        }
        site->channels[std::size_t(channel)] = true;
        site->distance_lsb = std::max(site->distance_lsb, distance * 255.0);
        return source(unit, ErrorSourceKind::Saturation, what + " may leave [0,1] and clamp", distance * 255.0);
    }

    // An 8-bit constant standing for a real one.
    Value constant_value(std::uint8_t code, std::size_t constant_source) {
        const double value = code / 255.0;
        const double error = facts_.constant_error_lsb / 255.0;
        Value constant = exact_value(point(value));
        if (error > 0) {
            constant.exact = clamp01(widened(point(value), error));
            constant.clamped_gap = single(constant_source, error);
            constant.exact_gap = constant.clamped_gap;
        }
        return constant;
    }

    Pixel constant_pixel(const plan::Rgba8& codes, int unit, const std::string& what) {
        const std::size_t id =
            facts_.constant_error_lsb > 0 ? source(unit, ErrorSourceKind::Constant, what + " rounded to 8 bits",
                                                   facts_.constant_error_lsb)
                                          : 0;
        Pixel pixel;
        for (std::size_t k = 0; k < 4; ++k) pixel[k] = constant_value(codes[k], id);
        return pixel;
    }

    Pixel input_pixel(const std::string& name) const {
        Pixel pixel;
        const auto found = facts_.inputs.find(name);
        for (std::size_t k = 0; k < 4; ++k) {
            Interval range{0, 1};
            if (found != facts_.inputs.end()) range = clamp01({found->second[k].first, found->second[k].second});
            pixel[k] = exact_value(range);
        }
        return pixel;
    }

    // The base formats a texture may have: its own for a temporary or a known input, else all.
    std::vector<TextureFormat> formats_of(const std::string& name) const {
        if (auto temporary = temporaries_.find(name); temporary != temporaries_.end()) return {temporary->second.second};
        if (auto known = facts_.texture_formats.find(name); known != facts_.texture_formats.end()) return {known->second};
        return {std::begin(all_base_formats), std::end(all_base_formats)};
    }

    Pixel raw_texels(const std::string& name) const {
        if (auto temporary = temporaries_.find(name); temporary != temporaries_.end()) return temporary->second.first;
        return input_pixel(name);
    }

    // What a texture stage reads from `name`, over every format it may have.
    Pixel sampled_texels(const std::string& name) const {
        const Pixel raw = raw_texels(name);
        std::optional<Pixel> merged;
        for (TextureFormat format : formats_of(name)) {
            const Pixel one = sampled(raw, format);
            merged = merged ? either(*merged, one) : one;
        }
        return *merged;
    }

    // --- texture stages -----------------------------------------------------------------

    struct UnitInputs {
        std::vector<std::optional<Pixel>> texels; // per unit; empty: no texture
        Pixel primary;
        Pixel previous;
        Pixel constant;
    };

    Value argument_value(const plan::CombineArgument& argument, int unit, int channel, const UnitInputs& inputs) {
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
    Value combine_channel(const plan::Combiner& combiner, int unit, int channel, const UnitInputs& inputs,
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
    Value dot3_value(const plan::Combiner& combiner, int unit, const UnitInputs& inputs, std::size_t rounding_source,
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

    Pixel run_combine_unit(const plan::TextureStage& stage, int unit, const UnitInputs& inputs) {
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

    Pixel run_unit(const plan::TextureStage& stage, int unit, const UnitInputs& inputs) {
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

    // --- blending and storing -----------------------------------------------------------

    Value blend_factor(BlendFactor factor, int channel, const Pixel& source, const Pixel& destination,
                       const Pixel& constant) const {
        const auto c = std::size_t(channel);
        switch (factor) {
        case BlendFactor::Zero: return exact_value(point(0));
        case BlendFactor::One: return exact_value(point(1));
        case BlendFactor::SrcColor: return source[c];
        case BlendFactor::OneMinusSrcColor: return complement(source[c]);
        case BlendFactor::SrcAlpha: return source[3];
        case BlendFactor::OneMinusSrcAlpha: return complement(source[3]);
        case BlendFactor::DstAlpha: return destination[3];
        case BlendFactor::OneMinusDstAlpha: return complement(destination[3]);
        case BlendFactor::DstColor: return destination[c];
        case BlendFactor::OneMinusDstColor: return complement(destination[c]);
        case BlendFactor::SrcAlphaSaturate:
            if (channel == 3) return exact_value(point(1));
            return minimum(source[3], complement(destination[3]));
        case BlendFactor::ConstantColor: return constant[c];
        case BlendFactor::OneMinusConstantColor: return complement(constant[c]);
        case BlendFactor::ConstantAlpha: return constant[3];
        case BlendFactor::OneMinusConstantAlpha: return complement(constant[3]);
        }
        return exact_value(point(0));
    }

    static bool is_trivial(BlendFactor factor) { return factor == BlendFactor::Zero || factor == BlendFactor::One; }

    // The error of storing a value into channel k without blending, in value units.
    double store_error(int channel, bool dither) const {
        if (format_.is_float) return float32_store_error;
        const int bits = format_.bits[std::size_t(channel)];
        return store_error_lsb(model_, bits, dither) / lsb_per_value(format_, channel);
    }

    Value blend_channel(const plan::BlendState& state, int channel, const Pixel& fragment, const Pixel& destination,
                        const Pixel& constant, bool dither) {
        const bool alpha = channel == 3;
        const BlendFactor source_factor = alpha ? state.source_alpha : state.source_rgb;
        const BlendFactor destination_factor = alpha ? state.destination_alpha : state.destination_rgb;
        const BlendEquation equation = alpha ? state.equation_alpha : state.equation_rgb;
        const auto c = std::size_t(channel);
        const bool widened_8_bit = !format_.all_8_bit && !format_.is_float &&
                                   (model_ == RoundingModel::Llvmpipe || model_ == RoundingModel::Swrast);
        // llvmpipe and swrast blend narrow formats as 8 bits: the destination is read back first.
        Value destination_value = destination[c];
        Pixel destination_pixel = destination;
        if (widened_8_bit) {
            for (int k = 0; k < 4; ++k) {
                if (!stored(k)) continue;
                const double q = read_error_lsb(model_, format_.bits[std::size_t(k)]) / 255.0;
                if (q <= 0) continue;
                Value& read = destination_pixel[std::size_t(k)];
                read.rounding = read.rounding + single(source(-1, ErrorSourceKind::Read, "destination read as 8 bits",
                                                              q * 255.0),
                                                       q);
                read.pipeline = clamp01(widened(read.pipeline, q));
            }
            destination_value = destination_pixel[c];
        }
        // The blender's own rounding: per product (llvmpipe, swrast), once at the end (exact,
        // truncate), or when storing into the format.
        double q = 0;
        const double term_q = blend_term_error_lsb(model_) / 255.0;
        const bool min_max = equation == BlendEquation::Min || equation == BlendEquation::Max;
        if (format_.is_float) {
            q = float32_store_error;
        } else if (format_.all_8_bit) {
            // s·255 + d·255 is a whole code: with factors ONE and ZERO nothing rounds.
            const bool whole = is_trivial(source_factor) && is_trivial(destination_factor);
            q = whole ? 0.0 : blend_finish_error_lsb(model_, dither) / 255.0;
            if (!min_max) q += term_q * ((is_trivial(source_factor) ? 0 : 1) + (is_trivial(destination_factor) ? 0 : 1));
            if (min_max) q = 0; // a whole 8-bit value: nothing to round
        } else if (widened_8_bit) {
            if (!min_max) q += term_q * ((is_trivial(source_factor) ? 0 : 1) + (is_trivial(destination_factor) ? 0 : 1));
            q += store_error(channel, dither);
        } else {
            q = rational_store_error_lsb(model_, dither) / lsb_per_value(format_, channel);
        }
        const std::size_t rounding_source =
            q > 0 ? source(-1, ErrorSourceKind::Blend, "blend rounds", q * lsb_per_value(format_, channel)) : 0;
        if (q > 0) blend_rounds_ = true;

        if (min_max) {
            Value out = equation == BlendEquation::Min ? minimum(fragment[c], destination_value)
                                                       : maximum(fragment[c], destination_value);
            out.rounding.add_source(rounding_source, q);
            out.pipeline = clamp01(widened(out.pipeline, q));
            return out;
        }
        const Value source_factor_value = blend_factor(source_factor, channel, fragment, destination_pixel, constant);
        const Value destination_factor_value =
            blend_factor(destination_factor, channel, fragment, destination_pixel, constant);
        const Ranges3 source_term = ranges_of_product(fragment[c], source_factor_value);
        const Ranges3 destination_term = ranges_of_product(destination_value, destination_factor_value);
        const ErrorForm source_rounding = product_error(rounding_pair(fragment[c]), rounding_pair(source_factor_value));
        const ErrorForm destination_rounding =
            product_error(rounding_pair(destination_value), rounding_pair(destination_factor_value));
        ErrorForm clamped_gap =
            product_error(gap_pair(fragment[c]), gap_pair(source_factor_value)) +
            product_error(gap_pair(destination_value), gap_pair(destination_factor_value));
        // Terms with factor ONE or ZERO are sums of the operands themselves: clamping may commute.
        if (is_trivial(source_factor) && is_trivial(destination_factor)) {
            std::vector<SignedOperand> terms;
            const bool source_first = equation != BlendEquation::ReverseSubtract;
            const bool subtracts = equation != BlendEquation::Add;
            if (source_factor == BlendFactor::One) terms.push_back({&fragment[c], !source_first && subtracts});
            if (destination_factor == BlendFactor::One) terms.push_back({&destination_value, source_first && subtracts});
            if (clamps_commute(terms)) clamped_gap = sum_clamped_gap(terms);
        } else if (destination_factor == BlendFactor::Zero && equation != BlendEquation::ReverseSubtract) {
            if (product_clamps_commute(fragment[c], source_factor_value))
                clamped_gap = product_error(clamped_pair(fragment[c]), clamped_pair(source_factor_value));
        } else if (source_factor == BlendFactor::Zero && equation != BlendEquation::Subtract) {
            if (product_clamps_commute(destination_value, destination_factor_value))
                clamped_gap = product_error(clamped_pair(destination_value), clamped_pair(destination_factor_value));
        }
        Ranges3 combined;
        auto combine = [&](Interval s, Interval d) {
            switch (equation) {
            case BlendEquation::Subtract: return s - d;
            case BlendEquation::ReverseSubtract: return d - s;
            default: return s + d;
            }
        };
        combined.pipeline = combine(source_term.pipeline, destination_term.pipeline);
        combined.clamped = combine(source_term.clamped, destination_term.clamped);
        combined.exact = combine(source_term.exact, destination_term.exact);
        const std::size_t saturation = saturation_source(-1, channel, saturation_distance(combined.exact), "the blend");
        return unit_result(combined.exact, combined.clamped, combined.pipeline, source_rounding + destination_rounding,
                           clamped_gap, q, rounding_source, saturation);
    }

    Value store_channel(const Value& fragment, int channel, bool dither) {
        const double q = store_error(channel, dither);
        if (q <= 0) return fragment;
        store_rounds_ = true;
        Value out = fragment;
        out.rounding.add_source(
            source(-1, ErrorSourceKind::Store, "stored into " + std::string(info(result_.format).name),
                   q * lsb_per_value(format_, channel)),
            q);
        out.pipeline = clamp01(widened(out.pipeline, q));
        return out;
    }

    bool blend_rounds_ = false;
    bool store_rounds_ = false;

    void run_pass(const plan::Pass& pass) {
        blend_rounds_ = store_rounds_ = false;
        const bool dither = facts_.dither.value_or(pass.dither);
        UnitInputs inputs;
        inputs.texels.resize(pass.stages.size());
        for (std::size_t unit = 0; unit < pass.stages.size(); ++unit)
            if (!pass.stages[unit].texture.empty()) inputs.texels[unit] = sampled_texels(pass.stages[unit].texture);
        inputs.primary = pass.primary_color ? constant_pixel(*pass.primary_color, -1, "glColor")
                                            : input_pixel("color");
        Pixel fragment = inputs.primary;
        for (std::size_t unit = 0; unit < pass.stages.size(); ++unit) {
            inputs.previous = fragment;
            inputs.constant = constant_pixel(pass.stages[unit].constant, int(unit), "TEXTURE_ENV_COLOR");
            fragment = run_unit(pass.stages[unit], int(unit), inputs);
        }

        // What the framebuffer would hold if the fragment is written.
        Pixel written = framebuffer_;
        const bool blending = pass.blend.enabled && !pass.logic_op;
        const Pixel blend_constant = blending ? constant_pixel(pass.blend.constant, -1, "BLEND_COLOR") : Pixel{};
        for (int channel = 0; channel < 4; ++channel) {
            if (!stored(channel) || (format_.luminance && channel > 0 && channel < 3)) continue;
            Value value = blending ? blend_channel(pass.blend, channel, fragment, framebuffer_, blend_constant, dither)
                                   : store_channel(fragment[std::size_t(channel)], channel, dither);
            if (pass.logic_op && *pass.logic_op != LogicOp::Copy) {
                // Bitwise on codes: nothing better than the whole range.
                value.rounding = value.rounding +
                                 single(source(-1, ErrorSourceKind::LogicOp,
                                               "logic op " + std::string(name_of(*pass.logic_op)), 255.0),
                                        1.0);
                value.pipeline = {0, 1};
            }
            const bool write = pass.color_mask[std::size_t(channel)];
            if (!write) continue;
            written[std::size_t(channel)] = value;
            if (format_.luminance && channel == 0) written[1] = written[2] = value;
        }
        if (blend_rounds_ || store_rounds_) ++step_rounding_steps_;

        // Whether the fragment is written at all.
        Decision decision = Decision::Pass;
        if (pass.alpha_test.enabled) {
            const Value& alpha = fragment[3];
            const double reference = pass.alpha_test.reference / 255.0;
            const Decision by_pipeline = decide(pass.alpha_test.function, alpha.pipeline, reference);
            const Decision by_clamped = decide(pass.alpha_test.function, alpha.clamped, reference);
            const Decision by_exact = decide(pass.alpha_test.function, alpha.exact, reference);
            const Decision by_clamped_exact = decide(pass.alpha_test.function, clamp01(alpha.exact), reference);
            decision = by_pipeline == by_clamped && by_clamped == by_exact && by_exact == by_clamped_exact ? by_pipeline
                                                                                                       : Decision::Unknown;
        }
        const bool tests_by_position = pass.scissor.has_value() || pass.stencil.enabled || pass.depth.enabled;
        if (decision == Decision::Fail) return;
        if (decision == Decision::Unknown || ((pass.stencil.enabled || pass.depth.enabled) && depth_stencil_history_differs_)) {
            const std::size_t id = source(-1, ErrorSourceKind::Decision, "alpha test may decide differently", 255.0);
            for (std::size_t k = 0; k < 4; ++k) framebuffer_[k] = either_independently(framebuffer_[k], written[k], id);
            if (pass.stencil.enabled || pass.depth.enabled) depth_stencil_history_differs_ = true;
            return;
        }
        if (tests_by_position) {
            for (std::size_t k = 0; k < 4; ++k) framebuffer_[k] = bound_domain::either(framebuffer_[k], written[k]);
            return;
        }
        framebuffer_ = written;
    }

    void run_copy(const plan::Copy& copy) {
        Pixel read = framebuffer_;
        for (int k = 0; k < 4; ++k) {
            if (!stored(k)) {
                read[std::size_t(k)] = exact_value(point(absent_value(k)));
                continue;
            }
            const double q = read_error_lsb(model_, format_.is_float ? 32 : format_.bits[std::size_t(k)]) / 255.0;
            if (q <= 0) continue;
            Value& value = read[std::size_t(k)];
            value.rounding =
                value.rounding + single(source(-1, ErrorSourceKind::Read, "framebuffer read as 8 bits", q * 255.0), q);
            value.pipeline = clamp01(widened(value.pipeline, q));
            ++step_rounding_steps_;
        }
        temporaries_[copy.temporary] = {sampled(read, copy.format), copy.format};
    }

    void run_clear(const plan::Clear& clear) {
        if (!clear.color) return;
        const bool dither = facts_.dither.value_or(false);
        for (int k = 0; k < 4; ++k) {
            if (!stored(k)) continue;
            const int from = format_.luminance && k < 3 ? 0 : k;
            // A clear colour is the accumulator's start: its code is its meaning.
            Value value = exact_value(point((*clear.color)[std::size_t(from)] / 255.0));
            const double q = store_error(k, dither);
            if (q > 0) {
                value.rounding = single(source(-1, ErrorSourceKind::Clear, "clear colour stored",
                                               q * lsb_per_value(format_, k)),
                                        q);
                value.pipeline = clamp01(widened(value.pipeline, q));
                ++step_rounding_steps_;
            }
            framebuffer_[std::size_t(k)] = value;
        }
    }

    // --- reporting ----------------------------------------------------------------------

    double constant_part(const ErrorForm& form) const {
        double sum = 0;
        for (std::size_t id = 0; id < form.coefficients.size(); ++id)
            if (result_.sources[id].kind == ErrorSourceKind::Constant) sum += form.coefficients[id];
        return sum;
    }

    // The framebuffer's bound in channel k, in LSB: the total (capped at full scale) and its
    // rounding, constant and saturation parts.
    struct ChannelParts {
        double total = 0, rounding = 0, constant = 0, saturation = 0;
    };
    ChannelParts channel_parts(int k) const {
        const Value& value = framebuffer_[std::size_t(k)];
        const double scale = lsb_per_value(format_, k);
        const double constant = constant_part(value.clamped_gap);
        return {full_scale_cap((value.rounding.total() + value.clamped_gap.total()) * scale, scale),
                value.rounding.total() * scale, constant * scale, (value.clamped_gap.total() - constant) * scale};
    }

    void record_step(const std::string& what) {
        StepBound entry;
        entry.step = step_;
        entry.what = what;
        for (int k = 0; k < 4; ++k) {
            if (!stored(k)) continue;
            const ChannelParts parts = channel_parts(k);
            entry.channel_bound_lsb[std::size_t(k)] = parts.total;
            entry.bound_lsb = std::max(entry.bound_lsb, parts.total);
            entry.rounding_lsb = std::max(entry.rounding_lsb, parts.rounding);
            entry.constant_lsb = std::max(entry.constant_lsb, parts.constant);
            entry.saturation_lsb = std::max(entry.saturation_lsb, parts.saturation);
        }
        entry.may_saturate = step_may_saturate_;
        entry.rounding_steps = step_rounding_steps_;
        result_.rounding_steps += step_rounding_steps_;
        result_.steps.push_back(entry);
    }

    void finish_output() {
        std::vector<Contribution> shares(result_.sources.size());
        for (std::size_t id = 0; id < shares.size(); ++id) shares[id].source = id;
        for (int k = 0; k < 4; ++k) {
            if (!stored(k)) continue;
            const Value& value = framebuffer_[std::size_t(k)];
            const double scale = lsb_per_value(format_, k);
            const ChannelParts parts = channel_parts(k);
            result_.channel_lsb[std::size_t(k)] = parts.total;
            result_.max_lsb = std::max(result_.max_lsb, parts.total);
            result_.rounding_lsb = std::max(result_.rounding_lsb, parts.rounding);
            result_.constant_lsb = std::max(result_.constant_lsb, parts.constant);
            result_.saturation_lsb = std::max(result_.saturation_lsb, parts.saturation);
            result_.higher_order_lsb = std::max(
                result_.higher_order_lsb, (value.rounding.higher_order + value.clamped_gap.higher_order) * scale);
            for (std::size_t id = 0; id < shares.size(); ++id) {
                const double share = (value.rounding.coefficient(id) + value.clamped_gap.coefficient(id)) * scale;
                shares[id].channel_lsb[std::size_t(k)] = share;
                shares[id].lsb = std::max(shares[id].lsb, share);
            }
        }
        std::erase_if(shares, [](const Contribution& share) { return share.lsb <= 0; });
        std::stable_sort(shares.begin(), shares.end(),
                         [](const Contribution& a, const Contribution& b) { return a.lsb > b.lsb; });
        result_.attribution = std::move(shares);
    }
};

std::string fixed(double value, int digits = 3) {
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", digits, value);
    return text;
}

} // namespace

ErrorBound bound_plan(const plan::Plan& plan, RoundingModel model, PixelFormat format, const BoundFacts& facts) {
    return Interpreter(plan, model, format, facts).run();
}

BoundFacts bound_facts_for(const ir::Graph& graph) {
    BoundFacts facts;
    double worst = 0;
    for (ir::NodeId id : ir::live_nodes(graph)) {
        if (graph[id].op != ir::Op::Constant) continue;
        for (double value : graph[id].value) {
            if (value < 0 || value > 1) continue; // a scale, never stored as a code
            const double scaled = value * 255.0;
            worst = std::max(worst, std::fabs(std::floor(scaled + 0.5) - scaled));
        }
    }
    facts.constant_error_lsb = std::min(worst + 1e-9, constant_error_lsb);
    return facts;
}

ErrorBound bound_plan(const plan::Plan& plan, const BoundFacts& facts) {
    return bound_plan(plan, plan.rounding, plan.framebuffer, facts);
}

std::string format_error_bound(const ErrorBound& bound, std::size_t contributions) {
    std::string text = "bound under " + std::string(name_of(bound.model)) + " into " +
                       std::string(info(bound.format).name) + " (LSB of the output format)\n";
    text += "  step                      bound   rounding  saturation  constant  roundings  may saturate\n";
    for (const StepBound& step : bound.steps) {
        std::string name = std::to_string(step.step + 1) + " " + step.what;
        name.resize(std::max<std::size_t>(name.size(), 24), ' ');
        text += "  " + name + "  " + fixed(step.bound_lsb) + "  " + fixed(step.rounding_lsb) + "     " +
                fixed(step.saturation_lsb) + "     " + fixed(step.constant_lsb) + "     " +
                std::to_string(step.rounding_steps) + "          " + (step.may_saturate ? "yes" : "no") + "\n";
    }
    text += "output: " + fixed(bound.max_lsb) + " LSB (rounding " + fixed(bound.rounding_lsb) + ", saturation " +
            fixed(bound.saturation_lsb) + ", constants " + fixed(bound.constant_lsb) + ", higher order " +
            fixed(bound.higher_order_lsb, 6) + ")\n";
    for (std::size_t i = 0; i < bound.attribution.size() && i < contributions; ++i) {
        const Contribution& share = bound.attribution[i];
        const ErrorSource& source = bound.sources[share.source];
        text += "  " + fixed(share.lsb) + "  " + source.description + " (own " + fixed(source.own_error_lsb) + ")\n";
    }
    for (const SaturationSite& site : bound.saturation_sites) {
        text += "  may clamp: step " + std::to_string(site.step + 1) +
                (site.unit >= 0 ? ", unit " + std::to_string(site.unit) : std::string(", blend")) + ", up to " +
                fixed(site.distance_lsb) + " LSB outside [0,1]\n";
    }
    return text;
}

} // namespace passplan::compiler
