#pragma once
// Comparing the GL device with the emulator's model of it, for the GL tests: one device a
// program (GALLIUM_DRIVER picks Mesa's driver once, when the display opens), value-by-value
// comparison, and random plans (tests/common/random_plans.hpp) run on both.
// PASSPLAN_DUMP_PLANS=DIR writes each differing plan to DIR/planN.json, for
// `passplan check --plan`.

#include "gl/execute.hpp"

#include "compiler/emit_text.hpp"
#include "compiler/plan_json.hpp"
#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/procedural.hpp"
#include "support/diagnostic.hpp"
#include "tests/common/fog_state.hpp"
#include "tests/common/random_plans.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace passplan::gl::testing {

using test_support::Random;

inline Device& device_on(const char* driver) {
    ::setenv("GALLIUM_DRIVER", driver, 1);
    ::setenv("LIBGL_ALWAYS_SOFTWARE", "1", 1);
    static std::unique_ptr<Device> shared = std::make_unique<Device>();
    return *shared;
}

struct Comparison {
    std::size_t values = 0;
    std::size_t differing = 0;
    std::string first;
};

inline Comparison compare(const runtime::Framebuffer& device_result, const runtime::Framebuffer& emulator_result) {
    Comparison comparison;
    comparison.values = device_result.color.size();
    for (std::size_t i = 0; i < device_result.color.size(); ++i) {
        if (device_result.color[i] == emulator_result.color[i]) continue;
        if (comparison.differing++ == 0)
            comparison.first = "pixel " + std::to_string(i / 4 % std::size_t(device_result.width)) + "," +
                               std::to_string(i / 4 / std::size_t(device_result.width)) + " channel " +
                               std::to_string(i % 4) + ": device " + std::to_string(device_result.color[i]) +
                               ", emulator " + std::to_string(emulator_result.color[i]);
    }
    return comparison;
}

// "" when the two agree, else how many values differ and the first.
inline std::string differences(const runtime::Framebuffer& device_result, const runtime::Framebuffer& emulator_result) {
    const Comparison comparison = compare(device_result, emulator_result);
    if (comparison.differing == 0) return "";
    return std::to_string(comparison.differing) + " of " + std::to_string(comparison.values) + " values differ, first at " +
           comparison.first;
}

inline std::string texture_formats(const runtime::Bindings& bindings) {
    std::string text;
    for (const auto& [name, texture] : bindings.textures) text += " " + name + " " + std::string(name_of(texture.base_format));
    const runtime::Texture& colour = *bindings.primary_color;
    if (colour.width > 1) return text + ", a colour a pixel";
    const plan::Rgba8& texel = colour.texels.at(0);
    return text + ", colour (" + std::to_string(texel[0]) + ", " + std::to_string(texel[1]) + ", " +
           std::to_string(texel[2]) + ", " + std::to_string(texel[3]) + ")";
}

// The emulator's result of `plan` under `model`.
inline runtime::Framebuffer emulate(const plan::Plan& plan, const runtime::Bindings& bindings, int width, int height,
                                    RoundingModel model) {
    runtime::Framebuffer framebuffer =
        runtime::make_framebuffer(width, height, plan.framebuffer, plan.depth_bits, plan.stencil_bits);
    runtime::ExecuteOptions options;
    options.rounding = model;
    runtime::execute(plan, bindings, framebuffer, options);
    return framebuffer;
}

// Noise in every texture the plan reads, and one vertex colour.
inline runtime::Bindings noise_bindings(const plan::Plan& plan, int width, int height) {
    runtime::Bindings bindings;
    std::uint64_t seed = 1;
    for (const std::string& name : plan.textures)
        bindings.textures[name] = runtime::generate_procedural(runtime::Noise{seed++}, width, height);
    if (plan.uses_primary_color) bindings.primary_color = runtime::generate_procedural(runtime::Noise{seed}, 1, 1);
    return bindings;
}

// The number of the first step after which the device and the emulator differ.
inline std::size_t first_differing_step(Device& device, const plan::Plan& plan, const runtime::Bindings& bindings, int size,
                                 RoundingModel model) {
    for (std::size_t steps = 1; steps < plan.steps.size(); ++steps) {
        plan::Plan prefix = plan;
        prefix.steps.resize(steps);
        const GlRun run = execute_on_device(device, prefix, bindings, size, size);
        if (compare(run.framebuffer, emulate(prefix, bindings, size, size, model)).differing > 0) return steps;
    }
    return plan.steps.size();
}

