#pragma once
// `--backend gl`: a plan executed on the real GL ES 1.1 device (gl/) instead of the emulator,
// with the device described for reports.

#include "compiler/plan.hpp"
#include "compiler/target.hpp"
#include "runtime/binding_spec.hpp"
#include "runtime/image.hpp"
#include "scene/prepare.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace passplan::cli {

// Adds --backend emulator|gl (default emulator) to `command`.
void add_backend_option(CLI::App* command, std::string& backend);

struct DeviceRun {
    runtime::Framebuffer framebuffer;
    double execute_ms = 0;
    nlohmann::ordered_json device; // platform, vendor, renderer, version, extensions_used
};

// Opens the device and runs the plan on it. A device that does not open, or that lacks what
// the plan needs, is an InputError naming it.
// The target the GL device offers (gl/device_target.hpp), as target-file JSON, and loaded.
std::string device_target_text();
compiler::Target device_target();

// --target NAME: `gl` is the device's own target; anything else as compiler::resolve_target.
compiler::Target resolve_target_option(const std::string& name);

DeviceRun run_on_gl(const plan::Plan& plan, const runtime::Bindings& bindings, runtime::ImageSize size,
                    std::optional<bool> dither_override);

// A prepared scene drawn on the device: a clear, then each object's passes over its
// triangles (vertex arrays in clip space, its textures sampled as the scene says).
DeviceRun render_on_gl(const scene::PreparedScene& scene);

} // namespace passplan::cli
