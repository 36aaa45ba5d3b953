#include "runtime/pass_program.hpp"

#include "runtime/binding_check.hpp"
#include "runtime/float_chain.hpp"
#include "runtime/framebuffer.hpp"
#include "support/diagnostic.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <optional>
#include <span>

namespace passplan::runtime {

namespace {

std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

PrimaryContext resolve_primary(const plan::Plan& plan, const plan::Pass& pass, const Bindings& bindings,
                               const Framebuffer& framebuffer, FragmentInputs inputs) {
    PrimaryContext primary;
    if (pass.primary_color) {
        primary.constant = *pass.primary_color;
    } else if (inputs == FragmentInputs::External) {
        // The caller interpolates the vertex colour into the span.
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
        throw InputError(unbound_input_message(primary_color_name));
    }
    return primary;
}

// The fog coordinate of a full-screen pass: an image of the framebuffer's size, or 1×1.
const Texture& resolve_fog_coordinate(const Bindings& bindings, const Framebuffer& framebuffer) {
    if (!bindings.fog_coordinate) throw InputError(unbound_input_message(fog_coordinate_name));
    const Texture& image = *bindings.fog_coordinate;
    if ((image.width == 1 && image.height == 1) ||
        (image.width == framebuffer.width && image.height == framebuffer.height))
        return image;
    throw InputError("the fog coordinate 'fog_coordinate' is " + size_text(image.width, image.height) +
                     " but the framebuffer is " + size_text(framebuffer.width, framebuffer.height));
}

} // namespace

PassProgram::PassProgram(const plan::Plan& plan, const plan::Pass& pass, int pass_number,
                         const TextureLookup& find_texture, const Bindings& bindings, Framebuffer& framebuffer,
                         const PassProgramOptions& options) {
    const std::string where = "pass " + std::to_string(pass_number);
    if (pass.stages.size() > std::size_t(max_texture_units))
        throw InputError(where + " has " + std::to_string(pass.stages.size()) + " texture stages; at most " +
                         std::to_string(max_texture_units) + " are supported");
    const FormatLayout layout = layout_of(framebuffer.format);
    if (pass.logic_op && layout.is_float)
        throw InputError(where + ": logic ops need an integer framebuffer format, not float32");
    const bool external = options.inputs == FragmentInputs::External;
    unit_count_ = int(pass.stages.size());

    std::vector<std::optional<TextureFormat>> base_formats(pass.stages.size());
    for (std::size_t unit = 0; unit < pass.stages.size(); ++unit) {
        const auto& stage = pass.stages[unit];
        if (stage.texture.empty()) continue;
        const Texture& texture = find_texture(stage.texture);
        const TextureFormat base_format = planned_base_format(plan, stage.texture, texture);
        base_formats[unit] = base_format;
        samples_[unit] = SampleContext{&texture, int(unit)};
        const bool sampled_here = !external || options.window_textures.contains(stage.texture);
        stages_.push_back({sampled_here ? sample_stage(base_format) : texel_format_stage(base_format), &samples_[unit]});
    }
    primary_ = resolve_primary(plan, pass, bindings, framebuffer, options.inputs);
    // The primary colour is loaded only when read: as unit 0's PREVIOUS, as PRIMARY_COLOR,
    // or as the fragment colour of a pass without units.
    reads_primary_ = pass.stages.empty();
    for (std::size_t unit = 0; unit < pass.stages.size(); ++unit) {
        units_[unit] = resolve_unit(pass.stages[unit], int(unit), base_formats, where + ", unit " + std::to_string(unit));
        reads_primary_ = reads_primary_ || unit_reads(units_[unit], ArgumentSourceKind::Primary) ||
                         (unit == 0 && unit_reads(units_[unit], ArgumentSourceKind::Previous));
    }
    // Mesa fogs in the fragment shader: a pass without units but with fog is a float chain too.
    const bool float_chain = uses_float_chain(options.model) && (!pass.stages.empty() || pass.fog);
    // Unit 0 REPLACE of its own texel is the sampling itself, when no later unit reads that
    // texel: it samples into `previous`, and the unit's stage is gone.
    bool sampled_into_previous = !external && !float_chain && base_formats.size() > 0 && base_formats[0] &&
                                 replaces_with_own_texel(units_[0]);
    for (std::size_t unit = 1; unit < pass.stages.size(); ++unit)
        if (unit_reads(units_[unit], ArgumentSourceKind::Texel, 0)) sampled_into_previous = false;
    samples_[0].into_previous = sampled_into_previous;
    // The primary colour is `previous` only for a unit 0 that reads PREVIOUS (or no unit).
    primary_.to_previous = pass.stages.empty() || (!float_chain && !sampled_into_previous &&
                                                   unit_reads(units_[0], ArgumentSourceKind::Previous));
    // A pass constant overrides the interpolated colour for geometry too (glColor for the pass).
    if (reads_primary_) {
        const bool interpolated = external && !pass.primary_color;
        stages_.push_back({interpolated ? &primary_to_previous : &load_primary, &primary_});
    }
    if (float_chain && reads_primary_) stages_.push_back({&primary_to_previous_float, nullptr});
    const StageFunction unit_function = float_chain ? float_unit_stage(options.model) : unit_stage(options.model);
    for (std::size_t unit = sampled_into_previous ? 1 : 0; unit < pass.stages.size(); ++unit)
        stages_.push_back({unit_function, &units_[unit]});
    // Fog after the last unit, before the tests that read the colour (the alpha test).
    if (pass.fog) {
        fog_ = make_fog_context(*pass.fog, options.model, external ? nullptr : &resolve_fog_coordinate(bindings, framebuffer));
        if (!external) stages_.push_back({&load_fog_coordinate, &fog_});
        stages_.push_back({float_chain ? &apply_fog_float : &apply_fog, &fog_});
    }
    if (float_chain) stages_.push_back({&round_float_fragment, nullptr});

    // Tests run before texturing for geometry unless an alpha test may discard afterwards.
    std::vector<Stage>& tests = external && options.early_tests && !pass.alpha_test.enabled ? tests_ : stages_;
    if (pass.scissor) {
        const plan::Scissor& scissor = *pass.scissor;
        scissor_ = ScissorContext{scissor.x, scissor.x + scissor.width, scissor.y, scissor.y + scissor.height};
        tests.push_back({&scissor_test, &scissor_});
    }
    if (pass.alpha_test.enabled) {
        alpha_test_ = AlphaTestContext{pass.alpha_test.function, pass.alpha_test.reference};
        // llvmpipe tests the rounded alpha on 8-bit colour buffers, the float one on others;
        // softpipe always tests the float alpha.
        const bool eight_bit = framebuffer.format == PixelFormat::Rgba8888 || framebuffer.format == PixelFormat::Rgb888;
        const bool float_alpha = float_chain && (options.model == RoundingModel::Softpipe || !eight_bit);
        stages_.push_back({float_alpha ? &alpha_test_float : &alpha_test, &alpha_test_});
    }
    StencilDepthContext& stencil_depth = stencil_depth_;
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
        stencil_depth.per_fragment_depth = external;
    }
    if (stencil_depth.stencil_test || stencil_depth.depth_test) tests.push_back({&stencil_depth_test, &stencil_depth_});
    may_discard_ = pass.scissor || pass.alpha_test.enabled || stencil_depth.stencil_test || stencil_depth.depth_test;

