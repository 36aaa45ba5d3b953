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
#include "runtime/image.hpp"

#include <optional>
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

// The extensions a plan needs, by their GL names.
std::vector<std::string> extensions_needed(const plan::Plan& plan);

} // namespace passplan::gl
