#include "runtime/executor.hpp"

#include "runtime/framebuffer.hpp"
#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace passplan::runtime {
namespace {

using plan::CombineArgument;
using plan::Pass;
using plan::Plan;
using plan::TextureStage;

Texture texture_of(int width, int height, std::function<Rgba8(int, int)> texel,
                   TextureFormat base_format = TextureFormat::Rgba) {
    Texture texture;
    texture.width = width;
    texture.height = height;
    texture.base_format = base_format;
    texture.texels.resize(std::size_t(width) * std::size_t(height));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) texture.at(x, y) = texel(x, y);
    return texture;
}

Rgba8 gray(int value) { return {std::uint8_t(value), std::uint8_t(value), std::uint8_t(value), std::uint8_t(value)}; }

TextureStage stage_of(std::string texture, TexEnvMode mode) {
    TextureStage stage;
    stage.texture = std::move(texture);
    stage.mode = mode;
    return stage;
}

// unit 0 REPLACE first, unit 1 MODULATE second: first·second.
Pass product_pass(const std::string& first, const std::string& second) {
    Pass pass;
    pass.stages = {stage_of(first, TexEnvMode::Replace), stage_of(second, TexEnvMode::Modulate)};
    return pass;
}

Bindings gradient_bindings(int size) {
    Bindings bindings;
    bindings.textures["A"] = texture_of(size, size, [](int x, int) { return gray(x); });
    bindings.textures["B"] = texture_of(size, size, [](int, int y) { return gray(y); });
    bindings.textures["C"] = texture_of(size, size, [](int x, int y) { return gray(((x / 8 + y / 8) % 2) * 255); });
    bindings.textures["D"] = texture_of(size, size, [](int x, int y) { return gray((x * 37 + y * 101 + x * y) % 256); });
    return bindings;
}

int round_product(int a, int b) { return int(std::floor(a * b / 255.0 + 0.5)); }

TEST(Executor, ProductEnumeratesAllPairs) {
    Plan plan;
    plan.textures = {"A", "B"};
    plan.steps = {product_pass("A", "B")};
    Framebuffer framebuffer = make_framebuffer(256, 256, PixelFormat::Rgba8888);
    const ExecuteCounters counters = execute(plan, gradient_bindings(256), framebuffer);
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x)
            for (int channel = 0; channel < 4; ++channel)
                ASSERT_EQ(framebuffer.color[(std::size_t(y) * 256 + std::size_t(x)) * 4 + std::size_t(channel)],
                          round_product(x, y));
    EXPECT_EQ(counters.passes_run, 1);
    EXPECT_EQ(counters.fragments, 65536u);
    EXPECT_EQ(counters.fragments_written, 65536u);
    EXPECT_EQ(counters.stage_evaluations, 2u * 65536u);
    EXPECT_EQ(counters.tiles, 16u);
    EXPECT_EQ(counters.fast_path_passes, 1);
    EXPECT_EQ(counters.spans, 256u); // a fused pass runs whole tiles and counts a span a row
}

Plan two_pass_sum() {
    Plan plan;
    plan.textures = {"A", "B", "C", "D"};
    Pass second = product_pass("C", "D");
    second.blend.enabled = true;
    second.blend.source_rgb = second.blend.source_alpha = BlendFactor::One;
    second.blend.destination_rgb = second.blend.destination_alpha = BlendFactor::One;
    plan.steps = {product_pass("A", "B"), second};
    return plan;
}

TEST(Executor, TwoPassSumBlendsOneOne) {
    Framebuffer framebuffer = make_framebuffer(256, 256, PixelFormat::Rgba8888);
    const Bindings bindings = gradient_bindings(256);
    execute(two_pass_sum(), bindings, framebuffer);
    for (int y = 0; y < 256; ++y)
        for (int x = 0; x < 256; ++x) {
            const int c = bindings.textures.at("C").at(x, y)[0];
            const int d = bindings.textures.at("D").at(x, y)[0];
            ASSERT_EQ(framebuffer.color[(std::size_t(y) * 256 + std::size_t(x)) * 4],
                      std::min(255, round_product(x, y) + round_product(c, d)));
        }
}

