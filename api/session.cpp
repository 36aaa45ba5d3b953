#include <passplan/session.hpp>
#include <passplan/version.hpp>

#include "compiler/base_format.hpp"
#include "compiler/compile.hpp"
#include "compiler/ir.hpp"
#include "compiler/plan.hpp"
#include "compiler/plan_json.hpp"
#include "compiler/target.hpp"
#include "runtime/binding_check.hpp"
#include "runtime/binding_spec.hpp"
#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/image.hpp"
#include "runtime/image_io.hpp"
#include "runtime/measured_run.hpp"
#include "runtime/metrics.hpp"
#include "runtime/procedural.hpp"
#include "support/diagnostic.hpp"
#include "support/identifier.hpp"

#include <cctype>
#include <cstring>
#include <limits>
#include <variant>

namespace passplan::api {

// The facade's own copies of stage vocabulary are converted by value: keep them equal.
static_assert(max_image_dimension == runtime::max_image_dimension);
static_assert(std::uint16_t(TextureFormat::Alpha) == std::uint16_t(passplan::TextureFormat::Alpha));
static_assert(std::uint16_t(TextureFormat::Rgb) == std::uint16_t(passplan::TextureFormat::Rgb));
static_assert(std::uint16_t(TextureFormat::Rgba) == std::uint16_t(passplan::TextureFormat::Rgba));
static_assert(std::uint16_t(TextureFormat::Luminance) == std::uint16_t(passplan::TextureFormat::Luminance));
static_assert(std::uint16_t(TextureFormat::LuminanceAlpha) ==
              std::uint16_t(passplan::TextureFormat::LuminanceAlpha));
static_assert(int(RoundingModel::Exact) == int(passplan::RoundingModel::Exact));
static_assert(int(RoundingModel::Llvmpipe) == int(passplan::RoundingModel::Llvmpipe));
static_assert(int(RoundingModel::Truncate) == int(passplan::RoundingModel::Truncate));
static_assert(int(RoundingModel::Swrast) == int(passplan::RoundingModel::Swrast));
static_assert(int(RoundingModel::Softpipe) == int(passplan::RoundingModel::Softpipe));

struct Program::Impl {
    plan::Plan plan;
    ir::Graph graph; // the exact meaning, evaluated in double precision for the error metrics
};

struct ProgramAccess {
    static Program make(plan::Plan plan, ir::Graph graph) {
        return Program(std::make_shared<const Program::Impl>(Program::Impl{std::move(plan), std::move(graph)}));
    }
};

// The facade mirrors these field by field (counters_of, metrics_of): a field added to the
// runtime's struct must be added to the facade's too.
static_assert(sizeof(ExecuteCounters) == sizeof(runtime::ExecuteCounters));
static_assert(sizeof(ErrorMetrics) == sizeof(runtime::ErrorMetrics));
static_assert(sizeof(HistogramBin) == sizeof(runtime::HistogramBin));

namespace {

// Texels and output pixels are copied as packed bytes.
static_assert(sizeof(plan::Rgba8) == 4);

ExecuteCounters counters_of(const runtime::ExecuteCounters& counters) {
    ExecuteCounters result;
    result.passes_run = counters.passes_run;
    result.fast_path_passes = counters.fast_path_passes;
    result.copies = counters.copies;
    result.clears = counters.clears;
    result.fragments = counters.fragments;
    result.fragments_written = counters.fragments_written;
    result.stage_evaluations = counters.stage_evaluations;
    result.spans = counters.spans;
    result.tiles = counters.tiles;
    return result;
}

ErrorMetrics metrics_of(const runtime::ErrorMetrics& metrics) {
    ErrorMetrics result;
    result.channels = metrics.channels;
    result.pixels = metrics.pixels;
    result.samples = metrics.samples;
    result.max_lsb = metrics.max_lsb;
    result.mean_lsb = metrics.mean_lsb;
    result.rms_lsb = metrics.rms_lsb;
    result.psnr_db = metrics.psnr_db;
    for (const runtime::HistogramBin& bin : metrics.histogram)
        result.histogram.push_back(HistogramBin{bin.lower_lsb, bin.upper_lsb, bin.samples});
    result.has_split = metrics.has_split;
    result.saturated_pixels = metrics.saturated_pixels;
    result.rounding_max_lsb = metrics.rounding_max_lsb;
    result.rounding_mean_lsb = metrics.rounding_mean_lsb;
    result.saturation_max_lsb = metrics.saturation_max_lsb;
    result.saturation_mean_lsb = metrics.saturation_mean_lsb;
    return result;
}

std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

// Texture names are identifiers, as in --bind: [A-Za-z_][A-Za-z0-9_]*.
std::string checked_name(std::string_view name) {
    if (!is_identifier(name)) throw InputError("binding name '" + std::string(name) + "' is not an identifier");
    return std::string(name);
}

Program program_of_plan(plan::Plan plan, const std::string& where) {
    // The plan's canonical expression text gives back the graph it computes; a plan without
    // one runs, with no error measured.
    ir::Graph graph;
    if (!plan.expression.empty()) graph = compiler::lower_source(plan.expression, where + " (expression)");
    return ProgramAccess::make(std::move(plan), std::move(graph));
}

// Keeps only what the base format lets the texture units read, so that every consumer of
// the texture (pipeline, references) sees the same values.
void normalize_to_base_format(runtime::Texture& texture) {
    for (plan::Rgba8& texel : texture.texels) texel = texel_as_read<std::uint8_t>(texture.base_format, texel, 0, 255);
}

} // namespace

std::string_view version() noexcept { return PASSPLAN_VERSION_STRING; }

Program::Program(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
Program::~Program() = default;

const std::vector<std::string>& Program::textures() const { return impl_->plan.textures; }
bool Program::uses_primary_color() const { return impl_->plan.uses_primary_color; }
const std::string& Program::target() const { return impl_->plan.target; }
const std::string& Program::expression() const { return impl_->plan.expression; }
std::string Program::to_json() const { return plan::plan_to_json(impl_->plan); }
const plan::Plan& Program::plan() const { return impl_->plan; }
const ir::Graph& Program::graph() const { return impl_->graph; }

Program compile(std::string_view source, std::string_view target) {
    return compile(source, compiler::resolve_target(target));
}

Program compile(std::string_view source, const compiler::Target& target) {
    compiler::Compiled compiled = compiler::compile(source, "<expr>", target);
    return ProgramAccess::make(std::move(compiled.plan), std::move(compiled.graph));
}

Program load_plan(std::string_view json, std::string_view where) {
    const std::string name(where);
    return program_of_plan(plan::load_plan(std::string(json), name), name);
}

Program load_plan_file(const std::string& path) { return program_of_plan(plan::load_plan_file(path), path); }

Inputs::Inputs(int width, int height)
    : width_(width), height_(height), bindings_(std::make_unique<runtime::Bindings>()) {
    if (width < 1 || height < 1 || width > runtime::max_image_dimension || height > runtime::max_image_dimension)
        throw InputError("inputs of " + size_text(width, height) + ": width and height must be between 1 and " +
                         std::to_string(runtime::max_image_dimension));
}

Inputs::Inputs(const Inputs& other)
    : width_(other.width_), height_(other.height_), bindings_(std::make_unique<runtime::Bindings>(*other.bindings_)) {}

Inputs& Inputs::operator=(const Inputs& other) {
    if (this != &other) *this = Inputs(other);
    return *this;
}

Inputs::Inputs(Inputs&&) noexcept = default;
Inputs& Inputs::operator=(Inputs&&) noexcept = default;
Inputs::~Inputs() = default;

const runtime::Bindings& Inputs::bindings() const { return *bindings_; }

Inputs& Inputs::bind(std::string_view name, std::span<const std::uint8_t> rgba8, int width, int height,
                     TextureFormat base_format) {
    const std::string binding = checked_name(name);
    if (width != width_ || height != height_)
        throw InputError("binding '" + binding + "': texture is " + size_text(width, height) + ", but the inputs are " +
                         size_text(width_, height_));
    const std::size_t texels = std::size_t(width) * std::size_t(height);
    if (rgba8.size() != texels * 4)
        throw InputError("binding '" + binding + "': " + std::to_string(rgba8.size()) + " bytes given, but a " +
                         size_text(width, height) + " RGBA8 texture has " + std::to_string(texels * 4));
    return bind(name, rgba8, width, height, std::size_t(width) * 4, base_format);
}

Inputs& Inputs::bind(std::string_view name, std::span<const std::uint8_t> rgba8, int width, int height,
                     std::size_t row_stride_bytes, TextureFormat base_format) {
    const std::string binding = checked_name(name);
    if (width != width_ || height != height_)
        throw InputError("binding '" + binding + "': texture is " + size_text(width, height) + ", but the inputs are " +
                         size_text(width_, height_));
    const std::size_t row_bytes = std::size_t(width) * 4;
    if (row_stride_bytes < row_bytes)
        throw InputError("binding '" + binding + "': row stride of " + std::to_string(row_stride_bytes) +
                         " bytes is less than a row of " + std::to_string(width) + " RGBA8 texels (" +
                         std::to_string(row_bytes) + " bytes)");
    // The last row needs only its texels, not the padding after them. A stride so large that
    // the size overflows cannot fit any span.
    const std::size_t rows_before_last = std::size_t(height) - 1;
    if (rows_before_last > 0 &&
        row_stride_bytes > (std::numeric_limits<std::size_t>::max() - row_bytes) / rows_before_last)
        throw InputError("binding '" + binding + "': row stride of " + std::to_string(row_stride_bytes) +
                         " bytes is too large");
    const std::size_t needed = rows_before_last * row_stride_bytes + row_bytes;
    if (rgba8.size() < needed)
        throw InputError("binding '" + binding + "': " + std::to_string(rgba8.size()) + " bytes given, but a " +
                         size_text(width, height) + " RGBA8 texture with rows " + std::to_string(row_stride_bytes) +
                         " bytes apart needs at least " + std::to_string(needed));
    runtime::Texture texture;
    texture.width = width;
    texture.height = height;
    texture.base_format = passplan::TextureFormat(base_format);
    texture.texels.resize(std::size_t(width) * std::size_t(height));
    for (int y = 0; y < height; ++y)
        std::memcpy(texture.texels.data() + std::size_t(y) * std::size_t(width),
                    rgba8.data() + std::size_t(y) * row_stride_bytes, row_bytes);
    normalize_to_base_format(texture);
    if (binding == runtime::primary_color_name) bindings_->primary_color = std::move(texture);
    else if (binding == runtime::fog_coordinate_name) bindings_->fog_coordinate = std::move(texture);
    else bindings_->textures.insert_or_assign(binding, std::move(texture));
    return *this;
}

Inputs& Inputs::bind(std::string_view name, std::string_view spec) {
    const runtime::BindingArgument binding{checked_name(name), std::string(spec)};
    if (binding.spec.empty()) throw InputError("binding '" + binding.name + "' has an empty spec");
    const runtime::TextureSource source = runtime::parse_texture_source(binding.name, binding.spec);
    runtime::Texture texture;
    if (const auto* procedural = std::get_if<runtime::ProceduralTexture>(&source)) {
        texture = runtime::generate_procedural(*procedural, width_, height_);
    } else {
        const std::string& path = std::get<runtime::ImageFile>(source).path;
        texture = runtime::read_image_file(
            path, runtime::RequiredSize{width_, height_, "the inputs are", "binding '" + binding.name + "': "});
    }
    if (binding.name == runtime::primary_color_name) bindings_->primary_color = std::move(texture);
    else if (binding.name == runtime::fog_coordinate_name) bindings_->fog_coordinate = std::move(texture);
    else bindings_->textures.insert_or_assign(binding.name, std::move(texture));
    return *this;
}

bool Inputs::is_bound(std::string_view name) const {
    if (name == runtime::primary_color_name) return bindings_->primary_color.has_value();
    if (name == runtime::fog_coordinate_name) return bindings_->fog_coordinate.has_value();
    return bindings_->textures.contains(std::string(name));
}

std::size_t output_bytes(const Inputs& inputs) {
    return std::size_t(inputs.width()) * std::size_t(inputs.height()) * 4;
}

RunResult execute(const Program& program, const Inputs& inputs, std::span<std::uint8_t> rgba8_out,
                  const RunOptions& options) {
    const plan::Plan& plan = program.plan();
    if (rgba8_out.size() != output_bytes(inputs))
        throw InputError("output buffer holds " + std::to_string(rgba8_out.size()) + " bytes, but a " +
                         size_text(inputs.width(), inputs.height()) + " RGBA8 image needs " +
                         std::to_string(output_bytes(inputs)));
    if (const auto name = runtime::first_unbound_input(inputs.bindings(), plan.textures, plan.uses_primary_color,
                                                       plan::uses_fog(plan)))
        throw InputError(runtime::unbound_input_message(*name) +
                         (*name == runtime::primary_color_name ? " (bind 'color' in the Inputs)" : " (bind it in the Inputs)"));
    if (options.tile_size < 1)
        throw InputError("tile size " + std::to_string(options.tile_size) + " is not at least 1");

    runtime::ExecuteOptions execute_options;
    execute_options.rounding = options.rounding ? passplan::RoundingModel(*options.rounding) : plan.rounding;
    execute_options.dither_override = options.dither;
    execute_options.tile_size = options.tile_size;
    execute_options.threads = options.threads;
    const runtime::MeasuredRun run = runtime::run_measured(plan, program.graph(), inputs.bindings(), inputs.width(),
                                                           inputs.height(), execute_options, options.measure_error);

    RunResult result;
    result.counters = counters_of(run.counters);
    result.execute_ms = run.execute_ms;
    if (run.error) result.error = metrics_of(*run.error);

    const runtime::Texture image = runtime::read_rgba8(run.framebuffer);
    std::memcpy(rgba8_out.data(), image.texels.data(), rgba8_out.size());
    return result;
}

} // namespace passplan::api
