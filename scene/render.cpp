#include "scene/render.hpp"

#include "raster/sampler.hpp"
#include "runtime/fragment_ops.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/pass_program.hpp"
#include "scene/depth_tiles.hpp"
#include "scene/specialize.hpp"
#include "support/diagnostic.hpp"
#include "support/thread_pool.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

namespace passplan::scene {

FragmentCounters& FragmentCounters::operator+=(const FragmentCounters& other) {
    rasterized += other.rasterized;
    shaded += other.shaded;
    early_z_rejected += other.early_z_rejected;
    written += other.written;
    tiles_rejected += other.tiles_rejected;
    return *this;
}

TriangleCounters& TriangleCounters::operator+=(const TriangleCounters& other) {
    drawn += other.drawn;
    culled += other.culled;
    return *this;
}

namespace {

using raster::FragmentSpan;
using raster::RasterVertex;

bool uses_depth(const PreparedScene& scene) {
    for (const PreparedObject& object : scene.objects)
        for (const plan::Pass& pass : object.passes)
            if (pass.depth.enabled) return true;
    return false;
}

bool uses_stencil(const PreparedScene& scene) {
    for (const PreparedObject& object : scene.objects)
        for (const plan::Pass& pass : object.passes)
            if (pass.stencil.enabled) return true;
    return false;
}

raster::RasterOptions raster_options(const PreparedObject& object, const plan::Pass& pass,
                                      const runtime::Framebuffer& framebuffer) {
    raster::RasterOptions options;
    options.region = raster::RasterRegion{0, 0, framebuffer.width, framebuffer.height};
    options.depth_bits = framebuffer.depth_bits;
    options.offset = raster::PolygonOffset{pass.depth.offset_factor, pass.depth.offset_units};
    options.coordinate_sets = object.coordinate_sets;
    options.derivatives = object.needs_derivatives;
    return options;
}

// Conservative depth codes of a triangle's fragments, or empty when its polygon offset
// depends on the slope (tile rejection then leaves it alone).
std::optional<std::pair<std::uint32_t, std::uint32_t>> depth_code_range(const WindowTriangle& triangle,
                                                                         const plan::Pass& pass, int bits) {
    if (pass.depth.offset_factor != 0.0) return std::nullopt;
    const double offset = pass.depth.offset_units / double(runtime::code_max(bits));
    double low = 1.0, high = 0.0;
    for (const RasterVertex& vertex : triangle) {
        low = std::min(low, vertex.z);
        high = std::max(high, vertex.z);
    }
    // One code of slack each way covers the rounding of interpolated depths.
    const std::uint32_t code_low = runtime::depth_code(low + offset, bits);
    const std::uint32_t code_high = runtime::depth_code(high + offset, bits);
    return std::make_pair(code_low == 0 ? 0u : code_low - 1, std::min(code_high + 1, runtime::code_max(bits)));
}

// Whether a pass's hidden fragments have no effect at all, so they may be skipped unseen.
bool hidden_fragments_inert(const plan::Pass& pass) {
    if (!pass.depth.enabled) return false;
    if (!pass.stencil.enabled) return true;
    return pass.stencil.depth_fail == StencilOp::Keep;
}

std::uint8_t unit_code(double value) { return std::uint8_t(std::floor(std::clamp(value, 0.0, 1.0) * 255.0 + 0.5)); }

// Everything one pass needs to shade a span of fragments.
struct PassInputs {
    struct Unit {
        const ObjectTexture* texture = nullptr;
        std::optional<plan::Rgba8> constant; // a constant texture: never sampled
    };
    std::vector<Unit> units;
    bool interpolated_primary = false; // else `primary` everywhere
    plan::Rgba8 primary{255, 255, 255, 255};
};

void fill_lanes(runtime::Lanes& lanes, plan::Rgba8 value, int count) {
    for (int channel = 0; channel < 4; ++channel)
        std::fill_n(lanes.channel[channel], count, std::uint16_t(value[std::size_t(channel)]));
}

// λ of each fragment for `texture`, from the derivatives of its coordinate set.
void level_of_detail_lanes(const ObjectTexture& texture, const FragmentSpan& fragments, int count, double* out) {
    const int set = texture.coordinate_set;
    for (int i = 0; i < count; ++i)
        out[i] = raster::level_of_detail(texture.texture->width, texture.texture->height, fragments.ds_dx[set][i],
                                         fragments.ds_dy[set][i], fragments.dt_dx[set][i], fragments.dt_dy[set][i]);
}

void load_inputs(const PassInputs& inputs, const FragmentSpan& fragments, runtime::SpanState& span, bool all_alive) {
    for (std::size_t unit = 0; unit < inputs.units.size(); ++unit) {
        const PassInputs::Unit& input = inputs.units[unit];
        if (!input.texture) continue;
        runtime::Lanes& lanes = span.texel[unit];
        if (input.constant) {
            fill_lanes(lanes, *input.constant, span.count);
            continue;
        }
        const ObjectTexture& texture = *input.texture;
        const int set = texture.coordinate_set;
        const double* s = fragments.s[set];
        const double* t = fragments.t[set];
        const double* lambda = nullptr;
        double lambdas[runtime::span_capacity];
        if (raster::needs_level_of_detail(texture.sampler)) {
            level_of_detail_lanes(texture, fragments, span.count, lambdas);
            lambda = lambdas;
        }
        if (all_alive) {
            raster::sample_span(texture.levels, texture.sampler, s, t, lambda, span.count, lanes);
            continue;
        }
        for (int i = 0; i < span.count; ++i) {
            if (!span.alive[i]) continue;
            const plan::Rgba8 texel =
                raster::sample(texture.levels, texture.sampler, s[i], t[i], lambda ? lambda[i] : -HUGE_VAL);
            for (int channel = 0; channel < 4; ++channel) lanes.channel[channel][i] = texel[std::size_t(channel)];
        }
    }
    if (inputs.interpolated_primary) {
        for (int channel = 0; channel < 4; ++channel)
            for (int i = 0; i < span.count; ++i) span.primary.channel[channel][i] = unit_code(fragments.color[channel][i]);
    } else {
        fill_lanes(span.primary, inputs.primary, span.count);
    }
}

// What the first object's first pass leaves of the clears: whether it writes every pixel
// (the colour clear is then dead) and whether it covers each exactly once with every
// fragment passing (the depth clear too, with the test made ALWAYS).
struct ClearElision {
    bool color = false;
    bool depth = false;
};

ClearElision find_clear_elision(const PreparedScene& prepared, const runtime::Framebuffer& framebuffer,
                                std::uint32_t clear_depth) {
    ClearElision elision;
    if (prepared.objects.empty()) return elision;
    const PreparedObject& object = prepared.objects.front();
    const plan::Pass& pass = object.passes.front();
    const bool writes_everything = !pass.blend.enabled && !pass.alpha_test.enabled && !pass.stencil.enabled &&
                                   !pass.logic_op && pass.color_mask == std::array<bool, 4>{true, true, true, true};
    if (!writes_everything) return elision;
    std::vector<std::uint8_t> coverage(std::size_t(framebuffer.width) * std::size_t(framebuffer.height), 0);
    bool all_pass = true;
    const bool depth_test = pass.depth.enabled && framebuffer.depth_bits > 0;
    const raster::RasterOptions options = raster_options(object, pass, framebuffer);
    for (const WindowTriangle& triangle : object.triangles) {
        raster::rasterize_triangle(triangle[0], triangle[1], triangle[2], options, [&](const FragmentSpan& fragments) {
            for (int i = 0; i < fragments.count; ++i) {
                std::uint8_t& covered = coverage[std::size_t(fragments.row) * std::size_t(framebuffer.width) +
                                                 std::size_t(fragments.x + i)];
                covered = std::uint8_t(std::min(covered + 1, 2));
                if (depth_test && !runtime::compare(pass.depth.function, fragments.depth[i], clear_depth))
                    all_pass = false;
            }
        });
    }
    const bool covered = std::all_of(coverage.begin(), coverage.end(), [](std::uint8_t c) { return c >= 1; });
    const bool once = std::all_of(coverage.begin(), coverage.end(), [](std::uint8_t c) { return c == 1; });
    elision.color = covered && all_pass;
    elision.depth = elision.color && once && depth_test && pass.depth.write;
    return elision;
}

class SceneRenderer {
public:
    SceneRenderer(const PreparedScene& prepared, const RenderOptions& options)
        : prepared_(prepared), scene_(*prepared.scene), options_(options) {}

