#include "runtime/fragment_ops.hpp"

#include "runtime/lane_io.hpp"
#include "runtime/pixel_convert.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace passplan::runtime {

std::uint32_t stencil_op_result(StencilOp op, std::uint32_t old_value, std::uint32_t reference, int bits) {
    const std::uint32_t max = code_max(bits);
    switch (op) {
    case StencilOp::Keep: return old_value;
    case StencilOp::Zero: return 0;
    case StencilOp::Replace: return std::min(reference, max);
    case StencilOp::Incr: return old_value < max ? old_value + 1 : max;
    case StencilOp::Decr: return old_value > 0 ? old_value - 1 : 0;
    case StencilOp::Invert: return ~old_value & max;
    case StencilOp::IncrWrap: return (old_value + 1) & max;
    case StencilOp::DecrWrap: return (old_value - 1) & max;
    }
    return old_value;
}

std::uint32_t depth_code(double z, int bits) {
    const double max = double(code_max(bits));
    const double clamped = std::clamp(z, 0.0, 1.0);
    return std::uint32_t(std::floor(clamped * max + 0.5));
}

std::uint32_t pass_depth_code(const plan::DepthState& depth, int bits) {
    const double slope = 0.0; // a full-screen pass is parallel to the screen
    const double r = 1.0 / double(code_max(bits));
    return depth_code(depth.quad_depth + slope * depth.offset_factor + r * depth.offset_units, bits);
}

void scissor_test(SpanState& span, const void* context) {
    const auto& scissor = *static_cast<const ScissorContext*>(context);
    if (span.window_y < scissor.bottom || span.window_y >= scissor.top) {
        std::memset(span.alive, 0, std::size_t(span.count));
        return;
    }
    for (int i = 0; i < span.count; ++i) {
        const int x = span.x + i;
        if (x < scissor.left || x >= scissor.right) span.alive[i] = 0;
    }
}

void alpha_test(SpanState& span, const void* context) {
    const auto& test = *static_cast<const AlphaTestContext*>(context);
    for (int i = 0; i < span.count; ++i)
        if (!compare(test.function, span.previous.channel[3][i], test.reference)) span.alive[i] = 0;
}

void stencil_depth_test(SpanState& span, const void* context) {
    const auto& test = *static_cast<const StencilDepthContext*>(context);
    Framebuffer& framebuffer = *test.framebuffer;
    for (int i = 0; i < span.count; ++i) {
        if (!span.alive[i]) continue;
        const std::size_t pixel = span.first_pixel + std::size_t(i);
        std::uint32_t stencil = test.stencil_test ? framebuffer.stencil[pixel] : 0;
        StencilOp op = test.depth_pass;
        bool passes = true;
        if (test.stencil_test &&
            !compare(test.stencil_function, test.stencil_reference & test.stencil_value_mask,
                     stencil & test.stencil_value_mask)) {
            op = test.stencil_fail;
            passes = false;
        } else if (test.depth_test) {
            const std::uint32_t depth = test.per_fragment_depth ? span.fragment_depth[i] : test.fragment_depth;
            if (!compare(test.depth_function, depth, framebuffer.depth[pixel])) {
                op = test.depth_fail;
                passes = false;
            } else if (test.depth_write) {
                framebuffer.depth[pixel] = depth;
            }
        }
        if (test.stencil_test) {
            const int bits = framebuffer.stencil_bits;
            const std::uint32_t updated = stencil_op_result(op, stencil, test.stencil_reference, bits);
            framebuffer.stencil[pixel] =
                std::uint8_t(masked_stencil_write(stencil, updated, test.stencil_write_mask, bits));
        }
        if (!passes) span.alive[i] = 0;
    }
}

void load_dither_thresholds(SpanState& span, const void*) {
    const std::uint8_t* row = bayer4x4[span.window_y & 3];
    for (int i = 0; i < span.count; ++i) span.dither_threshold[i] = row[(span.x + i) & 3];
}