TEST(Executor, CopyMakesATemporaryForLaterPasses) {
    Plan plan;
    plan.textures = {"A", "B", "C"};
    plan::Copy copy;
    copy.temporary = "T0";
    copy.format = TextureFormat::Luminance;
    plan::Clear clear;
    clear.color = Rgba8{9, 9, 9, 9};
    plan.steps = {product_pass("A", "B"), copy, clear, product_pass("T0", "C")};
    Framebuffer framebuffer = make_framebuffer(64, 64, PixelFormat::Rgba8888);
    const Bindings bindings = gradient_bindings(64);
    const ExecuteCounters counters = execute(plan, bindings, framebuffer);
    EXPECT_EQ(counters.copies, 1);
    EXPECT_EQ(counters.clears, 1);
    EXPECT_EQ(counters.passes_run, 2);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const std::size_t pixel = std::size_t(y) * 64 + std::size_t(x);
            const int c = bindings.textures.at("C").at(x, y)[0];
            ASSERT_EQ(framebuffer.color[pixel * 4], round_product(round_product(x, y), c));
            // LUMINANCE: alpha 1 under REPLACE, so alpha is C's alpha.
            ASSERT_EQ(framebuffer.color[pixel * 4 + 3], c);
        }
}

TEST(Executor, StencilMasksASecondPassToTheScissoredRegion) {
    Plan plan;
    Pass mark;
    mark.primary_color = Rgba8{1, 2, 3, 4};
    mark.scissor = plan::Scissor{2, 1, 3, 2}; // x 2..4, window y 1..2 → image rows 5..6 of 8
    mark.stencil.enabled = true;
    mark.stencil.reference = 1;
    mark.stencil.depth_pass = StencilOp::Replace;
    mark.color_mask = {false, false, false, false};
    Pass paint;
    paint.primary_color = Rgba8{200, 100, 50, 255};
    paint.stencil.enabled = true;
    paint.stencil.function = CompareFunction::Equal;
    paint.stencil.reference = 1;
    plan.steps = {mark, paint};
    Framebuffer framebuffer = make_framebuffer(8, 8, PixelFormat::Rgb565, 0, 8);
    ExecuteOptions small_tiles;
    small_tiles.tile_size = 3;
    const ExecuteCounters counters = execute(plan, {}, framebuffer, small_tiles);
    EXPECT_EQ(counters.fragments_written, 12u);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            const bool inside = x >= 2 && x < 5 && y >= 5 && y < 7;
            const std::size_t pixel = std::size_t(y) * 8 + std::size_t(x);
            EXPECT_EQ(framebuffer.stencil[pixel], inside ? 1 : 0);
            // 200·31/255 = 24.3; 100·63/255 = 24.7; 50·31/255 = 6.1.
            EXPECT_EQ(framebuffer.color[pixel * 4 + 0], inside ? 24 : 0);
            EXPECT_EQ(framebuffer.color[pixel * 4 + 1], inside ? 25 : 0);
            EXPECT_EQ(framebuffer.color[pixel * 4 + 2], inside ? 6 : 0);
        }
}

TEST(Executor, DepthTestAndPolygonOffset) {
    Plan plan;
    Pass first;
    first.primary_color = Rgba8{10, 10, 10, 10};
    first.depth.enabled = true;
    first.depth.quad_depth = 0.5;
    Pass same_depth = first;
    same_depth.primary_color = Rgba8{20, 20, 20, 20};
    Pass pulled_forward = same_depth;
    pulled_forward.primary_color = Rgba8{30, 30, 30, 30};
    pulled_forward.depth.offset_units = -1;
    pulled_forward.depth.write = false;
    plan.steps = {first, same_depth, pulled_forward};
    Framebuffer framebuffer = make_framebuffer(4, 4, PixelFormat::Rgba8888, 16);
    std::vector<int> colors;
    ExecuteOptions options;
    options.after_step = [&](std::size_t, const Framebuffer& snapshot) { colors.push_back(snapshot.color[0]); };
    execute(plan, {}, framebuffer, options);
    EXPECT_EQ(colors, (std::vector<int>{10, 10, 30}));
    EXPECT_EQ(framebuffer.depth[7], 32768u); // the third pass does not write depth
}

