#pragma once
// The two real-arithmetic references that error is measured against.
//
// reference_exact: the expression's meaning. Every node is evaluated in double precision,
// texel k meaning k/255, and the result is clamped to [0,1] once, at the output.
//
// reference_clamped: the plan evaluated as the hardware would without rounding: every unit
// (texture stage, blend, copy) clamps its output to [0,1] exactly where the pipeline does,
// but nothing is ever rounded, dithered or quantised to the framebuffer's bits.
//
// With the pipeline's image P, the clamped reference C and the exact reference E,
// |P − C| is rounding error and |C − E| saturation error (runtime/metrics.hpp).
// The clamped reference follows scissor, alpha test, colour masks, blending and copies;
// plans that rely on stencil, depth or logic ops are evaluated as if those were disabled.

#include "compiler/ir.hpp"
#include "compiler/plan.hpp"
#include "runtime/image.hpp"

namespace passplan::runtime {

// The bound texture `name`, checked to have the framebuffer's size (InputError otherwise).
const Texture& bound_texture(const Bindings& bindings, const std::string& name, int width, int height);

ImageF reference_exact(const ir::Graph& graph, const Bindings& bindings, int width, int height);

ImageF reference_clamped(const plan::Plan& plan, const Bindings& bindings, int width, int height);

// The same for the rows row_begin ≤ y < row_end of a width × height image alone: an image of
// width × (row_end − row_begin), equal to those rows of the whole one. Measuring band by band
// (runtime/metrics.hpp's ErrorAccumulator) holds one band of the references at a time.
ImageF reference_exact_rows(const ir::Graph& graph, const Bindings& bindings, int width, int height, int row_begin,
                            int row_end);
ImageF reference_clamped_rows(const plan::Plan& plan, const Bindings& bindings, int width, int height, int row_begin,
                              int row_end);

// The fog a plan's result stands for: the fog of its first pass with fog (later passes fog
// with the same factor, with the fog colour or black as their blend needs), or null. The
// meaning of a plan with fog is its expression's value fogged once, at the output.
const plan::FogState* output_fog(const plan::Plan& plan);

// Fogs rows row_begin.. of an image of exact values in real arithmetic, as the output fog of
// a plan: rgb = f·v + (1 − f)·Cf with f of the `fog_coordinate` binding at each pixel.
void fog_exact_rows(ImageF& image, const plan::FogState& fog, const Bindings& bindings, int width, int height,
                    int row_begin);

// The fog coordinate c = k/255 of pixel (x, y), from the binding (1×1: every pixel's).
double fog_coordinate_at(const Bindings& bindings, int width, int height, int x, int y);

// The real value a texel contributes as a texture source, after its base format's mapping
// (ES 1.1 Table 3.14): RGB and LUMINANCE read alpha 1, ALPHA reads colour 0.
ir::Vec4 texel_value(const Texture& texture, int x, int y);

} // namespace passplan::runtime
