#include "analysis/stress_chains.hpp"

#include "compiler/bound.hpp"
#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/metrics.hpp"
#include "runtime/prng.hpp"
#include "runtime/procedural.hpp"
#include "runtime/reference.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <stdexcept>

namespace passplan::analysis {

namespace {

constexpr std::array<bool, 4> colour_only{true, true, true, false};
constexpr int measured_channels = 3; // r, g, b: the chains keep alpha as loaded

runtime::Texture texture_of(int width, int height, const std::function<std::uint8_t(int, int)>& code) {
    runtime::Texture texture;
    texture.width = width;
    texture.height = height;
    texture.texels.resize(std::size_t(width) * std::size_t(height));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::uint8_t value = code(x, y);
            texture.at(x, y) = {value, value, value, value};
        }
    return texture;
}

// The first pass: the framebuffer takes `texture` as it is (REPLACE, no blending).
plan::Pass load_pass(const std::string& texture) {
    plan::Pass pass;
    plan::TextureStage stage;
    stage.texture = texture;
    stage.mode = TexEnvMode::Replace;
    pass.stages.push_back(stage);
    pass.result = texture;
    return pass;
}

// A fragment with the colour of `texture` (times the constant's alpha when `premultiply`)
// and alpha `alpha` from TEXTURE_ENV_COLOR.
plan::TextureStage colour_with_alpha(const std::string& texture, std::uint8_t alpha, bool premultiply = false) {
    plan::TextureStage stage;
    stage.texture = texture;
    stage.mode = TexEnvMode::Combine;
    stage.rgb.function = premultiply ? CombineFunction::Modulate : CombineFunction::Replace;
    stage.rgb.arguments[0] = {CombineSource::Texture, 0, CombineOperand::SrcColor};
    stage.rgb.arguments[1] = {CombineSource::Constant, 0, CombineOperand::SrcAlpha};
    stage.alpha.function = CombineFunction::Replace;
    stage.alpha.arguments[0] = {CombineSource::Constant, 0, CombineOperand::SrcAlpha};
    stage.constant = {0, 0, 0, alpha};
    return stage;
}

plan::TextureStage colour_of(const std::string& texture) {
    plan::TextureStage stage;
    stage.texture = texture;
    stage.mode = TexEnvMode::Replace;
    return stage;
}

plan::Pass blend_pass(std::vector<plan::TextureStage> stages, BlendFactor source, BlendFactor destination,
                      std::string result) {
    plan::Pass pass;
    pass.stages = std::move(stages);
    pass.blend.enabled = true;
    pass.blend.source_rgb = pass.blend.source_alpha = source;
    pass.blend.destination_rgb = pass.blend.destination_alpha = destination;
    pass.color_mask = colour_only;
    pass.result = std::move(result);
    return pass;
}

plan::Plan chain_plan(const std::string& name, std::vector<std::string> textures) {
    plan::Plan plan;
    plan.target = "stress";
    plan.expression = name;
    plan.framebuffer = PixelFormat::Rgba8888;
    plan.rounding = RoundingModel::Exact;
    plan.textures = std::move(textures);
    return plan;
}

std::string code_fraction(int code) { return code == 0 ? "0" : code == 255 ? "1" : fmt::format("{}/255", code); }

// The plan's first `steps` steps.
plan::Plan prefix_of(const plan::Plan& plan, std::size_t steps) {
    plan::Plan prefix = plan;
    prefix.steps.resize(std::min(steps, prefix.steps.size()));
    return prefix;
}

double quantized(double error_lsb) { return std::round(error_lsb / runtime::error_resolution_lsb) * runtime::error_resolution_lsb; }

// What one execution of a chain is observed for.
struct Observation {
    int passes = 0;
    runtime::ImageF reference;        // after `passes`
    runtime::ImageF reference_before; // after passes − k
    int window = 1;          // k
};

struct Measured {
    double max_lsb = 0;
    double mean_lsb = 0;
    double drift_lsb = 0;
    std::uint64_t stuck_pixels = 0;
};

// Runs `plan` once (dithered or not) and measures it at every observation.
std::vector<Measured> observe(const StressCase& stress_case, const plan::Plan& plan,
                              const std::vector<Observation>& observations, RoundingModel rounding, bool dither) {
    const PixelFormatInfo& format = info(plan.framebuffer);
    if (format.is_float) throw std::invalid_argument("stress chains measure integer framebuffers only");
    std::array<double, measured_channels> code_max{};
    for (int k = 0; k < measured_channels; ++k) code_max[std::size_t(k)] = double((1u << format.bits[std::size_t(k)]) - 1);

    const std::size_t pixels = std::size_t(stress_case.width) * std::size_t(stress_case.height);
    runtime::ColorCodes previous;
    std::vector<int> last_change(pixels * measured_channels, 0); // pass that last changed each sample
    std::vector<Measured> results(observations.size());
    std::size_t next = 0;
    const int setup = stress_case.setup_steps;

    runtime::ExecuteOptions options;
    options.rounding = rounding;
    options.dither_override = dither;
    options.after_step = [&](std::size_t step_index, const runtime::Framebuffer& framebuffer) {
        const int pass = int(step_index) - setup + 1; // 0: the setup's result
        if (pass < 0) return;
        if (pass > 0) {
            for (std::size_t p = 0; p < pixels; ++p)
                for (int k = 0; k < measured_channels; ++k)
                    if (framebuffer.color[p * 4 + std::size_t(k)] != previous[p * 4 + std::size_t(k)])
                        last_change[p * measured_channels + std::size_t(k)] = pass;
        }
        previous = framebuffer.color;
        if (next >= observations.size() || observations[next].passes != pass) return;
        const Observation& observation = observations[next];
        Measured& measured = results[next];
        double sum = 0, signed_sum = 0;
        for (std::size_t p = 0; p < pixels; ++p) {
            bool stuck = false;
            for (int k = 0; k < measured_channels; ++k) {
                const std::size_t channel = std::size_t(k);
                const double lsb = code_max[channel];
                const double reference = observation.reference.rgba[p * 4 + channel];
                const double error = quantized(framebuffer.color[p * 4 + channel] - reference * lsb);
                measured.max_lsb = std::max(measured.max_lsb, std::fabs(error));
                sum += std::fabs(error);
                signed_sum += error;
                const bool unchanged = last_change[p * measured_channels + channel] <= pass - observation.window;
                const double moved = std::fabs(reference - observation.reference_before.rgba[p * 4 + channel]) * lsb;
                if (unchanged && moved > 0.5 + 1e-9) stuck = true;
            }
            if (stuck) ++measured.stuck_pixels;
        }
        const double samples = double(pixels * measured_channels);
        measured.mean_lsb = sum / samples;
        measured.drift_lsb = signed_sum / samples;
        ++next;
    };
    runtime::Framebuffer framebuffer = runtime::make_framebuffer(stress_case.width, stress_case.height, plan.framebuffer);
    execute(plan, stress_case.bindings, framebuffer, options);
    return results;
}

compiler::BoundFacts chain_facts(const StressCase& stress_case, bool dither) {
    compiler::BoundFacts facts;
    facts.constant_error_lsb = 0; // the codes are the chain's meaning
    facts.dither = dither;
    for (const auto& [name, texture] : stress_case.bindings.textures) facts.texture_formats[name] = texture.base_format;
    return facts;
}

double colour_bound(const compiler::StepBound& step) {
    return std::max({step.channel_bound_lsb[0], step.channel_bound_lsb[1], step.channel_bound_lsb[2]});
}

bool exceeds(double measured, double bound) { return measured > bound * (1 + 1e-9) + 1e-6; }

} // namespace