// Runs `plans` random plans on the device and under `model`; every value must agree. With
// `fog`, passes have fog too, and a fog coordinate is bound (one, or one a pixel).
inline void expect_random_plans_match(Device& device, RoundingModel model, int plans, std::uint64_t seed,
                                      bool fog = false) {
    static constexpr PixelFormat formats[] = {PixelFormat::Rgba8888, PixelFormat::Rgb888, PixelFormat::Rgb565,
                                              PixelFormat::Rgba4444, PixelFormat::Rgba5551};
    static constexpr TextureFormat input_formats[] = {TextureFormat::Rgba,  TextureFormat::Rgba,
                                                      TextureFormat::Rgb,   TextureFormat::Alpha,
                                                      TextureFormat::Luminance, TextureFormat::LuminanceAlpha};
    constexpr int size = 8;
    test_support::RandomPlanOptions options;
    options.es_blend_factors = true;
    options.depth_stencil = true;
    options.fog = fog;
    Random random(seed);
    std::size_t values = 0, differing = 0, failed_plans = 0;
    for (int index = 0; index < plans; ++index) {
        plan::Plan plan = test_support::random_plan(random, random.pick(formats), options);
        plan.rounding = model;
        runtime::Bindings bindings;
        for (const std::string& name : plan.textures)
            bindings.textures[name] = test_support::random_texture(random, size, random.pick(input_formats));
        // One vertex colour, or one a pixel.
        bindings.primary_color = test_support::random_texture(random, random.chance(0.5) ? 1 : size, TextureFormat::Rgba);
        if (fog)
            bindings.fog_coordinate = test_support::random_texture(random, random.chance(0.3) ? 1 : size, TextureFormat::Rgba);
        runtime::Framebuffer emulated;
        GlRun run;
        try {
            emulated = emulate(plan, bindings, size, size, model);
            run = execute_on_device(device, plan, bindings, size, size);
        } catch (const InputError& error) {
            ADD_FAILURE() << "random plan " << index << " was refused: " << error.what() << "\n" << plan::emit_text(plan);
            continue;
        }
        const Comparison comparison = compare(run.framebuffer, emulated);
        values += comparison.values;
        differing += comparison.differing;
        if (comparison.differing > 0 && std::getenv("PASSPLAN_DUMP_PLANS")) {
            const std::string path = std::string(std::getenv("PASSPLAN_DUMP_PLANS")) + "/plan" + std::to_string(index) + ".json";
            if (FILE* file = std::fopen(path.c_str(), "w")) {
                std::fputs(plan::plan_to_json(plan).c_str(), file);
                std::fclose(file);
            }
        }
        if (comparison.differing > 0 && ++failed_plans <= 5)
            ADD_FAILURE() << "random plan " << index << " into " << info(plan.framebuffer).name << ": "
                          << comparison.differing << " of " << comparison.values << " values differ from step "
                          << first_differing_step(device, plan, bindings, size, model) << " on, first at "
                          << comparison.first << "; textures" << texture_formats(bindings) << "\n"
                          << plan::emit_text(plan);
    }
    std::printf("%d random plans%s under %s: %zu of %zu values differ (%zu plans)\n", plans, fog ? " with fog" : "",
                std::string(name_of(model)).c_str(), differing, values, failed_plans);
    EXPECT_EQ(differing, 0u);
}

// --- fog ----------------------------------------------------------------------------------

using test_support::fog_of;

// One pass, REPLACE(A) of noise or (without a unit) a glColor, fogged with `fog`; column x has
// fog coordinate x/255, so every code of c meets 64 colours.
inline Comparison compare_fog(Device& device, const plan::FogState& fog, bool with_unit, RoundingModel model) {
    plan::Plan plan;
    plan.rounding = model;
    plan::Pass pass;
    if (with_unit) {
        plan.textures = {"A"};
        plan::TextureStage stage;
        stage.texture = "A";
        stage.mode = TexEnvMode::Replace;
        pass.stages = {stage};
    } else {
        pass.primary_color = plan::Rgba8{200, 90, 17, 255};
    }
    pass.fog = fog;
    plan.steps = {pass};
    const int width = 256, height = 64;
    runtime::Bindings bindings;
    bindings.textures["A"] = runtime::generate_procedural(runtime::Noise{5}, width, height);
    bindings.fog_coordinate = runtime::generate_procedural(runtime::Gradient{runtime::GradientAxis::X}, width, height);
    const GlRun run = execute_on_device(device, plan, bindings, width, height);
    return compare(run.framebuffer, emulate(plan, bindings, width, height, model));
}

// 60 fog states: each mode, LINEAR over ranges that shrink and shift (one reversed end to
// start among them), densities from 0.05 to 7.3, a fog colour each; every fifth without a unit.
inline std::vector<std::pair<plan::FogState, bool>> many_fog_states() {
    static constexpr FogMode modes[] = {FogMode::Linear, FogMode::Exp, FogMode::Exp2};
    std::vector<std::pair<plan::FogState, bool>> states;
    for (int i = 0; i < 60; ++i) {
        const plan::Rgba8 colour{std::uint8_t(i * 7), std::uint8_t(255 - i), std::uint8_t(i * 13), 0};
        states.emplace_back(fog_of(modes[i % 3], -0.3 + i * 0.0074, 1.1 - i * 0.0082, 0.05 + i * 0.122, colour), i % 5 != 0);
    }
    return states;
}

} // namespace passplan::gl::testing