void load_destination_codes(SpanState& span, const void* context) {
    const auto& framebuffer = *static_cast<const Framebuffer*>(context);
    if (framebuffer.color.wide())
        deinterleave_rgba16(framebuffer.color.words() + span.first_pixel * 4, span.destination, span.count);
    else
        lanes::widen_rgba8(framebuffer.color.bytes() + span.first_pixel * 4, &span.destination.channel[0][0], span.count);
}

void load_destination_8(SpanState& span, const void* context) {
    const auto& framebuffer = *static_cast<const Framebuffer*>(context);
    load_destination_codes(span, context);
    const auto& bits = info(framebuffer.format).bits;
    for (int channel = 0; channel < 4; ++channel) {
        if (bits[std::size_t(channel)] != 0) continue;
        std::fill_n(span.destination.channel[channel], span.count, std::uint16_t(channel == 3 ? 255 : 0));
    }
}

void load_destination_float(SpanState& span, const void* context) {
    const auto& framebuffer = *static_cast<const Framebuffer*>(context);
    const float* values = &framebuffer.color_float[span.first_pixel * 4];
    for (int i = 0; i < span.count; ++i)
        for (int channel = 0; channel < 4; ++channel)
            span.destination_float[channel][i] = values[std::size_t(i) * 4 + std::size_t(channel)];
}

void apply_logic_op(SpanState& span, const void* context) {
    const auto& logic = *static_cast<const LogicOpContext*>(context);
    for (int channel = 0; channel < 4; ++channel) {
        const int bits = logic.bits[std::size_t(channel)];
        if (logic.widened && bits > 0 && bits < 8) {
            for (int i = 0; i < span.count; ++i) {
                const std::uint32_t destination = read_to_8(logic.model, span.destination.channel[channel][i], bits);
                const std::uint32_t value = logic_op_result(logic.op, span.previous.channel[channel][i], destination, 255);
                span.output.channel[channel][i] = std::uint16_t(store_from_8(logic.model, value, bits, false, 0));
            }
            continue;
        }
        const std::uint32_t max = logic.max_codes[std::size_t(channel)];
        for (int i = 0; i < span.count; ++i)
            span.output.channel[channel][i] = std::uint16_t(
                logic_op_result(logic.op, span.output.channel[channel][i], span.destination.channel[channel][i], max));
    }
}

void store_codes(SpanState& span, const void* context) {
    const auto& store = *static_cast<const StoreContext*>(context);
    ColorCodes& codes = store.framebuffer->color;
    const std::size_t first = span.first_pixel * 4;
    const Lanes& output = store.from_fragment ? span.previous : span.output;
    const bool every_lane = !store.may_discard || std::memchr(span.alive, 0, std::size_t(span.count)) == nullptr;
    // Luminance keeps L in r, g and b alike.
    const std::uint16_t* const sources[4] = {output.channel[0], output.channel[store.luminance ? 0 : 1],
                                             output.channel[store.luminance ? 0 : 2], output.channel[3]};
    unsigned channels = 0;
    for (int channel = 0; channel < 4; ++channel)
        if (store.write[std::size_t(store.luminance && channel < 3 ? 0 : channel)]) channels |= 1u << channel;
    if (store.luminance) channels &= 7u;
    if (channels == 0) return;
    const std::uint8_t* alive = every_lane ? nullptr : span.alive;
    if (!codes.wide()) {
        if (channels == 15 && every_lane) narrow_rgba8(output, codes.bytes() + first, span.count);
        else lanes::store_rgba8_masked(sources, codes.bytes() + first, span.count, channels, alive);
        return;
    }
    if (channels == 15 && every_lane) interleave_rgba16(output, codes.words() + first, span.count);
    else lanes::store_rgba16_masked(sources, codes.words() + first, span.count, channels, alive);
}

void store_float(SpanState& span, const void* context) {
    const auto& store = *static_cast<const StoreContext*>(context);
    float* values = &store.framebuffer->color_float[span.first_pixel * 4];
    for (int i = 0; i < span.count; ++i) {
        if (!span.alive[i]) continue;
        for (int channel = 0; channel < 4; ++channel)
            if (store.write[std::size_t(channel)])
                values[std::size_t(i) * 4 + std::size_t(channel)] = span.output_float[channel][i];
    }
}

} // namespace passplan::runtime