std::vector<int> stress_pass_counts(int max_passes) {
    if (max_passes < 1) throw std::invalid_argument("stress_pass_counts: max_passes must be at least 1");
    std::vector<int> counts;
    for (long decade = 1; decade <= max_passes; decade *= 10)
        for (long factor : {1, 2, 5})
            if (decade * factor <= max_passes) counts.push_back(int(decade * factor));
    if (counts.back() != max_passes) counts.push_back(max_passes);
    return counts;
}

runtime::Texture every_code_texture(int height) {
    return texture_of(256, height, [](int x, int) { return std::uint8_t(x); });
}

runtime::Texture extreme_rows_texture(int width) {
    constexpr std::uint8_t extremes[] = {0, 1, 254, 255};
    return texture_of(width, 4, [&](int, int y) { return extremes[y]; });
}

StressCase feedback_case(runtime::Texture start, runtime::Texture source, std::uint8_t alpha) {
    StressCase stress_case;
    stress_case.name = "feedback";
    stress_case.description =
        fmt::format("fb <- (1 - a)*fb + a*A, a = {} = {:.5f}; blend (SRC_ALPHA, ONE_MINUS_SRC_ALPHA)", code_fraction(alpha),
                    alpha / 255.0);
    stress_case.width = start.width;
    stress_case.height = start.height;
    stress_case.bindings.textures["S"] = std::move(start);
    stress_case.bindings.textures["A"] = std::move(source);
    stress_case.build = [alpha](int passes) {
        plan::Plan plan = chain_plan("feedback", {"A", "S"});
        plan.steps.push_back(load_pass("S"));
        for (int i = 0; i < passes; ++i)
            plan.steps.push_back(blend_pass({colour_with_alpha("A", alpha)}, BlendFactor::SrcAlpha,
                                            BlendFactor::OneMinusSrcAlpha, "feedback"));
        return plan;
    };
    return stress_case;
}

