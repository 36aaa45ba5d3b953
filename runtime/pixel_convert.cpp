#include "runtime/pixel_convert.hpp"

namespace passplan::runtime {

std::uint32_t quantize_fraction(int128 numerator, int128 denominator, std::uint32_t max_code,
                                Quantization quantization, std::uint32_t threshold) {
    if (numerator <= 0) return 0;
    if (numerator >= denominator) return max_code;
    // numerator < denominator, so whole < max_code; the remainder tests compare values below
    // 32·denominator. With a denominator under 2^40 all of it fits 64 bits, and the 64-bit
    // division is several times faster than the 128-bit one (formats of at most 8 bits).
    auto finish = [&](auto whole, auto remainder, auto denominator_) {
        switch (quantization) {
        case Quantization::Floor: return std::uint32_t(whole);
        case Quantization::Dither:
            return std::uint32_t(whole) + (32 * remainder > decltype(remainder)(2 * threshold + 1) * denominator_ ? 1u : 0u);
        case Quantization::Nearest: break;
        }
        return std::uint32_t(whole) + (2 * remainder >= denominator_ ? 1u : 0u);
    };
    if (denominator < (int128(1) << 40)) {
        const auto narrow_denominator = std::int64_t(denominator);
        const std::int64_t scaled = std::int64_t(numerator) * std::int64_t(max_code); // < 2^40 · 2^16
        const std::int64_t whole = scaled / narrow_denominator;
        return finish(whole, scaled - whole * narrow_denominator, narrow_denominator);
    }
    const int128 scaled = numerator * max_code;
    const int128 whole = scaled / denominator;
    return finish(whole, scaled - whole * denominator, denominator);
}

std::uint32_t clear_from_8(RoundingModel model, std::uint32_t value, int bits, bool dither, std::uint32_t threshold) {
    if (model == RoundingModel::Llvmpipe || model == RoundingModel::Softpipe)
        return bits == 8 ? value : narrow_from_8(value, bits);
    return store_from_8(model, value, bits, dither, threshold);
}

std::uint32_t copy_read_to_8(RoundingModel model, std::uint32_t code, int bits) {
    return read_to_8(model == RoundingModel::Llvmpipe ? RoundingModel::Exact : model, code, bits);
}

std::uint32_t read_to_8(RoundingModel model, std::uint32_t code, int bits) {
    if (model == RoundingModel::Llvmpipe && bits < 8) return widen_to_8_replicated(code, bits);
    return model == RoundingModel::Truncate ? widen_to_8_floor(code, bits) : widen_to_8(code, bits);
}

} // namespace passplan::runtime
