#pragma once
// bound: a sound static bound of |pipeline − exact| for a plan, per step and for the output,
// in LSB of the framebuffer format, with the share of every rounding step.
//
// The plan itself is interpreted abstractly (an abstract interpretation in the manner of
// Fluctuat and Daisy): every value a unit, a blend, a store or a copy produces carries an
// interval of its real value and bounds on how far the pipeline's code and the clamped
// reference may be from it (compiler/bound_domain.hpp). Each rounding step adds its own
// worst case for the chosen rounding model (compiler/rounding_error.hpp); errors then
// propagate through products, lerps, sums, scales, DOT3 and blends using the intervals;
// clamping never increases an error, but where an intermediate's exact value may leave
// [0,1] the clamp itself is an error against the exact meaning (clamped once, at the
// output), bounded apart as saturation. docs/precision.md ("Static bound") has the rules,
// the constants and a worked example.
//
// Inputs (textures, the bound colour) are exact 8-bit values anywhere in [0,1] unless
// BoundFacts narrow them; constants (TEXTURE_ENV_COLOR, a pass's glColor, BLEND_COLOR) are
// the 8-bit codes of real constants, within BoundFacts::constant_error_lsb of them.
// Soundness is a property test over random plans and inputs
// (tests/runtime/bound_soundness_test.cpp).

#include "compiler/gl_enums.hpp"
#include "compiler/ir.hpp"
#include "compiler/pixel_format.hpp"
#include "compiler/plan.hpp"
#include "compiler/plan_meaning.hpp"

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace passplan::compiler {

// What is known about a plan's inputs.
struct BoundFacts {
    // Per channel [lo, hi] of an input texture (by name) or of "color"; default [0,1].
    std::map<std::string, std::array<std::pair<double, double>, 4>> inputs;
    // Base formats of input textures (they decide what classic modes read); an input not
    // listed may have any format, and every one is accounted for.
    std::map<std::string, TextureFormat> texture_formats;
    // How far each 8-bit constant may be from the real constant it stands for, in 8-bit
    // LSB: 0.5 for constants rounded from reals (the compiler's), 0 when the codes are the
    // meaning (hand-written plans).
    double constant_error_lsb = 0.5;
    // Set: every pass dithers (or not) whatever the plan says, as runtime::ExecuteOptions.
    std::optional<bool> dither;
    // The fog coordinates c the fragments of passes with fog may have; default [0, 1], what
    // an 8-bit fog_coordinate binding gives.
    std::pair<double, double> fog_coordinate{0.0, 1.0};
    // Per step index, per channel [lo, hi] of the exact value the framebuffer holds after
    // the step where its fragments are written (what the compiler knows of its plan's
    // meaning, compiler/plan_meaning.hpp). A blend whose exact value stays within [0, 1]
    // cannot saturate, however wide interval arithmetic over the plan finds it.
    std::map<std::size_t, std::array<std::pair<double, double>, 4>> step_values;
};

enum class ErrorSourceKind : std::uint8_t {
    Stage,      // a texture unit's rounding
    Blend,      // the blender's rounding (products and the final conversion)
    Store,      // converting a fragment into the framebuffer's format
    Read,       // reading a narrow framebuffer back as 8 bits (blenders, copies)
    Clear,      // a clear colour stored into the framebuffer's format
    Constant,   // an 8-bit constant standing for a real one
    Saturation, // a unit or blend whose exact value may leave [0,1] and is clamped
    Decision,   // an alpha test that rounding may decide the other way
    LogicOp,    // a logic op on codes: bounded by the whole range
    Fog,        // the fog blend's rounding, and a fog factor computed in float
};

std::string_view name_of(ErrorSourceKind kind);

// One place that contributes error.
struct ErrorSource {
    std::size_t step = 0; // index into plan.steps
    int unit = -1;        // texture unit, or −1 (blend, store, copy, clear, …)
    ErrorSourceKind kind = ErrorSourceKind::Stage;
    std::string description; // "step 2 (pass 2), unit 1: MODULATE rounds"
    double own_error_lsb = 0; // what the step itself adds, in LSB of its own output
};

// A unit or blend whose exact value may leave [0,1].
struct SaturationSite {
    std::size_t step = 0;
    int unit = -1;                           // −1: the blend
    std::array<bool, 4> channels{};          // r, g, b, a
    double distance_lsb = 0;                 // how far outside [0,1] it may go, in 8-bit LSB
};

// The framebuffer's contents after one step, in LSB of the framebuffer format (8-bit LSB
// for float32), the largest over the stored channels.
struct StepBound {
    std::size_t step = 0;
    std::string what;              // "pass 1", "copy to $7", "clear"
    double bound_lsb = 0;          // |pipeline − exact| ≤ bound_lsb = rounding + saturation + constant
    double rounding_lsb = 0;       // |pipeline − clamped reference|
    double saturation_lsb = 0;     // saturation's part of |clamped reference − exact|
    double constant_lsb = 0;       // rounded constants' part of it
    std::array<double, 4> channel_bound_lsb{}; // per channel (0 where not stored)
    bool may_saturate = false;     // some unit or the blend of this step may clamp
    int rounding_steps = 0;        // roundings this step performs (units, blend, store, reads)
};

// One source's first-order share of the output bound.
struct Contribution {
    std::size_t source = 0;                  // index into ErrorBound::sources
    double lsb = 0;                          // the largest over the stored channels
    std::array<double, 4> channel_lsb{};
};

struct ErrorBound {
    RoundingModel model = RoundingModel::Exact;
    PixelFormat format = PixelFormat::Rgba8888;
    std::array<int, 4> channel_bits{};       // bits per output channel, 0 = not stored
    std::vector<ErrorSource> sources;
    std::vector<StepBound> steps;
    std::vector<SaturationSite> saturation_sites;
    // The output: what the framebuffer holds after the last step.
    double max_lsb = 0;                      // |pipeline − exact| ≤ max_lsb in every stored channel
    std::array<double, 4> channel_lsb{};
    double rounding_lsb = 0;
    double saturation_lsb = 0;
    double constant_lsb = 0;
    double higher_order_lsb = 0;             // the part no single source owns (products of errors)
    std::vector<Contribution> attribution;   // non-zero shares, largest first
    int rounding_steps = 0;                  // over the whole plan
};

// Facts for a plan compiled from `graph`: every constant the plan holds is one of the
// graph's constants in [0,1], its complement, 0 or 1, so each is as far from its real value
// as the worst of the graph's constants rounds (0 when they are all k/255); and with the
// plan's `meaning`, the range of each step's exact value (compiler/ranges.hpp), the inputs
// in [0, 1] and each temporary within the range of the value it holds.
BoundFacts bound_facts_for(const ir::Graph& graph, const PlanMeaning& meaning = {});

// The bound of `plan` executed with `model` into a framebuffer of `format`. A plan the
// runtime would reject (a stage that reads TEXTURE without naming one, …) is an InputError.
ErrorBound bound_plan(const plan::Plan& plan, RoundingModel model, PixelFormat format,
                      const BoundFacts& facts = {});

// The same with the plan's own rounding model and framebuffer format.
ErrorBound bound_plan(const plan::Plan& plan, const BoundFacts& facts = {});

// A short table: per step, then the output and its largest contributions.
std::string format_error_bound(const ErrorBound& bound, std::size_t contributions = 8);

} // namespace passplan::compiler
