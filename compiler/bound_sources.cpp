#include "compiler/bound_interpreter.hpp"

#include <algorithm>
#include <iterator>
#include <string>

namespace passplan::compiler::bound_interpreter {

using namespace bound_domain;

std::size_t Interpreter::source(int unit, ErrorSourceKind kind, const std::string& description, double own_error_lsb) {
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
std::size_t Interpreter::saturation_source(int unit, int channel, double distance, const std::string& what) {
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
Value Interpreter::constant_value(std::uint8_t code, std::size_t constant_source) {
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

Pixel Interpreter::constant_pixel(const plan::Rgba8& codes, int unit, const std::string& what) {
    const std::size_t id =
        facts_.constant_error_lsb > 0 ? source(unit, ErrorSourceKind::Constant, what + " rounded to 8 bits",
                                               facts_.constant_error_lsb)
                                      : 0;
    Pixel pixel;
    for (std::size_t k = 0; k < 4; ++k) pixel[k] = constant_value(codes[k], id);
    return pixel;
}

Pixel Interpreter::input_pixel(const std::string& name) const {
    Pixel pixel;
    const auto found = facts_.inputs.find(name);
    for (std::size_t k = 0; k < 4; ++k) {
        Interval range{0, 1};
        if (found != facts_.inputs.end()) range = clamp01({found->second[k].first, found->second[k].second});
        pixel[k] = exact_value(range);
    }
    return pixel;
}

} // namespace passplan::compiler::bound_interpreter
