#include "compiler/select.hpp"

#include <algorithm>
#include <cmath>

namespace passplan::compiler {

using ir::NodeId;
using ir::Op;

const StageInput* Stage::previous() const {
    for (int i = 0; i < input_count; ++i)
        if (inputs[std::size_t(i)].kind == StageInput::Kind::Previous) return &inputs[std::size_t(i)];
    return nullptr;
}

unsigned classic_mode_bit(TexEnvMode mode) {
    switch (mode) {
    case TexEnvMode::Replace: return 1u;
    case TexEnvMode::Modulate: return 2u;
    case TexEnvMode::Decal: return 4u;
    case TexEnvMode::Blend: return 8u;
    case TexEnvMode::Add: return 16u;
    case TexEnvMode::Combine: return 32u;
    }
    return 0;
}

std::vector<NodeId> Chain::textures() const {
    std::vector<NodeId> result;
    for (const Stage& stage : stages)
        for (int i = 0; i < stage.input_count; ++i) {
            const StageInput& input = stage.inputs[std::size_t(i)];
            if (input.kind == StageInput::Kind::Texture &&
                std::find(result.begin(), result.end(), input.node) == result.end())
                result.push_back(input.node);
        }
    return result;
}

Selector::Selector(ir::Graph& graph, const Target& target, RangeFacts facts)
    : graph_(graph), target_(target), zero_(graph.constant(0.0)), facts_(std::move(facts)) {}

bool Selector::is_leaf(NodeId node) const {
    Op op = graph_[node].op;
    return op == Op::Texture || op == Op::Constant || op == Op::PrimaryColor;
}

static bool in_unit_interval(const ir::Vec4& value) {
    return std::all_of(value.begin(), value.end(), [](double v) { return v >= 0.0 && v <= 1.0; });
}

std::optional<StageInput> Selector::operand_of(NodeId id, ChannelGroup group) const {
    bool complement = false;
    bool alpha = group == ChannelGroup::Alpha;
    bool alpha_broadcast = false;
    NodeId node = id;
    auto strip_complement = [&] {
        const ir::Node& n = graph_[node];
        if (!complement && n.op == Op::Subtract && is_constant(graph_, n.operands[0], group, 1.0)) {
            complement = true;
            node = n.operands[1];
        }
    };
    strip_complement();
    const ir::Node& swizzled = graph_[node];
    if (swizzled.op == Op::Swizzle) {
        const auto& p = swizzled.pattern;
        if (group == ChannelGroup::Rgb && p[0] == 3 && p[1] == 3 && p[2] == 3) {
            alpha_broadcast = true;
            node = swizzled.operands[0];
        } else if (group == ChannelGroup::Rgb && p[0] == 0 && p[1] == 1 && p[2] == 2) {
            node = swizzled.operands[0];
        } else if (group == ChannelGroup::Alpha && p[3] == 3) {
            node = swizzled.operands[0];
        }
        strip_complement();
    }

    StageInput input;
    input.node = node;
    const ir::Node& leaf = graph_[node];
    switch (leaf.op) {
    case Op::Texture: input.kind = StageInput::Kind::Texture; break;
    case Op::PrimaryColor: input.kind = StageInput::Kind::PrimaryColor; break;
    case Op::Constant:
        // TEXTURE_ENV_COLOR is clamped to [0,1] when it is set: other constants are scales.
        if (!in_unit_interval(leaf.value)) return std::nullopt;
        input.kind = StageInput::Kind::Constant;
        break;
    default:
        // The previous unit's alpha is the other combiner's work: an RGB chain cannot read it.
        if (alpha_broadcast) return std::nullopt;
        input.kind = StageInput::Kind::Previous;
        break;
    }
    if (alpha || alpha_broadcast)
        input.operand = complement ? CombineOperand::OneMinusSrcAlpha : CombineOperand::SrcAlpha;
    else
        input.operand = complement ? CombineOperand::OneMinusSrcColor : CombineOperand::SrcColor;
    bool operand_ok = group == ChannelGroup::Rgb ? target_.has_rgb_operand(input.operand)
                                                 : target_.has_alpha_operand(input.operand);
    if (!operand_ok) return std::nullopt;
    return input;
}

// A stage's inputs must be available on one unit: one texture of its own (without the
// crossbar), one constant colour, one previous value; and the sources must exist.
bool Selector::stage_fits(const Stage& stage) const {
    std::optional<NodeId> texture, constant, previous;
    for (int i = 0; i < stage.input_count; ++i) {
        const StageInput& input = stage.inputs[std::size_t(i)];
        auto claim = [&](std::optional<NodeId>& slot) {
            if (slot && *slot != input.node) return false;
            slot = input.node;
            return true;
        };
        switch (input.kind) {
        case StageInput::Kind::Texture:
            if (!target_.has_crossbar() && !claim(texture)) return false;
            break;
        case StageInput::Kind::Constant:
            if (input.via_primary) break;
            if (stage.classic) {
                if (!claim(constant)) return false;
                break;
            }
            if (!target_.has_source(CombineSource::Constant) || !target_.combiner.constant_color_per_unit ||
                !claim(constant))
                return false;
            break;
        case StageInput::Kind::PrimaryColor:
            if (!stage.classic && !target_.has_source(CombineSource::PrimaryColor)) return false;
            break;
        case StageInput::Kind::Previous:
            if (!claim(previous)) return false;
            if (!stage.classic && !target_.has_source(CombineSource::Previous)) return false;
            break;
        }
    }
    if (stage.classic) return target_.has_texenv_mode(*stage.classic);
    if (stage.scale != 1 && !target_.has_scale(stage.scale)) return false;
    return stage.combiner == ChannelGroup::Rgb ? target_.has_rgb_function(stage.function)
                                               : target_.has_alpha_function(stage.function);
}

void Selector::add_combine_tiles(NodeId id, ChannelGroup group, int scale, std::vector<Stage>& out) {
    // `scale` may be raised for one tile below (scale hoisting); emit reads it when called.
    const ir::Node& node = graph_[id];
    auto emit = [&](CombineFunction function, std::initializer_list<std::optional<StageInput>> inputs) {
        Stage stage;
        stage.combiner = group;
        stage.function = function;
        stage.scale = scale;
        stage.value = id;
        for (const auto& input : inputs) {
            if (!input) return;
            stage.inputs[std::size_t(stage.input_count++)] = *input;
        }
        // A texture or constant may also arrive as PREVIOUS, read by a unit below: that is
        // how a chain reads more textures than one unit has.
        std::vector<int> movable;
        for (int i = 0; i < stage.input_count; ++i) {
            auto kind = stage.inputs[std::size_t(i)].kind;
            if (kind == StageInput::Kind::Texture || kind == StageInput::Kind::Constant) movable.push_back(i);
        }
        for (unsigned mask = 0; mask < (1u << movable.size()); ++mask) {
            Stage variant = stage;
            for (std::size_t k = 0; k < movable.size(); ++k)
                if (mask >> k & 1u) variant.inputs[std::size_t(movable[k])].kind = StageInput::Kind::Previous;
            if (stage_fits(variant)) out.push_back(variant);
        }
    };
    auto operand = [&](NodeId n) { return operand_of(n, group); };
    const NodeId a = node.operands[0], b = node.operands[1], c = node.operands[2];

    // REPLACE: the value itself is an operand (a leaf, 1 − x, x.aaa). REPLACE of the plain
    // previous value is the identity, worth a stage only to apply a scale.
    if (auto input = operand(id)) {
        bool identity = input->kind == StageInput::Kind::Previous &&
                        (input->operand == CombineOperand::SrcColor || input->operand == CombineOperand::SrcAlpha);
        if (!identity || scale > 1) emit(CombineFunction::Replace, {input});
    }
    switch (node.op) {
    case Op::Multiply:
        emit(CombineFunction::Modulate, {operand(a), operand(b)});
        // (k·x)·y = k·(x·y): the scale moves to the product, where it saturates no earlier
        // than the exact value does.
        for (auto [scaled, other] : {std::pair{a, b}, std::pair{b, a}}) {
            const ir::Node& inner = graph_[scaled];
            if (inner.op != Op::Multiply) continue;
            for (auto [k, x] : {std::pair{inner.operands[0], inner.operands[1]}, std::pair{inner.operands[1], inner.operands[0]}}) {
                if (graph_[k].op != Op::Constant) continue;
                auto factor = uniform_value(graph_[k].value, group);
                if (!factor || (*factor != 2.0 && *factor != 4.0) || scale * int(*factor) > 4) continue;
                int saved = scale;
                scale *= int(*factor);
                emit(CombineFunction::Modulate, {operand(x), operand(other)});
                scale = saved;
            }
        }
        // (p·q)·y = p·(q·y): a product of several factors may be taken in any order, so
        // that the factors no unit needs to sample (the colour, constants) meet first.
        for (auto [product, other] : {std::pair{a, b}, std::pair{b, a}}) {
            const ir::Node inner = graph_[product];
            if (inner.op != Op::Multiply) continue;
            for (auto [p, q] : {std::pair{inner.operands[0], inner.operands[1]}, std::pair{inner.operands[1], inner.operands[0]}}) {
                if (!is_leaf(p)) continue;
                const NodeId rest = graph_.binary(Op::Multiply, q, other);
                emit(CombineFunction::Modulate, {operand(p), operand(rest)});
            }
        }
        break;
    case Op::Add:
        emit(CombineFunction::Add, {operand(a), operand(b)});
        // x + (y − ½) and (x − ½) + y are ADD_SIGNED(x, y).
        for (auto [half, other] : {std::pair{a, b}, std::pair{b, a}}) {
            const ir::Node& h = graph_[half];
            if (h.op == Op::Subtract && is_constant(graph_, h.operands[1], group, 0.5))
                emit(CombineFunction::AddSigned, {operand(h.operands[0]), operand(other)});
        }
        break;
    case Op::Subtract: {
        emit(CombineFunction::Subtract, {operand(a), operand(b)});
        const ir::Node& left = graph_[a];
        if (is_constant(graph_, b, group, 0.5) && left.op == Op::Add)
            emit(CombineFunction::AddSigned, {operand(left.operands[0]), operand(left.operands[1])});
        // x − ½ = ADD_SIGNED(x, 0): exact, where a constant ½ would round to 128/255.
        if (is_constant(graph_, b, group, 0.5)) emit(CombineFunction::AddSigned, {operand(a), operand(zero_)});
        // 1 − x·y = INTERPOLATE(1 − x, 1, y) = (1 − x)·y + 1·(1 − y).
        const ir::Node& right = graph_[b];
        if (is_constant(graph_, a, group, 1.0) && right.op == Op::Multiply) {
            StageInput one;
            one.kind = StageInput::Kind::Constant;
            one.node = a;
            one.operand = group == ChannelGroup::Rgb ? CombineOperand::SrcColor : CombineOperand::SrcAlpha;
            for (auto [x, y] : {std::pair{right.operands[0], right.operands[1]},
                                std::pair{right.operands[1], right.operands[0]}}) {
                auto complement = operand(x);
                if (!complement) continue;
                if (complement->operand == CombineOperand::SrcColor) complement->operand = CombineOperand::OneMinusSrcColor;
                else if (complement->operand == CombineOperand::SrcAlpha) complement->operand = CombineOperand::OneMinusSrcAlpha;
                else continue;
                emit(CombineFunction::Interpolate, {complement, one, operand(y)});
            }
        }
        break;
    }
    // lerp(a, b, t) = b·t + a·(1 − t) = INTERPOLATE(b, a, t).
    case Op::Lerp: emit(CombineFunction::Interpolate, {operand(b), operand(a), operand(c)}); break;
    case Op::Dot3:
        if (group == ChannelGroup::Rgb) {
            emit(CombineFunction::Dot3Rgb, {operand(a), operand(b)});
            emit(CombineFunction::Dot3Rgba, {operand(a), operand(b)});
        }
        break;
    default: break;
    }
}

void Selector::add_classic_tiles(NodeId id, ChannelGroup group, std::vector<Stage>& out) {
    const ir::Node& node = graph_[id];
    auto texture_input = [&](NodeId n, CombineOperand operand) -> std::optional<StageInput> {
        if (graph_[n].op != Op::Texture) return std::nullopt;
        StageInput input;
        input.kind = StageInput::Kind::Texture;
        input.node = n;
        input.operand = operand;
        return input;
    };
    // The fragment colour entering the unit: the previous unit's output, or on unit 0 the
    // primary colour, which a pass may set to a constant with glColor.
    auto fragment_input = [&](NodeId n) -> std::optional<StageInput> {
        StageInput input;
        input.node = n;
        input.operand = group == ChannelGroup::Rgb ? CombineOperand::SrcColor : CombineOperand::SrcAlpha;
        const ir::Node& leaf = graph_[n];
        if (leaf.op == Op::PrimaryColor) input.kind = StageInput::Kind::PrimaryColor;
        else if (leaf.op == Op::Constant) {
            if (!in_unit_interval(leaf.value)) return std::nullopt;
            input.kind = StageInput::Kind::Constant;
            input.via_primary = true;
        } else input.kind = StageInput::Kind::Previous; // a texture too: a unit below replaces it
        return input;
    };
    auto emit = [&](TexEnvMode mode, unsigned alpha_modes, std::initializer_list<std::optional<StageInput>> inputs) {
        Stage stage;
        stage.combiner = group;
        stage.classic = mode;
        stage.classic_alpha_modes = alpha_modes;
        stage.value = id;
        for (const auto& input : inputs) {
            if (!input) return;
            stage.inputs[std::size_t(stage.input_count++)] = *input;
        }
        if (stage_fits(stage)) out.push_back(stage);
    };
    const CombineOperand color = group == ChannelGroup::Rgb ? CombineOperand::SrcColor : CombineOperand::SrcAlpha;
    const unsigned product_alpha = classic_mode_bit(TexEnvMode::Modulate) | classic_mode_bit(TexEnvMode::Blend) |
                                   classic_mode_bit(TexEnvMode::Add);
    if (node.op == Op::Texture) emit(TexEnvMode::Replace, classic_mode_bit(TexEnvMode::Replace), {texture_input(id, color)});
    if (node.op == Op::Multiply) {
        for (auto [t, p] : {std::pair{node.operands[0], node.operands[1]}, std::pair{node.operands[1], node.operands[0]}})
            emit(TexEnvMode::Modulate, product_alpha, {fragment_input(p), texture_input(t, color)});
    }
    if (group == ChannelGroup::Rgb && node.op == Op::Add) {
        for (auto [t, p] : {std::pair{node.operands[0], node.operands[1]}, std::pair{node.operands[1], node.operands[0]}})
            emit(TexEnvMode::Add, product_alpha, {fragment_input(p), texture_input(t, color)});
    }
    if (group == ChannelGroup::Rgb && node.op == Op::Lerp) {
        // DECAL: lerp(Cp, Ct, At); BLEND: lerp(Cp, Cc, Ct).
        const ir::Node& t = graph_[node.operands[2]];
        if (t.op == Op::Swizzle && t.pattern[0] == 3 && t.pattern[1] == 3 && t.pattern[2] == 3 &&
            t.operands[0] == node.operands[1])
            emit(TexEnvMode::Decal, classic_mode_bit(TexEnvMode::Decal),
                 {fragment_input(node.operands[0]), texture_input(node.operands[1], color)});
        if (graph_[node.operands[1]].op == Op::Constant) {
            std::optional<StageInput> constant;
            if (in_unit_interval(graph_[node.operands[1]].value)) {
                constant = StageInput{StageInput::Kind::Constant, node.operands[1], color, false};
            }
            emit(TexEnvMode::Blend, product_alpha,
                 {fragment_input(node.operands[0]), texture_input(node.operands[2], color), constant});
        }
    }
}

std::vector<Stage> Selector::tiles(NodeId id, ChannelGroup group, int scale) {
    std::vector<Stage> out;
    const ir::Node& node = graph_[id];
    if (target_.has_combine()) {
        // k·x with k ∈ {2, 4}: the stage computing x, scaled.
        if (node.op == Op::Multiply) {
            for (auto [k, x] : {std::pair{node.operands[0], node.operands[1]}, std::pair{node.operands[1], node.operands[0]}}) {
                if (graph_[k].op != Op::Constant) continue;
                auto factor = uniform_value(graph_[k].value, group);
                if (!factor || (*factor != 2.0 && *factor != 4.0)) continue;
                int scaled = scale * int(*factor);
                if (scaled <= 4) {
                    for (Stage stage : tiles(x, group, scaled)) {
                        stage.value = id;
                        out.push_back(stage);
                    }
                }
            }
        }
        add_combine_tiles(id, group, scale, out);
    } else if (scale == 1) {
        add_classic_tiles(id, group, out);
    }
    return out;
}

// How far before the end of the chain its scales sit (a scale on the last stage costs 0).
static int early_scales(const Chain& chain) {
    int cost = 0;
    for (std::size_t i = 0; i < chain.stages.size(); ++i)
        if (chain.stages[i].scale > 1) cost += int(chain.stages.size() - 1 - i);
    return cost;
}

// Constants that 8 bits cannot hold exactly (0.5 becomes 128/255): each is an input error.
int Selector::inexact_constants(const Chain& chain) const {
    int count = 0;
    for (const Stage& stage : chain.stages)
        for (int i = 0; i < stage.input_count; ++i) {
            const StageInput& input = stage.inputs[std::size_t(i)];
            if (input.kind != StageInput::Kind::Constant) continue;
            for (double channel : graph_[input.node].value)
                if (std::abs(channel * 255.0 - std::round(channel * 255.0)) > 1e-9) ++count;
        }
    return count;
}

bool Selector::may_saturate_in(NodeId node, ChannelGroup group) {
    if (ranges_.size() < graph_.size()) extend_ranges(graph_, ranges_, facts_);
    ChannelMask mask{false, false, false, false};
    for (int c = first_channel(group); c < first_channel(group) + channel_count(group); ++c) mask[std::size_t(c)] = true;
    return may_saturate(ranges_[node], mask);
}

bool Selector::surely_saturates_in(NodeId node, ChannelGroup group) {
    if (ranges_.size() < graph_.size()) extend_ranges(graph_, ranges_, facts_);
    for (int c = first_channel(group); c < first_channel(group) + channel_count(group); ++c) {
        const Interval range = ranges_[node][std::size_t(c)];
        if ((range.lo >= 1.0 && range.hi > 1.0) || (range.hi <= 0.0 && range.lo < 0.0)) return true;
    }
    return false;
}

int Selector::saturating_intermediates(const Chain& chain) {
    int count = 0;
    for (std::size_t i = 0; i + 1 < chain.stages.size(); ++i)
        count += may_saturate_in(chain.stages[i].value, chain.group) ? 1 : 0;
    return count;
}

std::optional<Chain> Selector::search(NodeId id, ChannelGroup group, int units_left) {
    auto key = std::make_tuple(id, group, units_left);
    if (auto found = memo_.find(key); found != memo_.end()) return found->second;

    std::optional<Chain> best;
    auto consider = [&](Chain candidate) {
        if (target_.has_crossbar() && int(candidate.textures().size()) > target_.texture_units) return;
        if (best && candidate.stages.size() > best->stages.size()) return;
        if (best && candidate.stages.size() == best->stages.size()) {
            // Then fewer intermediates that may clamp, then scales as late as possible.
            auto key = [&](const Chain& chain) {
                return std::make_tuple(saturating_intermediates(chain), inexact_constants(chain), early_scales(chain));
            };
            if (key(candidate) >= key(*best)) return;
        }
        best = std::move(candidate);
    };
    for (const Stage& stage : tiles(id, group, 1)) {
        Chain candidate;
        candidate.group = group;
        candidate.value = id;
        if (const StageInput* previous = stage.previous()) {
            if (units_left <= 1) continue;
            auto below = search(previous->node, group, units_left - 1);
            if (!below) continue;
            candidate.stages = below->stages;
        }
        candidate.stages.push_back(stage);
        consider(std::move(candidate));
    }
    // Alpha has no DOT3 function: DOT3_RGBA writes the dot product into alpha too, so the
    // alpha of dot3(a, b) borrows the RGB combiners of the chain that computes it.
    if (group == ChannelGroup::Alpha && graph_[id].op == Op::Dot3) {
        if (auto rgb = search(id, ChannelGroup::Rgb, units_left)) {
            Stage& last = rgb->stages.back();
            if (last.function == CombineFunction::Dot3Rgb) last.function = CombineFunction::Dot3Rgba;
            if (target_.has_rgb_function(CombineFunction::Dot3Rgba) && last.function == CombineFunction::Dot3Rgba) {
                rgb->group = ChannelGroup::Alpha;
                consider(std::move(*rgb));
            }
        }
    }
    memo_.emplace(key, best);
    return best;
}

std::optional<Chain> Selector::chain(NodeId node, ChannelGroup group) {
    const ir::Node& n = graph_[node];
    if (n.op == Op::PrimaryColor || (n.op == Op::Constant && in_unit_interval(n.value)))
        return Chain{group, {}, node};
    return search(node, group, target_.texture_units);
}

} // namespace passplan::compiler