StressCase equal_mix_case(runtime::Texture source) {
    StressCase stress_case;
    stress_case.name = "equal-mix";
    stress_case.description = "sum of n layers a*A, a = round(255/n)/255, n = N; blend (SRC_ALPHA, ONE) from 0";
    stress_case.width = source.width;
    stress_case.height = source.height;
    stress_case.bindings.textures["A"] = std::move(source);
    stress_case.prefix = false;
    stress_case.build = [](int layers) {
        const auto alpha = std::uint8_t(std::min(255, (255 + layers / 2) / layers)); // round(255/n), half up
        plan::Plan plan = chain_plan("equal-mix", {"A"});
        plan.steps.push_back(plan::Clear{plan::Rgba8{0, 0, 0, 0}, std::nullopt, std::nullopt});
        for (int i = 0; i < layers; ++i)
            plan.steps.push_back(
                blend_pass({colour_with_alpha("A", alpha)}, BlendFactor::SrcAlpha, BlendFactor::One, "equal-mix"));
        return plan;
    };
    return stress_case;
}

StressCase modulation_case(runtime::Texture start, runtime::Texture source) {
    StressCase stress_case;
    stress_case.name = "modulation";
    stress_case.description = "fb <- fb*A; blend (DST_COLOR, ZERO)";
    stress_case.width = start.width;
    stress_case.height = start.height;
    stress_case.bindings.textures["S"] = std::move(start);
    stress_case.bindings.textures["A"] = std::move(source);
    stress_case.build = [](int passes) {
        plan::Plan plan = chain_plan("modulation", {"A", "S"});
        plan.steps.push_back(load_pass("S"));
        for (int i = 0; i < passes; ++i)
            plan.steps.push_back(blend_pass({colour_of("A")}, BlendFactor::DstColor, BlendFactor::Zero, "modulation"));
        return plan;
    };
    return stress_case;
}

StressCase accumulation_case(runtime::Texture start, runtime::Texture term) {
    StressCase stress_case;
    stress_case.name = "accumulation";
    stress_case.description = "fb <- fb + T; blend (ONE, ONE)";
    stress_case.width = start.width;
    stress_case.height = start.height;
    stress_case.bindings.textures["S"] = std::move(start);
    stress_case.bindings.textures["T"] = std::move(term);
    stress_case.build = [](int passes) {
        plan::Plan plan = chain_plan("accumulation", {"S", "T"});
        plan.steps.push_back(load_pass("S"));
        for (int i = 0; i < passes; ++i)
            plan.steps.push_back(blend_pass({colour_of("T")}, BlendFactor::One, BlendFactor::One, "accumulation"));
        return plan;
    };
    return stress_case;
}

