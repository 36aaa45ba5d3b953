#pragma once
// A scene made ready to draw: every material compiled into a plan for the scene's target,
// every object's passes given the depth, stencil and blend state of multi-pass rendering,
// its vertices taken to window space, the triangles its face culling discards set apart, and
// the objects put in draw order.
//
// Multi-pass over geometry, as fixed-function hardware does it: an object's first pass
// tests and lays depth with the object's own state; every later pass tests depth EQUAL
// with depth writes off, so it shades exactly the fragments its first pass left visible,
// and under a stencil test it tests stencil against what the first pass left there
// (scene/later_pass_stencil.hpp). (A depth pre-pass would cost one more pass per object,
// which only pays when several passes shade fragments a later object hides; front-to-back
// order already prevents most of that.) A transparent or alpha-tested object of several
// passes, and one whose first pass writes no depth, is composed apart and drawn into the
// scene once (scene/composite.hpp). Opaque objects are drawn front to back (by their nearest
// depth), so that early depth rejects what they hide; transparent ones after them, back to
// front (by their farthest depth), each blended once with the object's blend state. The
// order is part of the scene's meaning: the exact render draws in the same order.
//
// What a scene object may not be (each an InputError naming the object and what it needs):
// a material whose plan clears; a material of several passes under a stencil test whose ops
// leave no stencil value that tells the pixels the first pass drew from those its stencil
// test refused; a composed object whose blend or alpha test reads the source alpha in a
// framebuffer format that keeps none.

#include "compiler/compile.hpp"
#include "compiler/target.hpp"
#include "raster/raster.hpp"
#include "raster/sampler.hpp"
#include "scene/scene.hpp"

#include <array>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace passplan::scene {

using WindowTriangle = std::array<raster::RasterVertex, 3>;

// What one material texture name reads.
struct ObjectTexture {
    const runtime::Texture* texture = nullptr; // level 0
    std::span<const runtime::Texture> levels;  // the mipmap chain, level 0 first (one level without mipmaps)
    raster::SamplerState sampler;
    int coordinate_set = 0;
    // The value of every texel the sampler can read (every level's with mipmap filters), when
    // they are all equal.
    std::optional<plan::Rgba8> constant;
};

// A copy of the material's plan to a temporary texture, made before pass `before_pass` (an
// index into the object's passes) runs.
struct ObjectCopy {
    plan::Copy copy;
    std::size_t before_pass = 0;
};

struct PreparedObject {
    const SceneObject* object = nullptr;
    int scene_index = 0;                    // position in the scene file
    compiler::Compiled compiled;            // the material's graph and plan
    std::vector<plan::Pass> passes;         // the plan's passes with the object's per-pass state
    std::vector<ObjectCopy> copies;         // the plan's copies to temporaries, in order
    // A composed object (scene/composite.hpp): its passes draw into the scratch buffer, group by
    // group (where each group starts in `triangles`), and this pass draws each group's result
    // into the scene.
    std::optional<plan::Pass> composite;
    std::vector<std::size_t> groups;
    std::vector<WindowTriangle> triangles;  // window space (clipped for clip-space objects), the ones drawn
    // The ones the object's cull state discards: never rasterized, kept so that a real GL can be
    // handed the whole object with GL_CULL_FACE on and decide for itself.
    std::vector<WindowTriangle> culled_triangles;
    std::map<std::string, ObjectTexture> textures; // by material texture name
    int coordinate_sets = 0;                // sets the rasterizer interpolates
    bool needs_derivatives = false;         // some texture's sampler needs λ: the rasterizer gives ∂(s, t)
    // The 8-bit colour every fragment interpolates to, when the material reads `color` and
    // the vertices give it one value (scene/specialize.hpp, constant_vertex_color).
    std::optional<plan::Rgba8> constant_color;
    double nearest_z = 1.0, farthest_z = 0.0;
};

// The pass whose tests and blend decide the object's fragments in the scene: the composite
// pass of a composed object, the first pass of any other.
inline const plan::Pass& scene_pass(const PreparedObject& object) {
    return object.composite ? *object.composite : object.passes.front();
}

struct PreparedScene {
    const Scene* scene = nullptr;
    std::map<std::string, std::vector<runtime::Texture>> textures; // by scene texture name: level 0 first
    compiler::Target target;                // the scene's target with its framebuffer
    RoundingModel rounding = RoundingModel::Exact;
    std::vector<PreparedObject> objects;    // in draw order
};

// Loads the textures and compiles every object. `scene` must outlive the result.
PreparedScene prepare_scene(const Scene& scene);

} // namespace passplan::scene
