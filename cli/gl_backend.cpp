#include "cli/gl_backend.hpp"

#include "gl/device.hpp"
#include "gl/device_target.hpp"
#include "support/json_document.hpp"
#include "gl/execute.hpp"
#include "support/diagnostic.hpp"

#include <memory>
#include <stdexcept>

namespace passplan::cli {

void add_backend_option(CLI::App* command, std::string& backend) {
    command->add_option("--backend", backend, "Execute on the emulator or on the GL ES 1.1 device through EGL (gl)")
        ->check(CLI::IsMember({"emulator", "gl"}))
        ->capture_default_str();
}

namespace {

// One device a program, opened on first use: a bench runs many plans on it.
gl::Device& shared_device() {
    static std::unique_ptr<gl::Device> device;
    if (!device) {
        try {
            device = std::make_unique<gl::Device>();
        } catch (const std::runtime_error& error) {
            if (dynamic_cast<const InputError*>(&error)) throw;
            throw InputError(std::string("--backend gl: ") + error.what());
        }
    }
    return *device;
}

} // namespace

std::string device_target_text() { return gl::device_target_json(shared_device(), "gl"); }

compiler::Target device_target() {
    return compiler::load_target(JsonDocument(device_target_text(), "the GL device's target"));
}

compiler::Target resolve_target_option(const std::string& name) {
    return name == "gl" ? device_target() : compiler::resolve_target(name);
}

DeviceRun run_on_gl(const plan::Plan& plan, const runtime::Bindings& bindings, runtime::ImageSize size,
                    std::optional<bool> dither_override) {
    gl::Device* device = &shared_device();
    gl::GlRun run = gl::execute_on_device(*device, plan, bindings, size.width, size.height, dither_override);
    DeviceRun result{std::move(run.framebuffer), run.execute_ms, {}};
    const gl::DeviceInfo& info = device->info();
    result.device["platform"] = info.platform;
    result.device["vendor"] = info.vendor;
    result.device["renderer"] = info.renderer;
    result.device["version"] = info.version;
    result.device["texture_units"] = info.texture_units;
    result.device["extensions_used"] = run.extensions_used;
    return result;
}

} // namespace passplan::cli