TEST(Executor, PrimaryColourBindingAndDefault) {
    Plan plan;
    plan.steps = {Pass{}};
    Framebuffer framebuffer = make_framebuffer(2, 1, PixelFormat::Rgba8888);
    execute(plan, {}, framebuffer);
    EXPECT_EQ(framebuffer.color.to_words(), std::vector<std::uint16_t>(8, 255)); // GL's current colour (1,1,1,1)
    Bindings bindings;
    bindings.primary_color = texture_of(2, 1, [](int x, int) { return gray(40 + x); });
    execute(plan, bindings, framebuffer);
    EXPECT_EQ(framebuffer.color[4], 41);
    bindings.primary_color = texture_of(1, 1, [](int, int) { return gray(7); });
    execute(plan, bindings, framebuffer);
    EXPECT_EQ(framebuffer.color[4], 7);
}

TEST(Executor, DitherOverrideAndLogicOp) {
    Plan plan;
    Pass pass;
    pass.primary_color = Rgba8{100, 100, 100, 255};
    pass.dither = false;
    plan.steps = {pass};
    Framebuffer framebuffer = make_framebuffer(4, 4, PixelFormat::Rgba4444);
    execute(plan, {}, framebuffer);
    EXPECT_EQ(framebuffer.color[0], 6); // 100·15/255 = 5.88
    ExecuteOptions dithered;
    dithered.dither_override = true;
    execute(plan, {}, framebuffer, dithered);
    int sum = 0;
    for (std::size_t pixel = 0; pixel < 16; ++pixel) sum += framebuffer.color[pixel * 4];
    EXPECT_EQ(sum, 5 * 16 + 14); // frac 0.88 > (t + ½)/16 for t ≤ 13
    pass.logic_op = LogicOp::Xor;
    pass.primary_color = Rgba8{255, 0, 255, 255};
    plan.steps = {pass};
    execute(plan, {}, framebuffer);
    EXPECT_EQ(framebuffer.color[0], 15 ^ 5); // pixel (0,0) is window (0, 3): threshold 15, stays 5
}

template <class Function> std::string error_of(Function&& function) {
    try {
        function();
    } catch (const InputError& error) {
        return error.diagnostic().message;
    }
    return "no error";
}

TEST(Executor, BadInputsAreInputErrors) {
    Framebuffer framebuffer = make_framebuffer(8, 8, PixelFormat::Rgba8888);
    Bindings bindings = gradient_bindings(8);
    bindings.textures.erase("C");
    EXPECT_EQ(error_of([&] { execute(two_pass_sum(), bindings, framebuffer); }), "no binding for texture 'C'");
    bindings.textures["C"] = texture_of(4, 2, [](int, int) { return gray(1); });
    EXPECT_EQ(error_of([&] { execute(two_pass_sum(), bindings, framebuffer); }),
              "texture 'C' is 4x2 but the framebuffer is 8x8");
    // Nothing ran: the first pass would have written A·B.
    EXPECT_EQ(framebuffer.color[(7 * 8 + 7) * 4], 0);

    Plan uses_color;
    uses_color.uses_primary_color = true;
    uses_color.steps = {Pass{}};
    EXPECT_EQ(error_of([&] { execute(uses_color, {}, framebuffer); }), "no binding for the primary colour");
    Bindings wrong_color;
    wrong_color.primary_color = texture_of(2, 2, [](int, int) { return gray(1); });
    EXPECT_EQ(error_of([&] { execute(uses_color, wrong_color, framebuffer); }),
              "primary colour 'color' is 2x2 but the framebuffer is 8x8");
    ExecuteOptions no_tiles;
    no_tiles.tile_size = 0;
    EXPECT_EQ(error_of([&] { execute(uses_color, {}, framebuffer, no_tiles); }), "tile size 0 is not at least 1");
    ExecuteOptions too_many_threads;
    too_many_threads.threads = 257;
    EXPECT_EQ(error_of([&] { execute(uses_color, {}, framebuffer, too_many_threads); }),
              "thread count 257 is not from 0 (one per core) to 256");

    Plan many_units;
    Pass wide;
    wide.stages.resize(9, stage_of("A", TexEnvMode::Modulate));
    many_units.steps = {Pass{}, wide};
    EXPECT_EQ(error_of([&] { execute(many_units, gradient_bindings(8), framebuffer); }),
              "pass 2 has 9 texture stages; at most 8 are supported");

    Plan bad_copy;
    plan::Copy copy;
    copy.temporary = "T";
    copy.format = TextureFormat::Alpha;
    bad_copy.steps = {copy};
    Framebuffer rgb = make_framebuffer(8, 8, PixelFormat::Rgb888);
    EXPECT_EQ(error_of([&] { execute(bad_copy, {}, rgb); }),
              "copy to 'T' as ALPHA: a rgb888 framebuffer allows only LUMINANCE, RGB");

    Plan logic;
    Pass logic_pass;
    logic_pass.logic_op = LogicOp::And;
    logic.steps = {logic_pass};
    Framebuffer floats = make_framebuffer(8, 8, PixelFormat::Float32);
    EXPECT_EQ(error_of([&] { execute(logic, {}, floats); }),
              "pass 1: logic ops need an integer framebuffer format, not float32");

    Plan unknown_temporary;
    unknown_temporary.steps = {product_pass("A", "T9")};
    EXPECT_EQ(error_of([&] { execute(unknown_temporary, gradient_bindings(8), framebuffer); }),
              "no binding for texture 'T9'");
}

