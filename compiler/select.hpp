#pragma once
// Selection: map a subexpression onto a chain of texture stages, the work one pass can do
// before blending.
//
// A pass's texture units form a chain: unit k reads its own texture (any unit's with the
// crossbar), its constant colour, the primary colour and the previous unit's output, and
// applies one combiner function. So a subexpression fits one pass when its tree is a
// caterpillar: every stage combines at most one computed value (PREVIOUS) with leaves.
// Selection covers the tree with stage "tiles" (one per combiner function, with operand
// modifiers 1 − x and x.aaa and the ×2/×4 scales), bottom-up, and keeps the shortest chain.
// Tiles match the IR modulo a few identities the hardware offers for free, e.g.
// 1 − a·c = INTERPOLATE(1 − a, 1, c) and (a + b) − ½ = ADD_SIGNED(a, b).
//
// RGB and alpha are selected apart (ChannelGroup): each has its own combiner per unit.

#include "compiler/channel_group.hpp"
#include "compiler/ir.hpp"
#include "compiler/ranges.hpp"
#include "compiler/target.hpp"

#include <array>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace passplan::compiler {

// What one argument of a stage reads, and how (the OPERANDn modifier).
struct StageInput {
    enum class Kind : std::uint8_t {
        Texture,      // a texture (input or temporary): node is the Texture node
        Constant,     // a constant colour: node is the Constant node
        PrimaryColor, // the vertex colour
        Previous,     // the previous unit's output: node is what it computed
    };
    Kind kind = Kind::Previous;
    ir::NodeId node = 0;
    CombineOperand operand = CombineOperand::SrcColor;
    bool via_primary = false; // classic modes: a constant carried by glColor (unit 0's PREVIOUS)

    friend bool operator==(const StageInput&, const StageInput&) = default;
};

// One texture stage: a COMBINE function (or a classic mode) over up to three inputs.
struct Stage {
    ChannelGroup combiner = ChannelGroup::Rgb; // which of the unit's combiners this programs
    CombineFunction function = CombineFunction::Replace;
    std::optional<TexEnvMode> classic;         // classic texture environment instead of COMBINE
    unsigned classic_alpha_modes = 0;          // alpha half of a classic stage: modes giving this alpha (bit per mode)
    std::array<StageInput, 3> inputs{};
    int input_count = 0;
    int scale = 1;
    ir::NodeId value = 0;                      // what the stage outputs (in its group)

    const StageInput* previous() const;        // the Previous input, if any
    friend bool operator==(const Stage&, const Stage&) = default;
};

// Bit for a classic mode in Stage::classic_alpha_modes.
unsigned classic_mode_bit(TexEnvMode mode);

struct Chain {
    ChannelGroup group = ChannelGroup::Rgb;
    std::vector<Stage> stages; // unit 0 first
    ir::NodeId value = 0;

    // The distinct textures the chain reads, in unit order.
    std::vector<ir::NodeId> textures() const;
};

class Selector {
public:
    // Adds the constant 0 to `graph` (ADD_SIGNED's second operand for x − ½).
    Selector(ir::Graph& graph, const Target& target, RangeFacts facts = {});

    // The shortest stage chain computing `node` in `group` on the target; nullopt when no
    // chain fits its units (the pass planner then splits the work over passes). Among chains
    // of one length, the one whose intermediate stages cannot saturate wins. The primary
    // colour and constants in [0,1] need no stage at all (an empty chain): the pass sets or
    // interpolates the primary colour, which is the fragment's colour without texturing.
    std::optional<Chain> chain(ir::NodeId node, ChannelGroup group);

    // Whether `node` is a leaf a stage reads directly (texture, constant, colour).
    bool is_leaf(ir::NodeId node) const;

    // Whether `node`'s exact value may leave [0,1] in the group's channels.
    bool may_saturate_in(ir::NodeId node, ChannelGroup group);
    // Whether in some channel of the group `node`'s exact value is never inside (0, 1) and
    // may leave [0,1]: a pass storing it keeps a clamped constant, D·D + 1 as 1.
    bool surely_saturates_in(ir::NodeId node, ChannelGroup group);

private:
    ir::Graph& graph_; // re-associated products are added to it
    const Target& target_;
    ir::NodeId zero_;
    std::map<std::tuple<ir::NodeId, ChannelGroup, int>, std::optional<Chain>> memo_;
    std::vector<ChannelRanges> ranges_;
    RangeFacts facts_;

    int saturating_intermediates(const Chain& chain);
    int inexact_constants(const Chain& chain) const;

    std::optional<Chain> search(ir::NodeId node, ChannelGroup group, int units_left);
    std::vector<Stage> tiles(ir::NodeId node, ChannelGroup group, int scale);
    void add_combine_tiles(ir::NodeId node, ChannelGroup group, int scale, std::vector<Stage>& out);
    void add_classic_tiles(ir::NodeId node, ChannelGroup group, std::vector<Stage>& out);
    std::optional<StageInput> operand_of(ir::NodeId node, ChannelGroup group) const;
    bool stage_fits(const Stage& stage) const;
};

} // namespace passplan::compiler