    if (options.dither) stages_.push_back({&load_dither_thresholds, nullptr});
    const bool blending = pass.blend.enabled && !pass.logic_op;
    if (blending || pass.logic_op) stages_.push_back({destination_loader(layout), &framebuffer});
    blend_ = make_blend_context(pass.blend, blending, options.dither, options.model, framebuffer.format);
    blend_.float_source = float_chain;
    // A fragment stored as it is (8-bit codes, no blending or logic op) goes from `previous`
    // to memory without the copy into `output`.
    store_.from_fragment = !pass.logic_op && stores_fragment_as_is(blend_);
    if (!store_.from_fragment) stages_.push_back({blend_stage(blend_), &blend_});
    if (pass.logic_op) {
        logic_.op = *pass.logic_op;
        for (int channel = 0; channel < 4; ++channel) {
            logic_.max_codes[std::size_t(channel)] = code_max(layout.bits[std::size_t(channel)]);
            logic_.bits[std::size_t(channel)] = layout.bits[std::size_t(channel)];
        }
        logic_.widened = uses_float_chain(options.model) && !layout.luminance;
        logic_.model = options.model;
        stages_.push_back({&apply_logic_op, &logic_});
    }
    store_.framebuffer = &framebuffer;
    store_.luminance = layout.luminance;
    store_.may_discard = may_discard_ || external;
    for (int channel = 0; channel < 4; ++channel)
        store_.write[std::size_t(channel)] = pass.color_mask[std::size_t(channel)] && layout.bits[std::size_t(channel)] > 0;
    stages_.push_back({layout.is_float ? &store_float : &store_codes, &store_});

