#include "scene/composite.hpp"

#include <cstdint>

namespace passplan::scene {

bool needs_composition(const SceneObject& object, std::size_t pass_count, int depth_bits) {
    if (pass_count < 2) return false;
    const bool first_pass_writes_depth = depth_bits > 0 && object.depth.enabled && object.depth.write;
    return object.transparent || object.alpha_test.enabled || !first_pass_writes_depth;
}

TextureFormat scratch_texture_format(PixelFormat framebuffer) { return copy_formats(framebuffer).back(); }

plan::Pass composite_pass(const Scene& scene, const SceneObject& object) {
    plan::Pass pass;
    plan::TextureStage stage;
    stage.texture = scratch_texture_name;
    stage.mode = TexEnvMode::Combine;
    stage.rgb.function = CombineFunction::Replace;
    stage.rgb.arguments[0] = plan::CombineArgument{CombineSource::Texture, 0, CombineOperand::SrcColor};
    stage.alpha.function = CombineFunction::Replace;
    stage.alpha.arguments[0] = plan::CombineArgument{CombineSource::Texture, 0, CombineOperand::SrcAlpha};
    pass.stages.push_back(stage);
    pass.primary_color = plan::Rgba8{255, 255, 255, 255}; // read by no unit: the texel is the colour
    if (object.transparent) pass.blend = object.blend;
    pass.alpha_test = object.alpha_test;
    pass.stencil = object.stencil;
    pass.stencil.enabled = object.stencil.enabled && scene.stencil_bits > 0;
    pass.depth = object.depth;
    pass.depth.enabled = object.depth.enabled && scene.depth_bits > 0;
    pass.dither = scene.dither;
    pass.result = "the object's material, composed in the scratch buffer";
    return pass;
}

std::vector<std::size_t> disjoint_groups(const std::vector<std::array<raster::RasterVertex, 3>>& triangles, int width,
                                         int height) {
    std::vector<std::size_t> starts;
    // owner[pixel] is 1 + the group that covers it; groups only grow, so stale marks are harmless.
    std::vector<std::uint32_t> owner(std::size_t(width) * std::size_t(height), 0);
    raster::RasterOptions options;
    options.region = raster::RasterRegion{0, 0, width, height};
    options.depth_bits = 0;
    struct Run {
        int row, x, count;
    };
    std::vector<Run> runs;
    for (std::size_t index = 0; index < triangles.size(); ++index) {
        const auto& triangle = triangles[index];
        runs.clear();
        raster::rasterize_triangle(triangle[0], triangle[1], triangle[2], options, [&](const raster::FragmentSpan& span) {
            runs.push_back({span.row, span.x, span.count});
        });
        const std::uint32_t group = std::uint32_t(starts.size());
        bool overlaps = starts.empty();
        for (const Run& run : runs)
            for (int i = 0; i < run.count && !overlaps; ++i)
                overlaps = owner[std::size_t(run.row) * std::size_t(width) + std::size_t(run.x + i)] == group;
        if (overlaps) starts.push_back(index);
        const std::uint32_t mark = std::uint32_t(starts.size());
        for (const Run& run : runs)
            for (int i = 0; i < run.count; ++i) owner[std::size_t(run.row) * std::size_t(width) + std::size_t(run.x + i)] = mark;
    }
    return starts;
}

} // namespace passplan::scene
