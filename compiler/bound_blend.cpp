#include "compiler/bound_interpreter.hpp"

#include "compiler/bound_rules.hpp"
#include "compiler/rounding_error.hpp"

#include <string>
#include <vector>

namespace passplan::compiler::bound_interpreter {

using namespace bound_domain;

namespace {

bool is_trivial(BlendFactor factor) { return factor == BlendFactor::Zero || factor == BlendFactor::One; }

} // namespace

Value Interpreter::blend_factor(BlendFactor factor, int channel, const Pixel& source, const Pixel& destination,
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

// The error of storing a value into channel k without blending, in value units.
double Interpreter::store_error(int channel, bool dither) const {
    if (format_.is_float) return float32_store_error;
    const int bits = format_.bits[std::size_t(channel)];
    return store_error_lsb(model_, bits, dither) / lsb_per_value(format_, channel);
}

Value Interpreter::blend_channel(const plan::BlendState& state, int channel, const Pixel& fragment, const Pixel& destination,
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
    // truncate), or when storing into the format. A factor that is ONE or ZERO, or whose
    // code is surely 255 or 0 (a source alpha of 1), multiplies without rounding.
    double q = 0;
    const double term_q = blend_term_error_lsb(model_) / 255.0;
    const bool min_max = equation == BlendEquation::Min || equation == BlendEquation::Max;
    const Value source_factor_value = blend_factor(source_factor, channel, fragment, destination_pixel, constant);
    const Value destination_factor_value =
        blend_factor(destination_factor, channel, fragment, destination_pixel, constant);
    // Only the pipeline's product rounds here; how far the exact factor may be is the
    // product's error below. ONE and ZERO are such factors.
    auto whole_factor = [](const Value& factor) { return factor.pipeline == point(0) || factor.pipeline == point(1); };
    const bool whole_source = whole_factor(source_factor_value), whole_destination = whole_factor(destination_factor_value);
    if (format_.is_float) {
        q = float32_store_error;
    } else if (format_.all_8_bit) {
        // s·255 + d·255 is a whole code: with factors of 1 and 0 nothing rounds.
        const bool whole = whole_source && whole_destination;
        q = whole ? 0.0 : blend_finish_error_lsb(model_, dither) / 255.0;
        if (!min_max) q += term_q * ((whole_source ? 0 : 1) + (whole_destination ? 0 : 1));
        if (min_max) q = 0; // a whole 8-bit value: nothing to round
    } else if (widened_8_bit) {
        if (!min_max) q += term_q * ((whole_source ? 0 : 1) + (whole_destination ? 0 : 1));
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
    combined.exact = known_exact(channel, combine(source_term.exact, destination_term.exact));
    const std::size_t saturation = saturation_source(-1, channel, saturation_distance(combined.exact), "the blend");
    return unit_result(combined.exact, combined.clamped, combined.pipeline, source_rounding + destination_rounding,
                       clamped_gap, q, rounding_source, saturation);
}

Interval Interpreter::known_exact(int channel, Interval exact) const {
    const auto known = facts_.step_values.find(step_);
    if (known == facts_.step_values.end()) return exact;
    const auto [lo, hi] = known->second[std::size_t(channel)];
    return intersect(exact, Interval{lo, hi});
}

Value Interpreter::store_channel(const Value& fragment, int channel, bool dither) {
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

} // namespace passplan::compiler::bound_interpreter
