#pragma once
// The blend forms: the binary operations framebuffer blending can apply between a pass's
// source value P and the framebuffer's value F, each with the factor settings that realise
// it. Data, not code: the pass planner matches expressions against these forms and picks a
// realisation the target allows (ES 1.1 takes SRC_COLOR only as a destination factor and
// DST_COLOR only as a source factor, for example).

#include "compiler/channel_group.hpp"
#include "compiler/gl_enums.hpp"
#include "compiler/target.hpp"

#include <vector>

namespace passplan::compiler {

enum class BlendForm : std::uint8_t {
    Replace,                  // P (blending off)
    Add,                      // P + F
    Multiply,                 // P·F
    ComplementOfDestination,  // P·(1 − F)
    ComplementOfSource,       // F·(1 − P)
    TwiceProduct,             // 2·P·F
    SourceMinusDestination,   // P − F
    DestinationMinusSource,   // F − P
    Minimum,                  // min(P, F)
    Maximum,                  // max(P, F)
    LerpBySourceAlpha,        // F·(1 − Pa) + P·Pa (RGB; P's alpha is the pass's alpha combiner)
    AddTimesSourceAlpha,      // F + P·Pa
};

const char* name_of(BlendForm form);

// Whether the form reads the source's alpha as a factor (the pass's alpha combiner is then
// busy, so RGB and alpha cannot share the pass).
bool uses_source_alpha(BlendForm form);

struct BlendRealization {
    BlendFactor source = BlendFactor::One;
    BlendFactor destination = BlendFactor::Zero;
    BlendEquation equation = BlendEquation::Add;
    bool enabled = true; // Replace is blending off

    friend bool operator==(const BlendRealization&, const BlendRealization&) = default;
};

// The factor settings that realise `form` on the channels of `group`, restricted to what
// `target` allows; empty when the target cannot blend this way.
std::vector<BlendRealization> realizations(BlendForm form, ChannelGroup group, const Target& target);

} // namespace passplan::compiler
