#pragma once
// Executes a plan on a real GL ES 1.1 device (gl/device.hpp), the way its emitted C would:
// each pass a full-screen quad through the texture units and per-fragment operations, each
// copy a glCopyTexSubImage2D into a temporary texture, each clear a glClear. The result is
// read back into the emulator's framebuffer layout, so that everything that measures an
// emulated run measures this one.
//
// The framebuffer is a framebuffer object of the plan's format (rgba8888, rgb888, rgb565,
// rgba4444, rgba5551) with the plan's depth and stencil, cleared as the emulator's starts:
// colour 0, depth 1, stencil 0. Textures are sampled NEAREST, texel = pixel. Image row 0 is
// the top row, window row height − 1.

#include "compiler/plan.hpp"
#include "gl/device.hpp"
#include "raster/cull.hpp"
#include "raster/sampler.hpp"
#include "runtime/image.hpp"

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace passplan::gl {

struct GlRun {
    runtime::Framebuffer framebuffer; // read back: codes of the format's bits, as the emulator keeps them
    double execute_ms = 0;            // the plan's GL calls and a glFinish, without uploads and read-back
    std::vector<std::string> extensions_used;
};

// Throws InputError naming what the device lacks when the plan needs more than it offers (a
// texture unit, an extension, a framebuffer format) or when an input cannot be drawn (a
// colour binding that varies per pixel).
// `dither_override` forces dithering on or off in every pass, as the emulator's option does.
GlRun execute_on_device(Device& device, const plan::Plan& plan, const runtime::Bindings& bindings, int width, int height,
                        std::optional<bool> dither_override = std::nullopt);

// What a program that executes the plan itself (the emitted C of compiler/emit_c.hpp) is
// handed: the GL names of the plan's inputs and temporaries by name (temporaries allocated at
// the framebuffer's size in their copy's format), a complete texture for units that read
// none, and a draw_quad callback that keeps the emitted C's contract.
struct HostedContext {
    std::map<std::string, unsigned> textures;
    unsigned any_texture = 0;
    void (*draw_quad)(float window_z, int texture_units, unsigned char vertex_color, void* user_data) = nullptr;
    void* user_data = nullptr;
};
using HostedBody = std::function<void(const HostedContext&)>;

// Runs `body` in place of the plan's steps, on the framebuffer and inputs execute_on_device
// sets up, and reads the result back the same way.
GlRun execute_hosted(Device& device, const plan::Plan& plan, const runtime::Bindings& bindings, int width, int height,
                     const HostedBody& body);

// Geometry that a pass draws instead of the full-screen quad (a scene's triangles): clip-space
// vertices, three a triangle, with a colour and up to four texture-coordinate sets each, the
// set each texture unit reads, and the face culling they are drawn with (GL_CULL_FACE,
// glCullFace, glFrontFace).
struct GlVertex {
    float position[4]; // clip coordinates
    float colour[4];
    float texcoord[4][2];
};
// The coordinate set of a unit that reads its texture at the fragment's window position,
// texel (x, y) for pixel (x, y), as a full-screen pass does: a temporary, copied from the
// framebuffer. Its coordinates are the vertex's window position, projective (s·w, t·w, 0, w)
// so that they interpolate linearly on screen.
inline constexpr int window_position_set = -1;
struct PassGeometry {
    std::vector<GlVertex> vertices;
    std::vector<int> unit_coordinate_set; // by unit; missing units read set 0
    raster::CullState cull;               // None: GL_CULL_FACE off
};
// How a texture is sampled (plans sample NEAREST and clamp to the edge): its filters and wrap
// modes, and the mipmap levels 1..q uploaded after the base level (glTexImage2D per level).
struct TextureSampling {
    raster::SamplerState sampler;
    std::vector<runtime::Texture> mipmaps;
};
struct SceneGeometry {
    std::map<std::size_t, PassGeometry> passes;      // by step index
    std::map<std::string, TextureSampling> sampling; // by texture name
    // Steps (passes, copies, clears) that draw into, copy from or clear the scratch framebuffer:
    // a second framebuffer object of the same format whose colour buffer is its own and whose
    // depth and stencil buffers are the framebuffer's.
    std::set<std::size_t> into_scratch;
};

// As execute_on_device, with the passes of `geometry` drawn as its triangles and textures of
// any size sampled as it says. The vertex colours are the primary colour of a pass that has
// none of its own.
GlRun execute_geometry_on_device(Device& device, const plan::Plan& plan, const runtime::Bindings& bindings, int width,
                                 int height, const SceneGeometry& geometry, std::optional<bool> dither_override);

// The extensions a plan needs, by their GL names.
std::vector<std::string> extensions_needed(const plan::Plan& plan);

} // namespace passplan::gl
