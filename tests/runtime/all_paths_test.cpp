// Every way the executor can run a plan gives the same bytes: each SIMD instruction set the
// machine runs (the scalar one is the reference), with and without the fused fast paths,
// for random plans under every rounding model into every framebuffer format.

#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/lane_kernels.hpp"
#include "tests/common/random_plans.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace passplan::runtime {
namespace {

using test_support::Random;

TEST(AllPaths, EveryInstructionSetAndFastPathGiveTheSameBytes) {
    const std::vector<std::string> sets = lanes::instruction_sets();
    ASSERT_GE(sets.size(), 2u); // at least one vector set beside the scalar one
    constexpr PixelFormat formats[] = {PixelFormat::Rgba8888, PixelFormat::Rgb888, PixelFormat::Rgb565,
                                       PixelFormat::Rgba4444, PixelFormat::Rgba5551, PixelFormat::L8,
                                       PixelFormat::A8,       PixelFormat::Rgba16,   PixelFormat::Float32};
    constexpr RoundingModel models[] = {RoundingModel::Exact, RoundingModel::Llvmpipe, RoundingModel::Truncate,
                                        RoundingModel::Swrast, RoundingModel::Softpipe};
    constexpr TextureFormat input_formats[] = {TextureFormat::Rgba, TextureFormat::Rgba, TextureFormat::Rgb,
                                               TextureFormat::Alpha, TextureFormat::Luminance,
                                               TextureFormat::LuminanceAlpha};
    // Two whole spans and a tail in every row.
    constexpr int size = 150;
    Random random(20261220);
    int compared = 0;
    for (int index = 0; index < 60; ++index) {
        const PixelFormat format = formats[std::size_t(index) % std::size(formats)];
        test_support::RandomPlanOptions plan_options;
        plan_options.depth_stencil = index % 3 == 0;
        const plan::Plan plan = test_support::random_plan(random, format, plan_options);
        Bindings bindings;
        for (const std::string& name : plan.textures)
            bindings.textures[name] = test_support::random_texture(random, size, random.pick(input_formats));
        bindings.primary_color = test_support::random_texture(random, size, TextureFormat::Rgba);
        const RoundingModel model = models[std::size_t(index / int(std::size(formats))) % std::size(models)];
        const int depth_bits = plan_options.depth_stencil ? 24 : 0;
        const int stencil_bits = plan_options.depth_stencil ? 8 : 0;

        auto run = [&](int instruction_set, bool fast_paths) {
            lanes::use_instruction_set(instruction_set);
            Framebuffer framebuffer = make_framebuffer(size, size, format, depth_bits, stencil_bits);
            ExecuteOptions options;
            options.rounding = model;
            options.fast_paths = fast_paths;
            execute(plan, bindings, framebuffer, options);
            return framebuffer;
        };
        const int scalar = int(sets.size()) - 1; // the list ends with the portable set
        const Framebuffer reference = run(scalar, false);
        for (int set = 0; set < int(sets.size()); ++set)
            for (bool fast_paths : {false, true}) {
                if (set == scalar && !fast_paths) continue;
                const Framebuffer framebuffer = run(set, fast_paths);
                const std::string where = "plan " + std::to_string(index) + " under " + std::string(name_of(model)) +
                                          " into " + std::string(info(format).name) + " on " +
                                          sets[std::size_t(set)] + (fast_paths ? " with" : " without") +
                                          " fast paths";
                ASSERT_EQ(framebuffer.color, reference.color) << where;
                ASSERT_EQ(framebuffer.color_float, reference.color_float) << where;
                ASSERT_EQ(framebuffer.depth, reference.depth) << where;
                ASSERT_EQ(framebuffer.stencil, reference.stencil) << where;
                ++compared;
            }
    }
    lanes::use_instruction_set(-1);
    EXPECT_EQ(compared, 60 * (2 * int(sets.size()) - 1));
}

} // namespace
} // namespace passplan::runtime