StressCase random_case(std::uint64_t seed, int width, int height) {
    StressCase stress_case;
    stress_case.name = fmt::format("random-{}", seed);
    stress_case.description = fmt::format(
        "random chain (seed {}): OVER a = k/255, premultiplied OVER, screen, fb*k/255 (k >= 200), fb + k/255 (k <= 4)",
        seed);
    stress_case.width = width;
    stress_case.height = height;
    const std::string names[] = {"R0", "R1", "R2", "R3"};
    for (std::uint64_t t = 0; t < 4; ++t)
        stress_case.bindings.textures[names[t]] = runtime::noise_texture(seed * 4 + t, width, height);
    stress_case.build = [seed, names](int passes) {
        plan::Plan plan = chain_plan(fmt::format("random-{}", seed), {"R0", "R1", "R2", "R3"});
        plan.steps.push_back(load_pass("R0"));
        for (int i = 0; i < passes; ++i) {
            // Pass i depends on output i of its own stream only, so plans of every length agree.
            const std::uint64_t bits = runtime::SplitMix64::output_at(~seed, std::uint64_t(i));
            const std::string& texture = names[(bits >> 8) & 3];
            const auto alpha = std::uint8_t(1 + ((bits >> 16) & 0xFF) % 254);
            const int kind = int((bits & 0xFF) % 100);
            if (kind < 35) {
                plan.steps.push_back(blend_pass({colour_with_alpha(texture, alpha)}, BlendFactor::SrcAlpha,
                                                BlendFactor::OneMinusSrcAlpha, "over"));
            } else if (kind < 60) {
                plan.steps.push_back(blend_pass({colour_with_alpha(texture, alpha, true)}, BlendFactor::One,
                                                BlendFactor::OneMinusSrcAlpha, "premultiplied over"));
            } else if (kind < 75) {
                plan.steps.push_back(
                    blend_pass({colour_of(texture)}, BlendFactor::OneMinusDstColor, BlendFactor::One, "screen"));
            } else {
                const bool modulate = kind < 90;
                const auto k = std::uint8_t(modulate ? 200 + (bits >> 24) % 55 : 1 + (bits >> 32) % 4);
                plan::Pass pass = blend_pass({}, modulate ? BlendFactor::DstColor : BlendFactor::One,
                                             modulate ? BlendFactor::Zero : BlendFactor::One,
                                             modulate ? "modulate" : "add");
                pass.primary_color = plan::Rgba8{k, k, k, 255};
                plan.steps.push_back(std::move(pass));
            }
        }
        return plan;
    };
    return stress_case;
}

std::vector<StressCase> quick_stress_cases() {
    std::vector<StressCase> cases;
    cases.push_back(feedback_case(extreme_rows_texture(), every_code_texture(), 26));
    cases.push_back(equal_mix_case(every_code_texture()));
    cases.push_back(modulation_case(extreme_rows_texture(), every_code_texture()));
    return cases;
}

std::vector<StressCase> default_stress_cases(std::uint64_t seed) {
    std::vector<StressCase> cases = quick_stress_cases();
    cases.push_back(accumulation_case(every_code_texture(),
                                      texture_of(256, 4, [](int, int y) { return std::uint8_t(y < 2 ? 1 : 2); })));
    cases.push_back(random_case(seed));
    cases.push_back(random_case(seed + 1));
    return cases;
}

