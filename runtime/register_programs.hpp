#pragma once
// A full-screen pass as a register program (register_kernels.hpp): the shape it needs, the
// program resolved from the pass once, and the fused stage that runs it over a row.
//
// Every pass of the integer models (exact, truncate, swrast) without tests, masks, logic op or
// fog, whose primary colour is one constant, has that shape where its blend allows: no blending
// or ONE + ONE into every format, any blend into formats of 8-bit channels (not dithered,
// unless ONE + ONE); rgba16 blends under exact and truncate only; the narrow formats (rgb565,
// rgba4444, rgba5551) take exact and truncate, never dithered. fast_paths.hpp tries its own
// shapes first.

#include "runtime/fast_paths.hpp"

#include <optional>

namespace passplan::runtime {

// The register program's stage for this pass, if it has the shape; it fills context.program
// and context.unit_textures.
std::optional<Stage> find_register_program(const PassShape& shape, Framebuffer& framebuffer, FastPathContext& context);

} // namespace passplan::runtime
