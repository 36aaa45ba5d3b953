#include "runtime/executor.hpp"

#include "runtime/blend.hpp"
#include "runtime/combine.hpp"
#include "runtime/fast_paths.hpp"
#include "runtime/fragment_ops.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/span.hpp"
#include "support/diagnostic.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <variant>

namespace passplan::runtime {

namespace {

// A pass with every context its stages point into; never moved once built.
struct CompiledPass {
    std::array<SampleContext, max_texture_units> samples{};
    PrimaryContext primary;
    std::array<UnitProgram, max_texture_units> units;
    int unit_count = 0;
    ScissorContext scissor;
    AlphaTestContext alpha_test;
    StencilDepthContext stencil_depth;
    BlendContext blend;
    LogicOpContext logic;
    StoreContext store;
    FastPathContext fast_path;
    bool fused = false;
    std::vector<Stage> stages;
};

struct CompiledStep {
    const plan::Step* step = nullptr;
    std::unique_ptr<CompiledPass> pass; // for a Pass
    Texture* temporary = nullptr;       // for a Copy: where it goes
};

std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

// The textures a pass may read: temporaries produced by earlier copies, then the bindings.
class TextureTable {
public:
    TextureTable(const Bindings& bindings, const Framebuffer& framebuffer)
        : bindings_(bindings), framebuffer_(framebuffer) {}

    const Texture& find(const std::string& name) const {
        if (auto temporary = temporaries_.find(name); temporary != temporaries_.end()) return temporary->second;
        auto bound = bindings_.textures.find(name);
        if (bound == bindings_.textures.end()) throw InputError("no binding for texture '" + name + "'");
        const Texture& texture = bound->second;
        if (texture.width != framebuffer_.width || texture.height != framebuffer_.height)
            throw InputError("texture '" + name + "' is " + size_text(texture.width, texture.height) +
                             " but the framebuffer is " + size_text(framebuffer_.width, framebuffer_.height));
        return texture;
    }

