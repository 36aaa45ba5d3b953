#pragma once
// What the units of one pass read for a span of an object's fragments: each unit's texels,
// sampled with the texture's sampler at the fragment's coordinates (or one constant value,
// never sampled), and the primary colour, interpolated or one value. Temporaries are no such
// input: the pass program reads them itself at the fragment's window position.

#include "raster/raster.hpp"
#include "runtime/span.hpp"
#include "scene/prepare.hpp"
#include "scene/specialize.hpp"

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace passplan::scene {

// Everything one pass needs to shade a span of fragments.
struct PassInputs {
    struct Unit {
        const ObjectTexture* texture = nullptr; // null: no texture, or one read at window position
        std::optional<plan::Rgba8> constant;    // a constant texture: never sampled
    };
    std::vector<Unit> units;
    bool interpolated_primary = false; // else `primary` everywhere
    plan::Rgba8 primary{255, 255, 255, 255};
};

// The inputs of `pass` of `object`, whose `window_textures` the pass program samples itself.
// A texture the object does not bind is an InputError naming its material.
PassInputs pass_inputs(const PreparedObject& object, const plan::Pass& pass, const ConstantInputs& constants,
                       const std::set<std::string>& window_textures);

// Fills the span's texel and primary lanes for `fragments`; only live lanes are sampled
// unless `all_alive`.
void load_inputs(const PassInputs& inputs, const raster::FragmentSpan& fragments, runtime::SpanState& span,
                 bool all_alive);

} // namespace passplan::scene