// --- the same bytes for every tile size, over random plans --------------------------------

template <class Enum, std::size_t N> Enum pick(std::mt19937& random, const Enum (&choices)[N]) {
    return choices[random() % N];
}

constexpr CombineFunction rgb_functions[] = {
    CombineFunction::Replace, CombineFunction::Modulate, CombineFunction::Add, CombineFunction::AddSigned,
    CombineFunction::Interpolate, CombineFunction::Subtract, CombineFunction::Dot3Rgb, CombineFunction::Dot3Rgba};
constexpr CombineFunction alpha_functions[] = {CombineFunction::Replace, CombineFunction::Modulate,
                                               CombineFunction::Add, CombineFunction::AddSigned,
                                               CombineFunction::Interpolate, CombineFunction::Subtract};
constexpr CombineOperand color_operands[] = {CombineOperand::SrcColor, CombineOperand::OneMinusSrcColor,
                                             CombineOperand::SrcAlpha, CombineOperand::OneMinusSrcAlpha};
constexpr CombineOperand alpha_operands[] = {CombineOperand::SrcAlpha, CombineOperand::OneMinusSrcAlpha};
constexpr CombineSource sources[] = {CombineSource::Texture, CombineSource::Constant, CombineSource::PrimaryColor,
                                     CombineSource::Previous, CombineSource::TextureUnit};
constexpr TexEnvMode modes[] = {TexEnvMode::Replace, TexEnvMode::Modulate, TexEnvMode::Decal, TexEnvMode::Blend,
                                TexEnvMode::Add, TexEnvMode::Combine, TexEnvMode::Combine};
constexpr BlendFactor factors[] = {
    BlendFactor::Zero, BlendFactor::One, BlendFactor::SrcColor, BlendFactor::OneMinusSrcColor,
    BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha, BlendFactor::DstAlpha, BlendFactor::OneMinusDstAlpha,
    BlendFactor::DstColor, BlendFactor::OneMinusDstColor, BlendFactor::SrcAlphaSaturate,
    BlendFactor::ConstantColor, BlendFactor::OneMinusConstantAlpha};
constexpr BlendEquation equations[] = {BlendEquation::Add, BlendEquation::Subtract, BlendEquation::ReverseSubtract,
                                       BlendEquation::Min, BlendEquation::Max};
constexpr CompareFunction comparisons[] = {CompareFunction::Never, CompareFunction::Less, CompareFunction::Equal,
                                           CompareFunction::Lequal, CompareFunction::Greater,
                                           CompareFunction::Notequal, CompareFunction::Gequal, CompareFunction::Always};
