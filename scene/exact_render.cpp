#include "scene/exact_render.hpp"

#include "compiler/base_format.hpp"
#include "compiler/evaluate.hpp"
#include "raster/raster.hpp"
#include "raster/sampler.hpp"
#include "runtime/exact_fragment_ops.hpp"
#include "runtime/fog.hpp"
#include "runtime/fragment_ops.hpp"

#include <algorithm>
#include <cmath>

namespace passplan::scene {

namespace {

// What a unit reads of a texel of each base format.
ir::Vec4 as_base_format(const std::array<double, 4>& texel, TextureFormat format) {
    return texel_as_read(format, texel, 0.0, 1.0);
}

struct ExactBuffers {
    int width = 0, height = 0;
    runtime::ImageF color;
    int depth_bits = 0, stencil_bits = 0;
    std::vector<std::uint32_t> depth;
    std::vector<std::uint32_t> stencil;
};

// The stencil and depth tests of one fragment, with their writes, as the pipeline's.
bool stencil_depth_pass(const plan::Pass& pass, ExactBuffers& buffers, std::size_t pixel, std::uint32_t depth) {
    const bool stencil_test = pass.stencil.enabled && buffers.stencil_bits > 0;
    const bool depth_test = pass.depth.enabled && buffers.depth_bits > 0;
    const std::uint32_t max = runtime::code_max(std::max(buffers.stencil_bits, 1));
    const std::uint32_t reference = std::min(pass.stencil.reference, max);
    const std::uint32_t mask = pass.stencil.value_mask & max;
    StencilOp op = pass.stencil.depth_pass;
    bool passes = true;
    if (stencil_test && !runtime::compare(pass.stencil.function, reference & mask, buffers.stencil[pixel] & mask)) {
        op = pass.stencil.fail;
        passes = false;
    } else if (depth_test) {
        if (!runtime::compare(pass.depth.function, depth, buffers.depth[pixel])) {
            op = pass.stencil.depth_fail;
            passes = false;
        } else if (pass.depth.write) {
            buffers.depth[pixel] = depth;
        }
    }
    if (stencil_test) {
        const std::uint32_t old = buffers.stencil[pixel];
        const std::uint32_t updated = runtime::stencil_op_result(op, old, reference, buffers.stencil_bits);
        buffers.stencil[pixel] =
            runtime::masked_stencil_write(old, updated, pass.stencil.write_mask, buffers.stencil_bits);
    }
    return passes;
}

} // namespace

runtime::ImageF render_exact(const PreparedScene& prepared) {
    const Scene& scene = *prepared.scene;
    ExactBuffers buffers;
    buffers.width = scene.width;
    buffers.height = scene.height;
    const std::size_t pixels = std::size_t(scene.width) * std::size_t(scene.height);
    const bool stores_alpha = info(scene.format).bits[3] > 0;
    buffers.color = runtime::ImageF{scene.width, scene.height, std::vector<double>(pixels * 4)};
    for (std::size_t pixel = 0; pixel < pixels; ++pixel)
        for (int channel = 0; channel < 4; ++channel)
            buffers.color.rgba[pixel * 4 + std::size_t(channel)] =
                channel == 3 && !stores_alpha ? 1.0 : scene.clear.color[std::size_t(channel)] / 255.0;
    buffers.depth_bits = scene.depth_bits;
    buffers.stencil_bits = scene.stencil_bits;
    if (buffers.depth_bits > 0)
        buffers.depth.assign(pixels, runtime::depth_code(scene.clear.depth, buffers.depth_bits));
    if (buffers.stencil_bits > 0)
        buffers.stencil.assign(pixels, scene.clear.stencil & runtime::code_max(buffers.stencil_bits));

    for (const PreparedObject& object : prepared.objects) {
        const plan::Pass& pass = scene_pass(object); // the object's tests and blend in the scene
        ir::Evaluator evaluator(object.compiled.graph);
        const ir::Graph& graph = object.compiled.graph;
        std::vector<const ObjectTexture*> leaf_textures;
        for (ir::NodeId leaf : evaluator.leaves())
            leaf_textures.push_back(graph[leaf].op == ir::Op::Texture ? &object.textures.at(graph[leaf].name) : nullptr);
        std::vector<ir::Vec4> leaf_values(leaf_textures.size());

        raster::RasterOptions options;
        options.region = raster::RasterRegion{0, 0, scene.width, scene.height};
        options.depth_bits = scene.depth_bits;
        options.offset = raster::PolygonOffset{pass.depth.offset_factor, pass.depth.offset_units};
        options.coordinate_sets = object.coordinate_sets;
        options.derivatives = object.needs_derivatives;
        auto shade = [&](const raster::FragmentSpan& fragments) {
            for (int i = 0; i < fragments.count; ++i) {
                const std::size_t pixel =
                    std::size_t(fragments.row) * std::size_t(scene.width) + std::size_t(fragments.x + i);
                for (std::size_t leaf = 0; leaf < leaf_textures.size(); ++leaf) {
                    if (const ObjectTexture* texture = leaf_textures[leaf]) {
                        const int set = texture->coordinate_set;
                        const double lambda =
                            raster::needs_level_of_detail(texture->sampler)
                                ? raster::level_of_detail(texture->texture->width, texture->texture->height,
                                                          fragments.ds_dx[set][i], fragments.ds_dy[set][i],
                                                          fragments.dt_dx[set][i], fragments.dt_dy[set][i])
                                : -HUGE_VAL;
                        leaf_values[leaf] = as_base_format(raster::sample_exact(texture->levels, texture->sampler,
                                                                                fragments.s[set][i], fragments.t[set][i], lambda),
                                                           texture->texture->base_format);
                    } else {
                        leaf_values[leaf] = {fragments.color[0][i], fragments.color[1][i], fragments.color[2][i],
                                             fragments.color[3][i]};
                    }
                }
                ir::Vec4 value = evaluator.evaluate(leaf_values);
                if (scene.fog) {
                    // The object's colour, clamped, fogged once with the real fog colour.
                    const double f = runtime::fog_factor(scene.fog->pass_fog({}), fragments.w[i]);
                    for (int channel = 0; channel < 3; ++channel)
                        value[channel] = runtime::fog_blend(f, value[channel], scene.fog->color[std::size_t(channel)]);
                }
                if (pass.alpha_test.enabled &&
                    !runtime::alpha_test_passes(pass.alpha_test.function, value[3], pass.alpha_test.reference / 255.0))
                    continue;
                if (!stencil_depth_pass(pass, buffers, pixel, fragments.depth[i])) continue;
                double* destination = &buffers.color.rgba[pixel * 4];
                const ir::Vec4 old{destination[0], destination[1], destination[2], destination[3]};
                const ir::Vec4 result = pass.blend.enabled ? runtime::blend_exact(pass.blend, value, old) : value;
                for (int channel = 0; channel < 4; ++channel)
                    if (pass.color_mask[std::size_t(channel)]) destination[channel] = std::clamp(result[channel], 0.0, 1.0);
                if (!stores_alpha) destination[3] = 1.0;
            }
        };
        for (const WindowTriangle& triangle : object.triangles)
            raster::rasterize_triangle(triangle[0], triangle[1], triangle[2], options, shade);
    }
    return buffers.color;
}

} // namespace passplan::scene