StressCaseResult measure_stress_case(const StressCase& stress_case, const StressOptions& options,
                                     std::vector<BoundViolation>& violations) {
    StressCaseResult result;
    result.name = stress_case.name;
    result.description = stress_case.description;
    result.width = stress_case.width;
    result.height = stress_case.height;
    const std::vector<int> counts = stress_pass_counts(options.max_passes);

    // The plans to execute, each with the pass counts it is observed at.
    std::vector<std::pair<plan::Plan, std::vector<int>>> runs;
    if (stress_case.prefix) runs.emplace_back(stress_case.build(counts.back()), counts);
    else
        for (int count : counts) runs.emplace_back(stress_case.build(count), std::vector<int>{count});
    for (auto& run : runs) run.first.framebuffer = options.format;

    const std::size_t setup = std::size_t(stress_case.setup_steps);
    for (const auto& [plan, observed] : runs) {
        std::vector<Observation> observations;
        for (int count : observed) {
            Observation observation;
            observation.passes = count;
            observation.window = std::max(1, std::min(options.stuck_window, count));
            observation.reference = runtime::reference_clamped(prefix_of(plan, setup + std::size_t(count)), stress_case.bindings,
                                                      stress_case.width, stress_case.height);
            observation.reference_before =
                runtime::reference_clamped(prefix_of(plan, setup + std::size_t(count - observation.window)),
                                  stress_case.bindings, stress_case.width, stress_case.height);
            observations.push_back(std::move(observation));
        }
        const compiler::ErrorBound bound =
            compiler::bound_plan(plan, options.rounding, plan.framebuffer, chain_facts(stress_case, false));
        const compiler::ErrorBound dithered_bound =
            compiler::bound_plan(plan, options.rounding, plan.framebuffer, chain_facts(stress_case, true));
        const std::vector<Measured> plain = observe(stress_case, plan, observations, options.rounding, false);
        const std::vector<Measured> dithered = observe(stress_case, plan, observations, options.rounding, true);
        for (std::size_t i = 0; i < observed.size(); ++i) {
            const std::size_t step = setup + std::size_t(observed[i]) - 1;
            StressRow row;
            row.passes = observed[i];
            row.max_lsb = plain[i].max_lsb;
            row.mean_lsb = plain[i].mean_lsb;
            row.drift_lsb = plain[i].drift_lsb;
            row.stuck_pixels = plain[i].stuck_pixels;
            row.bound_lsb = colour_bound(bound.steps[step]) * options.bound_scale;
            row.dithered_max_lsb = dithered[i].max_lsb;
            row.dithered_mean_lsb = dithered[i].mean_lsb;
            row.dithered_drift_lsb = dithered[i].drift_lsb;
            row.dithered_stuck_pixels = dithered[i].stuck_pixels;
            row.dithered_bound_lsb = colour_bound(dithered_bound.steps[step]) * options.bound_scale;
            if (exceeds(row.max_lsb, row.bound_lsb)) {
                row.within_bound = false;
                violations.push_back({stress_case.name, row.passes, false, row.max_lsb, row.bound_lsb});
            }
            if (exceeds(row.dithered_max_lsb, row.dithered_bound_lsb)) {
                row.within_bound = false;
                violations.push_back({stress_case.name, row.passes, true, row.dithered_max_lsb, row.dithered_bound_lsb});
            }
            result.rows.push_back(row);
        }
    }
    return result;
}

StressResult run_stress(const std::vector<StressCase>& cases, const StressOptions& options,
                        const std::function<void(std::size_t, std::size_t, const StressCase&)>& progress) {
    StressResult result;
    for (std::size_t i = 0; i < cases.size(); ++i) {
        if (progress) progress(i, cases.size(), cases[i]);
        result.cases.push_back(measure_stress_case(cases[i], options, result.violations));
    }
    return result;
}

std::vector<std::vector<std::uint16_t>> chain_codes(const StressCase& stress_case, const std::vector<int>& counts,
                                                    RoundingModel rounding, bool dither) {
    std::vector<std::vector<std::uint16_t>> codes(counts.size());
    std::map<int, std::vector<std::size_t>> wanted; // pass count → indices into counts
    for (std::size_t i = 0; i < counts.size(); ++i) wanted[counts[i]].push_back(i);
    auto run = [&](const plan::Plan& plan) {
        runtime::ExecuteOptions options;
        options.rounding = rounding;
        options.dither_override = dither;
        options.after_step = [&](std::size_t step_index, const runtime::Framebuffer& framebuffer) {
            const int pass = int(step_index) - stress_case.setup_steps + 1;
            if (auto found = wanted.find(pass); found != wanted.end())
                for (std::size_t index : found->second)
                    if (codes[index].empty()) codes[index] = framebuffer.color.to_words();
        };
        runtime::Framebuffer framebuffer = runtime::make_framebuffer(stress_case.width, stress_case.height, plan.framebuffer);
        execute(plan, stress_case.bindings, framebuffer, options);
    };
    if (counts.empty()) return codes;
    if (stress_case.prefix) {
        run(stress_case.build(*std::max_element(counts.begin(), counts.end())));
        return codes;
    }
    const std::map<int, std::vector<std::size_t>> all = wanted;
    for (const auto& [count, indices] : all) {
        wanted = {{count, indices}}; // a plan of `count` passes answers for that count only
        run(stress_case.build(count));
    }
    return codes;
}

} // namespace passplan::analysis
