#pragma once
// Per-fragment operations other than blending, in pipeline order (ES 1.1 chapter 4):
// scissor, alpha test, stencil test, depth test (16/24 bits, polygon offset), dithering
// thresholds, logic op, and the masked store of colour codes. Blending is blend.hpp.
//
// Each operation is a scalar rule (tested exhaustively where the space is small) and a span
// stage built on it. A discarded fragment clears its lane in `alive`; the store writes only
// live lanes.

#include "compiler/gl_enums.hpp"
#include "compiler/plan.hpp"
#include "runtime/image.hpp"
#include "runtime/pixel_convert.hpp"
#include "runtime/span.hpp"

#include <array>
#include <cstdint>

namespace passplan::runtime {

// --- scalar rules -----------------------------------------------------------------------

// `incoming OP reference` (alpha and depth); stencil passes (ref & mask) OP (stored & mask).
// Codes, or floats for the alpha test of the float-chain models.
template <class Value> constexpr bool compare_values(CompareFunction function, Value incoming, Value reference) {
    switch (function) {
    case CompareFunction::Never: return false;
    case CompareFunction::Less: return incoming < reference;
    case CompareFunction::Equal: return incoming == reference;
    case CompareFunction::Lequal: return incoming <= reference;
    case CompareFunction::Greater: return incoming > reference;
    case CompareFunction::Notequal: return incoming != reference;
    case CompareFunction::Gequal: return incoming >= reference;
    case CompareFunction::Always: return true;
    }
    return true;
}
constexpr bool compare(CompareFunction function, std::uint32_t incoming, std::uint32_t reference) {
    return compare_values(function, incoming, reference);
}

// The new stencil value an op produces (before the write mask), for s bits.
std::uint32_t stencil_op_result(StencilOp op, std::uint32_t old_value, std::uint32_t reference, int bits);

// (old & ~write_mask) | (new & write_mask), within s bits.
constexpr std::uint32_t masked_stencil_write(std::uint32_t old_value, std::uint32_t new_value,
                                             std::uint32_t write_mask, int bits) {
    const std::uint32_t mask = write_mask & code_max(bits);
    return ((old_value & ~mask) | (new_value & mask)) & code_max(bits);
}

// A logic op on b-bit codes: bit i of (op & 0xF) is the result for (s,d) = (1,1), (1,0),
// (0,1), (0,0), i = 0..3, as GL encodes its LogicOp enums.
constexpr std::uint32_t logic_op_result(LogicOp op, std::uint32_t source, std::uint32_t destination,
                                        std::uint32_t max_code) {
    const std::uint32_t table = std::uint32_t(op) & 0xFu;
    std::uint32_t result = 0;
    if (table & 1u) result |= source & destination;
    if (table & 2u) result |= source & ~destination;
    if (table & 4u) result |= ~source & destination;
    if (table & 8u) result |= ~source & ~destination;
    return result & max_code;
}

// A window z in [0,1] (clamped) as a depth code of `bits` bits: round(z·(2^bits − 1)),
// half up.
std::uint32_t depth_code(double z, int bits);

// The depth code of a full-screen pass's fragments: polygon offset d' = d + m·factor +
// r·units with slope m = 0 and r = 1/(2^bits − 1) (one code), clamped to [0,1], then
// depth_code.
std::uint32_t pass_depth_code(const plan::DepthState& depth, int bits);

// --- stages -----------------------------------------------------------------------------

// Scissor in window coordinates: left ≤ x < right, bottom ≤ window_y < top.
struct ScissorContext {
    int left = 0, right = 0, bottom = 0, top = 0;
};
void scissor_test(SpanState& span, const void* context);

struct AlphaTestContext {
    CompareFunction function = CompareFunction::Always;
    std::uint32_t reference = 0; // 8-bit code
};
void alpha_test(SpanState& span, const void* context);

// Stencil then depth, with the stencil op each outcome selects and the depth write.
struct StencilDepthContext {
    Framebuffer* framebuffer = nullptr;
    bool stencil_test = false; // enabled and the buffer exists
    CompareFunction stencil_function = CompareFunction::Always;
    std::uint32_t stencil_reference = 0;  // clamped to s bits
    std::uint32_t stencil_value_mask = 0; // within s bits
    std::uint32_t stencil_write_mask = 0;
    StencilOp stencil_fail = StencilOp::Keep;
    StencilOp depth_fail = StencilOp::Keep;
    StencilOp depth_pass = StencilOp::Keep;
    bool depth_test = false; // enabled and the buffer exists
    CompareFunction depth_function = CompareFunction::Less;
    bool depth_write = false;
    std::uint32_t fragment_depth = 0; // code, for every lane of a full-screen pass
    bool per_fragment_depth = false;  // geometry: span.fragment_depth holds each lane's code
};
void stencil_depth_test(SpanState& span, const void* context);

// Per-lane Bayer thresholds at the lanes' window positions.
void load_dither_thresholds(SpanState& span, const void* context);

// Reads the framebuffer under the span into `destination`. For formats whose stored
// channels are all 8 bits the lanes hold 8-bit values with absent channels filled
// (alpha 255, colour 0 for a8); otherwise they hold the raw codes. Context: Framebuffer.
void load_destination_8(SpanState& span, const void* context);
void load_destination_codes(SpanState& span, const void* context);
void load_destination_float(SpanState& span, const void* context);

// `output` = op(output, destination) on the stored codes. Replaces blending. llvmpipe and
// softpipe apply the op in 8 bits instead (`widened`): the fragment's 8-bit value with the
// destination read as 8 bits, the result stored as any value is (the same as on the codes
// where a store drops bits; not where it rounds).
struct LogicOpContext {
    LogicOp op = LogicOp::Copy;
    std::array<std::uint32_t, 4> max_codes{};
    bool widened = false;
    RoundingModel model = RoundingModel::Exact;
    std::array<int, 4> bits{};
};
void apply_logic_op(SpanState& span, const void* context);

// Writes `output` (or `output_float`) of live lanes into the channels the format stores and
// the colour mask allows; luminance stores red in r, g and b.
struct StoreContext {
    Framebuffer* framebuffer = nullptr;
    std::array<bool, 4> write{}; // per stored channel, after the colour mask
    bool luminance = false;
    bool may_discard = true; // false: every lane is alive, alive[] is not read
    bool from_fragment = false; // store `previous` (the fragment's codes) instead of `output`
};
void store_codes(SpanState& span, const void* context);
void store_float(SpanState& span, const void* context);

} // namespace passplan::runtime
