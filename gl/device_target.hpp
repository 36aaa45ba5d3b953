#pragma once
// A target read from the GL device (`passplan target --from-gl`, `--target gl`): its texture
// units, the extensions that widen GL ES 1.1 (the texture crossbar, blend subtract, separate
// blend functions and equations, min/max, 8-bit colour, 24-bit depth, stencil), the
// framebuffer they allow, and the rounding model passplan has for the driver, as target-file
// JSON (docs/targets.md) that the target loader reads back.

#include "compiler/gl_enums.hpp"
#include "gl/device.hpp"

#include <optional>
#include <string>

namespace passplan::gl {

// The emulator's model of a device, by its renderer string (Mesa's llvmpipe and softpipe);
// none for a device passplan has no model of.
std::optional<RoundingModel> rounding_model_of(const std::string& renderer);

// The target file's text for what `device` offers, named `name`.
std::string device_target_json(const Device& device, const std::string& name);

} // namespace passplan::gl
