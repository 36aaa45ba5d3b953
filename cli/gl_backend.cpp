#include "cli/gl_backend.hpp"

#include "gl/device.hpp"
#include "gl/device_target.hpp"
#include "gl/execute.hpp"
#include "scene/composite.hpp"
#include "support/diagnostic.hpp"
#include "support/json_document.hpp"

#include <memory>
#include <span>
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

namespace {

// The plan and geometry that draw a prepared scene on the device: the clear, then each
// object's passes over its triangles, with its copies to temporaries; a composed object group
// by group into the scratch framebuffer, copied to a texture that its composite pass draws
// into the framebuffer (docs/rendering.md, "Composed objects").
class SceneSteps {
public:
    explicit SceneSteps(const scene::PreparedScene& prepared) : prepared_(prepared), scene_(*prepared.scene) {
        plan_.target = prepared.target.name;
        plan_.rounding = prepared.rounding;
        plan_.framebuffer = scene_.format;
        plan_.depth_bits = scene_.depth_bits;
        plan_.stencil_bits = scene_.stencil_bits;
        plan::Clear clear;
        clear.color = scene_.clear.color;
        if (scene_.depth_bits > 0) clear.depth = scene_.clear.depth;
        if (scene_.stencil_bits > 0) clear.stencil = scene_.clear.stencil;
        plan_.steps.push_back(clear);
        for (std::size_t index = 0; index < prepared.objects.size(); ++index) add_object(index);
    }

    const plan::Plan& plan() const { return plan_; }
    const runtime::Bindings& bindings() const { return bindings_; }
    const gl::SceneGeometry& geometry() const { return geometry_; }

private:
    const scene::PreparedScene& prepared_;
    const scene::Scene& scene_;
    plan::Plan plan_;
    runtime::Bindings bindings_;
    gl::SceneGeometry geometry_;

    std::vector<gl::GlVertex> vertices(std::span<const scene::WindowTriangle> triangles) const {
        std::vector<gl::GlVertex> out;
        for (const scene::WindowTriangle& triangle : triangles)
            for (const raster::RasterVertex& vertex : triangle) out.push_back(clip_vertex(vertex, scene_.width, scene_.height));
        return out;
    }

    void add_step(plan::Step step, bool into_scratch) {
        if (into_scratch) geometry_.into_scratch.insert(plan_.steps.size());
        plan_.steps.push_back(std::move(step));
    }

    // `pass` of object `index` over `vertices`; textures are named per object (two objects may
    // sample one image differently), and a temporary is read at the window position.
    void add_pass(std::size_t index, plan::Pass pass, std::vector<gl::GlVertex> vertices, const raster::CullState& cull,
                  bool into_scratch) {
        const scene::PreparedObject& object = prepared_.objects[index];
        gl::PassGeometry pass_geometry;
        pass_geometry.vertices = std::move(vertices);
        pass_geometry.cull = cull;
        for (plan::TextureStage& stage : pass.stages) {
            if (stage.texture.empty()) {
                pass_geometry.unit_coordinate_set.push_back(0);
                continue;
            }
            const auto texture = object.textures.find(stage.texture);
            if (texture == object.textures.end()) { // a temporary, or the scratch buffer's copy
                if (stage.texture != scene::scratch_texture_name) stage.texture = temporary_name(index, stage.texture);
                pass_geometry.unit_coordinate_set.push_back(gl::window_position_set);
                continue;
            }
            const std::string name = "object " + std::to_string(index) + " " + stage.texture;
            stage.texture = name;
            pass_geometry.unit_coordinate_set.push_back(texture->second.coordinate_set);
            if (bindings_.textures.count(name)) continue;
            bindings_.textures[name] = *texture->second.texture;
            plan_.textures.push_back(name);
            gl::TextureSampling& sampling = geometry_.sampling[name];
            sampling.sampler = texture->second.sampler;
            if (raster::uses_mipmaps(texture->second.sampler.min_filter))
                sampling.mipmaps.assign(texture->second.levels.begin() + 1, texture->second.levels.end());
        }
        geometry_.passes[plan_.steps.size()] = std::move(pass_geometry);
        add_step(std::move(pass), into_scratch);
    }

    static std::string temporary_name(std::size_t index, const std::string& temporary) {
        return "object " + std::to_string(index) + " " + temporary;
    }

    // The object's passes and copies over `triangles`, in its plan's order.
    void add_passes_and_copies(std::size_t index, const std::vector<gl::GlVertex>& vertices,
                               const raster::CullState& cull, bool into_scratch) {
        const scene::PreparedObject& object = prepared_.objects[index];
        for (std::size_t pass_index = 0; pass_index <= object.passes.size(); ++pass_index) {
            for (const scene::ObjectCopy& copy : object.copies) {
                if (copy.before_pass != pass_index) continue;
                plan::Copy renamed = copy.copy;
                renamed.temporary = temporary_name(index, copy.copy.temporary);
                add_step(renamed, into_scratch);
            }
            if (pass_index < object.passes.size()) add_pass(index, object.passes[pass_index], vertices, cull, into_scratch);
        }
    }

    void add_object(std::size_t index) {
        const scene::PreparedObject& object = prepared_.objects[index];
        if (!object.composite) {
            // The culled triangles too, with GL_CULL_FACE on: the device decides their facing itself.
            std::vector<gl::GlVertex> all = vertices(object.triangles);
            const std::vector<gl::GlVertex> culled = vertices(object.culled_triangles);
            all.insert(all.end(), culled.begin(), culled.end());
            add_passes_and_copies(index, all, object.object->cull, false);
            return;
        }
        // Composed: the triangles drawn, group by group (culling has decided already).
        const std::span<const scene::WindowTriangle> triangles(object.triangles);
        for (std::size_t group = 0; group < object.groups.size(); ++group) {
            const std::size_t end = group + 1 < object.groups.size() ? object.groups[group + 1] : triangles.size();
            const std::vector<gl::GlVertex> group_vertices =
                vertices(triangles.subspan(object.groups[group], end - object.groups[group]));
            plan::Clear clear;
            clear.color = plan::Rgba8{0, 0, 0, 0};
            add_step(clear, true);
            add_passes_and_copies(index, group_vertices, raster::CullState{}, true);
            plan::Copy copy;
            copy.temporary = scene::scratch_texture_name;
            copy.format = scene::scratch_texture_format(scene_.format);
            add_step(copy, true);
            add_pass(index, *object.composite, group_vertices, raster::CullState{}, false);
        }
    }
};

} // namespace

DeviceRun render_on_gl(const scene::PreparedScene& prepared) {
    const SceneSteps steps(prepared);
    gl::Device& device = shared_device();
    gl::GlRun run = gl::execute_geometry_on_device(device, steps.plan(), steps.bindings(), prepared.scene->width,
                                                   prepared.scene->height, steps.geometry(), prepared.scene->dither);
    return DeviceRun{std::move(run.framebuffer), run.execute_ms, device_json(device, run.extensions_used)};
}

DeviceRun run_on_gl(const plan::Plan& plan, const runtime::Bindings& bindings, runtime::ImageSize size,
                    std::optional<bool> dither_override) {
    gl::Device& device = shared_device();
    gl::GlRun run = gl::execute_on_device(device, plan, bindings, size.width, size.height, dither_override);
    return DeviceRun{std::move(run.framebuffer), run.execute_ms, device_json(device, run.extensions_used)};
}

} // namespace passplan::cli
