#include "compiler/bound_interpreter.hpp"

#include "compiler/bound_rules.hpp"
#include "compiler/rounding_error.hpp"

#include <string>
#include <variant>

namespace passplan::compiler::bound_interpreter {

using namespace bound_domain;

namespace {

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

} // namespace

Interpreter::Interpreter(const plan::Plan& plan, RoundingModel model, PixelFormat format, const BoundFacts& facts)
    : plan_(plan), model_(model), format_(info(format)), facts_(facts) {
    result_.model = model;
    result_.format = format;
    result_.channel_bits = format_.bits;
    // GL's cleared state: colour 0; a format without alpha reads alpha 1.
    for (int k = 0; k < 4; ++k) framebuffer_[std::size_t(k)] = exact_value(point(stored(k) ? 0.0 : absent_value(k)));
}

ErrorBound Interpreter::run() {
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

void Interpreter::run_pass(const plan::Pass& pass) {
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
    if (pass.fog) fragment = fog_fragment(*pass.fog, fragment);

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

void Interpreter::run_copy(const plan::Copy& copy) {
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

void Interpreter::run_clear(const plan::Clear& clear) {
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

} // namespace passplan::compiler::bound_interpreter
