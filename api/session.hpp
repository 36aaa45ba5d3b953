#pragma once
// <passplan/session.hpp>, the public facade (namespace passplan::api), included by
// <passplan/passplan.hpp>:
//
//   Program  — a plan ready to run, compiled from an expression or loaded from plan JSON,
//              together with the expression's meaning (what error is measured against);
//   Inputs   — the textures (and primary colour) it reads, at one image size, bound from the
//              caller's memory or from the procedural specs of `passplan run --bind`;
//   execute  — runs the plan into the caller's RGBA8 buffer and returns the counters, the
//              time and the error against the exact evaluation.
//
// It is a thin layer over the compiler and the runtime. Its own types hold no type of theirs,
// so the stage libraries can change without changing this header or the layout of what it
// declares; the few accessors that hand out a stage type (Program::plan, Inputs::bindings,
// the Target overload of compile) name it by a forward declaration only, for programs that
// also use the stage headers (<passplan/detail/...>). Every bad input is a passplan::InputError
// (<passplan/diagnostic.hpp>) whose message says what is wrong; nothing is executed or written
// into the caller's buffer before all inputs have been checked. docs/api.md has an example.

#include <passplan/diagnostic.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

// The stage types a few accessors hand out; their definitions are in the stage headers.
namespace passplan::compiler {
struct Target;
}
namespace passplan::plan {
struct Plan;
}
namespace passplan::ir {
class Graph;
}
namespace passplan::runtime {
struct Bindings;
}

namespace passplan::api {

// "MAJOR.MINOR.PATCH" of the library linked, which is PASSPLAN_VERSION_STRING of the headers
// it was built with (<passplan/version.hpp>).
std::string_view version() noexcept;

// The GL base format of a texture bound from memory (ES 1.1 Table 3.14), by its GL enum value.
enum class TextureFormat : std::uint16_t {
    Alpha = 0x1906, Rgb = 0x1907, Rgba = 0x1908, Luminance = 0x1909, LuminanceAlpha = 0x190A,
};

// How the fixed-function units round (docs/precision.md).
enum class RoundingModel : std::uint8_t { Exact, Llvmpipe, Truncate, Swrast, Softpipe };

// The largest width or height of Inputs.
inline constexpr int max_image_dimension = 16384;

// A plan and the graph of the expression it computes. Copies share the same immutable plan.
class Program {
public:
    // The names of the textures the plan reads, which must be bound in the Inputs.
    const std::vector<std::string>& textures() const;
    // Whether the plan reads the primary colour (bind `color`).
    bool uses_primary_color() const;
    // The name of the target the plan was compiled for ("gles11").
    const std::string& target() const;
    // The canonical text of the expression the plan computes.
    const std::string& expression() const;
    // The plan as JSON (docs/plan-format.md), which load_plan reads back to the same plan.
    std::string to_json() const;

    // For the stage headers: the plan (<passplan/detail/compiler/plan.hpp>) and the exact
    // meaning the error metrics evaluate (<passplan/detail/compiler/ir.hpp>).
    const plan::Plan& plan() const;
    const ir::Graph& graph() const;

    // Copying shares the plan; a move copies too, so that no Program is ever empty.
    Program(const Program&) = default;
    Program& operator=(const Program&) = default;
    ~Program();

private:
    struct Impl;
    explicit Program(std::shared_ptr<const Impl> impl);
    std::shared_ptr<const Impl> impl_;

    friend struct ProgramAccess; // session.cpp, which makes Programs
};

// Compiles a program or expression ("AB + CD") for a built-in target ("gles11") or a target
// file ("my_target.json"). Diagnostics name the source "<expr>".
Program compile(std::string_view source, std::string_view target = "gles11");
// The same for a target the caller built or adjusted (e.g. another framebuffer format) with
// the stage header <passplan/detail/compiler/target.hpp>.
Program compile(std::string_view source, const compiler::Target& target);

// A plan from its JSON text (passplan compile --format json, Program::to_json);
// diagnostics name it `where`.
Program load_plan(std::string_view json, std::string_view where = "<plan>");
// A plan JSON file; diagnostics name `path`.
Program load_plan_file(const std::string& path);

// What a plan reads, at one size: every texture must be width × height, as the framebuffer
// is (a full-screen pass reads texel (x, y) at pixel (x, y)).
class Inputs {
public:
    // 1 ≤ width, height ≤ max_image_dimension.
    Inputs(int width, int height);
    Inputs(const Inputs& other);
    Inputs& operator=(const Inputs& other);
    Inputs(Inputs&&) noexcept;            // leaves `other` fit only to be assigned or destroyed
    Inputs& operator=(Inputs&&) noexcept;
    ~Inputs();

    int width() const { return width_; }
    int height() const { return height_; }