    RenderResult render() {
        RenderResult result;
        RenderCounters& counters = result.counters;
        const bool need_depth = !options_.skip || uses_depth(prepared_);
        const bool need_stencil = !options_.skip || uses_stencil(prepared_);
        const int depth_bits = need_depth ? scene_.depth_bits : 0;
        const int stencil_bits = need_stencil ? scene_.stencil_bits : 0;
        result.framebuffer = runtime::make_framebuffer(scene_.width, scene_.height, scene_.format, depth_bits, stencil_bits);
        runtime::Framebuffer& framebuffer = result.framebuffer;
        counters.buffers_allocated.push_back("color");
        if (depth_bits > 0) counters.buffers_allocated.push_back("depth");
        if (stencil_bits > 0) counters.buffers_allocated.push_back("stencil");

        plan::Clear clear;
        clear.color = scene_.clear.color;
        if (depth_bits > 0) clear.depth = scene_.clear.depth;
        if (stencil_bits > 0) clear.stencil = scene_.clear.stencil;
        ClearElision elision;
        if (options_.skip) elision = find_clear_elision(prepared_, framebuffer, runtime::depth_code(scene_.clear.depth, std::max(depth_bits, 1)));
        if (elision.color) {
            clear.color.reset();
            counters.clears_elided.push_back("color");
        }
        if (elision.depth) {
            clear.depth.reset();
            counters.clears_elided.push_back("depth");
        }
        if (clear.color || clear.depth || clear.stencil)
            runtime::clear_framebuffer(framebuffer, clear, prepared_.rounding, scene_.dither);

        std::unique_ptr<DepthTiles> tiles;
        if (options_.skip && depth_bits > 0) tiles = std::make_unique<DepthTiles>(framebuffer);
        std::vector<std::uint8_t> visible(std::size_t(scene_.width) * std::size_t(scene_.height), 0);

        // What to draw, in order: each object's passes after specialization, compiled once.
        std::vector<std::unique_ptr<DrawItem>> items;
        for (std::size_t index = 0; index < prepared_.objects.size(); ++index) {
            const PreparedObject& object = prepared_.objects[index];
            ObjectCounters object_counters;
            object_counters.name = object.object->name;
            object_counters.triangles = {object.triangles.size(), object.culled_triangles.size()};
            counters.triangles += object_counters.triangles;
            const ConstantInputs constants = constant_inputs(object);
            const std::map<std::string, TextureFormat> formats = base_formats(object);
            for (std::size_t pass_index = 0; pass_index < object.passes.size(); ++pass_index) {
                plan::Pass pass = object.passes[pass_index];
                ++object_counters.passes.planned;
                object_counters.passes.stages_planned += int(pass.stages.size());
                if (index == 0 && pass_index == 0 && elision.depth) pass.depth.function = CompareFunction::Always;
                if (options_.skip) {
                    if (auto folded = fold_constant_pass(pass, constants, prepared_.rounding)) {
                        if (pass_index > 0 && pass_is_identity(*folded, scene_.format, prepared_.rounding)) {
                            ++object_counters.passes.skipped;
                            continue;
                        }
                        pass = std::move(*folded);
                        ++object_counters.passes.folded;
                    } else {
                        pass = drop_constant_units(pass, constants, formats, prepared_.rounding);
                    }
                }
                ++object_counters.passes.run;
                object_counters.passes.stages_run += int(pass.stages.size());
                items.push_back(make_item(index, std::move(pass), int(pass_index) + 1, constants, framebuffer, tiles.get()));
            }
            counters.passes.planned += object_counters.passes.planned;
            counters.passes.run += object_counters.passes.run;
            counters.passes.skipped += object_counters.passes.skipped;
            counters.passes.folded += object_counters.passes.folded;
            counters.passes.stages_planned += object_counters.passes.stages_planned;
            counters.passes.stages_run += object_counters.passes.stages_run;
            counters.objects.push_back(std::move(object_counters));
        }

        // Bands of rows, whole depth tiles each, run every item in order on any thread: a
        // fragment's history is its pixel's alone, so the bytes do not depend on the bands.
        // A band is one row of depth tiles whatever the thread count, so that the counts (a
        // triangle is set up and tile-tested per band) do not depend on it either.
        ThreadPool& pool = shared_pool(resolved_thread_count(options_.threads));
        constexpr int band_rows = DepthTiles::tile_size;
        const std::size_t band_count = std::size_t((scene_.height + band_rows - 1) / band_rows);
        struct Worker {
            std::unique_ptr<runtime::SpanState> span = std::make_unique<runtime::SpanState>();
            std::vector<FragmentCounters> objects;
        };
        std::vector<Worker> workers(std::size_t(pool.size()));
        for (Worker& worker : workers) worker.objects.resize(prepared_.objects.size());
        pool.parallel_for(band_count, [&](std::size_t band, int worker_index) {
            Worker& worker = workers[std::size_t(worker_index)];
            const int y0 = int(band) * band_rows, y1 = std::min(y0 + band_rows, scene_.height);
            for (const auto& item : items)
                draw_pass(*item, y0, y1, framebuffer, tiles.get(), visible, *worker.span,
                          worker.objects[item->object]);
        });
        for (std::size_t index = 0; index < prepared_.objects.size(); ++index) {
            for (const Worker& worker : workers) counters.objects[index].fragments += worker.objects[index];
            counters.fragments += counters.objects[index].fragments;
        }
        counters.visible_pixels = std::uint64_t(std::count(visible.begin(), visible.end(), std::uint8_t(1)));
        return result;
    }

private:
    // What the object's passes may treat as constant: GL's current colour, white, for a
    // material that never reads `color` (the colour it was compiled for); with skipping also
    // constant textures and a vertex colour that is one value everywhere.
    ConstantInputs constant_inputs(const PreparedObject& object) const {
        ConstantInputs constants;
        if (!object.compiled.plan.uses_primary_color) constants.primary = plan::Rgba8{255, 255, 255, 255};
        if (!options_.skip) return constants;
        if (object.constant_color) constants.primary = object.constant_color;
        for (const auto& [name, texture] : object.textures)
            if (texture.constant) constants.textures[name] = texture.texture;
        return constants;
    }

