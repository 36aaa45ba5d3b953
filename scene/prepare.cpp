#include "scene/prepare.hpp"

#include "compiler/fog_passes.hpp"
#include "raster/clip.hpp"
#include "scene/composite.hpp"
#include "scene/later_pass_stencil.hpp"
#include "scene/scene_textures.hpp"
#include "scene/specialize.hpp"
#include "support/diagnostic.hpp"

#include <algorithm>
#include <filesystem>

namespace passplan::scene {

namespace {

compiler::Target scene_target(const Scene& scene) {
    compiler::Target target = compiler::resolve_target(scene.target);
    compiler::use_framebuffer_format(target, scene.format);
    target.framebuffer.depth_bits = scene.depth_bits;
    target.framebuffer.stencil_bits = scene.stencil_bits;
    return target;
}

raster::RasterVertex raster_vertex(const SceneVertex& vertex) {
    raster::RasterVertex out;
    out.x = vertex.position[0];
    out.y = vertex.position[1];
    out.z = vertex.position[2];
    out.w = vertex.position[3];
    out.color = vertex.color;
    for (std::size_t set = 0; set < vertex.texcoords.size() && set < out.texcoord.size(); ++set)
        out.texcoord[set] = vertex.texcoords[set];
    return out;
}

raster::ClipVertex clip_vertex(const SceneVertex& vertex) {
    const raster::RasterVertex raster = raster_vertex(vertex);
    raster::ClipVertex out;
    out.x = raster.x;
    out.y = raster.y;
    out.z = raster.z;
    out.w = raster.w;
    out.color = raster.color;
    out.texcoord = raster.texcoord;
    return out;
}

// The object's triangles in window space, into `drawn` or, when its cull state discards them,
// `culled`. A clip-space triangle is culled as the polygon clipping leaves of it (§3.5.1
// decides after clipping), by the snapped area of that polygon, the sum of its fan's areas:
// clipping keeps the winding, but a sliver of the fan could snap to the other sign, and the
// fan is kept or culled whole.
void window_triangles(const Scene& scene, const SceneObject& object, std::vector<WindowTriangle>& drawn,
                      std::vector<WindowTriangle>& culled) {
    for (const auto& triangle : object.triangles) {
        const SceneVertex& a = object.vertices[std::size_t(triangle[0])];
        const SceneVertex& b = object.vertices[std::size_t(triangle[1])];
        const SceneVertex& c = object.vertices[std::size_t(triangle[2])];
        const std::size_t first = drawn.size();
        if (object.space == CoordinateSpace::Pixels) {
            drawn.push_back({raster_vertex(a), raster_vertex(b), raster_vertex(c)});
        } else {
            raster::clip_to_window(clip_vertex(a), clip_vertex(b), clip_vertex(c), scene.width, scene.height, drawn);
        }
        if (object.cull.mode == raster::CullMode::None || first == drawn.size()) continue;
        std::int64_t area = 0;
        for (std::size_t index = first; index < drawn.size(); ++index)
            area += raster::snapped_doubled_area(drawn[index][0], drawn[index][1], drawn[index][2]);
        if (!raster::culled(area, object.cull)) continue;
        culled.insert(culled.end(), drawn.begin() + std::ptrdiff_t(first), drawn.end());
        drawn.resize(first);
    }
}

// The fog of pass `index` of an object (compiler/fog_passes.hpp): the object's colour is fogged
// once, so its first pass fogs towards the scene's fog colour and each later pass towards what
// its blend needs; a blend that no fog colour makes exact is an error naming the pass.
plan::FogState pass_fog_state(const SceneFog& fog, const SceneObject& object, const plan::Plan& plan,
                              const std::vector<plan::Pass>& passes, std::size_t index) {
    const plan::Rgba8 colour = fog.color_code();
    if (index == 0) return fog.pass_fog(colour);
    const plan::Rgba8 black{0, 0, 0, colour[3]};
    const bool black_fog = colour[0] == 0 && colour[1] == 0 && colour[2] == 0;
    const plan::BlendState& blend = passes[index].blend;
    switch (compiler::pass_fog(blend)) {
    case compiler::PassFog::FogColour: return fog.pass_fog(colour);
    case compiler::PassFog::Black: return fog.pass_fog(black);
    case compiler::PassFog::BlackOnly:
        if (black_fog) return fog.pass_fog(black);
        break;
    case compiler::PassFog::Never: break;
    }
    throw InputError(object.material_where + ": material '" + object.material + "' cannot be fogged exactly on target '" +
                     plan.target + "': its pass " + std::to_string(index + 1) + " of " + std::to_string(passes.size()) +
                     " blends " + compiler::blend_rgb_text(blend) +
                     (compiler::pass_fog(blend) == compiler::PassFog::Never
                          ? ", a product with the fogged framebuffer"
                          : ", which keeps the fog colour only when it is black") +
                     "; with fog, a material must compile into one pass or into passes that add or mix");
}

std::string stencil_ops_text(const plan::StencilState& stencil) {
    return "fail " + std::string(name_of(stencil.fail)) + ", depth_fail " + std::string(name_of(stencil.depth_fail)) +
           ", depth_pass " + std::string(name_of(stencil.depth_pass));
}

// Every later pass's stencil test (scene/later_pass_stencil.hpp), in draw order: what the
// objects before can leave in the stencil buffer decides what a test can tell apart. An
// object whose first pass leaves no test that finds what it drew is an error naming it.
void set_later_pass_stencil(const Scene& scene, std::vector<PreparedObject>& objects) {
    const int bits = scene.stencil_bits;
    const bool any_later_test = std::any_of(objects.begin(), objects.end(), [](const PreparedObject& object) {
        return !object.composite && object.passes.size() > 1 && object.passes.front().stencil.enabled;
    });
    if (bits == 0 || !any_later_test) return;
    StencilValues values = only_stencil_value(scene.clear.stencil, bits);
    for (PreparedObject& object : objects) {
        const plan::StencilState& first = scene_pass(object).stencil;
        if (!first.enabled) continue;
        const bool one_fragment_per_pixel =
            (object.composite ? object.groups : disjoint_groups(object.triangles, scene.width, scene.height)).size() <= 1;
        if (!object.composite && object.passes.size() > 1) {
            const LaterPassStencil later = later_pass_stencil(first, bits, values, one_fragment_per_pixel);
            if (!later.state) {
                const SceneObject& source = *object.object;
                throw InputError(
                    scene.path + ":" + source.json_pointer + "/stencil: material '" + source.material + "' needs " +
                    std::to_string(object.passes.size()) + " passes on target '" + object.compiled.plan.target +
                    "', and no stencil test of its later passes finds the pixels its first pass drew: its stencil ops (" +
                    stencil_ops_text(first) + ") leave " +
                    (later.witness ? "the value " + std::to_string(*later.witness) + " both where it drew and"
                                   : "no value that tells where it drew from") +
                    " where its stencil test failed; give it ops that keep the values it tests, or that write a "
                    "value the pixels it refuses cannot hold");
            }
            for (std::size_t index = 1; index < object.passes.size(); ++index) object.passes[index].stencil = *later.state;
        }
        values = stencil_values_after(first, bits, values, one_fragment_per_pixel);
    }
}

// Whether a blend or alpha test reads the source alpha, which a scratch copy of a framebuffer
// without alpha reads as 1.
bool reads_source_alpha(const SceneObject& object) {
    if (object.alpha_test.enabled) return true;
    if (!object.transparent) return false;
    for (const BlendFactor factor : {object.blend.source_rgb, object.blend.destination_rgb})
        if (factor == BlendFactor::SrcAlpha || factor == BlendFactor::OneMinusSrcAlpha ||
            factor == BlendFactor::SrcAlphaSaturate)
            return true;
    return false;
}

// The passes and copies of a compiled material with the object's state. Drawn into the scene,
// the first pass tests and lays depth as the object says and later ones shade only what it
// left (depth EQUAL, no writes; their stencil test is set_later_pass_stencil's). Composed
// (scene/composite.hpp), every pass blends as the plan says and tests the object's depth
// without writing it, and the composite pass carries the object's tests and blend.
void object_steps(const Scene& scene, const SceneObject& object, const plan::Plan& plan, PreparedObject& out) {
    for (const plan::Step& step : plan.steps) {
        if (const auto* pass = std::get_if<plan::Pass>(&step)) {
            out.passes.push_back(*pass);
        } else if (const auto* copy = std::get_if<plan::Copy>(&step)) {
            out.copies.push_back(ObjectCopy{*copy, out.passes.size()});
        } else {
            throw InputError(object.material_where + ": material '" + object.material + "' needs a clear on target '" +
                             plan.target + "'; a scene object's material must compile into passes and copies");
        }
    }
    std::vector<plan::Pass>& passes = out.passes;
    const bool has_depth = scene.depth_bits > 0;
    const bool composed = needs_composition(object, passes.size(), scene.depth_bits);
    if (composed) {
        if (!has_alpha(scene.format) && reads_source_alpha(object))
            throw InputError(object.material_where + ": material '" + object.material + "' needs " +
                             std::to_string(passes.size()) + " passes on target '" + plan.target + "', so the " +
                             (object.transparent ? "transparent" : "alpha-tested") +
                             " object is composed in a scratch buffer of the framebuffer's format, and " +
                             std::string(info(scene.format).name) + " keeps no alpha for its " +
                             (object.alpha_test.enabled ? "alpha test" : "blend") + " to read");
        out.composite = composite_pass(scene, object);
        // The composed colour is fogged once, as one pass would fog it, before its blend.
        if (scene.fog) out.composite->fog = scene.fog->pass_fog(scene.fog->color_code());
    }
    for (std::size_t index = 0; index < passes.size(); ++index) {
        plan::Pass& pass = passes[index];
        pass.dither = scene.dither;
        pass.scissor.reset();
        pass.depth = object.depth;
        pass.depth.enabled = object.depth.enabled && has_depth;
        if (composed) {
            pass.depth.write = false;
        } else if (index == 0) {
            pass.stencil = object.stencil;
            pass.alpha_test = object.alpha_test;
            if (object.transparent) pass.blend = object.blend;
        } else {
            pass.depth.enabled = has_depth;
            pass.depth.function = CompareFunction::Equal;
            pass.depth.write = false;
            pass.stencil = plan::StencilState{}; // set in draw order, set_later_pass_stencil
        }
        if (scene.fog && !composed) pass.fog = pass_fog_state(*scene.fog, object, plan, passes, index);
    }
}

// The one value of every texel `sampler` can read from `levels`: level 0's, or with a mipmap
// filter every level's.
std::optional<plan::Rgba8> constant_texels_read(const std::vector<runtime::Texture>& levels,
                                                const raster::SamplerState& sampler) {
    const std::optional<plan::Rgba8> first = constant_texel(levels.front());
    if (!first || !raster::uses_mipmaps(sampler.min_filter)) return first;
    for (const runtime::Texture& level : levels)
        if (constant_texel(level) != first) return std::nullopt;
    return first;
}

} // namespace

PreparedScene prepare_scene(const Scene& scene) {
    PreparedScene prepared;
    prepared.scene = &scene;
    prepared.target = scene_target(scene);
    prepared.rounding = scene.rounding.value_or(prepared.target.rounding);
    prepared.textures = load_scene_texture_chains(scene);
    std::map<std::string, std::optional<plan::Rgba8>> constant_texels; // each scene texture scanned once
    for (const SceneTexture& texture : scene.textures)
        constant_texels[texture.name] = constant_texels_read(prepared.textures.at(texture.name), texture.sampler);

    for (std::size_t index = 0; index < scene.objects.size(); ++index) {
        const SceneObject& object = scene.objects[index];
        PreparedObject out;
        out.object = &object;
        out.scene_index = int(index);
        out.compiled = compiler::compile(object.material, object.material_where, prepared.target);
        out.compiled.plan.rounding = prepared.rounding;
        object_steps(scene, object, out.compiled.plan, out);
        for (const auto& [material_name, scene_name] : object.material_textures) {
            const SceneTexture* texture = scene.find_texture(scene_name);
            if (!texture) throw InputError(object.material_where + ": no scene texture '" + scene_name + "'");
            const std::vector<runtime::Texture>& levels = prepared.textures.at(scene_name);
            out.textures[material_name] = ObjectTexture{&levels.front(), levels, texture->sampler,
                                                        texture->coordinate_set, constant_texels.at(scene_name)};
            out.coordinate_sets = std::max(out.coordinate_sets, texture->coordinate_set + 1);
            out.needs_derivatives = out.needs_derivatives || raster::needs_level_of_detail(texture->sampler);
        }
        window_triangles(scene, object, out.triangles, out.culled_triangles);
        if (out.composite) out.groups = disjoint_groups(out.triangles, scene.width, scene.height);
        if (out.compiled.plan.uses_primary_color) {
            std::vector<std::array<double, 4>> colors;
            for (const WindowTriangle& triangle : out.triangles)
                for (const auto& vertex : triangle) colors.push_back(vertex.color);
            out.constant_color = constant_vertex_color(colors);
        }
        for (const WindowTriangle& triangle : out.triangles)
            for (const auto& vertex : triangle) {
                out.nearest_z = std::min(out.nearest_z, vertex.z);
                out.farthest_z = std::max(out.farthest_z, vertex.z);
            }
        prepared.objects.push_back(std::move(out));
    }
    // Opaque front to back, then transparent back to front; ties keep the file's order.
    std::stable_sort(prepared.objects.begin(), prepared.objects.end(),
                     [](const PreparedObject& a, const PreparedObject& b) {
                         if (a.object->transparent != b.object->transparent) return !a.object->transparent;
                         if (!a.object->transparent) return a.nearest_z < b.nearest_z;
                         return a.farthest_z > b.farthest_z;
                     });
    set_later_pass_stencil(scene, prepared.objects);
    return prepared;
}

} // namespace passplan::scene
