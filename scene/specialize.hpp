#pragma once
// Specialization on what a scene knows of a pass's inputs, without changing a byte.
//
// A texture whose texels are all one value samples to that value under every filter and
// wrap mode (the bilinear weights sum to one exactly), and a vertex colour that is the same
// at every vertex interpolates to it. When every input a pass reads is such a constant, its
// fragment colour is one 8-bit value: the pass is replaced by one without texture units
// whose colour is that value, computed once by the pipeline itself, so nothing per
// fragment samples or combines. A later pass of an object (depth EQUAL, no depth or
// stencil writes, perhaps a stencil test) whose constant colour leaves every possible destination value unchanged
// (checked by running it over all of them, at every dither position) is dropped.

#include "compiler/gl_enums.hpp"
#include "compiler/pixel_format.hpp"
#include "compiler/plan.hpp"
#include "runtime/image.hpp"

#include <map>
#include <vector>
#include <optional>
#include <string>

namespace passplan::scene {

// The value of every texel, when they are all equal.
std::optional<plan::Rgba8> constant_texel(const runtime::Texture& texture);

// The 8-bit colour a vertex colour interpolates to everywhere, when every vertex has the
// same colour and it is not near a rounding boundary (so interpolation cannot change it).
std::optional<plan::Rgba8> constant_vertex_color(const std::vector<std::array<double, 4>>& colors);

// The inputs of one object known to be constant.
struct ConstantInputs {
    std::map<std::string, const runtime::Texture*> textures; // material name → the texture (constant)
    std::optional<plan::Rgba8> primary; // the colour every fragment gets, when it is one value
};

// `pass` with its fragment colour folded into a constant when every input it reads is
// constant; empty otherwise.
std::optional<plan::Pass> fold_constant_pass(const plan::Pass& pass, const ConstantInputs& inputs,
                                             RoundingModel model);

// `pass` with fewer texture units where that changes no byte: a leading run of units whose
// inputs are all constant becomes the pass's colour (when no later unit reads the primary
// colour or a unit's texture by number), and a unit that returns its PREVIOUS unchanged for
// every possible PREVIOUS value (checked over all of them) is dropped. `base_formats` gives
// each unit texture's base format by name.
plan::Pass drop_constant_units(const plan::Pass& pass, const ConstantInputs& inputs,
                               const std::map<std::string, TextureFormat>& base_formats, RoundingModel model);

// Whether `pass` (units-free, see fold_constant_pass) leaves every colour the framebuffer
// format can hold unchanged, whatever its depth and stencil tests decide. Passes that write
// depth or stencil are never identities.
bool pass_is_identity(const plan::Pass& pass, PixelFormat format, RoundingModel model);

} // namespace passplan::scene
