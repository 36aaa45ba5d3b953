#include "compiler/pass_builder.hpp"

#include "compiler/print_ir.hpp"

#include <algorithm>
#include <cmath>

namespace passplan::compiler {

using ir::NodeId;

std::uint8_t constant_to_byte(double value) {
    value = std::clamp(value, 0.0, 1.0);
    return std::uint8_t(std::floor(value * 255.0 + 0.5));
}

namespace {

plan::Combiner pass_through(ChannelGroup group) {
    plan::Combiner combiner = group == ChannelGroup::Rgb ? plan::Combiner{} : plan::default_alpha_combiner();
    combiner.function = CombineFunction::Replace;
    combiner.arguments[0] = plan::CombineArgument{
        CombineSource::Previous, 0,
        group == ChannelGroup::Rgb ? CombineOperand::SrcColor : CombineOperand::SrcAlpha};
    return combiner;
}

} // namespace

PassBuilder::PassBuilder(const ir::Graph& graph, const Target& target, const TextureNames& rgb_names,
                         const TextureNames& alpha_names, bool describe)
    : graph_(graph), target_(target), rgb_names_(rgb_names), alpha_names_(alpha_names),
      stores_alpha_(has_alpha(target.framebuffer.format)), describe_(describe), printer_(graph) {}

std::string PassBuilder::describe_value(NodeId value, ChannelGroup group) const {
    const ir::TextureNamer namer = [&](const std::string& name) { return final_name(name, group); };
    return printer_.print(value, &namer);
}

std::string PassBuilder::final_name(const std::string& name, ChannelGroup group) const {
    const TextureNames& names = group == ChannelGroup::Rgb ? rgb_names_ : alpha_names_;
    auto found = names.find(name);
    return found == names.end() ? name : found->second;
}

std::string PassBuilder::texture_name(NodeId texture, ChannelGroup group) const {
    return final_name(graph_[texture].name, group);
}

// Fills the combiner for `stage` into `out`; textures resolve through `unit_of`.
void PassBuilder::fill_combiner(const Stage& stage, ChannelGroup names, plan::Combiner& out,
                                plan::TextureStage& unit, const std::map<std::string, int>& unit_of, int this_unit,
                                bool& uses_color, plan::Rgba8& primary, bool& has_primary) const {
    out.function = stage.function;
    out.scale = stage.scale;
    for (int i = 0; i < stage.input_count; ++i) {
        const StageInput& input = stage.inputs[std::size_t(i)];
        plan::CombineArgument& argument = out.arguments[std::size_t(i)];
        argument.operand = input.operand;
        switch (input.kind) {
        case StageInput::Kind::Texture: {
            int unit = unit_of.at(texture_name(input.node, names));
            argument.source = unit == this_unit ? CombineSource::Texture : CombineSource::TextureUnit;
            argument.unit = unit == this_unit ? 0 : unit;
            break;
        }
        case StageInput::Kind::Constant: {
            const ir::Vec4& value = graph_[input.node].value;
            if (input.via_primary) {
                argument.source = CombineSource::Previous;
                plan::Rgba8 wanted = primary;
                if (stage.combiner == ChannelGroup::Rgb)
                    for (int c = 0; c < 3; ++c) wanted[std::size_t(c)] = constant_to_byte(value[std::size_t(c)]);
                else
                    wanted[3] = constant_to_byte(value[3]);
                primary = wanted;
                has_primary = true;
                break;
            }
            argument.source = CombineSource::Constant;
            bool alpha_read = input.operand == CombineOperand::SrcAlpha || input.operand == CombineOperand::OneMinusSrcAlpha;
            if (stage.combiner == ChannelGroup::Rgb && !alpha_read)
                for (int c = 0; c < 3; ++c) unit.constant[std::size_t(c)] = constant_to_byte(value[std::size_t(c)]);
            else
                unit.constant[3] = constant_to_byte(value[3]);
            break;
        }
        case StageInput::Kind::PrimaryColor:
            argument.source = CombineSource::PrimaryColor;
            uses_color = true;
            break;
        case StageInput::Kind::Previous: argument.source = CombineSource::Previous; break;
        }
    }
}

std::optional<plan::Pass> PassBuilder::build(const PassHalf* rgb, const PassHalf* alpha) const {
    plan::Pass pass;
    // --- blending
    std::vector<BlendRealization> rgb_ways, alpha_ways;
    if (rgb) rgb_ways = realizations(rgb->form, ChannelGroup::Rgb, target_);
    if (alpha) alpha_ways = realizations(alpha->form, ChannelGroup::Alpha, target_);
    if (rgb && alpha && (uses_source_alpha(rgb->form) || rgb->source_alpha)) return std::nullopt;
    std::optional<std::pair<BlendRealization, BlendRealization>> chosen;
    if (rgb && alpha) {
        for (const auto& r : rgb_ways)
            for (const auto& a : alpha_ways) {
                if (chosen) break;
                bool factors_ok = (r.source == a.source && r.destination == a.destination && r.enabled == a.enabled) ||
                                  target_.blend.separate_func;
                bool equation_ok = r.equation == a.equation || target_.blend.separate_equation;
                if (factors_ok && equation_ok) chosen = std::make_pair(r, a);
            }
        if (!chosen) return std::nullopt;
    } else if (rgb) {
        if (rgb_ways.empty()) return std::nullopt;
        chosen = std::make_pair(rgb_ways[0], rgb_ways[0]);
    } else {
        if (alpha_ways.empty()) return std::nullopt;
        chosen = std::make_pair(alpha_ways[0], alpha_ways[0]);
    }
    const auto& [rgb_blend, alpha_blend] = *chosen;
    pass.blend.enabled = rgb_blend.enabled || alpha_blend.enabled;
    if (pass.blend.enabled) {
        pass.blend.source_rgb = rgb_blend.source;
        pass.blend.destination_rgb = rgb_blend.destination;
        pass.blend.equation_rgb = rgb_blend.equation;
        pass.blend.source_alpha = alpha_blend.source;
        pass.blend.destination_alpha = alpha_blend.destination;
        pass.blend.equation_alpha = alpha_blend.equation;
    }

    // --- stages
    const std::vector<Stage> none;
    const std::vector<Stage>& rgb_list = rgb ? rgb->chain.stages : none;
    const std::vector<Stage>& alpha_list =
        alpha ? alpha->chain.stages : (rgb && rgb->source_alpha ? rgb->source_alpha->stages : none);
    // A chain's first stage reads no previous value, so a chain may start on any unit:
    // shifting one half up can free a unit's texture for the other.
    const int unit_count = target_.texture_units;
    const int rgb_slack = unit_count - int(rgb_list.size());
    const int alpha_slack = unit_count - int(alpha_list.size());
    if (rgb_slack < 0 || alpha_slack < 0) return std::nullopt;
    for (int rgb_offset = 0; rgb_offset <= rgb_slack; ++rgb_offset) {
        for (int alpha_offset = 0; alpha_offset <= alpha_slack; ++alpha_offset) {
            int units = std::max(rgb_list.empty() ? 0 : rgb_offset + int(rgb_list.size()),
                                 alpha_list.empty() ? 0 : alpha_offset + int(alpha_list.size()));
            std::vector<const Stage*> rgb_at(std::size_t(units), nullptr), alpha_at(std::size_t(units), nullptr);
            for (std::size_t i = 0; i < rgb_list.size(); ++i) rgb_at[std::size_t(rgb_offset) + i] = &rgb_list[i];
            for (std::size_t i = 0; i < alpha_list.size(); ++i) alpha_at[std::size_t(alpha_offset) + i] = &alpha_list[i];
            plan::Pass attempt = pass;
            if (build_stages(rgb, alpha, rgb_at, alpha_at, attempt)) return attempt;
        }
    }
    return std::nullopt;
}

bool PassBuilder::build_stages(const PassHalf* rgb, const PassHalf* alpha, const std::vector<const Stage*>& rgb_at,
                               const std::vector<const Stage*>& alpha_at, plan::Pass& pass) const {
    const ChannelGroup alpha_names = alpha ? ChannelGroup::Alpha : ChannelGroup::Rgb;
    int units = int(rgb_at.size());
    // Which unit each texture is bound to.
    std::map<std::string, int> unit_of;
    std::vector<std::string> bound(static_cast<std::size_t>(units));
    auto bind_stage_textures = [&](const Stage& stage, ChannelGroup names, int unit) -> bool {
        for (int i = 0; i < stage.input_count; ++i) {
            const StageInput& input = stage.inputs[std::size_t(i)];
            if (input.kind != StageInput::Kind::Texture) continue;
            std::string name = texture_name(input.node, names);
            if (target_.has_crossbar()) {
                if (unit_of.count(name)) continue;
                // Prefer the stage's own unit; else the first free one.
                int slot = bound[std::size_t(unit)].empty() ? unit : -1;
                for (std::size_t u = 0; slot < 0 && u < bound.size(); ++u)
                    if (bound[u].empty()) slot = int(u);
                if (slot < 0) {
                    bound.push_back("");
                    slot = int(bound.size()) - 1;
                }
                bound[std::size_t(slot)] = name;
                unit_of[name] = slot;
            } else {
                if (!bound[std::size_t(unit)].empty() && bound[std::size_t(unit)] != name) return false;
                bound[std::size_t(unit)] = name;
                unit_of[name] = unit;
            }
        }
        return true;
    };
    for (int k = 0; k < units; ++k) {
        if (rgb_at[std::size_t(k)] && !bind_stage_textures(*rgb_at[std::size_t(k)], ChannelGroup::Rgb, k)) return false;
        if (alpha_at[std::size_t(k)] && !bind_stage_textures(*alpha_at[std::size_t(k)], alpha_names, k)) return false;
    }
    units = std::max<int>(units, int(bound.size()));
    if (units > target_.texture_units) return false;
    bound.resize(std::size_t(units));

    bool uses_color = false, has_primary = false;
    plan::Rgba8 primary{255, 255, 255, 255};
    const bool classic = !target_.has_combine();
    for (int k = 0; k < units; ++k) {
        const Stage* rgb_stage = k < int(rgb_at.size()) ? rgb_at[std::size_t(k)] : nullptr;
        const Stage* alpha_stage = k < int(alpha_at.size()) ? alpha_at[std::size_t(k)] : nullptr;
        plan::TextureStage unit;
        unit.texture = bound[std::size_t(k)];
        if (classic) {
            // A classic mode sets RGB and alpha together.
            if (rgb_stage && alpha_stage) {
                if (!(alpha_stage->classic_alpha_modes & classic_mode_bit(*rgb_stage->classic))) return false;
            } else if (rgb && (alpha || rgb->source_alpha) &&
                       !(rgb_stage && graph_.rgb_inputs.count(bound[std::size_t(k)]))) {
                // One half would need a pass-through, which classic modes lack (an
                // alpha read as a blend factor counts: REPLACE would overwrite it), but for
                // a texture bound RGB, whose every mode keeps the previous alpha.
                return false;
            }
            if (!rgb_stage && !alpha_stage) return false;
            const Stage& stage = rgb_stage ? *rgb_stage : *alpha_stage;
            TexEnvMode mode = stage.classic ? *stage.classic : TexEnvMode::Replace;
            if (!rgb_stage) {
                for (TexEnvMode m : {TexEnvMode::Modulate, TexEnvMode::Replace, TexEnvMode::Blend, TexEnvMode::Add, TexEnvMode::Decal})
                    if ((stage.classic_alpha_modes & classic_mode_bit(m)) && target_.has_texenv_mode(m)) { mode = m; break; }
            }
            unit.mode = mode;
            for (const Stage* half : {rgb_stage, alpha_stage}) {
                if (!half) continue;
                for (int i = 0; i < half->input_count; ++i) {
                    const StageInput& input = half->inputs[std::size_t(i)];
                    if (input.kind == StageInput::Kind::PrimaryColor) uses_color = true;
                    if (input.kind != StageInput::Kind::Constant) continue;
                    const ir::Vec4& value = graph_[input.node].value;
                    if (input.via_primary) {
                        has_primary = true;
                        if (half->combiner == ChannelGroup::Rgb)
                            for (int c = 0; c < 3; ++c) primary[std::size_t(c)] = constant_to_byte(value[std::size_t(c)]);
                        else
                            primary[3] = constant_to_byte(value[3]);
                    } else {
                        for (int c = 0; c < 4; ++c) unit.constant[std::size_t(c)] = constant_to_byte(value[std::size_t(c)]);
                    }
                }
            }
            pass.stages.push_back(unit);
            continue;
        }
        unit.mode = TexEnvMode::Combine;
        unit.rgb = pass_through(ChannelGroup::Rgb);
        unit.alpha = pass_through(ChannelGroup::Alpha);
        const Stage* rgb_combiner = rgb_stage;
        const Stage* alpha_combiner = alpha_stage;
        ChannelGroup rgb_names = ChannelGroup::Rgb;
        if (alpha_stage && alpha_stage->combiner == ChannelGroup::Rgb) {
            // The alpha of a dot3 borrows this unit's RGB combiner (DOT3_RGBA).
            if (rgb) {
                if (!rgb_stage || rgb_stage->inputs != alpha_stage->inputs || rgb_stage->scale != alpha_stage->scale ||
                    rgb_stage->value != alpha_stage->value)
                    return false;
            } else {
                rgb_combiner = alpha_stage;
                rgb_names = alpha_names;
            }
            alpha_combiner = nullptr;
        }
        if (rgb_combiner) {
            fill_combiner(*rgb_combiner, rgb_names, unit.rgb, unit, unit_of, k, uses_color, primary, has_primary);
            if (alpha_stage && alpha_stage->combiner == ChannelGroup::Rgb &&
                alpha_stage->function == CombineFunction::Dot3Rgba)
                unit.rgb.function = CombineFunction::Dot3Rgba;
        }
        if (rgb_combiner && rgb_combiner->function == CombineFunction::Dot3Rgba && !alpha_stage && alpha)
            return false; // DOT3_RGBA would overwrite the alpha half's value
        if (alpha_combiner)
            fill_combiner(*alpha_combiner, alpha_names, unit.alpha, unit, unit_of, k, uses_color, primary, has_primary);
        pass.stages.push_back(unit);
    }
    // A half without stages is the primary colour: interpolated `color`, or a constant
    // the pass sets with glColor.
    const Chain* alpha_chain = alpha ? &alpha->chain : (rgb && rgb->source_alpha ? &*rgb->source_alpha : nullptr);
    for (const Chain* chain : {rgb ? &rgb->chain : nullptr, alpha_chain}) {
        if (!chain || !chain->stages.empty()) continue;
        const ir::Node& value = graph_[chain->value];
        if (value.op == ir::Op::PrimaryColor) {
            uses_color = true;
        } else if (value.op == ir::Op::Constant) {
            has_primary = true;
            if (chain->group == ChannelGroup::Rgb)
                for (int c = 0; c < 3; ++c) primary[std::size_t(c)] = constant_to_byte(value.value[std::size_t(c)]);
            else
                primary[3] = constant_to_byte(value.value[3]);
        }
    }
    if (uses_color && has_primary) return false;
    if (has_primary) pass.primary_color = primary;

    // --- masks and description
    if (stores_alpha_) {
        pass.color_mask = {rgb != nullptr, rgb != nullptr, rgb != nullptr, alpha != nullptr};
    }
    if (describe_) pass.result = describe_pass(rgb, alpha);
    return true;
}

std::string PassBuilder::describe_pass(const PassHalf* rgb, const PassHalf* alpha) const {
    if (rgb && alpha && rgb->result == alpha->result) return describe_value(rgb->result, ChannelGroup::Rgb);
    std::string text;
    if (rgb) text = "rgb: " + describe_value(rgb->result, ChannelGroup::Rgb);
    if (alpha) text += std::string(rgb ? "; " : "") + "alpha: " + describe_value(alpha->result, ChannelGroup::Alpha);
    return text;
}

bool pass_fits(const ir::Graph& graph, const Target& target, const PassHalf* rgb, const PassHalf* alpha) {
    const TextureNames no_names;
    return PassBuilder(graph, target, no_names, no_names, false).build(rgb, alpha).has_value();
}

} // namespace passplan::compiler