    if (options.fast_paths && !external && !pass.fog) {
        std::array<const Texture*, max_texture_units> unit_textures{};
        for (std::size_t unit = 0; unit < pass.stages.size(); ++unit)
            if (base_formats[unit]) unit_textures[unit] = samples_[unit].texture;
        PassShape shape;
        shape.pass = &pass;
        shape.units = std::span<const UnitProgram>(units_.data(), pass.stages.size());
        shape.textures = std::span<const Texture* const>(unit_textures.data(), pass.stages.size());
        shape.base_formats = base_formats;
        shape.model = options.model;
        shape.dither = options.dither;
        shape.tests_active = may_discard_;
        shape.primary = &primary_;
        if (const auto fused = find_fast_path(shape, framebuffer, fast_path_)) {
            stages_ = {*fused};
            fused_ = true;
        }
    }
}

namespace {

// The live lanes of a span: alive holds 0 or 1, so eight bytes at a time sum by one multiply.
std::uint64_t alive_count(const SpanState& span) {
    std::uint64_t live = 0;
    int i = 0;
    for (; i + 8 <= span.count; i += 8) {
        std::uint64_t word = 0;
        std::memcpy(&word, span.alive + i, sizeof word);
        live += (word * 0x0101010101010101ull) >> 56;
    }
    for (; i < span.count; ++i) live += span.alive[i];
    return live;
}

} // namespace

std::uint64_t run_full_screen(const PassProgram& program, const Framebuffer& framebuffer, int x0, int y0, int x1,
                              int y1, SpanState& span, std::uint64_t& spans) {
    std::uint64_t written = 0;
    if (program.fused()) {
        // A fused stage works on memory, not lanes, and writes every fragment. Whole rows are
        // one run of memory in the framebuffer and in the textures it reads (each as large as
        // the framebuffer), so one call takes as many of a tile's rows as a span's count can
        // hold: in practice the tile. It counts a span a row, so that the counters do not
        // depend on the tile size.
        const int width = x1 - x0;
        const int rows_per_call =
            x0 == 0 && x1 == framebuffer.width ? std::max(1, std::numeric_limits<int>::max() / std::max(width, 1)) : 1;
        for (int y = y0, rows = 0; y < y1; y += rows) {
            rows = std::min(rows_per_call, y1 - y);
            span.row = y;
            span.window_y = framebuffer.height - 1 - y;
            span.x = x0;
            span.count = rows * width;
            span.first_pixel = std::size_t(y) * std::size_t(framebuffer.width) + std::size_t(x0);
            program.run(span);
            written += std::uint64_t(span.count);
            spans += std::uint64_t(rows);
        }
        return written;
    }
    for (int y = y0; y < y1; ++y) {
        span.row = y;
        span.window_y = framebuffer.height - 1 - y;
        for (int x = x0; x < x1; x += span_capacity) {
            span.x = x;
            span.count = std::min(span_capacity, x1 - x);
            span.first_pixel = std::size_t(y) * std::size_t(framebuffer.width) + std::size_t(x);
            std::memset(span.alive, 1, std::size_t(span.count));
            program.run(span);
            written += program.may_discard() ? alive_count(span) : std::uint64_t(span.count);
            ++spans;
        }
    }
    return written;
}

} // namespace passplan::runtime
