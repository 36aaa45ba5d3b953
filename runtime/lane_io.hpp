#pragma once
// Moving pixels between memory (interleaved RGBA) and span lanes (one array per channel).
//
// These transposes are most of a simple pass's work; they run on the SIMD kernels
// (lane_kernels.hpp), whole vectors of pixels at a time.

#include "runtime/image.hpp"
#include "runtime/lane_kernels.hpp"
#include "runtime/span.hpp"

#include <cstdint>

namespace passplan::runtime {

// count interleaved RGBA uint16 pixels → lanes.
inline void deinterleave_rgba16(const std::uint16_t* pixels, Lanes& lanes, int count) {
    lanes::deinterleave_rgba16(pixels, &lanes.channel[0][0], count);
}

// lanes → count interleaved RGBA uint16 pixels.
inline void interleave_rgba16(const Lanes& lanes, std::uint16_t* pixels, int count) {
    lanes::interleave_rgba16(&lanes.channel[0][0], pixels, count);
}

// lanes (codes ≤ 255) → count interleaved RGBA8 pixels.
inline void narrow_rgba8(const Lanes& lanes, std::uint8_t* pixels, int count) {
    lanes::narrow_rgba8(&lanes.channel[0][0], pixels, count);
}

// count RGBA8 texels → lanes (zero-extended).
inline void widen_rgba8(const Rgba8* texels, Lanes& lanes, int count) {
    static_assert(sizeof(Rgba8) == 4);
    lanes::widen_rgba8(reinterpret_cast<const std::uint8_t*>(texels), &lanes.channel[0][0], count);
}

} // namespace passplan::runtime
