// passplan render SCENE.json -o OUT.png [--report FILE] [--no-skip] [-q]: draws a scene
// through the 8-bit pipeline (scene/render.hpp), writes the image and, with --report, the
// skip counters, the timing and the error against the exact render of the same scene.

#include "cli/command_support.hpp"
#include "cli/commands.hpp"
#include "cli/gl_backend.hpp"
#include "cli/metrics_json.hpp"
#include "cli/report.hpp"
#include "raster/mipmap.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/image_io.hpp"
#include "runtime/measured_run.hpp"
#include "scene/exact_render.hpp"
#include "scene/prepare.hpp"
#include "scene/render.hpp"
#include "scene/scene_json.hpp"
#include "support/diagnostic.hpp"
#include "support/memory_limit.hpp"
#include "support/output_files.hpp"

#include <chrono>
#include <iostream>
#include <memory>
#include <set>

namespace passplan::cli {

namespace {

struct RenderCommandOptions {
    std::string scene;
    std::string output;
    std::string report;
    std::string backend = "emulator";
    bool no_skip = false;
    bool quiet = false;
};

nlohmann::ordered_json triangles_json(const scene::TriangleCounters& triangles) {
    nlohmann::ordered_json out;
    out["drawn"] = triangles.drawn;
    out["culled"] = triangles.culled;
    return out;
}

nlohmann::ordered_json fragments_json(const scene::FragmentCounters& fragments) {
    nlohmann::ordered_json out;
    out["rasterized"] = fragments.rasterized;
    out["shaded"] = fragments.shaded;
    out["early_z_rejected"] = fragments.early_z_rejected;
    out["written"] = fragments.written;
    out["tiles_rejected"] = fragments.tiles_rejected;
    return out;
}

nlohmann::ordered_json passes_json(const scene::PassCounters& passes) {
    nlohmann::ordered_json out;
    out["planned"] = passes.planned;
    out["run"] = passes.run;
    out["skipped"] = passes.skipped;
    out["folded"] = passes.folded;
    out["stages_planned"] = passes.stages_planned;
    out["stages_run"] = passes.stages_run;
    out["copies"] = passes.copies;
    out["composites"] = passes.composites;
    return out;
}

// What a render holds at once, worked out from the scene file before any texture is made:
// the textures whose size the scene gives (every mipmap level), the framebuffer with depth
// and stencil, the image read back and encoded, and with a report the exact render; once
// the objects are prepared, also the scratch buffer and the temporaries they draw through.
MemoryEstimate render_memory(const scene::Scene& scene, bool with_report, const scene::PreparedScene* prepared = nullptr) {
    const std::uint64_t pixels = std::uint64_t(scene.width) * std::uint64_t(scene.height);
    std::uint64_t texels = 0;
    for (const scene::SceneTexture& texture : scene.textures) {
        if (!texture.size) continue;
        const int levels = texture.has_mipmaps() ? raster::mipmap_level_count(texture.size->width, texture.size->height) : 1;
        for (int level = 0; level < levels; ++level) {
            const raster::LevelSize size = raster::mipmap_level_size(texture.size->width, texture.size->height, level);
            texels += std::uint64_t(size.width) * std::uint64_t(size.height);
        }
    }
    MemoryEstimate memory;
    memory.add(std::to_string(scene.textures.size()) + (scene.textures.size() == 1 ? " texture" : " textures"),
               texels * sizeof(plan::Rgba8));
    memory.add("the framebuffer", pixels * runtime::framebuffer_bytes_per_pixel(scene.format, scene.depth_bits, scene.stencil_bits));
    memory.add("the output image", pixels * 2 * sizeof(plan::Rgba8));
    if (with_report) memory.add("the exact render", pixels * 4 * sizeof(double));
    if (!prepared) return memory;
    std::set<std::pair<std::string, TextureFormat>> temporaries;
    bool composes = false;
    for (const scene::PreparedObject& object : prepared->objects) {
        composes = composes || object.composite.has_value();
        for (const scene::ObjectCopy& copy : object.copies) temporaries.emplace(copy.copy.temporary, copy.copy.format);
    }
    if (composes)
        memory.add("the scratch buffer",
                   pixels * (runtime::framebuffer_bytes_per_pixel(scene.format, 0, 0) + sizeof(plan::Rgba8)));
    memory.add(std::to_string(temporaries.size()) + (temporaries.size() == 1 ? " temporary" : " temporaries"),
               pixels * temporaries.size() * sizeof(plan::Rgba8));
    return memory;
}

// The fields every render report opens with.
nlohmann::ordered_json report_header(const RenderCommandOptions& options, const scene::Scene& scene,
                                     const scene::PreparedScene& prepared) {
    nlohmann::ordered_json report;
    report["scene"] = options.scene;
    report["size"] = std::to_string(scene.width) + "x" + std::to_string(scene.height);
    report["target"] = prepared.target.name;
    report["rounding"] = std::string(name_of(prepared.rounding));
    report["framebuffer"] = std::string(info(scene.format).name);
    return report;
}

// --backend gl: the scene drawn on the device; the image and the error as the emulator's
// report them, and the device in place of the counters (the device counts nothing).
void render_on_device(const RenderCommandOptions& options, const scene::Scene& scene, const scene::PreparedScene& prepared,
                      OutputFiles& outputs) {
    const DeviceRun run = render_on_gl(prepared);
    const runtime::Texture image = runtime::read_rgba8(run.framebuffer);
    outputs.add(options.output, runtime::encode_image(options.output, image.width, image.height, image.texels));
    if (!options.report.empty()) {
        const runtime::ImageF exact = scene::render_exact(prepared);
        nlohmann::ordered_json report = report_header(options, scene, prepared);
        report["backend"] = "gl";
        report["device"] = run.device;
        nlohmann::ordered_json timing;
        timing["render_ms"] = run.execute_ms;
        report["timing"] = timing;
        report["error"] = error_json(runtime::measure_error(run.framebuffer, exact));
        outputs.add(options.report, render_report(report, report_format_for(options.report), "passplan render " + options.scene));
    }
    outputs.commit();
    if (options.quiet) return;
    std::cout << "passplan render: " << options.scene << ": " << scene.width << "x" << scene.height << ", "
              << prepared.objects.size() << " objects on the GL device " << run.device["renderer"].get<std::string>()
              << " in " << run.execute_ms << " ms\n";
    std::cout << "wrote " << options.output << "\n";
    if (!options.report.empty()) std::cout << "wrote " << options.report << "\n";
}


void run_render(const RenderCommandOptions& options) {
    const scene::Scene scene = scene::load_scene_file(options.scene);
    check_memory(render_memory(scene, !options.report.empty()), "rendering " + options.scene);
    const scene::PreparedScene prepared = scene::prepare_scene(scene);
    check_memory(render_memory(scene, !options.report.empty(), &prepared), "rendering " + options.scene);
    for (const std::string& path : {options.output, options.report})
        if (!path.empty()) OutputFiles::check_destination(path);
    OutputFiles outputs;
    if (options.backend == "gl") {
        render_on_device(options, scene, prepared, outputs);
        return;
    }
    scene::RenderOptions render_options;
    render_options.skip = !options.no_skip;
    const auto start = std::chrono::steady_clock::now();
    const scene::RenderResult result = scene::render_scene(prepared, render_options);
    const double render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    const runtime::Texture image = runtime::read_rgba8(result.framebuffer);
    outputs.add(options.output, runtime::encode_image(options.output, image.width, image.height, image.texels));
    const scene::RenderCounters& counters = result.counters;
    const double visible = double(std::max<std::uint64_t>(counters.visible_pixels, 1));
    auto print_summary = [&] {
        if (options.quiet) return;
        std::cout << "passplan render: " << options.scene << ": " << scene.width << "x" << scene.height << ", "
                  << prepared.objects.size() << " objects, " << counters.passes.run << " of " << counters.passes.planned
                  << " passes run, " << counters.fragments.shaded << " fragments shaded of "
                  << counters.fragments.rasterized << " rasterized (" << double(counters.fragments.shaded) / visible
                  << " per visible pixel)\n";
        std::cout << "wrote " << options.output << "\n";
    };
    if (options.report.empty()) {
        outputs.commit();
        print_summary();
        return;
    }

    const runtime::ImageF exact = scene::render_exact(prepared);
    const runtime::ErrorMetrics metrics = runtime::measure_error(result.framebuffer, exact);
    nlohmann::ordered_json report = report_header(options, scene, prepared);
    report["skip"] = render_options.skip;
    report["triangles"] = triangles_json(counters.triangles);
    report["fragments"] = fragments_json(counters.fragments);
    report["passes"] = passes_json(counters.passes);
    // Each copy a later pass reads (a plan's copy to a temporary, a composed group's scratch
    // buffer) and the read-back.
    report["sync_points"] = plan::sync_points_of(counters.passes.copies);
    nlohmann::ordered_json buffers;
    buffers["allocated"] = counters.buffers_allocated.size();
    buffers["names"] = counters.buffers_allocated;
    buffers["clears_elided"] = counters.clears_elided;
    report["buffers"] = buffers;
    report["visible_pixels"] = counters.visible_pixels;
    report["shaded_per_visible_pixel"] = double(counters.fragments.shaded) / visible;
    nlohmann::ordered_json objects = nlohmann::ordered_json::array();
    for (const scene::ObjectCounters& object : counters.objects) {
        nlohmann::ordered_json entry;
        entry["name"] = object.name;
        entry["triangles"] = triangles_json(object.triangles);
        entry["fragments"] = fragments_json(object.fragments);
        entry["passes"] = passes_json(object.passes);
        objects.push_back(entry);
    }
    report["objects"] = objects;
    nlohmann::ordered_json timing;
    timing["render_ms"] = render_ms;
    report["timing"] = timing;
    report["error"] = error_json(metrics);
    outputs.add(options.report, render_report(report, report_format_for(options.report), "passplan render " + options.scene));
    outputs.commit();
    print_summary();
    if (!options.quiet) std::cout << "wrote " << options.report << "\n";
}


} // namespace

void add_render_command(CLI::App& app) {
    auto options = std::make_shared<RenderCommandOptions>();
    CLI::App* command = app.add_subcommand("render", "Render a scene file through the 8-bit pipeline");
    command->add_option("scene", options->scene, "The scene FILE.json (docs/scene-format.md)")->required();
    command->add_option("-o,--output", options->output, "The image to write (.png, .ppm, …)")->required();
    command->add_option("--report", options->report, "Write counters, timing and error: FILE.json, FILE.html, or text");
    command->add_flag("--no-skip", options->no_skip, "Draw everything: no early depth, tile rejection or specialization");
    add_backend_option(command, options->backend);
    add_threads_option(command);
    command->add_flag("-q,--quiet", options->quiet, "Print nothing on success");
    command->callback([options] { run_render(*options); });
}

} // namespace passplan::cli