constexpr StencilOp stencil_ops[] = {StencilOp::Keep, StencilOp::Zero, StencilOp::Replace, StencilOp::Incr,
                                     StencilOp::Decr, StencilOp::Invert, StencilOp::IncrWrap, StencilOp::DecrWrap};

Rgba8 random_color(std::mt19937& random) {
    return {std::uint8_t(random()), std::uint8_t(random()), std::uint8_t(random()), std::uint8_t(random())};
}

plan::Combiner random_combiner(std::mt19937& random, bool alpha, int unit, int units) {
    plan::Combiner combiner;
    combiner.function = alpha ? pick(random, alpha_functions) : pick(random, rgb_functions);
    combiner.scale = 1 << (random() % 3);
    for (auto& argument : combiner.arguments) {
        argument.source = pick(random, sources);
        argument.unit = int(random() % std::uint32_t(units));
        if (argument.source == CombineSource::Texture) argument.unit = unit;
        argument.operand = alpha ? pick(random, alpha_operands) : pick(random, color_operands);
    }
    return combiner;
}

Plan random_plan(std::mt19937& random, PixelFormat format) {
    Plan plan;
    plan.textures = {"A", "B", "C", "D"};
    const char* names[] = {"A", "B", "C", "D"};
    const int steps = 1 + int(random() % 4);
    bool copied = false;
    for (int step = 0; step < steps; ++step) {
        const int kind = int(random() % 8);
        if (kind == 0) {
            plan::Clear clear;
            if (random() % 2) clear.color = random_color(random);
            if (random() % 2) clear.depth = (random() % 100) / 99.0;
            if (random() % 2) clear.stencil = random() % 256;
            plan.steps.push_back(clear);
            continue;
        }
        if (kind == 1 && !info(format).is_float && format != PixelFormat::L8) {
            plan::Copy copy;
            copy.temporary = "T";
            copy.format = format == PixelFormat::A8 ? TextureFormat::Alpha
                          : has_alpha(format)      ? TextureFormat::Rgba
                                                   : TextureFormat::Rgb;
            plan.steps.push_back(copy);
            copied = true;
            continue;
        }
        Pass pass;
        const int units = int(random() % 4);
        for (int unit = 0; unit < units; ++unit) {
            TextureStage stage;
            stage.texture = copied && random() % 3 == 0 ? "T" : names[random() % 4];
            stage.mode = pick(random, modes);
            stage.rgb = random_combiner(random, false, unit, units);
            stage.alpha = random_combiner(random, true, unit, units);
            stage.constant = random_color(random);
            pass.stages.push_back(stage);
        }
        if (random() % 3 == 0) pass.primary_color = random_color(random);
        pass.blend.enabled = random() % 4 != 0;
        pass.blend.source_rgb = pick(random, factors);
        pass.blend.destination_rgb = pick(random, factors);
        pass.blend.source_alpha = pick(random, factors);
        pass.blend.destination_alpha = pick(random, factors);
        pass.blend.equation_rgb = pick(random, equations);
        pass.blend.equation_alpha = pick(random, equations);
        pass.blend.constant = random_color(random);
        pass.dither = random() % 2;
        if (random() % 4 == 0) pass.alpha_test = {true, pick(random, comparisons), std::uint8_t(random())};
        if (random() % 4 == 0) {
            pass.stencil.enabled = true;
            pass.stencil.function = pick(random, comparisons);
            pass.stencil.reference = random() % 300;
            pass.stencil.value_mask = random();
            pass.stencil.write_mask = random();
            pass.stencil.fail = pick(random, stencil_ops);
            pass.stencil.depth_fail = pick(random, stencil_ops);
            pass.stencil.depth_pass = pick(random, stencil_ops);
        }
        if (random() % 4 == 0) {
            pass.depth.enabled = true;
            pass.depth.function = pick(random, comparisons);
            pass.depth.write = random() % 2;
            pass.depth.quad_depth = (random() % 100) / 99.0;
            pass.depth.offset_units = double(int(random() % 5) - 2);
        }
        if (random() % 4 == 0) pass.scissor = plan::Scissor{int(random() % 40), int(random() % 40), int(random() % 60), int(random() % 60)};
        if (random() % 5 == 0 && !info(format).is_float) pass.logic_op = LogicOp(0x1500 + random() % 16);
        for (auto& channel : pass.color_mask) channel = random() % 5 != 0;
        plan.steps.push_back(pass);
    }
    return plan;
}

