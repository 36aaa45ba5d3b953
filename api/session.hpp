#pragma once
// The public facade for programs that execute plans, installed with <passplan/passplan.hpp>:
//
//   Program  — a plan ready to run, compiled from an expression or loaded from plan JSON,
//              together with the expression's meaning (what error is measured against);
//   Inputs   — the textures (and primary colour) it reads, at one image size, bound from the
//              caller's memory or from the procedural specs of `passplan run --bind`;
//   execute  — runs the plan into the caller's RGBA8 buffer and returns the counters, the
//              time and the error against the exact evaluation.
//
// It is a thin layer over compiler::compile, plan::load_plan, runtime::execute,
// runtime::reference_exact / reference_clamped and runtime::measure_error, for callers that
// want one obvious way through. Every bad input is a passplan::InputError
// (support/diagnostic.hpp) whose message says what is wrong; nothing is executed or written
// into the caller's buffer before all inputs have been checked. docs/api.md has an example.

#include "compiler/gl_enums.hpp"
#include "compiler/ir.hpp"
#include "compiler/plan.hpp"
#include "compiler/target.hpp"
#include "runtime/executor.hpp"
#include "runtime/image.hpp"
#include "runtime/metrics.hpp"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace passplan::api {

using runtime::ErrorMetrics;
using runtime::ExecuteCounters;

// A plan and the graph of the expression it computes.
struct Program {
    plan::Plan plan;
    ir::Graph graph; // the exact meaning, evaluated in double precision for the error metrics
};

// Compiles a program or expression ("AB + CD") for a built-in target ("gles11") or a target
// file ("my_target.json"). Diagnostics name the source "<expr>".
Program compile(std::string_view source, std::string_view target = "gles11");
// The same for a target the caller built or adjusted (e.g. another framebuffer format).
Program compile(std::string_view source, const compiler::Target& target);

// A plan from its JSON text (passplan compile --format json, plan::plan_to_json);
// diagnostics name it `where`.
Program load_plan(std::string_view json, std::string_view where = "<plan>");
// A plan JSON file; diagnostics name `path`.
Program load_plan_file(const std::string& path);

// What a plan reads, at one size: every texture must be width × height, as the framebuffer
// is (a full-screen pass reads texel (x, y) at pixel (x, y)).
class Inputs {
public:
    // 1 ≤ width, height ≤ runtime::max_image_dimension.
    Inputs(int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }

    // Binds `name` to a copy of the caller's texels: width·height RGBA8 texels, 4 bytes each
    // (r, g, b, a), top row first, rows packed (width·4 bytes apart). `base_format` decides
    // what the texture units read (ES 1.1 Table 3.14) and the copy keeps only that: RGB and
    // LUMINANCE store alpha 255, LUMINANCE and LUMINANCE_ALPHA take L from r (g = b = r),
    // ALPHA stores colour 0. The name `color` binds the primary colour. Binding a name again
    // replaces it.
    Inputs& bind(std::string_view name, std::span<const std::uint8_t> rgba8, int width, int height,
                 TextureFormat base_format = TextureFormat::Rgba);

    // Binds `name` to a spec as `passplan run --bind NAME=SPEC` takes it (docs/bindings.md):
    // "gradient:x", "gradient:y", "const:r,g,b[,a]", "#rrggbb[aa]", "checker:N", "noise:SEED",
    // or an image file path, which must have this size.
    Inputs& bind(std::string_view name, std::string_view spec);

    // Whether `name` (or `color`) is bound.
    bool is_bound(std::string_view name) const;

    const runtime::Bindings& bindings() const { return bindings_; }

private:
    int width_;
    int height_;
    runtime::Bindings bindings_;
};

struct RunOptions {
    std::optional<RoundingModel> rounding; // empty: the plan's (the target's) rounding model
    std::optional<bool> dither;            // set: every pass dithers, or none does
    int tile_size = 64;                    // rows per tile; every size gives the same bytes
    bool measure_error = true;             // false: skip the reference evaluations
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
