#pragma once
// Objects whose material's passes are composed apart from the scene and then drawn into it
// once, as GL draws them by rendering to a texture and blending that texture in one pass.
//
// An object's later passes find the fragments its first pass stored by depth EQUAL, which
// needs the first pass to have decided them and written their depth. A transparent object
// blends and an alpha-tested one tests the material's final value, which only its last pass
// has; an object whose first pass writes no depth (no depth buffer, depth test or writes off)
// leaves nothing for depth EQUAL to find. Such an object with several passes is composed:
//
//   1. its triangles are split into groups: runs of consecutive triangles no two of which
//      cover the same pixel;
//   2. for each group the scratch colour buffer (the framebuffer's size and format) is cleared
//      to 0, as `passplan run` starts its framebuffer, and the material's passes and copies run
//      into it over the group's triangles, each pass with the plan's own blend, no stencil or
//      alpha test, and the object's depth test read-only against the scene's depth (which only
//      spares shading fragments the composite pass would reject);
//   3. the scratch buffer is copied to a texture (glCopyTexSubImage2D, as a plan's copy to a
//      temporary is, and a synchronisation point as that is) and the group's triangles are
//      drawn once more into the scene by the composite pass: one unit that REPLACEs with that
//      texture at the fragment's window position, with the object's alpha test, stencil and
//      depth state and, for a transparent object, its blend.
//
// Within a group every pixel gets at most one fragment, so the scratch buffer holds each
// fragment's material colour as the framebuffer of `passplan run` would, and the composite
// pass tests and blends the group's fragments in their order, as one pass of the material
// would. A triangle never covers a pixel twice, so every object can be grouped.

#include "compiler/base_format.hpp"
#include "raster/raster.hpp"
#include "scene/scene.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace passplan::scene {

// The name the composite pass's unit reads the scratch texture by.
inline constexpr const char* scratch_texture_name = "scratch";

// Whether an object whose material compiles into `pass_count` passes is composed.
bool needs_composition(const SceneObject& object, std::size_t pass_count, int depth_bits);

// The base format the scratch buffer is copied as: every component the framebuffer keeps.
TextureFormat scratch_texture_format(PixelFormat framebuffer);

// The pass that draws a composed object into the scene.
plan::Pass composite_pass(const Scene& scene, const SceneObject& object);

// Where each group of `triangles` starts (the first is 0): runs of consecutive triangles of
// which no two cover one pixel of a width × height framebuffer. Empty without triangles.
std::vector<std::size_t> disjoint_groups(const std::vector<std::array<raster::RasterVertex, 3>>& triangles, int width,
                                         int height);

} // namespace passplan::scene
