#pragma once
// The pseudo-random generator behind `noise:SEED` textures: SplitMix64 (Steele, Lea and
// Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014), chosen because it
// is a few lines anyone can re-implement from docs/bindings.md and get the same bytes.
//
// The state is one 64-bit word, set to the seed. Each output adds the golden-ratio
// increment 0x9E3779B97F4A7C15 to the state (mod 2^64) and returns mix(state):
//
//   z = state;  z = (z ^ (z >> 30)) · 0xBF58476D1CE4E5B9;
//               z = (z ^ (z >> 27)) · 0x94D049BB133111EB;   return z ^ (z >> 31)
//
// Output number i (from 0) is therefore mix(seed + (i + 1) · increment): any output can be
// computed directly, which lets a texel's value depend only on its index.

#include <cstdint>

namespace passplan::runtime {

class SplitMix64 {
public:
    static constexpr std::uint64_t increment = 0x9E3779B97F4A7C15ull;

    explicit constexpr SplitMix64(std::uint64_t seed) : state_(seed) {}

    constexpr std::uint64_t next() {
        state_ += increment;
        return mix(state_);
    }

    // Output number `index` (0 is the first next()) of the generator seeded with `seed`.
    static constexpr std::uint64_t output_at(std::uint64_t seed, std::uint64_t index) {
        return mix(seed + (index + 1) * increment);
    }

    static constexpr std::uint64_t mix(std::uint64_t z) {
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }

private:
    std::uint64_t state_;
};

} // namespace passplan::runtime