    // Binds `name` to a copy of the caller's texels: width·height RGBA8 texels, 4 bytes each
    // (r, g, b, a), top row first, row y starting at byte y·row_stride_bytes. The bytes between
    // the end of a row (width·4) and the start of the next are not read, and `rgba8` must hold
    // at least (height − 1)·row_stride_bytes + width·4 bytes; row_stride_bytes ≥ width·4.
    // `base_format` decides what the texture units read (ES 1.1 Table 3.14) and the copy keeps
    // only that: RGB and LUMINANCE store alpha 255, LUMINANCE and LUMINANCE_ALPHA take L from
    // r (g = b = r), ALPHA stores colour 0. The name `color` binds the primary colour.
    // Binding a name again replaces it.
    Inputs& bind(std::string_view name, std::span<const std::uint8_t> rgba8, int width, int height,
                 std::size_t row_stride_bytes, TextureFormat base_format = TextureFormat::Rgba);
    // The same for packed rows (width·4 bytes apart): `rgba8` is exactly width·height·4 bytes.
    Inputs& bind(std::string_view name, std::span<const std::uint8_t> rgba8, int width, int height,
                 TextureFormat base_format = TextureFormat::Rgba);

    // Binds `name` to a spec as `passplan run --bind NAME=SPEC` takes it (docs/bindings.md):
    // "gradient:x", "gradient:y", "const:r,g,b[,a]", "#rrggbb[aa]", "checker:N", "noise:SEED",
    // or an image file path, which must have this size.
    Inputs& bind(std::string_view name, std::string_view spec);

    // Whether `name` (or `color`) is bound.
    bool is_bound(std::string_view name) const;

    // For the stage headers: the bound textures (<passplan/detail/runtime/image.hpp>).
    const runtime::Bindings& bindings() const;

private:
    int width_;
    int height_;
    std::unique_ptr<runtime::Bindings> bindings_;
};

struct RunOptions {
    std::optional<RoundingModel> rounding; // empty: the plan's (the target's) rounding model
    std::optional<bool> dither;            // set: every pass dithers, or none does
    int tile_size = 64;                    // rows per tile; every size gives the same bytes
    int threads = 0;                       // threads running tiles, 1..256; 0: one per core
    bool measure_error = true;             // false: skip the reference evaluations
};

// What the execution did.
struct ExecuteCounters {
    int passes_run = 0;
    int fast_path_passes = 0;            // passes that ran as one fused stage
    int copies = 0;
    int clears = 0;
    std::uint64_t fragments = 0;         // fragments that entered the per-fragment operations
    std::uint64_t fragments_written = 0; // fragments that passed every test and were stored
    std::uint64_t stage_evaluations = 0; // texture-unit evaluations (units × fragments)
    std::uint64_t spans = 0;             // stage-list runs
    std::uint64_t tiles = 0;             // tile visits
};

// One histogram bin: samples whose |error| lies in (lower_lsb, upper_lsb]; the first bin
// holds exactly 0 (lower = upper = 0) and the last bin's upper bound is infinity.
struct HistogramBin {
    double lower_lsb = 0;
    double upper_lsb = 0;
    std::uint64_t samples = 0;
};

// The error of the pipeline's output against the exact evaluation, in LSB of the framebuffer
// format, over the channels it stores (docs/bindings.md, "Metrics", has every formula).
struct ErrorMetrics {
    std::array<bool, 4> channels{}; // which of r, g, b, a were measured
    std::uint64_t pixels = 0;
    std::uint64_t samples = 0;      // pixels × measured channels
    double max_lsb = 0;
    double mean_lsb = 0;
    double rms_lsb = 0;
    std::optional<double> psnr_db;  // 10·log10(1 / MSE); empty when every error is 0
    std::vector<HistogramBin> histogram; // of |error| per sample
    bool has_split = false;              // true: the fields below are filled
    std::uint64_t saturated_pixels = 0;  // pixels where an intermediate left [0, 1]
    double rounding_max_lsb = 0;         // max |pipeline − clamped|
    double rounding_mean_lsb = 0;
    double saturation_max_lsb = 0;       // max |clamped − exact|
    double saturation_mean_lsb = 0;
};

struct RunResult {
    ExecuteCounters counters; // passes run, fragments, texture-unit evaluations, ...
    double execute_ms = 0;    // wall time of the execution alone
    // Error against the exact evaluation in LSB of the framebuffer format, with the split
    // into rounding and saturation error (has_split is true); empty when not measured.
    std::optional<ErrorMetrics> error;
};

// The number of bytes execute writes for `inputs`: width·height·4.
std::size_t output_bytes(const Inputs& inputs);

// Runs `program` on `inputs` and writes the framebuffer into `rgba8_out` as RGBA8: 4 bytes
// per pixel (r, g, b, a), top row first, rows packed, exactly output_bytes(inputs) bytes.
// Framebuffer formats other than rgba8888 are converted as image files are
// (round(k·255/(2^b − 1)), alpha 255 where the format stores none). InputError when the
// buffer has another size or a texture the plan reads is not bound.
RunResult execute(const Program& program, const Inputs& inputs, std::span<std::uint8_t> rgba8_out,
                  const RunOptions& options = {});

} // namespace passplan::api
