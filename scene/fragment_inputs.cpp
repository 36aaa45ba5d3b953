#include "scene/fragment_inputs.hpp"

#include "raster/sampler.hpp"
#include "support/diagnostic.hpp"

#include <algorithm>
#include <cmath>

namespace passplan::scene {

PassInputs pass_inputs(const PreparedObject& object, const plan::Pass& pass, const ConstantInputs& constants,
                       const std::set<std::string>& window_textures) {
    PassInputs inputs;
    for (const plan::TextureStage& stage : pass.stages) {
        PassInputs::Unit unit;
        if (!stage.texture.empty() && !window_textures.contains(stage.texture)) {
            const auto found = object.textures.find(stage.texture);
            if (found == object.textures.end())
                throw InputError(object.object->material_where + ": no texture bound to '" + stage.texture + "'");
            unit.texture = &found->second;
            if (constants.textures.contains(stage.texture)) unit.constant = found->second.constant;
        }
        inputs.units.push_back(unit);
    }
    inputs.interpolated_primary = !constants.primary;
    if (constants.primary) inputs.primary = *constants.primary;
    return inputs;
}

namespace {

std::uint8_t unit_code(double value) { return std::uint8_t(std::floor(std::clamp(value, 0.0, 1.0) * 255.0 + 0.5)); }

void fill_lanes(runtime::Lanes& lanes, plan::Rgba8 value, int count) {
    for (int channel = 0; channel < 4; ++channel)
        std::fill_n(lanes.channel[channel], count, std::uint16_t(value[std::size_t(channel)]));
}

// λ of each fragment for `texture`, from the derivatives of its coordinate set.
void level_of_detail_lanes(const ObjectTexture& texture, const raster::FragmentSpan& fragments, int count, double* out) {
    const int set = texture.coordinate_set;
    for (int i = 0; i < count; ++i)
        out[i] = raster::level_of_detail(texture.texture->width, texture.texture->height, fragments.ds_dx[set][i],
                                         fragments.ds_dy[set][i], fragments.dt_dx[set][i], fragments.dt_dy[set][i]);
}

} // namespace

void load_inputs(const PassInputs& inputs, const raster::FragmentSpan& fragments, runtime::SpanState& span, bool all_alive) {
    for (std::size_t unit = 0; unit < inputs.units.size(); ++unit) {
        const PassInputs::Unit& input = inputs.units[unit];
        if (!input.texture) continue;
        runtime::Lanes& lanes = span.texel[unit];
        if (input.constant) {
            fill_lanes(lanes, *input.constant, span.count);
            continue;
        }
        const ObjectTexture& texture = *input.texture;
        const int set = texture.coordinate_set;
        const double* s = fragments.s[set];
        const double* t = fragments.t[set];
        const double* lambda = nullptr;
        double lambdas[runtime::span_capacity];
        if (raster::needs_level_of_detail(texture.sampler)) {
            level_of_detail_lanes(texture, fragments, span.count, lambdas);
            lambda = lambdas;
        }
        if (all_alive) {
            raster::sample_span(texture.levels, texture.sampler, s, t, lambda, span.count, lanes);
            continue;
        }
        for (int i = 0; i < span.count; ++i) {
            if (!span.alive[i]) continue;
            const plan::Rgba8 texel =
                raster::sample(texture.levels, texture.sampler, s[i], t[i], lambda ? lambda[i] : -HUGE_VAL);
            for (int channel = 0; channel < 4; ++channel) lanes.channel[channel][i] = texel[std::size_t(channel)];
        }
    }
    if (inputs.interpolated_primary) {
        for (int channel = 0; channel < 4; ++channel)
            for (int i = 0; i < span.count; ++i) span.primary.channel[channel][i] = unit_code(fragments.color[channel][i]);
    } else {
        fill_lanes(span.primary, inputs.primary, span.count);
    }
}

} // namespace passplan::scene
