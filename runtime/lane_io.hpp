#pragma once
// Moving pixels between memory (interleaved RGBA) and span lanes (one array per channel).
//
// These transposes are most of a simple pass's work, so they have an SSE2 version (8 pixels
// per step, the same unpack ladder pixman and Skia use) beside the plain loop, which handles
// the tail and other targets. Both produce the same lanes.

#include "runtime/image.hpp"
#include "runtime/span.hpp"

#include <cstddef>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace passplan::runtime {

// count interleaved RGBA uint16 pixels → lanes.
inline void deinterleave_rgba16(const std::uint16_t* pixels, Lanes& lanes, int count) {
    int i = 0;
#if defined(__SSE2__)
    for (; i + 8 <= count; i += 8) {
        const auto* source = reinterpret_cast<const __m128i*>(pixels + std::size_t(i) * 4);
        const __m128i p0 = _mm_loadu_si128(source + 0), p1 = _mm_loadu_si128(source + 1);
        const __m128i p2 = _mm_loadu_si128(source + 2), p3 = _mm_loadu_si128(source + 3);
        const __m128i t0 = _mm_unpacklo_epi16(p0, p1), t1 = _mm_unpackhi_epi16(p0, p1);
        const __m128i t2 = _mm_unpacklo_epi16(p2, p3), t3 = _mm_unpackhi_epi16(p2, p3);
        const __m128i u0 = _mm_unpacklo_epi16(t0, t1), u1 = _mm_unpackhi_epi16(t0, t1);
        const __m128i u2 = _mm_unpacklo_epi16(t2, t3), u3 = _mm_unpackhi_epi16(t2, t3);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(lanes.channel[0] + i), _mm_unpacklo_epi64(u0, u2));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(lanes.channel[1] + i), _mm_unpackhi_epi64(u0, u2));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(lanes.channel[2] + i), _mm_unpacklo_epi64(u1, u3));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(lanes.channel[3] + i), _mm_unpackhi_epi64(u1, u3));
    }
#endif
    for (; i < count; ++i)
        for (int channel = 0; channel < 4; ++channel)
            lanes.channel[channel][i] = pixels[std::size_t(i) * 4 + std::size_t(channel)];
}

// lanes → count interleaved RGBA uint16 pixels.
inline void interleave_rgba16(const Lanes& lanes, std::uint16_t* pixels, int count) {
    int i = 0;
#if defined(__SSE2__)
    for (; i + 8 <= count; i += 8) {
        const __m128i r = _mm_loadu_si128(reinterpret_cast<const __m128i*>(lanes.channel[0] + i));
        const __m128i g = _mm_loadu_si128(reinterpret_cast<const __m128i*>(lanes.channel[1] + i));
        const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(lanes.channel[2] + i));
        const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(lanes.channel[3] + i));
        const __m128i rg_low = _mm_unpacklo_epi16(r, g), rg_high = _mm_unpackhi_epi16(r, g);
        const __m128i ba_low = _mm_unpacklo_epi16(b, a), ba_high = _mm_unpackhi_epi16(b, a);
        auto* target = reinterpret_cast<__m128i*>(pixels + std::size_t(i) * 4);
        _mm_storeu_si128(target + 0, _mm_unpacklo_epi32(rg_low, ba_low));
        _mm_storeu_si128(target + 1, _mm_unpackhi_epi32(rg_low, ba_low));
        _mm_storeu_si128(target + 2, _mm_unpacklo_epi32(rg_high, ba_high));
        _mm_storeu_si128(target + 3, _mm_unpackhi_epi32(rg_high, ba_high));
    }
#endif
    for (; i < count; ++i)
        for (int channel = 0; channel < 4; ++channel)
            pixels[std::size_t(i) * 4 + std::size_t(channel)] = lanes.channel[channel][i];
}

// count RGBA8 texels → lanes (zero-extended).
inline void widen_rgba8(const Rgba8* texels, Lanes& lanes, int count) {
    int i = 0;
#if defined(__SSE2__)
    const __m128i zero = _mm_setzero_si128();
    for (; i + 8 <= count; i += 8) {
        const auto* source = reinterpret_cast<const __m128i*>(texels + i);
        const __m128i q0 = _mm_loadu_si128(source), q1 = _mm_loadu_si128(source + 1);
        const __m128i p0 = _mm_unpacklo_epi8(q0, zero), p1 = _mm_unpackhi_epi8(q0, zero);
        const __m128i p2 = _mm_unpacklo_epi8(q1, zero), p3 = _mm_unpackhi_epi8(q1, zero);
        const __m128i t0 = _mm_unpacklo_epi16(p0, p1), t1 = _mm_unpackhi_epi16(p0, p1);
        const __m128i t2 = _mm_unpacklo_epi16(p2, p3), t3 = _mm_unpackhi_epi16(p2, p3);
        const __m128i u0 = _mm_unpacklo_epi16(t0, t1), u1 = _mm_unpackhi_epi16(t0, t1);
        const __m128i u2 = _mm_unpacklo_epi16(t2, t3), u3 = _mm_unpackhi_epi16(t2, t3);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(lanes.channel[0] + i), _mm_unpacklo_epi64(u0, u2));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(lanes.channel[1] + i), _mm_unpackhi_epi64(u0, u2));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(lanes.channel[2] + i), _mm_unpacklo_epi64(u1, u3));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(lanes.channel[3] + i), _mm_unpackhi_epi64(u1, u3));
    }
#endif
    for (; i < count; ++i)
        for (int channel = 0; channel < 4; ++channel) lanes.channel[channel][i] = texels[i][std::size_t(channel)];
}

} // namespace passplan::runtime
