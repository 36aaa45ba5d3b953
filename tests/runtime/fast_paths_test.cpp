// The fused passes (the byte shapes and the register programs) compute the same bytes as
// the general stage lists, on every instruction set.
#include "runtime/fast_paths.hpp"

#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/lane_kernels.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

namespace passplan::runtime {
namespace {

Texture random_texture(std::mt19937& random, int width, int height, TextureFormat base_format = TextureFormat::Rgba) {
    Texture texture;
    texture.width = width;
    texture.height = height;
    texture.base_format = base_format;
    texture.texels.resize(std::size_t(width) * std::size_t(height));
    for (auto& texel : texture.texels)
        for (auto& channel : texel) channel = std::uint8_t(random());
    return texture;
}

plan::TextureStage stage(const std::string& texture, TexEnvMode mode) {
    plan::TextureStage result;
    result.texture = texture;
    result.mode = mode;
    return result;
}

plan::Pass shaped_pass(bool modulate, int blend) {
    plan::Pass pass;
    pass.stages = {stage("A", TexEnvMode::Replace)};
    if (modulate) pass.stages.push_back(stage("B", TexEnvMode::Modulate));
    if (blend > 0) {
        pass.blend.enabled = true;
        const bool add = blend == 1;
        pass.blend.source_rgb = pass.blend.source_alpha = add ? BlendFactor::One : BlendFactor::SrcAlpha;
        pass.blend.destination_rgb = pass.blend.destination_alpha = add ? BlendFactor::One : BlendFactor::OneMinusSrcAlpha;
    }
    return pass;
}

// Any blend: random factors (SRC_ALPHA_SATURATE among them), equations and constant colour.
void randomize_blend(std::mt19937& random, plan::BlendState& blend) {
    constexpr BlendFactor factors[] = {
        BlendFactor::Zero,          BlendFactor::One,          BlendFactor::SrcColor,
        BlendFactor::OneMinusSrcColor, BlendFactor::SrcAlpha,  BlendFactor::OneMinusSrcAlpha,
        BlendFactor::DstAlpha,      BlendFactor::OneMinusDstAlpha, BlendFactor::DstColor,
        BlendFactor::OneMinusDstColor, BlendFactor::SrcAlphaSaturate, BlendFactor::ConstantColor,
        BlendFactor::OneMinusConstantColor, BlendFactor::ConstantAlpha, BlendFactor::OneMinusConstantAlpha};
    constexpr BlendEquation equations[] = {BlendEquation::Add, BlendEquation::Subtract, BlendEquation::ReverseSubtract,
                                           BlendEquation::Min, BlendEquation::Max};
    auto factor = [&] { return factors[random() % std::size(factors)]; };
    auto equation = [&] { return equations[random() % std::size(equations)]; };
    blend.enabled = true;
    blend.source_rgb = factor();
    blend.destination_rgb = factor();
    blend.source_alpha = factor();
    blend.destination_alpha = factor();
    blend.equation_rgb = equation();
    blend.equation_alpha = random() % 2 ? equation() : blend.equation_rgb;
    blend.constant = Rgba8{std::uint8_t(random()), std::uint8_t(random()), std::uint8_t(random()), std::uint8_t(random())};
}

struct Outcome {
    Framebuffer framebuffer;
    ExecuteCounters counters;
};

Outcome run(const plan::Plan& plan, const Bindings& bindings, bool fast_paths, PixelFormat format = PixelFormat::Rgba8888,
            RoundingModel model = RoundingModel::Exact) {
    Outcome outcome{make_framebuffer(71, 13, format), {}};
    // Channels a format does not store hold something other than 0, which both paths keep.
    for (std::size_t i = 0; i < outcome.framebuffer.color.size(); ++i)
        outcome.framebuffer.color.set(i, std::uint32_t(i * 7 % 256));
    // A non-trivial destination: clear, then an unfused pass of noise.
    plan::Plan prepared = plan;
    plan::Pass noise;
    noise.stages = {stage("C", TexEnvMode::Replace)};
    noise.color_mask = {true, true, true, true};
    noise.scissor = plan::Scissor{0, 0, 1000, 1000}; // a test keeps it off the fast path
    prepared.steps.insert(prepared.steps.begin(), noise);
    ExecuteOptions options;
    options.fast_paths = fast_paths;
    options.rounding = model;
    outcome.counters = execute(prepared, bindings, outcome.framebuffer, options);
    return outcome;
}

class FastPaths : public ::testing::Test {
protected:
    void SetUp() override {
        std::mt19937 random(99);
        for (const char* name : {"A", "B", "C"}) bindings.textures[name] = random_texture(random, 71, 13);
        bindings.textures["RGB"] = random_texture(random, 71, 13, TextureFormat::Rgb);
    }
    // Runs `pass` with and without fast paths on every instruction set (the stage lists on the
    // scalar one are the reference) and compares the bytes; returns how many runs were fused.
    int fused_on_every_set(const plan::Pass& pass, PixelFormat format, RoundingModel model, int index) {
        const std::vector<std::string> sets = lanes::instruction_sets();
        plan::Plan plan;
        plan.steps = {pass};
        lanes::use_instruction_set(int(sets.size()) - 1);
        const Outcome general = run(plan, bindings, false, format, model);
        int fused = 0;
        for (int set = 0; set < int(sets.size()); ++set) {
            lanes::use_instruction_set(set);
            const Outcome fast = run(plan, bindings, true, format, model);
            fused += fast.counters.fast_path_passes > 0 ? 1 : 0;
            const std::string where = "pass " + std::to_string(index) + " into " + std::string(info(format).name) +
                                      " under " + std::string(name_of(model)) + " on " + sets[std::size_t(set)];
            EXPECT_EQ(fast.framebuffer.color, general.framebuffer.color) << where;
            EXPECT_EQ(fast.framebuffer.color_float, general.framebuffer.color_float) << where;
        }
        lanes::use_instruction_set(-1);
        return fused;
    }
    Bindings bindings;
};

// MODULATE(PREVIOUS, TEXTURE) instead of MODULATE(TEXTURE, PREVIOUS) in unit 1.
plan::Pass swapped_arguments(plan::Pass pass) {
    pass.stages[1].mode = TexEnvMode::Combine;
    std::swap(pass.stages[1].rgb.arguments[0], pass.stages[1].rgb.arguments[1]);
    std::swap(pass.stages[1].alpha.arguments[0], pass.stages[1].alpha.arguments[1]);
    return pass;
}

TEST_F(FastPaths, EveryShapeMatchesTheGeneralPathUnderEveryModelAndEightBitFormat) {
    for (PixelFormat format : {PixelFormat::Rgba8888, PixelFormat::Rgb888, PixelFormat::L8, PixelFormat::A8})
        for (RoundingModel model : {RoundingModel::Exact, RoundingModel::Truncate, RoundingModel::Swrast,
                                    RoundingModel::Llvmpipe, RoundingModel::Softpipe})
            for (bool modulate : {false, true})
                for (bool swapped : {false, true})
                    for (int blend : {0, 1, 2}) {
                        if (swapped && !modulate) continue;
                        const plan::Pass pass = swapped ? swapped_arguments(shaped_pass(modulate, blend)) : shaped_pass(modulate, blend);
                        plan::Plan plan;
                        plan.steps = {pass, pass};
                        const Outcome fast = run(plan, bindings, true, format, model);
                        const Outcome general = run(plan, bindings, false, format, model);
                        // OVER is fused where the model blends as exact or truncate does, or
                        // where its units are integers (a register program: swrast).
                        const bool fused = blend != 2 || model == RoundingModel::Exact ||
                                           model == RoundingModel::Truncate || model == RoundingModel::Swrast;
                        const std::string where = std::string(info(format).name) + " " + std::string(name_of(model)) +
                                                  (modulate ? " modulate" : "") +
                                                  (swapped ? " swapped" : "") + " blend " + std::to_string(blend);
                        EXPECT_EQ(fast.counters.fast_path_passes, fused ? 2 : 0) << where;
                        EXPECT_EQ(general.counters.fast_path_passes, 0);
                        EXPECT_EQ(fast.counters.fragments_written, general.counters.fragments_written);
                        ASSERT_EQ(fast.framebuffer.color, general.framebuffer.color) << where;
                    }
}

TEST_F(FastPaths, ShapesIntoOtherFormatsMatchTheGeneralPathOnEveryInstructionSet) {
    const std::vector<std::string> sets = lanes::instruction_sets();
    for (PixelFormat format : {PixelFormat::Rgb565, PixelFormat::Rgba4444, PixelFormat::Rgba5551, PixelFormat::Rgba16,
                               PixelFormat::Float32})
        for (RoundingModel model : {RoundingModel::Exact, RoundingModel::Truncate})
            for (bool modulate : {false, true})
                for (bool swapped : {false, true})
                    for (int blend : {0, 1}) {
                        if (swapped && !modulate) continue;
                        const plan::Pass pass = swapped ? swapped_arguments(shaped_pass(modulate, blend)) : shaped_pass(modulate, blend);
                        plan::Plan plan;
                        plan.steps = {pass, pass};
                        lanes::use_instruction_set(int(sets.size()) - 1);
                        const Outcome general = run(plan, bindings, false, format, model);
                        for (int set = 0; set < int(sets.size()); ++set) {
                            lanes::use_instruction_set(set);
                            const Outcome fast = run(plan, bindings, true, format, model);
                            const std::string where = std::string(info(format).name) + " " + std::string(name_of(model)) +
                                                      (modulate ? " modulate" : "") + (swapped ? " swapped" : "") +
                                                      " blend " + std::to_string(blend) + " on " + sets[std::size_t(set)];
                            EXPECT_EQ(fast.counters.fast_path_passes, 2) << where;
                            ASSERT_EQ(fast.framebuffer.color, general.framebuffer.color) << where;
                            ASSERT_EQ(fast.framebuffer.color_float, general.framebuffer.color_float) << where;
                        }
                    }
    lanes::use_instruction_set(-1);
}

// The fused stores into float32 compute v/255 without a division where the machine has
// fused multiply-add: every code v, and every code added onto every stored v'/255, gives the
// float of the double arithmetic, on every instruction set.
TEST(FusedFloatStores, EveryCodeAndEverySumOfTwoCodesIsTheDoubleArithmeticRoundedOnce) {
    Bindings bindings;
    for (const char* name : {"A", "B"}) {
        Texture& texture = bindings.textures[name];
        texture.width = texture.height = 256;
        texture.base_format = TextureFormat::Rgba;
        texture.texels.resize(256 * 256);
        // A's code is the column, B's the row: the pixels hold every pair of codes.
        for (int y = 0; y < 256; ++y)
            for (int x = 0; x < 256; ++x)
                for (int c = 0; c < 4; ++c) texture.texels[std::size_t(y * 256 + x)][std::size_t(c)] = std::uint8_t(name[0] == 'A' ? x : y);
    }
    plan::Pass first = shaped_pass(false, 0);
    plan::Pass second = shaped_pass(false, 1);
    second.stages[0].texture = "B";
    plan::Plan plan;
    plan.steps = {first, second};
    const std::vector<std::string> sets = lanes::instruction_sets();
    for (int set = 0; set < int(sets.size()); ++set) {
        lanes::use_instruction_set(set);
        Framebuffer framebuffer = make_framebuffer(256, 256, PixelFormat::Float32);
        const ExecuteCounters counters = execute(plan, bindings, framebuffer, {});
        EXPECT_EQ(counters.fast_path_passes, 2) << sets[std::size_t(set)];
        int mismatches = 0;
        for (int y = 0; y < 256; ++y)
            for (int x = 0; x < 256; ++x) {
                const float expected = float(std::min(double(y) / 255.0 + double(float(double(x) / 255.0)), 1.0));
                for (int c = 0; c < 4; ++c)
                    mismatches += framebuffer.color_float[std::size_t((y * 256 + x) * 4 + c)] != expected;
            }
        EXPECT_EQ(mismatches, 0) << sets[std::size_t(set)];
    }
    lanes::use_instruction_set(-1);
}

TEST_F(FastPaths, WhatFusesAndWhatFallsBackToTheGeneralPath) {
    auto fused_count = [&](plan::Pass pass, PixelFormat format = PixelFormat::Rgba8888,
                           RoundingModel model = RoundingModel::Exact) {
        plan::Plan plan;
        plan.steps = {pass};
        const Outcome fast = run(plan, bindings, true, format, model);
        const Outcome general = run(plan, bindings, false, format, model);
        EXPECT_EQ(fast.framebuffer.color, general.framebuffer.color);
        return fast.counters.fast_path_passes;
    };
    EXPECT_EQ(fused_count(shaped_pass(true, 2)), 1);
    plan::Pass dithered_over = shaped_pass(true, 2);
    dithered_over.dither = true;
    EXPECT_EQ(fused_count(dithered_over), 0);
    plan::Pass dithered_add = shaped_pass(true, 1);
    dithered_add.dither = true;
    EXPECT_EQ(fused_count(dithered_add), 1); // ADD of whole codes: dithering changes nothing
    plan::Pass rgb_texture = shaped_pass(false, 1);
    rgb_texture.stages[0].texture = "RGB";
    EXPECT_EQ(fused_count(rgb_texture), 1); // a register program
    EXPECT_EQ(fused_count(shaped_pass(true, 1), PixelFormat::Rgb888), 1);
    // Register programs store into every format and accumulate ONE + ONE there, OVER only into
    // formats of 8-bit channels; narrow formats do not dither there.
    for (PixelFormat format : {PixelFormat::Rgb565, PixelFormat::Rgba4444, PixelFormat::Rgba5551, PixelFormat::Rgba16,
                               PixelFormat::Float32}) {
        EXPECT_EQ(fused_count(shaped_pass(true, 0), format), 1) << info(format).name;
        EXPECT_EQ(fused_count(shaped_pass(true, 1), format), 1) << info(format).name;
        EXPECT_EQ(fused_count(shaped_pass(true, 2), format), 0) << info(format).name;
        EXPECT_EQ(fused_count(shaped_pass(true, 1), format, RoundingModel::Llvmpipe), 0) << info(format).name;
    }
    EXPECT_EQ(fused_count(shaped_pass(true, 1), PixelFormat::Rgb565, RoundingModel::Swrast), 0);
    EXPECT_EQ(fused_count(shaped_pass(true, 1), PixelFormat::Rgba16, RoundingModel::Swrast), 0);
    EXPECT_EQ(fused_count(shaped_pass(true, 0), PixelFormat::Rgba16, RoundingModel::Swrast), 1);
    plan::Pass dithered_narrow = shaped_pass(true, 0);
    dithered_narrow.dither = true;
    EXPECT_EQ(fused_count(dithered_narrow, PixelFormat::Rgb565), 0);
    // The float-chain models round one product as exact does; their OVER differs.
    for (RoundingModel model : {RoundingModel::Llvmpipe, RoundingModel::Softpipe}) {
        EXPECT_EQ(fused_count(shaped_pass(true, 0), PixelFormat::Rgba8888, model), 1);
        EXPECT_EQ(fused_count(shaped_pass(true, 1), PixelFormat::Rgba8888, model), 1);
        EXPECT_EQ(fused_count(shaped_pass(false, 1), PixelFormat::Rgba8888, model), 1);
        EXPECT_EQ(fused_count(shaped_pass(true, 2), PixelFormat::Rgba8888, model), 0);
    }
    EXPECT_EQ(fused_count(shaped_pass(true, 1), PixelFormat::Rgba8888, RoundingModel::Truncate), 1);
    EXPECT_EQ(fused_count(shaped_pass(true, 2), PixelFormat::Rgba8888, RoundingModel::Swrast), 1);
    plan::Pass masked = shaped_pass(false, 0);
    masked.color_mask[3] = false;
    EXPECT_EQ(fused_count(masked), 0);
    plan::Pass tested = shaped_pass(false, 0);
    tested.alpha_test.enabled = true;
    EXPECT_EQ(fused_count(tested), 0);
    plan::Pass scaled = shaped_pass(true, 0);
    scaled.stages[1].mode = TexEnvMode::Combine;
    scaled.stages[1].rgb.scale = 2;
    EXPECT_EQ(fused_count(scaled), 1);
    EXPECT_EQ(fused_count(scaled, PixelFormat::Rgba8888, RoundingModel::Llvmpipe), 0); // a float chain
    EXPECT_EQ(fused_count(swapped_arguments(shaped_pass(true, 0))), 1); // MODULATE(PREVIOUS, TEXTURE) too
    plan::Pass mixed = swapped_arguments(shaped_pass(true, 0)); // RGB and alpha read them in other orders
    std::swap(mixed.stages[1].alpha.arguments[0], mixed.stages[1].alpha.arguments[1]);
    EXPECT_EQ(fused_count(mixed, PixelFormat::Rgba8888, RoundingModel::Swrast), 1);
    plan::Pass separate = shaped_pass(false, 1);
    separate.blend.destination_alpha = BlendFactor::Zero;
    EXPECT_EQ(fused_count(separate), 1);
    plan::Pass dithered_separate = separate;
    dithered_separate.dither = true;
    EXPECT_EQ(fused_count(dithered_separate), 0);
    // A primary colour that varies per pixel is not a register program's.
    plan::Pass primary = shaped_pass(false, 0);
    primary.stages[0].mode = TexEnvMode::Modulate;
    Bindings with_image = bindings;
    with_image.primary_color = bindings.textures.at("C");
    plan::Plan primary_plan;
    primary_plan.steps = {primary};
    EXPECT_EQ(run(primary_plan, with_image, true).counters.fast_path_passes, 0);
    primary.primary_color = Rgba8{10, 200, 30, 128};
    primary_plan.steps = {primary};
    EXPECT_EQ(run(primary_plan, with_image, true).counters.fast_path_passes, 1);
    EXPECT_EQ(run(primary_plan, with_image, true).framebuffer.color, run(primary_plan, with_image, false).framebuffer.color);
}

// Random passes of every combine function, operand, source and scale, blended by every
// equation and factor, into every format under the integer models: the register programs
// give the stage lists' bytes on every instruction set.
TEST_F(FastPaths, RegisterProgramsMatchTheStageListsOnEveryInstructionSet) {
    std::mt19937 random(1234);
    auto pick = [&](auto... values) {
        using Value = std::common_type_t<decltype(values)...>;
        const Value list[] = {values...};
        return list[random() % sizeof...(values)];
    };
    for (const auto& [name, format] : {std::pair{"L", TextureFormat::Luminance}, std::pair{"LA", TextureFormat::LuminanceAlpha},
                                       std::pair{"ALPHA", TextureFormat::Alpha}})
        bindings.textures[name] = random_texture(random, 71, 13, format);
    const std::vector<std::string> textures = {"A", "B", "RGB", "L", "LA", "ALPHA", ""};
    constexpr PixelFormat formats[] = {PixelFormat::Rgba8888, PixelFormat::Rgb888, PixelFormat::Rgb565,
                                       PixelFormat::Rgba4444, PixelFormat::Rgba5551, PixelFormat::L8,
                                       PixelFormat::A8,       PixelFormat::Rgba16,   PixelFormat::Float32};
    const std::vector<std::string> sets = lanes::instruction_sets();
    int fused = 0;
    for (int index = 0; index < 400; ++index) {
        plan::Pass pass;
        const int units = 1 + int(random() % 3);
        std::vector<bool> textured;
        for (int unit = 0; unit < units; ++unit) {
            plan::TextureStage stage;
            stage.texture = textures[random() % textures.size()];
            if (unit == 0 && stage.texture.empty()) stage.texture = "A";
            textured.push_back(!stage.texture.empty());
            stage.mode = TexEnvMode::Combine;
            stage.constant = Rgba8{std::uint8_t(random()), std::uint8_t(random()), std::uint8_t(random()), std::uint8_t(random())};
            auto argument = [&](bool alpha) {
                plan::CombineArgument result;
                result.source = pick(CombineSource::Texture, CombineSource::TextureUnit, CombineSource::Constant,
                                     CombineSource::PrimaryColor, CombineSource::Previous);
                if (result.source == CombineSource::TextureUnit) {
                    std::vector<int> candidates;
                    for (int k = 0; k < units && k < int(textured.size()); ++k)
                        if (textured[std::size_t(k)]) candidates.push_back(k);
                    result.unit = candidates[random() % candidates.size()];
                }
                if (result.source == CombineSource::Texture && stage.texture.empty()) result.source = CombineSource::Previous;
                result.operand = alpha ? pick(CombineOperand::SrcAlpha, CombineOperand::OneMinusSrcAlpha)
                                       : pick(CombineOperand::SrcColor, CombineOperand::OneMinusSrcColor,
                                              CombineOperand::SrcAlpha, CombineOperand::OneMinusSrcAlpha);
                return result;
            };
            stage.rgb.function = pick(CombineFunction::Replace, CombineFunction::Modulate, CombineFunction::Add,
                                      CombineFunction::AddSigned, CombineFunction::Interpolate, CombineFunction::Subtract,
                                      CombineFunction::Dot3Rgb, CombineFunction::Dot3Rgba);
            stage.alpha.function = pick(CombineFunction::Replace, CombineFunction::Modulate, CombineFunction::Add,
                                        CombineFunction::AddSigned, CombineFunction::Interpolate, CombineFunction::Subtract);
            for (int k = 0; k < 3; ++k) {
                stage.rgb.arguments[std::size_t(k)] = argument(false);
                stage.alpha.arguments[std::size_t(k)] = argument(true);
            }
            stage.rgb.scale = pick(1, 1, 2, 4);
            stage.alpha.scale = pick(1, 1, 2, 4);
            pass.stages.push_back(stage);
        }
        pass.primary_color = Rgba8{std::uint8_t(random()), std::uint8_t(random()), std::uint8_t(random()), std::uint8_t(random())};
        const PixelFormat format = formats[std::size_t(index) % std::size(formats)];
        const int blend = int(random() % 3); // none, ONE + ONE, any
        if (blend > 0) {
            pass.blend.enabled = true;
            if (blend == 1) {
                pass.blend.source_rgb = pass.blend.source_alpha = BlendFactor::One;
                pass.blend.destination_rgb = pass.blend.destination_alpha = BlendFactor::One;
            } else {
                randomize_blend(random, pass.blend);
            }
        }
        const RoundingModel model = pick(RoundingModel::Exact, RoundingModel::Truncate, RoundingModel::Swrast);
        fused += fused_on_every_set(pass, format, model, index);
        if (HasFailure()) return;
    }
    lanes::use_instruction_set(-1);
    EXPECT_GT(fused, 400 * int(sets.size()) / 2); // most of them run as register programs
}

// Unit 0 REPLACE, alone or before a unit 1 of any function on each half with arguments of
// unit 0's texel, its own or its constant, then any blend: the fused shape matches the stage
// lists into every 8-bit format.
TEST_F(FastPaths, AnySecondUnitMatchesTheStageListsOnEveryInstructionSet) {
    std::mt19937 random(4321);
    auto pick = [&](auto... values) {
        using Value = std::common_type_t<decltype(values)...>;
        const Value list[] = {values...};
        return list[random() % sizeof...(values)];
    };
    const std::vector<std::string> sets = lanes::instruction_sets();
    int fused = 0;
    for (int index = 0; index < 300; ++index) {
        const bool two_units = index % 5 != 0;
        plan::Pass pass = shaped_pass(two_units, int(random() % 3));
        if (random() % 2 == 0) randomize_blend(random, pass.blend); // any blend
        if (!two_units) pass.stages.push_back(stage("B", TexEnvMode::Combine)); // replaced below, then dropped
        plan::TextureStage& stage = pass.stages[1];
        stage.mode = TexEnvMode::Combine;
        stage.constant = Rgba8{std::uint8_t(random()), std::uint8_t(random()), std::uint8_t(random()), std::uint8_t(random())};
        stage.rgb.function = pick(CombineFunction::Replace, CombineFunction::Modulate, CombineFunction::Add,
                                  CombineFunction::AddSigned, CombineFunction::Interpolate, CombineFunction::Subtract,
                                  CombineFunction::Dot3Rgb, CombineFunction::Dot3Rgba);
        stage.alpha.function = pick(stage.rgb.function == CombineFunction::Dot3Rgb || stage.rgb.function == CombineFunction::Dot3Rgba
                                        ? CombineFunction::Modulate
                                        : stage.rgb.function,
                                    CombineFunction::Replace, CombineFunction::Add, CombineFunction::Interpolate,
                                    CombineFunction::AddSigned);
        for (int k = 0; k < 3; ++k) {
            for (plan::CombineArgument* argument : {&stage.rgb.arguments[std::size_t(k)], &stage.alpha.arguments[std::size_t(k)]}) {
                const bool alpha = argument == &stage.alpha.arguments[std::size_t(k)];
                argument->source = pick(CombineSource::Texture, CombineSource::TextureUnit, CombineSource::Previous,
                                        CombineSource::Constant);
                argument->unit = int(random() % 2);
                const bool constant = argument->source == CombineSource::Constant;
                argument->operand = alpha ? pick(CombineOperand::SrcAlpha, CombineOperand::OneMinusSrcAlpha)
                                    : constant ? pick(CombineOperand::SrcColor, CombineOperand::OneMinusSrcColor,
                                                      CombineOperand::SrcAlpha, CombineOperand::OneMinusSrcAlpha)
                                               : pick(CombineOperand::SrcColor, CombineOperand::OneMinusSrcColor);
            }
        }
        stage.rgb.scale = pick(1, 1, 2, 4);
        stage.alpha.scale = pick(1, 2, 4);
        if (!two_units) pass.stages.pop_back();
        const PixelFormat format = pick(PixelFormat::Rgba8888, PixelFormat::Rgb888, PixelFormat::L8, PixelFormat::A8);
        const RoundingModel model = pick(RoundingModel::Exact, RoundingModel::Truncate, RoundingModel::Swrast);
        fused += fused_on_every_set(pass, format, model, index);
        if (HasFailure()) return;
    }
    lanes::use_instruction_set(-1);
    EXPECT_EQ(fused, 300 * int(sets.size()));
}

} // namespace
} // namespace passplan::runtime
