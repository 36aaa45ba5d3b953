#pragma once
// Random plans and inputs for the property tests: the bound's soundness against the
// emulator (every model and format) and the emulator's models against a real GL device.
//
// A plan reads textures A, B, C and the temporaries its copies make, with up to 3 units a
// pass (any function, operand, source and scale), blending, dithering, colour masks, alpha
// tests, scissors, logic ops and, where asked, stencil and depth tests and fog.

#include "compiler/plan.hpp"
#include "runtime/image.hpp"
#include "runtime/prng.hpp"

#include <cstddef>
#include <cstdint>

namespace passplan::test_support {

class Random {
public:
    explicit Random(std::uint64_t seed) : generator_(seed) {}
    std::uint32_t below(std::uint32_t n) { return std::uint32_t(generator_.next() % n); }
    bool chance(double p) { return double(generator_.next() >> 11) * 0x1p-53 < p; }
    template <class T, std::size_t N> T pick(const T (&items)[N]) { return items[below(N)]; }
    // Codes that reach the worst cases more often than uniform ones.
    std::uint8_t code() {
        static constexpr std::uint8_t extremes[] = {0, 1, 127, 128, 254, 255};
        return chance(0.3) ? pick(extremes) : std::uint8_t(below(256));
    }

private:
    runtime::SplitMix64 generator_;
};

// A size × size texture of random codes (Random::code) in `format`.
runtime::Texture random_texture(Random& random, int size, TextureFormat format);

struct RandomPlanOptions {
    // GL ES 1.1 has no CONSTANT_COLOR and its kin, and SRC_ALPHA_SATURATE only as a source.
    bool es_blend_factors = false;
    bool depth_stencil = false; // a 24-bit depth and 8-bit stencil buffer, random tests on them
    bool fog = false;           // passes with fog of every mode (they read the fog_coordinate binding)
};

// Fog state of a random mode, range, density and colour.
plan::FogState random_fog(Random& random);

plan::Plan random_plan(Random& random, PixelFormat format, const RandomPlanOptions& options = {});

} // namespace passplan::test_support
