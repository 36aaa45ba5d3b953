#pragma once
// Fog over several passes (ES 1.1 §3.8). Fixed-function fog blends each pass's fragment
// towards a fog colour, but the colour the plan means is its result fogged once:
// f·R + (1 − f)·Cf. Each pass is fogged with the same factor f, so what a pass must fog
// towards follows from its blend, linear in its source s and destination d with factors
// S and D that do not depend on the colours:
//
//   S·(f·s + (1 − f)·C) + D·(f·d + (1 − f)·Cf) = f·(S·s + D·d) + (1 − f)·(S·C + D·Cf),
//
// which is the fogged result when S·C + D·Cf = Cf: C = Cf where S + D = 1 (a replace, a mix
// by an alpha or a constant, MIN and MAX), C = 0 where D = 1 (a sum, or d − s), and C = 0 for
// any such blend when Cf is black. Factors that read a colour (SRC_COLOR, DST_COLOR and their
// complements) multiply fogged colours, and no fog colour makes them exact.

#include "compiler/plan.hpp"

#include <string>

namespace passplan::compiler {

enum class PassFog : unsigned char {
    FogColour, // fog this pass towards the fog colour
    Black,     // towards black: the fog colour is already in the destination
    BlackOnly, // exact only when the fog colour is black (then towards black)
    Never,     // no fog colour is exact: the blend multiplies colours
};

// What a later pass of a multi-pass plan, blending with `blend` (r, g, b: fog never touches
// alpha), must fog towards. A pass without blending replaces: FogColour.
PassFog pass_fog(const plan::BlendState& blend);

// "DST_COLOR·s + ZERO·d": the RGB blend, for messages.
std::string blend_rgb_text(const plan::BlendState& blend);

} // namespace passplan::compiler
