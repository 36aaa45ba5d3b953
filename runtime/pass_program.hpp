#pragma once
// A pass compiled for the span pipeline: the stage list of one plan::Pass (combine.hpp,
// fragment_ops.hpp, blend.hpp), or one fused stage when a fast path matches
// (fast_paths.hpp), built once and run over many spans.
//
// Two kinds of fragments feed it. A full-screen pass (the executor) makes every pixel a
// fragment: its stages sample texel (x, y) of every texture for pixel (x, y), load the
// bound primary colour and test the pass's one quad depth. Geometry (the scene renderer)
// brings its own fragments: the caller sets the span's coverage (`alive`), per-lane depth
// codes, the sampled texels of every unit and the interpolated primary colour, and the
// program runs the rest, sampling itself only the temporaries it reads at the fragment's
// window position (`window_textures`). Its tests then split in two: when no alpha test can discard a
// fragment after texturing (ES 1.1 §4.1: scissor, alpha, stencil, depth), scissor, stencil
// and depth run first (`run_tests`), so a hidden fragment never samples or shades; with an
// alpha test they run in their place, after the units, as the spec orders them.

#include "compiler/plan.hpp"
#include "runtime/blend.hpp"
#include "runtime/combine.hpp"
#include "runtime/fast_paths.hpp"
#include "runtime/fog.hpp"
#include "runtime/fragment_ops.hpp"
#include "runtime/image.hpp"
#include "runtime/span.hpp"

#include <array>
#include <optional>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace passplan::runtime {

enum class FragmentInputs : unsigned char {
    FullScreen, // every pixel, texel (x, y) for pixel (x, y), the pass's quad depth
    External,   // the caller fills alive, fragment_depth, texel[unit], primary and fog_coordinate
};

// Finds the texture a stage names (a binding or a temporary); throws InputError if none.
using TextureLookup = std::function<const Texture&(const std::string& name)>;

struct PassProgramOptions {
    RoundingModel model = RoundingModel::Exact;
    bool dither = false;
    bool fast_paths = true; // full-screen passes only
    FragmentInputs inputs = FragmentInputs::FullScreen;
    bool early_tests = true; // external inputs: run the tests first when the spec allows it
    // External inputs: textures the program samples itself, texel (x, y) for the fragment at
    // pixel (x, y), as a full-screen pass does (temporaries, which hold a copy of a framebuffer).
    std::set<std::string> window_textures{};
};

class PassProgram {
public:
    // Checks and compiles pass number `pass_number` (1-based, for messages) of `plan`; every
    // mistake is an InputError naming the pass and unit. The program keeps pointers to
    // `framebuffer` and to the textures `find_texture` returns.
    PassProgram(const plan::Plan& plan, const plan::Pass& pass, int pass_number, const TextureLookup& find_texture,
                const Bindings& bindings, Framebuffer& framebuffer, const PassProgramOptions& options);
    PassProgram(const PassProgram&) = delete;
    PassProgram& operator=(const PassProgram&) = delete;

    int unit_count() const { return unit_count_; }
    bool fused() const { return fused_; }
    // The texture unit `unit` samples, null when it names none.
    const Texture* unit_texture(int unit) const { return samples_[std::size_t(unit)].texture; }
    // Whether any unit (or the fragment colour of a pass without units) reads the primary colour.
    bool reads_primary() const { return reads_primary_; }
    // External inputs: whether the depth and stencil tests run before texturing.
    bool tests_first() const { return !tests_.empty(); }
    // Whether a test (scissor, alpha, stencil, depth) may discard fragments.
    bool may_discard() const { return may_discard_; }

    // External inputs: the tests that may run before texturing (none when !tests_first()).
    void run_tests(SpanState& span) const { run_stages(tests_, span); }
    // Everything else: for full-screen inputs the whole pass. For external inputs the caller
    // has filled texel[unit] with raw RGBA8 texels; the base format's mapping comes first.
    void run(SpanState& span) const { run_stages(stages_, span); }

private:
    std::array<SampleContext, max_texture_units> samples_{};
    PrimaryContext primary_;
    std::array<UnitProgram, max_texture_units> units_;
    int unit_count_ = 0;
    bool reads_primary_ = false;
    ScissorContext scissor_;
    FogContext fog_;
    AlphaTestContext alpha_test_;
    StencilDepthContext stencil_depth_;
    BlendContext blend_;
    LogicOpContext logic_;
    StoreContext store_;
    FastPathContext fast_path_;
    bool fused_ = false;
    bool may_discard_ = false;
    std::vector<Stage> tests_;
    std::vector<Stage> stages_;
};

// Runs `program` over rows [y0, y1) and columns [x0, x1) of `framebuffer` as a full-screen
// pass; returns the fragments stored (alive after every test). `spans` counts stage-list runs.
std::uint64_t run_full_screen(const PassProgram& program, const Framebuffer& framebuffer, int x0, int y0, int x1,
                              int y1, SpanState& span, std::uint64_t& spans);

} // namespace passplan::runtime