    static PassInputs pass_inputs(const PreparedObject& object, const plan::Pass& pass, const ConstantInputs& constants) {
        PassInputs inputs;
        for (const plan::TextureStage& stage : pass.stages) {
            PassInputs::Unit unit;
            if (!stage.texture.empty()) {
                const auto found = object.textures.find(stage.texture);
                if (found == object.textures.end())
                    throw InputError(object.object->material_where + ": no texture bound to '" + stage.texture + "'");
                unit.texture = &found->second;
                if (constants.textures.contains(stage.texture)) unit.constant = found->second.constant;
            }
            inputs.units.push_back(unit);
        }
        inputs.interpolated_primary = !constants.primary;
        if (constants.primary) inputs.primary = *constants.primary;
        return inputs;
    }

    static std::map<std::string, TextureFormat> base_formats(const PreparedObject& object) {
        std::map<std::string, TextureFormat> formats;
        for (const auto& [name, texture] : object.textures) formats[name] = texture.texture->base_format;
        return formats;
    }

    // One pass of one object, compiled for the span pipeline.
    struct DrawItem {
        std::size_t object = 0;
        plan::Pass pass;
        PassInputs inputs;
        std::unique_ptr<runtime::PassProgram> program;
        raster::RasterOptions raster;
        bool writes_depth = false;
        bool reject_tiles = false;
    };

