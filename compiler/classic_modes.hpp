#pragma once
// The classic texture environments (REPLACE, MODULATE, DECAL, BLEND, ADD) as the GL_COMBINE
// stage each performs for a texture's base format (the ES 1.1 texture environment tables, as
// Mesa maps them; docs/targets.md). The runtime executes classic stages through it and the static bound
// analyses them through it, so both read one table.

#include "compiler/gl_enums.hpp"
#include "compiler/plan.hpp"

namespace passplan {

// The COMBINE stage a classic mode performs on a texture of `base_format`; a COMBINE stage
// is returned unchanged. Scales are 1: RGB_SCALE and ALPHA_SCALE act only in COMBINE mode.
plan::TextureStage classic_as_combine(const plan::TextureStage& stage, TextureFormat base_format);

} // namespace passplan
