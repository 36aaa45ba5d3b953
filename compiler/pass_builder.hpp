#pragma once
// The pass builder: the GL state of one pass from its RGB half, its alpha half or both —
// blend settings both halves accept, a unit for every stage and texture, constants, the
// primary colour, colour masks and the text of what the pass leaves in the framebuffer.
//
// The scheduler asks it whether a pass fits before committing to it, so that assembly
// (compiler/assemble.hpp), which builds the passes, never meets one it cannot build.

#include "compiler/channel_group.hpp"
#include "compiler/ir.hpp"
#include "compiler/plan.hpp"
#include "compiler/print_ir.hpp"
#include "compiler/schedule_step.hpp"
#include "compiler/target.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace passplan::compiler {

// Final names of textures: inputs keep theirs (absent here), temporaries "$id" become t0, t1, …
using TextureNames = std::map<std::string, std::string>;

class PassBuilder {
public:
    // The names are read at every build, so they may grow as assembly names temporaries.
    // `describe`: fill Pass::result (fit checks skip the text).
    PassBuilder(const ir::Graph& graph, const Target& target, const TextureNames& rgb_names,
                const TextureNames& alpha_names, bool describe);

    // The pass carrying these halves (either may be null, not both), or nullopt when the
    // target cannot run them as one pass.
    std::optional<plan::Pass> build(const PassHalf* rgb, const PassHalf* alpha) const;

    // The canonical text of a value, temporaries under their final names (t0, t1, …).
    std::string describe_value(ir::NodeId value, ChannelGroup group) const;

private:
    const ir::Graph& graph_;
    const Target& target_;
    const TextureNames& rgb_names_;
    const TextureNames& alpha_names_;
    bool stores_alpha_;
    bool describe_;
    mutable ir::NodePrinter printer_; // one for every pass built: texts of shared values once

    std::string final_name(const std::string& name, ChannelGroup group) const;
    std::string texture_name(ir::NodeId texture, ChannelGroup group) const;
    // What the framebuffer holds after the pass, per group when they differ.
    std::string describe_pass(const PassHalf* rgb, const PassHalf* alpha) const;
    void fill_combiner(const Stage& stage, ChannelGroup names, plan::Combiner& out, plan::TextureStage& unit,
                       const std::map<std::string, int>& unit_of, int this_unit, bool& uses_color,
                       plan::Rgba8& primary, bool& has_primary) const;
    bool build_stages(const PassHalf* rgb, const PassHalf* alpha, const std::vector<const Stage*>& rgb_at,
                      const std::vector<const Stage*>& alpha_at, plan::Pass& pass) const;
};

// Whether one pass can carry these halves (either may be null, not both).
bool pass_fits(const ir::Graph& graph, const Target& target, const PassHalf* rgb, const PassHalf* alpha);

// 8-bit value of a constant channel, rounding half up (0.5 → 128), clamped to [0,1].
std::uint8_t constant_to_byte(double value);

} // namespace passplan::compiler
