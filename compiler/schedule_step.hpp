#pragma once
// The steps a schedule is made of: a pass's share for one channel group, or a copy to a
// temporary. The scheduler (compiler/schedule.hpp) produces them; the pass builder
// (compiler/pass_builder.hpp) and assembly (compiler/assemble.hpp) consume them.

#include "compiler/blend_forms.hpp"
#include "compiler/ir.hpp"
#include "compiler/select.hpp"

#include <optional>
#include <variant>

namespace passplan::compiler {

// One pass's share for one channel group.
struct PassHalf {
    Chain chain;                        // computes the source value P
    BlendForm form = BlendForm::Replace;
    std::optional<Chain> source_alpha;  // forms that read P's alpha: the alpha chain computing it
    ir::NodeId result = 0;              // what the framebuffer holds in this group afterwards
};

// A copy of the framebuffer into the temporary standing for `value`.
struct CopyHalf {
    ir::NodeId value = 0;
    ir::NodeId temporary = 0; // the Texture node that replaces `value` afterwards
};

using HalfStep = std::variant<PassHalf, CopyHalf>;

} // namespace passplan::compiler