TEST(Executor, SameBytesForEveryTileSizeAndThreadCount) {
    std::mt19937 random(2024);
    const int width = 83;
    const int height = 47;
    Bindings bindings;
    for (const char* name : {"A", "B", "C", "D"})
        bindings.textures[name] = texture_of(width, height, [&](int, int) { return random_color(random); });
    bindings.primary_color = texture_of(width, height, [&](int, int) { return random_color(random); });
    const PixelFormat formats[] = {PixelFormat::Rgba8888, PixelFormat::Rgb888, PixelFormat::Rgb565,
                                   PixelFormat::Rgba4444, PixelFormat::Rgba5551, PixelFormat::L8,
                                   PixelFormat::A8, PixelFormat::Rgba16, PixelFormat::Float32};
    int plans = 0;
    int nonzero_results = 0;
    for (int trial = 0; trial < 120; ++trial) {
        const PixelFormat format = formats[std::size_t(trial) % std::size(formats)];
        const Plan plan = random_plan(random, format);
        const RoundingModel model = RoundingModel(trial / int(std::size(formats)) % 4);
        Framebuffer reference;
        ExecuteCounters reference_counters;
        // One tile on one thread first, then bands of every height on 1 to 8 threads (0: the
        // core count); more threads than tiles leaves some idle.
        const std::pair<int, int> layouts[] = {{4096, 1}, {1, 1}, {7, 3}, {64, 2}, {1, 8}, {5, 0}, {16, 2}};
        for (const auto& [tile_size, threads] : layouts) {
            Framebuffer framebuffer = make_framebuffer(width, height, format, trial % 3 == 0 ? 0 : 16, trial % 2 ? 8 : 0);
            ExecuteOptions options;
            options.rounding = model;
            options.tile_size = tile_size;
            options.threads = threads;
            const ExecuteCounters counters = execute(plan, bindings, framebuffer, options);
            if (tile_size == 4096) {
                reference = framebuffer;
                reference_counters = counters;
                const std::vector<std::uint16_t> codes = framebuffer.color.to_words();
                const bool wrote = std::any_of(codes.begin(), codes.end(), [](auto code) { return code != 0; }) ||
                                   std::any_of(framebuffer.color_float.begin(), framebuffer.color_float.end(), [](float value) { return value != 0; });
                nonzero_results += wrote;
                continue;
            }
            ASSERT_EQ(framebuffer.color, reference.color) << "trial " << trial << " tile " << tile_size << " threads " << threads;
            EXPECT_EQ(counters.fragments_written, reference_counters.fragments_written) << "trial " << trial;
            EXPECT_EQ(counters.spans, reference_counters.spans) << "trial " << trial;
            // The reference runs every run of passes as one tile.
            EXPECT_EQ(counters.tiles, reference_counters.tiles * std::uint64_t((height + tile_size - 1) / tile_size));
            ASSERT_EQ(framebuffer.color_float, reference.color_float) << "trial " << trial;
            ASSERT_EQ(framebuffer.depth, reference.depth) << "trial " << trial;
            ASSERT_EQ(framebuffer.stencil, reference.stencil) << "trial " << trial;
        }
        // One step at a time (after_step) gives the same bytes too.
        Framebuffer stepped = make_framebuffer(width, height, format, trial % 3 == 0 ? 0 : 16, trial % 2 ? 8 : 0);
        std::size_t calls = 0;
        ExecuteOptions options;
        options.rounding = model;
        options.after_step = [&](std::size_t index, const Framebuffer&) { EXPECT_EQ(index, calls++); };
        execute(plan, bindings, stepped, options);
        EXPECT_EQ(calls, plan.steps.size());
        ASSERT_EQ(stepped.color, reference.color) << "trial " << trial;
        ++plans;
    }
    EXPECT_EQ(plans, 120);
    EXPECT_GT(nonzero_results, 60); // most plans draw something (some clear to 0, mask or discard)
}

} // namespace
} // namespace passplan::runtime
