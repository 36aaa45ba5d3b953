#include "cli/gl_backend.hpp"

#include "gl/device.hpp"
#include "gl/device_target.hpp"
#include "gl/execute.hpp"
#include "support/diagnostic.hpp"
#include "support/json_document.hpp"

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

namespace {

nlohmann::ordered_json device_json(const gl::Device& device, const std::vector<std::string>& extensions_used) {
    const gl::DeviceInfo& info = device.info();
    nlohmann::ordered_json json;
    json["platform"] = info.platform;
    json["vendor"] = info.vendor;
    json["renderer"] = info.renderer;
    json["version"] = info.version;
    json["texture_units"] = info.texture_units;
    json["extensions_used"] = extensions_used;
    return json;
}

// A window-space vertex (pixels, y down, depth in [0,1], clip w) in clip coordinates.
gl::GlVertex clip_vertex(const raster::RasterVertex& vertex, int width, int height) {
    gl::GlVertex out{};
    const double w = vertex.w;
    const double x = 2 * vertex.x / width - 1, y = 1 - 2 * vertex.y / height, z = 2 * vertex.z - 1;
    const double position[4] = {x * w, y * w, z * w, w};
    for (int k = 0; k < 4; ++k) {
        out.position[k] = float(position[k]);
        out.colour[k] = float(vertex.color[std::size_t(k)]);
    }
    for (std::size_t set = 0; set < 4; ++set)
        for (std::size_t k = 0; k < 2; ++k) out.texcoord[set][k] = float(vertex.texcoord[set][k]);
    return out;
}

} // namespace

DeviceRun render_on_gl(const scene::PreparedScene& prepared) {
    const scene::Scene& scene = *prepared.scene;
    plan::Plan plan;
    plan.target = prepared.target.name;
    plan.rounding = prepared.rounding;
    plan.framebuffer = scene.format;
    plan.depth_bits = scene.depth_bits;
    plan.stencil_bits = scene.stencil_bits;
    plan::Clear clear;
    clear.color = scene.clear.color;
    if (scene.depth_bits > 0) clear.depth = scene.clear.depth;
    if (scene.stencil_bits > 0) clear.stencil = scene.clear.stencil;
    plan.steps.push_back(clear);
    runtime::Bindings bindings;
    gl::SceneGeometry geometry;
    for (std::size_t index = 0; index < prepared.objects.size(); ++index) {
        const scene::PreparedObject& object = prepared.objects[index];
        if (object.composite || !object.copies.empty())
            throw InputError(object.object->material_where + ": --backend gl draws an object's passes straight into the "
                             "framebuffer, but object '" + object.object->name + "' needs " +
                             (object.composite ? "a scratch buffer to compose its passes in"
                                               : "temporary textures read at the window position") +
                             " (docs/rendering.md); render it with the emulator");
        // The culled triangles too, with GL_CULL_FACE on: the device decides their facing itself.
        std::vector<gl::GlVertex> vertices;
        for (const auto* triangles : {&object.triangles, &object.culled_triangles})
            for (const scene::WindowTriangle& triangle : *triangles)
                for (const raster::RasterVertex& vertex : triangle)
                    vertices.push_back(clip_vertex(vertex, scene.width, scene.height));
        for (plan::Pass pass : object.passes) {
            gl::PassGeometry pass_geometry;
            pass_geometry.vertices = vertices;
            pass_geometry.cull = object.object->cull;
            for (plan::TextureStage& stage : pass.stages) {
                if (stage.texture.empty()) {
                    pass_geometry.unit_coordinate_set.push_back(0);
                    continue;
                }
                // Textures are named per object: two objects may sample one image differently.
                const scene::ObjectTexture& texture = object.textures.at(stage.texture);
                const std::string name = "object " + std::to_string(index) + " " + stage.texture;
                stage.texture = name;
                pass_geometry.unit_coordinate_set.push_back(texture.coordinate_set);
                if (bindings.textures.count(name)) continue;
                bindings.textures[name] = *texture.texture;
                plan.textures.push_back(name);
                gl::TextureSampling& sampling = geometry.sampling[name];
                sampling.sampler = texture.sampler;
                if (raster::uses_mipmaps(texture.sampler.min_filter))
                    sampling.mipmaps.assign(texture.levels.begin() + 1, texture.levels.end());
            }
            geometry.passes[plan.steps.size()] = std::move(pass_geometry);
            plan.steps.push_back(std::move(pass));
        }
    }
    gl::Device& device = shared_device();
    gl::GlRun run = gl::execute_geometry_on_device(device, plan, bindings, scene.width, scene.height, geometry, scene.dither);
    return DeviceRun{std::move(run.framebuffer), run.execute_ms, device_json(device, run.extensions_used)};
}

DeviceRun run_on_gl(const plan::Plan& plan, const runtime::Bindings& bindings, runtime::ImageSize size,
                    std::optional<bool> dither_override) {
    gl::Device& device = shared_device();
    gl::GlRun run = gl::execute_on_device(device, plan, bindings, size.width, size.height, dither_override);
    return DeviceRun{std::move(run.framebuffer), run.execute_ms, device_json(device, run.extensions_used)};
}

} // namespace passplan::cli
