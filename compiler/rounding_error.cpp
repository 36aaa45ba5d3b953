#include "compiler/rounding_error.hpp"

#include "compiler/pixel_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace passplan::compiler {

namespace {

// Largest error of rounding a multiple of 1/denominator to an integer: to nearest (the
// denominators here are odd, so no ties), by floor, or by the 4×4 Bayer dither, which goes
// up when the fraction r/denominator exceeds (2t + 1)/32 for some threshold t in 0..15.
double nearest_error(std::int64_t denominator) { return double(denominator / 2) / double(denominator); }
double floor_error(std::int64_t denominator) { return double(denominator - 1) / double(denominator); }
double dither_error(std::int64_t denominator) {
    const std::int64_t highest_kept_down = 31 * denominator / 32;       // 32r ≤ 31·D
    const std::int64_t lowest_sent_up = denominator / 32 + 1;           // 32r > D
    return std::max(double(highest_kept_down) / double(denominator),
                    1.0 - double(lowest_sent_up) / double(denominator));
}

std::int64_t code_max(int bits) { return (std::int64_t(1) << bits) - 1; }

// softpipe blends in float32: how far its value may be from the real one, in [0, 1] units,
// before it is packed (a chain of up to 8 units and a blend, a few float operations each, of
// 2^−24 relative error apiece, well inside 2^−18).
constexpr double softpipe_float_error = 0x1p-18;

} // namespace

double combine_error_lsb(RoundingModel model, CombineFunction function, int scale) {
    using enum CombineFunction;
    const double nearest = 127.0 / 255.0;
    const double floored = 254.0 / 255.0;
    switch (function) {
    case Replace:
    case Add:
    case Subtract: return 0.0; // integer arithmetic, then a clamp
    case AddSigned: return scale == 1 ? 0.5 : 0.0; // (a + b − 127.5)·scale: a half at scale 1 only
    case Modulate:
        if (model == RoundingModel::Swrast) return floored * scale; // (a·(b+1))>>8, then the shift
        return model == RoundingModel::Truncate ? floored : nearest;
    case Interpolate:
        // swrast: two products, each within 254/255, at most 496/255 together.
        if (model == RoundingModel::Swrast) return 496.0 / 255.0 * scale;
        return model == RoundingModel::Truncate ? floored : nearest;
    case Dot3Rgb:
    case Dot3Rgba:
        // swrast: each of the three signed products (2a−255)(2b−255)>>8 is within 479/255 of
        // its real value, and the scale applies after the sum.
        if (model == RoundingModel::Swrast) return 3.0 * 479.0 / 255.0 * scale;
        return model == RoundingModel::Truncate ? floored : nearest;
    }
    return floored * scale;
}

double blend_term_error_lsb(RoundingModel model) {
    switch (model) {
    case RoundingModel::Llvmpipe: return 128.0 / 255.0; // mul_norm: 24 pairs round the wrong way
    case RoundingModel::Swrast: return 254.0 / 255.0;
    case RoundingModel::Exact:
    case RoundingModel::Truncate:
    case RoundingModel::Softpipe: break; // float products
    }
    return 0.0;
}

double blend_finish_error_lsb(RoundingModel model, bool dither) {
    switch (model) {
    case RoundingModel::Llvmpipe:
    case RoundingModel::Swrast: return 0.0;
    case RoundingModel::Truncate: return dither ? dither_error(255) : floor_error(255);
    case RoundingModel::Softpipe: return 0.5 + softpipe_float_error * 255; // rounded once, never dithered
    case RoundingModel::Exact: break;
    }
    return dither ? dither_error(255) : nearest_error(255);
}

double fog_error_lsb(RoundingModel model) {
    constexpr double double_slack = 1e-9;
    switch (model) {
    case RoundingModel::Truncate:
    case RoundingModel::Swrast: return 1.0 + double_slack;
    case RoundingModel::Llvmpipe:
    case RoundingModel::Softpipe: return 0.5 + softpipe_float_error * 255;
    case RoundingModel::Exact: break;
    }
    return 0.5 + double_slack;
}

double rational_store_error_lsb(RoundingModel model, bool dither) {
    if (model == RoundingModel::Softpipe) return 0.5 + softpipe_float_error * 65535; // up to 16 bits
    if (dither) return 31.0 / 32.0;
    return model == RoundingModel::Truncate ? 1.0 : 0.5;
}

double store_error_lsb(RoundingModel model, int bits, bool dither) {
    if (bits == 8 || bits <= 0) return 0.0;
    const std::int64_t max_code = code_max(bits);
    // llvmpipe rounds to 4 bits and drops bits to the others (runtime/pixel_convert.cpp).
    const bool drops_bits =
        (model == RoundingModel::Llvmpipe && bits != 4) || (model == RoundingModel::Swrast && !dither);
    if (bits > 8) return 0.0; // 16 bits: k·257, exact whatever the model
    if (drops_bits) {
        double worst = 0.0;
        for (std::int64_t k = 0; k < 256; ++k)
            worst = std::max(worst, std::fabs(double(k >> (8 - bits)) - double(k * max_code) / 255.0));
        return worst;
    }
    // k·(2^b − 1)/255 is a multiple of 1/D, D = 255/gcd.
    const std::int64_t denominator = 255 / std::gcd(max_code, std::int64_t(255));
    if (denominator == 1) return 0.0;
    if (dither && model != RoundingModel::Llvmpipe && model != RoundingModel::Softpipe)
        return dither_error(denominator); // llvmpipe and softpipe do not dither
    return model == RoundingModel::Truncate ? floor_error(denominator) : nearest_error(denominator);
}

double read_error_lsb(RoundingModel model, int bits) {
    if (bits == 8 || bits <= 0) return 0.0;
    if (bits >= 32) return model == RoundingModel::Truncate ? 1.0 : 0.5; // float32: any real in [0,1]
    // k·255/(2^b − 1) is a multiple of 1/D, D = (2^b − 1)/gcd.
    const std::int64_t max_code = code_max(bits);
    if (model == RoundingModel::Llvmpipe && bits < 8) { // bit replication
        double worst = 0.0;
        for (std::int64_t k = 0; k <= max_code; ++k)
            worst = std::max(worst, std::fabs(double(widen_to_8_replicated(std::uint32_t(k), bits)) -
                                              double(k * 255) / double(max_code)));
        return worst;
    }
    const std::int64_t denominator = max_code / std::gcd(max_code, std::int64_t(255));
    if (denominator == 1) return 0.0;
    return model == RoundingModel::Truncate ? floor_error(denominator) : nearest_error(denominator);
}

} // namespace passplan::compiler
