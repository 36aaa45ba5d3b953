#pragma once
// RGB and alpha are compiled apart: a texture unit has separate RGB and alpha combiners, a
// pass may write either with the colour mask, and blending may treat them apart. A channel
// group names which channels of an IR node a piece of the plan computes.

#include "compiler/ir.hpp"

#include <cstdint>
#include <optional>

namespace passplan::compiler {

enum class ChannelGroup : std::uint8_t { Rgb, Alpha };

inline const char* name_of(ChannelGroup group) { return group == ChannelGroup::Rgb ? "rgb" : "alpha"; }

// The channels of a group: r, g, b or a alone.
inline int first_channel(ChannelGroup group) { return group == ChannelGroup::Rgb ? 0 : 3; }
inline int channel_count(ChannelGroup group) { return group == ChannelGroup::Rgb ? 3 : 1; }

// The value a constant takes in every channel of the group, if they agree.
inline std::optional<double> uniform_value(const ir::Vec4& value, ChannelGroup group) {
    int first = first_channel(group);
    for (int c = first; c < first + channel_count(group); ++c)
        if (value[std::size_t(c)] != value[std::size_t(first)]) return std::nullopt;
    return value[std::size_t(first)];
}

// Whether node `id` is a constant equal to `wanted` in every channel of the group.
inline bool is_constant(const ir::Graph& graph, ir::NodeId id, ChannelGroup group, double wanted) {
    const ir::Node& node = graph[id];
    if (node.op != ir::Op::Constant) return false;
    auto value = uniform_value(node.value, group);
    return value && *value == wanted;
}

} // namespace passplan::compiler
