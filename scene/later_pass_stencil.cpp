#include "scene/later_pass_stencil.hpp"

#include "runtime/fragment_ops.hpp"

#include <algorithm>
#include <array>

namespace passplan::scene {

namespace {

// What one pixel can hold after some of the object's first-pass fragments: its stencil value,
// whether a fragment passed there, and whether one failed the stencil test.
struct PixelState {
    std::uint32_t value = 0;
    bool drawn = false;
    bool stencil_failed = false;
};

bool test_passes(const plan::StencilState& state, std::uint32_t value, std::uint32_t max) {
    const std::uint32_t mask = state.value_mask & max;
    return runtime::compare(state.function, std::min(state.reference, max) & mask, value & mask);
}

// Every state a pixel reaches from a value of `before` through the object's fragments.
std::vector<PixelState> reachable_states(const plan::StencilState& first, int bits, const StencilValues& before,
                                         bool one_fragment_per_pixel) {
    const std::uint32_t max = runtime::code_max(bits);
    const std::uint32_t reference = std::min(first.reference, max);
    auto after = [&](StencilOp op, std::uint32_t value) {
        return runtime::masked_stencil_write(value, runtime::stencil_op_result(op, value, reference, bits),
                                             first.write_mask, bits);
    };
    auto index = [](const PixelState& state) {
        return (std::size_t(state.value) * 2 + std::size_t(state.drawn)) * 2 + std::size_t(state.stencil_failed);
    };
    std::vector<bool> seen(std::size_t(max + 1) * 4, false);
    std::vector<PixelState> states;
    std::vector<std::pair<PixelState, int>> pending; // with the fragments that reached it
    auto visit = [&](const PixelState& state, int fragments) {
        if (seen[index(state)]) return;
        seen[index(state)] = true;
        states.push_back(state);
        pending.emplace_back(state, fragments);
    };
    // Before any fragment a state asks nothing of the later test.
    for (std::uint32_t value = 0; value <= max; ++value)
        if (before[value]) visit({value, false, false}, 0);
    while (!pending.empty()) {
        const auto [state, fragments] = pending.back();
        pending.pop_back();
        if (one_fragment_per_pixel && fragments == 1) continue;
        if (test_passes(first, state.value, max)) {
            visit({after(first.depth_pass, state.value), true, state.stencil_failed}, fragments + 1);
            visit({after(first.depth_fail, state.value), state.drawn, state.stencil_failed}, fragments + 1);
        } else {
            visit({after(first.fail, state.value), state.drawn, true}, fragments + 1);
        }
    }
    return states;
}

bool meets_both_rules(const plan::StencilState& later, const std::vector<PixelState>& states, std::uint32_t max) {
    for (const PixelState& state : states) {
        const bool passes = test_passes(later, state.value, max);
        if (state.drawn && !passes) return false;
        if (!state.drawn && state.stencil_failed && passes) return false;
    }
    return true;
}

// A stencil test that writes nothing: ops KEEP.
constexpr plan::StencilState test_only(CompareFunction function, std::uint32_t reference, std::uint32_t value_mask) {
    return plan::StencilState{.enabled = true, .function = function, .reference = reference, .value_mask = value_mask};
}

} // namespace

StencilValues only_stencil_value(std::uint32_t value, int bits) {
    StencilValues values(std::size_t(runtime::code_max(bits)) + 1, false);
    values[value & runtime::code_max(bits)] = true;
    return values;
}

StencilValues stencil_values_after(const plan::StencilState& stencil, int bits, const StencilValues& before,
                                   bool one_fragment_per_pixel) {
    if (!stencil.enabled || bits <= 0) return before;
    StencilValues values = before; // pixels no fragment reaches
    for (const PixelState& state : reachable_states(stencil, bits, before, one_fragment_per_pixel))
        values[state.value] = true;
    return values;
}

LaterPassStencil later_pass_stencil(const plan::StencilState& first, int bits, const StencilValues& before,
                                    bool one_fragment_per_pixel) {
    LaterPassStencil result;
    if (!first.enabled || bits <= 0) {
        result.state = plan::StencilState{};
        return result;
    }
    const std::uint32_t max = runtime::code_max(bits);
    const std::vector<PixelState> states = reachable_states(first, bits, before, one_fragment_per_pixel);

    // The bits every value a passing fragment leaves has in common.
    std::uint32_t common_mask = max, common_value = 0;
    bool any_drawn = false;
    for (const PixelState& state : states) {
        if (!state.drawn) continue;
        if (!any_drawn) common_value = state.value;
        any_drawn = true;
        common_mask &= ~(state.value ^ common_value);
    }
    std::vector<plan::StencilState> candidates{test_only(first.function, first.reference, first.value_mask)};
    if (any_drawn) candidates.push_back(test_only(CompareFunction::Equal, common_value & common_mask, common_mask));
    for (const CompareFunction function :
         {CompareFunction::Never, CompareFunction::Less, CompareFunction::Equal, CompareFunction::Lequal,
          CompareFunction::Greater, CompareFunction::Notequal, CompareFunction::Gequal, CompareFunction::Always})
        for (const std::uint32_t mask : {max, first.value_mask & max})
            for (std::uint32_t reference = 0; reference <= max; ++reference)
                candidates.push_back(test_only(function, reference, mask));
    for (const plan::StencilState& candidate : candidates) {
        if (!meets_both_rules(candidate, states, max)) continue;
        result.state = candidate.function == CompareFunction::Always ? plan::StencilState{} : candidate;
        return result;
    }

    std::vector<std::array<bool, 2>> left(std::size_t(max) + 1, {false, false}); // drawn, refused
    for (const PixelState& state : states) {
        if (state.drawn) left[state.value][0] = true;
        else if (state.stencil_failed) left[state.value][1] = true;
    }
    for (std::uint32_t value = 0; value <= max && !result.witness; ++value)
        if (left[value][0] && left[value][1]) result.witness = value;
    return result;
}

} // namespace passplan::scene
