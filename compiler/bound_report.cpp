#include "compiler/bound_interpreter.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace passplan::compiler::bound_interpreter {

using namespace bound_domain;

namespace {

// Both the framebuffer and the exact value lie in [0,1], so no error exceeds full scale
// (one value unit): a bound past it says nothing more and is capped there.
double full_scale_cap(double bound_lsb, double lsb_per_value) { return std::min(bound_lsb, lsb_per_value); }

} // namespace

double Interpreter::constant_part(const ErrorForm& form) const {
    double sum = 0;
    for (std::size_t id = 0; id < form.coefficients.size(); ++id)
        if (result_.sources[id].kind == ErrorSourceKind::Constant) sum += form.coefficients[id];
    return sum;
}

Interpreter::ChannelParts Interpreter::channel_parts(int k) const {
    const Value& value = framebuffer_[std::size_t(k)];
    const double scale = lsb_per_value(format_, k);
    const double constant = constant_part(value.clamped_gap);
    return {full_scale_cap((value.rounding.total() + value.clamped_gap.total()) * scale, scale),
            value.rounding.total() * scale, constant * scale, (value.clamped_gap.total() - constant) * scale};
}

void Interpreter::record_step(const std::string& what) {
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

void Interpreter::finish_output() {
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

} // namespace passplan::compiler::bound_interpreter

namespace passplan::compiler {

namespace {

std::string fixed(double value, int digits = 3) {
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", digits, value);
    return text;
}

} // namespace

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
