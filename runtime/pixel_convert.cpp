#include "runtime/pixel_convert.hpp"

namespace passplan::runtime {

std::uint32_t quantize_fraction(int128 numerator, int128 denominator, std::uint32_t max_code,
                                Quantization quantization, std::uint32_t threshold) {
    if (numerator <= 0) return 0;
    if (numerator >= denominator) return max_code;
    const int128 scaled = numerator * max_code;
    const int128 whole = scaled / denominator;
    const int128 remainder = scaled - whole * denominator;
    switch (quantization) {
    case Quantization::Floor: return std::uint32_t(whole);
    case Quantization::Dither:
        return std::uint32_t(whole) + (32 * remainder > int128(2 * threshold + 1) * denominator ? 1u : 0u);
    case Quantization::Nearest: break;
    }
    return std::uint32_t(whole) + (2 * remainder >= denominator ? 1u : 0u);
}

std::uint32_t store_from_8(RoundingModel model, std::uint32_t value, int bits, bool dither,
                           std::uint32_t threshold) {
    if (bits == 8) return value;
    // llvmpipe converts to 4 bits as to 8, by rounding; to 5 and 6 bits it drops bits.
    if (model == RoundingModel::Llvmpipe && bits == 4) return narrow_from_8(value, bits);
    const bool drops_bits = model == RoundingModel::Llvmpipe || (model == RoundingModel::Swrast && !dither);
    if (drops_bits) return narrow_from_8_shift(value, bits);
    return quantize_fraction(value, 255, code_max(bits), quantization_of(model, dither), threshold);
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
