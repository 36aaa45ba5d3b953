#pragma once
// A plan's fog state from its five values, for tests that build fogged passes.

#include "compiler/plan.hpp"

namespace passplan::test_support {

inline plan::FogState fog_of(FogMode mode, double start, double end, double density, plan::Rgba8 colour) {
    plan::FogState fog;
    fog.mode = mode;
    fog.start = start;
    fog.end = end;
    fog.density = density;
    fog.color = colour;
    return fog;
}

} // namespace passplan::test_support