    // The storage a copy fills; std::map keeps it in place as other temporaries appear.
    Texture& declare_temporary(const std::string& name, TextureFormat format) {
        Texture& texture = temporaries_[name];
        texture.width = framebuffer_.width;
        texture.height = framebuffer_.height;
        texture.base_format = format;
        texture.texels.assign(std::size_t(framebuffer_.width) * std::size_t(framebuffer_.height), Rgba8{0, 0, 0, 0});
        return texture;
    }

private:
    const Bindings& bindings_;
    const Framebuffer& framebuffer_;
    std::map<std::string, Texture> temporaries_;
};

PrimaryContext resolve_primary(const plan::Plan& plan, const plan::Pass& pass, const Bindings& bindings,
                               const Framebuffer& framebuffer) {
    PrimaryContext primary;
    if (pass.primary_color) {
        primary.constant = *pass.primary_color;
    } else if (bindings.primary_color) {
        const Texture& image = *bindings.primary_color;
        if (image.width == 1 && image.height == 1) {
            primary.constant = image.texels.at(0);
        } else if (image.width == framebuffer.width && image.height == framebuffer.height) {
            primary.image = &image;
        } else {
            throw InputError("primary colour 'color' is " + size_text(image.width, image.height) +
                             " but the framebuffer is " + size_text(framebuffer.width, framebuffer.height));
        }
    } else if (plan.uses_primary_color) {
        throw InputError("no binding for the primary colour 'color'");
    }
    return primary;
}

std::unique_ptr<CompiledPass> compile_pass(const plan::Plan& plan, const plan::Pass& pass, int pass_number,
                                           const TextureTable& textures, const Bindings& bindings,
                                           Framebuffer& framebuffer, RoundingModel model, bool dither,
                                           bool fast_paths) {
    const std::string where = "pass " + std::to_string(pass_number);
    if (pass.stages.size() > std::size_t(max_texture_units))
        throw InputError(where + " has " + std::to_string(pass.stages.size()) + " texture stages; at most " +
                         std::to_string(max_texture_units) + " are supported");
    const FormatLayout layout = layout_of(framebuffer.format);
    if (pass.logic_op && layout.is_float)
        throw InputError(where + ": logic ops need an integer framebuffer format, not float32");

    auto compiled = std::make_unique<CompiledPass>();
    CompiledPass& out = *compiled;
    out.unit_count = int(pass.stages.size());

    std::vector<std::optional<TextureFormat>> base_formats(pass.stages.size());
    for (std::size_t unit = 0; unit < pass.stages.size(); ++unit) {
        const auto& stage = pass.stages[unit];
        if (stage.texture.empty()) continue;
        const Texture& texture = textures.find(stage.texture);
        base_formats[unit] = texture.base_format;
        out.samples[unit] = SampleContext{&texture, int(unit)};
        out.stages.push_back({sample_stage(texture.base_format), &out.samples[unit]});
    }
    out.primary = resolve_primary(plan, pass, bindings, framebuffer);
    // The primary colour is loaded only when read: as unit 0's PREVIOUS, as PRIMARY_COLOR,
    // or as the fragment colour of a pass without units.
    bool reads_primary = pass.stages.empty();
    for (std::size_t unit = 0; unit < pass.stages.size(); ++unit) {
        out.units[unit] = resolve_unit(pass.stages[unit], int(unit), base_formats,
                                       where + ", unit " + std::to_string(unit));
        reads_primary = reads_primary || unit_reads(out.units[unit], ArgumentSourceKind::Primary) ||
                        (unit == 0 && unit_reads(out.units[unit], ArgumentSourceKind::Previous));
    }
    if (reads_primary) out.stages.push_back({&load_primary, &out.primary});
    const StageFunction unit_function = unit_stage(model);
    for (std::size_t unit = 0; unit < pass.stages.size(); ++unit) out.stages.push_back({unit_function, &out.units[unit]});

    if (pass.scissor) {
        const plan::Scissor& scissor = *pass.scissor;
        out.scissor = ScissorContext{scissor.x, scissor.x + scissor.width, scissor.y, scissor.y + scissor.height};
        out.stages.push_back({&scissor_test, &out.scissor});
    }
    if (pass.alpha_test.enabled) {
        out.alpha_test = AlphaTestContext{pass.alpha_test.function, pass.alpha_test.reference};
        out.stages.push_back({&alpha_test, &out.alpha_test});
    }
    StencilDepthContext& stencil_depth = out.stencil_depth;
    stencil_depth.framebuffer = &framebuffer;
    stencil_depth.stencil_test = pass.stencil.enabled && framebuffer.stencil_bits > 0;
    if (stencil_depth.stencil_test) {
        const std::uint32_t max = code_max(framebuffer.stencil_bits);
        stencil_depth.stencil_function = pass.stencil.function;
        stencil_depth.stencil_reference = std::min(pass.stencil.reference, max);
        stencil_depth.stencil_value_mask = pass.stencil.value_mask & max;
        stencil_depth.stencil_write_mask = pass.stencil.write_mask & max;
        stencil_depth.stencil_fail = pass.stencil.fail;
        stencil_depth.depth_fail = pass.stencil.depth_fail;
        stencil_depth.depth_pass = pass.stencil.depth_pass;
    }
    stencil_depth.depth_test = pass.depth.enabled && framebuffer.depth_bits > 0;
    if (stencil_depth.depth_test) {
        stencil_depth.depth_function = pass.depth.function;
        stencil_depth.depth_write = pass.depth.write;
        stencil_depth.fragment_depth = pass_depth_code(pass.depth, framebuffer.depth_bits);
    }
    if (stencil_depth.stencil_test || stencil_depth.depth_test)
        out.stages.push_back({&stencil_depth_test, &out.stencil_depth});

    if (dither) out.stages.push_back({&load_dither_thresholds, nullptr});
    const bool blending = pass.blend.enabled && !pass.logic_op;
    if (blending || pass.logic_op) out.stages.push_back({destination_loader(layout), &framebuffer});
    out.blend = make_blend_context(pass.blend, blending, dither, model, framebuffer.format);
    out.stages.push_back({blend_stage(out.blend), &out.blend});
    if (pass.logic_op) {
        out.logic.op = *pass.logic_op;
        for (int channel = 0; channel < 4; ++channel)
            out.logic.max_codes[std::size_t(channel)] = code_max(layout.bits[std::size_t(channel)]);
        out.stages.push_back({&apply_logic_op, &out.logic});
    }
    out.store.framebuffer = &framebuffer;
    out.store.luminance = layout.luminance;
    for (int channel = 0; channel < 4; ++channel)
        out.store.write[std::size_t(channel)] =
            pass.color_mask[std::size_t(channel)] && layout.bits[std::size_t(channel)] > 0;
    out.stages.push_back({layout.is_float ? &store_float : &store_codes, &out.store});

    if (fast_paths) {
        std::array<const Texture*, max_texture_units> unit_textures{};
        for (std::size_t unit = 0; unit < pass.stages.size(); ++unit)
            if (base_formats[unit]) unit_textures[unit] = out.samples[unit].texture;
        PassShape shape;
        shape.pass = &pass;
        shape.units = std::span<const UnitProgram>(out.units.data(), pass.stages.size());
        shape.textures = std::span<const Texture* const>(unit_textures.data(), pass.stages.size());
        shape.model = model;
        shape.dither = dither;
        shape.tests_active = pass.scissor || pass.alpha_test.enabled || stencil_depth.stencil_test ||
                             stencil_depth.depth_test;
        if (const auto fused = find_fast_path(shape, framebuffer, out.fast_path)) {
            out.stages = {*fused};
            out.fused = true;
        }
    }
    return compiled;
}

struct Tile {
    int x0, y0, x1, y1;
};

std::uint64_t run_pass_on_tile(const CompiledPass& pass, const Framebuffer& framebuffer, const Tile& tile,
                               SpanState& span, ExecuteCounters& counters) {
    std::uint64_t written = 0;
    for (int y = tile.y0; y < tile.y1; ++y) {
        span.row = y;
        span.window_y = framebuffer.height - 1 - y;
        if (pass.fused) {
            // A fused stage works on memory, not lanes: a whole row is one span, and every
            // fragment is written.
            span.x = tile.x0;
            span.count = tile.x1 - tile.x0;
            span.first_pixel = std::size_t(y) * std::size_t(framebuffer.width) + std::size_t(tile.x0);
            run_stages(pass.stages, span);
            written += std::uint64_t(span.count);
            ++counters.spans;
            continue;
        }
        for (int x = tile.x0; x < tile.x1; x += span_capacity) {
            span.x = x;
            span.count = std::min(span_capacity, tile.x1 - x);
            span.first_pixel = std::size_t(y) * std::size_t(framebuffer.width) + std::size_t(x);
            std::memset(span.alive, 1, std::size_t(span.count));
            run_stages(pass.stages, span);
            const auto discarded = std::count(span.alive, span.alive + span.count, std::uint8_t(0));
            written += std::uint64_t(span.count - discarded);
            ++counters.spans;
        }
    }
    return written;
}

} // namespace

ExecuteCounters execute(const plan::Plan& plan, const Bindings& bindings, Framebuffer& framebuffer,
                        const ExecuteOptions& options) {
    if (options.tile_size < 1)
        throw InputError("tile size " + std::to_string(options.tile_size) + " is not at least 1");
    const RoundingModel model = options.rounding.value_or(plan.rounding);
    const bool clear_dither = options.dither_override.value_or(false);

    // Compile and check everything before running anything.
    TextureTable textures(bindings, framebuffer);
    std::vector<CompiledStep> steps;
    int pass_number = 0;
    for (const plan::Step& step : plan.steps) {
        CompiledStep compiled;
        compiled.step = &step;
        if (const auto* pass = std::get_if<plan::Pass>(&step)) {
            const bool dither = options.dither_override.value_or(pass->dither);
            compiled.pass = compile_pass(plan, *pass, ++pass_number, textures, bindings, framebuffer, model, dither,
                                         options.fast_paths);
        } else if (const auto* copy = std::get_if<plan::Copy>(&step)) {
            if (!can_copy(framebuffer.format, copy->format)) {
                (void)copy_to_texture(framebuffer, copy->format, model, copy->temporary); // throws the message
            }
            compiled.temporary = &textures.declare_temporary(copy->temporary, copy->format);
        }
        steps.push_back(std::move(compiled));
    }

    ExecuteCounters counters;
    const std::uint64_t pixels = std::uint64_t(framebuffer.width) * std::uint64_t(framebuffer.height);
    auto span = std::make_unique<SpanState>();
    std::size_t begin = 0;
    while (begin < steps.size()) {
        // A run of passes and clears between copies (one step when after_step wants each).
        std::size_t end = begin + 1;
        if (!std::holds_alternative<plan::Copy>(*steps[begin].step) && !options.after_step) {
            while (end < steps.size() && !std::holds_alternative<plan::Copy>(*steps[end].step)) ++end;
        }
        if (const auto* copy = std::get_if<plan::Copy>(steps[begin].step)) {
            *steps[begin].temporary = copy_to_texture(framebuffer, copy->format, model, copy->temporary);
            ++counters.copies;
        } else {
            for (std::size_t index = begin; index < end; ++index) {
                if (steps[index].pass) {
                    ++counters.passes_run;
                    counters.fast_path_passes += steps[index].pass->fused ? 1 : 0;
                    counters.fragments += pixels;
                    counters.stage_evaluations += pixels * std::uint64_t(steps[index].pass->unit_count);
                } else {
                    ++counters.clears;
                }
            }
            const int tile_size = options.tile_size;
            for (int y0 = 0; y0 < framebuffer.height; y0 += tile_size) {
                {
                    const Tile tile{0, y0, framebuffer.width, std::min(y0 + tile_size, framebuffer.height)};
                    ++counters.tiles;
                    for (std::size_t index = begin; index < end; ++index) {
                        if (steps[index].pass) {
                            counters.fragments_written +=
                                run_pass_on_tile(*steps[index].pass, framebuffer, tile, *span, counters);
                        } else {
                            const auto& clear = std::get<plan::Clear>(*steps[index].step);
                            clear_rectangle(framebuffer, clear, model, clear_dither, tile.x0, tile.y0, tile.x1, tile.y1);
                        }
                    }
                }
            }
        }
        if (options.after_step)
            for (std::size_t index = begin; index < end; ++index) options.after_step(index, framebuffer);
        begin = end;
    }
    return counters;
}

} // namespace passplan::runtime