    std::unique_ptr<DrawItem> make_item(std::size_t index, plan::Pass pass, int pass_number,
                                        const ConstantInputs& constants, runtime::Framebuffer& framebuffer,
                                        const DepthTiles* tiles) const {
        const PreparedObject& object = prepared_.objects[index];
        auto item = std::make_unique<DrawItem>();
        item->object = index;
        item->pass = std::move(pass);
        item->inputs = pass_inputs(object, item->pass, constants);
        const runtime::TextureLookup find_texture = [&](const std::string& name) -> const runtime::Texture& {
            return *object.textures.at(name).texture;
        };
        runtime::PassProgramOptions program_options;
        program_options.model = prepared_.rounding;
        program_options.dither = item->pass.dither;
        program_options.fast_paths = false;
        program_options.inputs = runtime::FragmentInputs::External;
        program_options.early_tests = options_.skip;
        item->program = std::make_unique<runtime::PassProgram>(object.compiled.plan, item->pass, pass_number,
                                                               find_texture, runtime::Bindings{}, framebuffer,
                                                               program_options);
        item->raster = raster_options(object, item->pass, framebuffer);
        item->writes_depth = item->pass.depth.enabled && item->pass.depth.write && framebuffer.depth_bits > 0;
        item->reject_tiles = tiles && hidden_fragments_inert(item->pass) && framebuffer.depth_bits > 0;
        return item;
    }

