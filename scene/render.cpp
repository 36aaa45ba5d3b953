#include "scene/render.hpp"

#include "runtime/fragment_ops.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/pass_program.hpp"
#include "scene/composite.hpp"
#include "scene/depth_tiles.hpp"
#include "scene/fragment_inputs.hpp"
#include "scene/specialize.hpp"
#include "support/diagnostic.hpp"
#include "support/thread_pool.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <span>
#include <variant>

namespace passplan::scene {

FragmentCounters& FragmentCounters::operator+=(const FragmentCounters& other) {
    rasterized += other.rasterized;
    shaded += other.shaded;
    early_z_rejected += other.early_z_rejected;
    written += other.written;
    tiles_rejected += other.tiles_rejected;
    return *this;
}

PassCounters& PassCounters::operator+=(const PassCounters& other) {
    planned += other.planned;
    run += other.run;
    skipped += other.skipped;
    folded += other.folded;
    stages_planned += other.stages_planned;
    stages_run += other.stages_run;
    copies += other.copies;
    composites += other.composites;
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

// Whether some pass of the scene's, composite passes included, satisfies `uses`.
template <class Uses> bool any_pass(const PreparedScene& scene, const Uses& uses) {
    for (const PreparedObject& object : scene.objects) {
        if (object.composite && uses(*object.composite)) return true;
        for (const plan::Pass& pass : object.passes)
            if (uses(pass)) return true;
    }
    return false;
}

bool uses_depth(const PreparedScene& scene) {
    return any_pass(scene, [](const plan::Pass& pass) { return pass.depth.enabled; });
}

bool uses_stencil(const PreparedScene& scene) {
    return any_pass(scene, [](const plan::Pass& pass) { return pass.stencil.enabled; });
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
    if (object.composite) return elision; // its first pass draws into the scratch buffer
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

        // The scratch buffer and its texture, for composed objects (scene/composite.hpp).
        const bool composes = std::any_of(prepared_.objects.begin(), prepared_.objects.end(),
                                          [](const PreparedObject& object) { return object.composite.has_value(); });
        if (composes) {
            scratch_ = runtime::make_framebuffer(scene_.width, scene_.height, scene_.format);
            scratch_texture_ = runtime::copy_to_texture(scratch_, scratch_texture_format(scene_.format),
                                                        prepared_.rounding, scratch_texture_name);
            counters.buffers_allocated.push_back("scratch");
        }

        // What to draw, in order: each object's passes after specialization, compiled once.
        std::vector<Item> items;
        for (std::size_t index = 0; index < prepared_.objects.size(); ++index) {
            ObjectCounters object_counters = add_object_items(index, framebuffer, tiles.get(), elision, items);
            counters.triangles += object_counters.triangles;
            counters.passes += object_counters.passes;
            counters.objects.push_back(std::move(object_counters));
        }
        for (const auto& [key, texture] : temporaries_) counters.buffers_allocated.push_back("temporary " + key.first);

        // Bands of rows, whole depth tiles each, run every item in order on any thread: a
        // fragment's history is its pixel's alone, so the bytes do not depend on the bands.
        // A band is one row of depth tiles whatever the thread count, so that the counts (a
        // triangle is set up and tile-tested per band) do not depend on it either.
        ThreadPool& pool = shared_pool(resolved_thread_count(options_.threads));
        constexpr int band_rows = DepthTiles::tile_size;
        const std::size_t band_count = std::size_t((scene_.height + band_rows - 1) / band_rows);
        struct Worker {
            std::vector<FragmentCounters> objects;
        };
        std::vector<Worker> workers(std::size_t(pool.size()));
        for (Worker& worker : workers) worker.objects.resize(prepared_.objects.size());
        pool.parallel_for(band_count, [&](std::size_t band, int worker_index) {
            Worker& worker = workers[std::size_t(worker_index)];
            const int y0 = int(band) * band_rows, y1 = std::min(y0 + band_rows, scene_.height);
            for (const Item& item : items) {
                if (const auto* draw = std::get_if<DrawItem>(&item)) {
                    const runtime::SpanLease lease;
                    draw_pass(*draw, y0, y1, framebuffer, tiles.get(), visible, lease.span(),
                              worker.objects[draw->pass->object]);
                } else if (const auto* copy = std::get_if<CopyItem>(&item)) {
                    const int first = std::max(y0, copy->rows.y0), last = std::min(y1, copy->rows.y1);
                    if (first < last)
                        runtime::copy_rows_to_texture(*copy->source, *copy->texture, prepared_.rounding, first, last);
                } else {
                    clear_scratch(std::get<ClearScratchItem>(item).region, y0, y1);
                }
            }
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

    // The textures one object's passes read, by the names its stages use.
    struct ObjectTextures {
        std::map<std::string, runtime::Texture*> temporaries; // read at window position
        std::map<std::string, TextureFormat> base_formats;    // of every texture a unit reads
    };

    // One pass of one object, compiled for the span pipeline once, however many groups of
    // triangles it draws.
    struct CompiledPass {
        std::size_t object = 0;
        plan::Pass pass;
        PassInputs inputs;
        std::unique_ptr<runtime::PassProgram> program;
        // A pass into the scratch buffer: the object's depth test, read-only against the scene's
        // depth, run before shading (with skipping only; the composite pass decides).
        std::unique_ptr<runtime::PassProgram> scene_depth_probe;
        raster::RasterOptions raster;
        bool into_scene = true; // else into the scratch buffer
        bool writes_depth = false;
        bool reject_tiles = false;
    };
    // A compiled pass over some of its object's triangles.
    struct DrawItem {
        std::shared_ptr<const CompiledPass> pass;
        std::span<const WindowTriangle> triangles;
    };
    // A buffer copied to a texture (a plan's copy, or the scratch buffer's hand-off) over the
    // rows of the triangles that read it, which are all the copy's readers look at.
    struct CopyItem {
        const runtime::Framebuffer* source = nullptr;
        runtime::Texture* texture = nullptr;
        raster::RasterRegion rows;
    };
    // The scratch buffer cleared under a group's triangles.
    struct ClearScratchItem {
        raster::RasterRegion region;
    };
    using Item = std::variant<DrawItem, CopyItem, ClearScratchItem>;

    std::shared_ptr<const CompiledPass> compile_pass(std::size_t index, plan::Pass pass, int pass_number,
                                                     const ConstantInputs& constants, const ObjectTextures& textures,
                                                     runtime::Framebuffer& target, runtime::Framebuffer& framebuffer,
                                                     const DepthTiles* tiles) const {
        const PreparedObject& object = prepared_.objects[index];
        auto item = std::make_shared<CompiledPass>();
        item->object = index;
        item->pass = std::move(pass);
        item->into_scene = &target == &framebuffer;
        std::set<std::string> window_textures;
        for (const auto& [name, texture] : textures.temporaries) window_textures.insert(name);
        item->inputs = pass_inputs(object, item->pass, constants, window_textures);
        const runtime::TextureLookup find_texture = [&](const std::string& name) -> const runtime::Texture& {
            if (const auto temporary = textures.temporaries.find(name); temporary != textures.temporaries.end())
                return *temporary->second;
            return *object.textures.at(name).texture;
        };
        runtime::PassProgramOptions program_options;
        program_options.model = prepared_.rounding;
        program_options.dither = item->pass.dither;
        program_options.fast_paths = false;
        program_options.inputs = runtime::FragmentInputs::External;
        program_options.early_tests = options_.skip;
        program_options.window_textures = window_textures;
        item->program = std::make_unique<runtime::PassProgram>(object.compiled.plan, item->pass, pass_number,
                                                               find_texture, runtime::Bindings{}, target,
                                                               program_options);
        const bool scene_depth = item->pass.depth.enabled && framebuffer.depth_bits > 0;
        if (!item->into_scene && options_.skip && scene_depth) {
            plan::Pass probe;
            probe.depth = item->pass.depth;
            probe.primary_color = plan::Rgba8{255, 255, 255, 255};
            item->scene_depth_probe = std::make_unique<runtime::PassProgram>(
                object.compiled.plan, probe, pass_number, find_texture, runtime::Bindings{}, framebuffer, program_options);
        }
        item->raster = raster_options(object, item->pass, framebuffer);
        item->writes_depth = item->into_scene && scene_depth && item->pass.depth.write;
        item->reject_tiles = tiles && hidden_fragments_inert(item->pass) && scene_depth;
        return item;
    }

    // The temporaries of `object`'s plan and the base format of every texture its units read.
    // Objects share temporaries of one name and format: each fills one before its own passes
    // read it, after every pass of the objects before it has run.
    ObjectTextures object_textures(const PreparedObject& object, const runtime::Framebuffer& source) {
        ObjectTextures textures;
        for (const auto& [name, texture] : object.textures) textures.base_formats[name] = texture.texture->base_format;
        for (const ObjectCopy& copy : object.copies) {
            const auto key = std::make_pair(copy.copy.temporary, copy.copy.format);
            if (!temporaries_.contains(key)) {
                try {
                    temporaries_[key] = runtime::copy_to_texture(source, copy.copy.format, prepared_.rounding,
                                                                 copy.copy.temporary);
                } catch (const InputError& error) {
                    throw InputError(object.object->material_where + ": " + error.diagnostic().message);
                }
            }
            textures.temporaries[copy.copy.temporary] = &temporaries_.at(key);
            textures.base_formats[copy.copy.temporary] = copy.copy.format;
        }
        return textures;
    }

    // The object's passes after specialization (skipped ones dropped), with their numbers.
    std::vector<std::pair<plan::Pass, int>> specialized_passes(std::size_t index, const ConstantInputs& constants,
                                                               const ObjectTextures& textures, bool elide_depth_clear,
                                                               PassCounters& counters) const {
        const PreparedObject& object = prepared_.objects[index];
        std::vector<std::pair<plan::Pass, int>> passes;
        for (std::size_t pass_index = 0; pass_index < object.passes.size(); ++pass_index) {
            plan::Pass pass = object.passes[pass_index];
            ++counters.planned;
            counters.stages_planned += int(pass.stages.size());
            if (pass_index == 0 && elide_depth_clear) pass.depth.function = CompareFunction::Always;
            if (options_.skip) {
                if (auto folded = fold_constant_pass(pass, constants, prepared_.rounding)) {
                    if (pass_index > 0 && pass_is_identity(*folded, scene_.format, prepared_.rounding)) {
                        ++counters.skipped;
                        passes.emplace_back(plan::Pass{}, -1);
                        continue;
                    }
                    pass = std::move(*folded);
                    ++counters.folded;
                } else {
                    pass = drop_constant_units(pass, constants, textures.base_formats, prepared_.rounding);
                }
            }
            ++counters.run;
            counters.stages_run += int(pass.stages.size());
            passes.emplace_back(std::move(pass), int(pass_index) + 1);
        }
        return passes;
    }

    // Appends what draws object `index` to `items`: its passes and copies into the scene, or,
    // composed, group by group into the scratch buffer and then into the scene. Returns its
    // counters so far (the fragments are counted as the items run).
    ObjectCounters add_object_items(std::size_t index, runtime::Framebuffer& framebuffer, const DepthTiles* tiles,
                                    const ClearElision& elision, std::vector<Item>& items) {
        const PreparedObject& object = prepared_.objects[index];
        ObjectCounters counters;
        counters.name = object.object->name;
        counters.triangles = {object.triangles.size(), object.culled_triangles.size()};
        const ConstantInputs constants = constant_inputs(object);
        runtime::Framebuffer& target = object.composite ? scratch_ : framebuffer;
        const ObjectTextures textures = object_textures(object, target);
        const auto passes = specialized_passes(index, constants, textures, index == 0 && elision.depth, counters.passes);
        std::vector<std::shared_ptr<const CompiledPass>> compiled; // null: skipped
        for (const auto& [pass, number] : passes)
            compiled.push_back(number < 0 ? nullptr
                                          : compile_pass(index, pass, number, constants, textures, target, framebuffer, tiles));
        std::shared_ptr<const CompiledPass> composite;
        if (object.composite) {
            ObjectTextures scratch;
            scratch.temporaries[scratch_texture_name] = &scratch_texture_;
            ConstantInputs texel_only; // the composite pass reads no colour of the vertices
            texel_only.primary = object.composite->primary_color;
            composite = compile_pass(index, *object.composite, int(passes.size()) + 1, texel_only, scratch, framebuffer,
                                     framebuffer, tiles);
        }
        const std::span<const WindowTriangle> all(object.triangles);
        const std::vector<std::size_t> whole{0};
        const std::vector<std::size_t>& groups = object.composite ? object.groups : whole;
        for (std::size_t group = 0; group < groups.size(); ++group) {
            const std::size_t end = group + 1 < groups.size() ? groups[group + 1] : object.triangles.size();
            const std::span<const WindowTriangle> triangles = all.subspan(groups[group], end - groups[group]);
            const raster::RasterRegion region = bounds_of(triangles);
            if (object.composite) items.emplace_back(ClearScratchItem{region});
            auto add_copies = [&](std::size_t before_pass) {
                for (const ObjectCopy& copy : object.copies) {
                    if (copy.before_pass != before_pass) continue;
                    items.emplace_back(CopyItem{&target, textures.temporaries.at(copy.copy.temporary), region});
                    ++counters.passes.copies;
                }
            };
            for (std::size_t pass_index = 0; pass_index < passes.size(); ++pass_index) {
                add_copies(pass_index);
                if (compiled[pass_index]) items.emplace_back(DrawItem{compiled[pass_index], triangles});
            }
            add_copies(passes.size());
            if (!object.composite) continue;
            items.emplace_back(CopyItem{&scratch_, &scratch_texture_, region});
            ++counters.passes.copies;
            items.emplace_back(DrawItem{composite, triangles});
            ++counters.passes.composites;
        }
        return counters;
    }

    void clear_scratch(const raster::RasterRegion& region, int y0, int y1) {
        const int first = std::max(y0, region.y0), last = std::min(y1, region.y1);
        if (first >= last) return;
        plan::Clear clear;
        clear.color = plan::Rgba8{0, 0, 0, 0};
        runtime::clear_rectangle(scratch_, clear, prepared_.rounding, false, region.x0, first, region.x1, last);
    }

    // The pixels `triangles` can cover.
    raster::RasterRegion bounds_of(std::span<const WindowTriangle> triangles) const {
        const raster::RasterRegion frame{0, 0, scene_.width, scene_.height};
        raster::RasterRegion bounds{scene_.width, scene_.height, 0, 0};
        for (const WindowTriangle& triangle : triangles) {
            const raster::RasterRegion box = raster::triangle_bounds(triangle[0], triangle[1], triangle[2], frame);
            if (box.x1 <= box.x0 || box.y1 <= box.y0) continue;
            bounds = {std::min(bounds.x0, box.x0), std::min(bounds.y0, box.y0), std::max(bounds.x1, box.x1),
                      std::max(bounds.y1, box.y1)};
        }
        return bounds.x1 > bounds.x0 ? bounds : raster::RasterRegion{};
    }

    // Draws `item` over rows [y0, y1), which are whole depth tiles.
    void draw_pass(const DrawItem& draw, int y0, int y1, runtime::Framebuffer& framebuffer, DepthTiles* tiles,
                   std::vector<std::uint8_t>& visible, runtime::SpanState& span, FragmentCounters& counters) const {
        const CompiledPass& item = *draw.pass;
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
            const runtime::PassProgram* tests = item.scene_depth_probe ? item.scene_depth_probe.get() : &program;
            if (tests->tests_first()) {
                tests->run_tests(span);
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
                if (item.into_scene) visible[span.first_pixel + std::size_t(i)] = 1;
            }
            if (tiles && item.writes_depth) tiles->mark_written(span.row, span.x, span.x + span.count);
        };

        raster::RasterOptions options = item.raster;
        options.region.y0 = std::max(options.region.y0, y0);
        options.region.y1 = std::min(options.region.y1, y1);
        if (options.region.empty()) return;
        for (const WindowTriangle& triangle : draw.triangles) {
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
    runtime::Framebuffer scratch_;    // composed objects draw their passes here
    runtime::Texture scratch_texture_; // the scratch buffer as the composite pass reads it
    // The plans' temporaries by name and format; a map keeps them in place, as programs keep
    // pointers to them.
    std::map<std::pair<std::string, TextureFormat>, runtime::Texture> temporaries_;
};

} // namespace

RenderResult render_scene(const PreparedScene& scene, const RenderOptions& options) {
    return SceneRenderer(scene, options).render();
}

} // namespace passplan::scene