    // Draws `item` over rows [y0, y1), which are whole depth tiles.
    void draw_pass(const DrawItem& item, int y0, int y1, runtime::Framebuffer& framebuffer, DepthTiles* tiles,
                   std::vector<std::uint8_t>& visible, runtime::SpanState& span, FragmentCounters& counters) const {
        const PreparedObject& object = prepared_.objects[item.object];
        const plan::Pass& pass = item.pass;
        const runtime::PassProgram& program = *item.program;
        auto shade = [&](const FragmentSpan& fragments) {
            span.row = fragments.row;
            span.x = fragments.x;
            span.count = fragments.count;
            span.window_y = framebuffer.height - 1 - fragments.row;
            span.first_pixel = std::size_t(fragments.row) * std::size_t(framebuffer.width) + std::size_t(fragments.x);
            std::memset(span.alive, 1, std::size_t(span.count));
            std::memcpy(span.fragment_depth, fragments.depth, sizeof(std::uint32_t) * std::size_t(span.count));
            if (pass.fog) std::memcpy(span.fog_coordinate, fragments.w, sizeof(double) * std::size_t(span.count));
            counters.rasterized += std::uint64_t(span.count);
            int alive = span.count;
            if (program.tests_first()) {
                program.run_tests(span);
                alive = int(std::count(span.alive, span.alive + span.count, std::uint8_t(1)));
                counters.early_z_rejected += std::uint64_t(span.count - alive);
                if (alive == 0) return;
            }
            load_inputs(item.inputs, fragments, span, alive == span.count);
            program.run(span);
            counters.shaded += std::uint64_t(alive);
            for (int i = 0; i < span.count; ++i) {
                if (!span.alive[i]) continue;
                ++counters.written;
                visible[span.first_pixel + std::size_t(i)] = 1;
            }
            if (tiles && item.writes_depth) tiles->mark_written(span.row, span.x, span.x + span.count);
        };

        raster::RasterOptions options = item.raster;
        options.region.y0 = std::max(options.region.y0, y0);
        options.region.y1 = std::min(options.region.y1, y1);
        if (options.region.empty()) return;
        for (const WindowTriangle& triangle : object.triangles) {
            const auto range = item.reject_tiles ? depth_code_range(triangle, pass, framebuffer.depth_bits) : std::nullopt;
            if (!range) {
                raster::rasterize_triangle(triangle[0], triangle[1], triangle[2], options, shade);
                continue;
            }
            const raster::RasterRegion bounds =
                raster::triangle_bounds(triangle[0], triangle[1], triangle[2], options.region);
            if (bounds.x1 <= bounds.x0 || bounds.y1 <= bounds.y0) continue;
            constexpr int size = DepthTiles::tile_size;
            for (int row = bounds.y0 / size; row <= (bounds.y1 - 1) / size; ++row) {
                for (int column = bounds.x0 / size; column <= (bounds.x1 - 1) / size; ++column) {
                    if (tiles->all_fail(column, row, pass.depth.function, range->first, range->second)) {
                        ++counters.tiles_rejected;
                        continue;
                    }
                    raster::RasterOptions tile = options;
                    tile.region = raster::RasterRegion{std::max(column * size, bounds.x0), std::max(row * size, bounds.y0),
                                                        std::min((column + 1) * size, bounds.x1),
                                                        std::min((row + 1) * size, bounds.y1)};
                    raster::rasterize_triangle(triangle[0], triangle[1], triangle[2], tile, shade);
                }
            }
        }
    }

    const PreparedScene& prepared_;
    const Scene& scene_;
    RenderOptions options_;
};

} // namespace

RenderResult render_scene(const PreparedScene& scene, const RenderOptions& options) {
    return SceneRenderer(scene, options).render();
}

} // namespace passplan::scene
