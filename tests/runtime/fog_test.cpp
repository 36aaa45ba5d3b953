#include "runtime/fog.hpp"

#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/reference.hpp"
#include "support/diagnostic.hpp"
#include "tests/common/fog_state.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace passplan::runtime {
namespace {

Texture texture_of(int width, int height, const std::function<Rgba8(int, int)>& texel) {
    Texture texture;
    texture.width = width;
    texture.height = height;
    texture.texels.resize(std::size_t(width) * std::size_t(height));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) texture.at(x, y) = texel(x, y);
    return texture;
}

Texture constant_coordinate(int code) {
    return texture_of(1, 1, [&](int, int) { return Rgba8{std::uint8_t(code), 0, 0, 255}; });
}

using test_support::fog_of;

// One pass without units: the primary colour, fogged.
plan::Plan fogged_colour_plan(const plan::FogState& fog, Rgba8 colour, RoundingModel model = RoundingModel::Exact) {
    plan::Plan plan;
    plan.rounding = model;
    plan::Pass pass;
    pass.primary_color = colour;
    pass.fog = fog;
    plan.steps = {pass};
    return plan;
}

Rgba8 pixel_of(const plan::Plan& plan, const Bindings& bindings, int x = 0, int y = 0, int width = 1, int height = 1) {
    Framebuffer framebuffer = make_framebuffer(width, height, PixelFormat::Rgba8888);
    execute(plan, bindings, framebuffer);
    return read_rgba8(framebuffer).at(x, y);
}

Bindings coordinate_bindings(int code) {
    Bindings bindings;
    bindings.fog_coordinate = constant_coordinate(code);
    return bindings;
}

const Rgba8 colour{200, 100, 50, 77};
const Rgba8 fog_colour{10, 20, 250, 0};

TEST(FogFactor, FollowsEachModeAndClamps) {
    EXPECT_DOUBLE_EQ(fog_factor(fog_of(FogMode::Linear, 0, 1, 1, {}), 0.25), 0.75);
    EXPECT_DOUBLE_EQ(fog_factor(fog_of(FogMode::Linear, 2, 6, 1, {}), 5), 0.25);
    EXPECT_EQ(fog_factor(fog_of(FogMode::Linear, 0.5, 1, 1, {}), 0.25), 1.0); // before start
    EXPECT_EQ(fog_factor(fog_of(FogMode::Linear, 0, 1, 1, {}), 3), 0.0);      // beyond end
    EXPECT_DOUBLE_EQ(fog_factor(fog_of(FogMode::Exp, 0, 1, 2, {}), 0.5), std::exp(-1.0));
    EXPECT_DOUBLE_EQ(fog_factor(fog_of(FogMode::Exp2, 0, 1, 3, {}), 0.5), std::exp(-2.25));
    EXPECT_EQ(fog_factor(fog_of(FogMode::Exp, 0, 1, 0, {}), 0.7), 1.0); // density 0: no fog
    // end < start is legal: the fog thins with distance.
    EXPECT_DOUBLE_EQ(fog_factor(fog_of(FogMode::Linear, 1, 0, 1, {}), 0.25), 0.25);
}

// Hand-computed bytes, one per mode: C = (200, 100, 50, 77), Cf = (10, 20, 250).
TEST(Fog, LinearGivesTheHandComputedBytes) {
    // c = 51/255 = 0.2, f = 0.8: 0.8·200 + 0.2·10 = 162, 80 + 4 = 84, 40 + 50 = 90.
    const plan::Plan plan = fogged_colour_plan(fog_of(FogMode::Linear, 0, 1, 1, fog_colour), colour);
    EXPECT_EQ(pixel_of(plan, coordinate_bindings(51)), (Rgba8{162, 84, 90, 77}));
}

TEST(Fog, ExpGivesTheHandComputedBytes) {
    // c = 200/255, density 0.75: f = e^−0.588… = 0.555306, blends 115.508, 64.425, 138.939.
    const plan::Plan plan = fogged_colour_plan(fog_of(FogMode::Exp, 0, 1, 0.75, fog_colour), colour);
    EXPECT_EQ(pixel_of(plan, coordinate_bindings(200)), (Rgba8{116, 64, 139, 77}));
}

TEST(Fog, Exp2GivesTheHandComputedBytes) {
    // c = 128/255, density 2: f = e^−1.00786 = 0.365000, blends 79.350, 49.200, 177.000.
    const plan::Plan plan = fogged_colour_plan(fog_of(FogMode::Exp2, 0, 1, 2, fog_colour), colour);
    EXPECT_EQ(pixel_of(plan, coordinate_bindings(128)), (Rgba8{79, 49, 177, 77}));
}

TEST(Fog, TruncateAndSwrastFloorTheBlend) {
    const plan::FogState fog = fog_of(FogMode::Exp, 0, 1, 0.75, fog_colour);
    for (RoundingModel model : {RoundingModel::Truncate, RoundingModel::Swrast})
        EXPECT_EQ(pixel_of(fogged_colour_plan(fog, colour, model), coordinate_bindings(200)), (Rgba8{115, 64, 138, 77}));
}

// Every 8-bit colour against every fog colour code in steps, for several f: one rounding of
// the real blend, half up (exact), or down (truncate), within 10⁻⁹ of it.
TEST(Fog, BlendRoundsOnceForEveryCode) {
    const std::vector<int> coordinates{0, 1, 37, 64, 127, 128, 200, 254, 255};
    for (const FogMode mode : {FogMode::Linear, FogMode::Exp, FogMode::Exp2}) {
        for (const int fog_code : {0, 1, 77, 128, 254, 255}) {
            const plan::FogState fog =
                fog_of(mode, 0.1, 0.9, 2.5, Rgba8{std::uint8_t(fog_code), std::uint8_t(255 - fog_code), 0, 0});
            plan::Plan plan = fogged_colour_plan(fog, colour);
            plan::Pass& pass = std::get<plan::Pass>(plan.steps[0]);
            pass.primary_color.reset();
            plan.uses_primary_color = true;
            Bindings bindings;
            bindings.primary_color = texture_of(256, int(coordinates.size()), [](int x, int) {
                return Rgba8{std::uint8_t(x), std::uint8_t(255 - x), std::uint8_t(x ^ 0x55), std::uint8_t(x)};
            });
            bindings.fog_coordinate = texture_of(256, int(coordinates.size()), [&](int, int y) {
                return Rgba8{std::uint8_t(coordinates[std::size_t(y)]), 0, 0, 0};
            });
            for (RoundingModel model : {RoundingModel::Exact, RoundingModel::Truncate}) {
                plan.rounding = model;
                Framebuffer framebuffer = make_framebuffer(256, int(coordinates.size()), PixelFormat::Rgba8888);
                execute(plan, bindings, framebuffer);
                const Texture result = read_rgba8(framebuffer);
                for (int y = 0; y < int(coordinates.size()); ++y) {
                    const long double f = (long double)fog_factor(fog, coordinates[std::size_t(y)] / 255.0);
                    for (int x = 0; x < 256; ++x) {
                        const Rgba8& in = bindings.primary_color->at(x, y);
                        for (int channel = 0; channel < 3; ++channel) {
                            const long double real = f * in[std::size_t(channel)] + (1 - f) * fog.color[std::size_t(channel)];
                            const int code = result.at(x, y)[std::size_t(channel)];
                            if (model == RoundingModel::Exact) {
                                ASSERT_LE(std::fabs((long double)code - real), 0.5L + 1e-9L) << x << " " << y;
                            } else {
                                ASSERT_LE((long double)code, real + 1e-9L) << x << " " << y;
                                ASSERT_GT((long double)code, real - 1 - 1e-9L) << x << " " << y;
                            }
                        }
                        ASSERT_EQ(result.at(x, y)[3], in[3]); // alpha is not fogged
                    }
                }
            }
        }
    }
}

// f = 1 leaves the colour and f = 0 gives the fog colour, in every model.
TEST(Fog, FactorOneKeepsTheColourAndZeroGivesTheFogColour) {
    for (RoundingModel model : {RoundingModel::Exact, RoundingModel::Llvmpipe, RoundingModel::Truncate,
                                RoundingModel::Swrast, RoundingModel::Softpipe}) {
        for (int code : {0, 1, 127, 128, 200, 255}) {
            const Rgba8 in{std::uint8_t(code), std::uint8_t(255 - code), std::uint8_t(code / 2), std::uint8_t(code)};
            // LINEAR from 0.5 to 0.75: c = 0.2 is before the start (f = 1), c = 1 beyond the end (f = 0).
            const plan::FogState fog = fog_of(FogMode::Linear, 0.5, 0.75, 1, fog_colour);
            EXPECT_EQ(pixel_of(fogged_colour_plan(fog, in, model), coordinate_bindings(51)), in) << name_of(model);
            EXPECT_EQ(pixel_of(fogged_colour_plan(fog, in, model), coordinate_bindings(255)),
                      (Rgba8{fog_colour[0], fog_colour[1], fog_colour[2], in[3]}))
                << name_of(model);
            // EXP with density 0: f = 1.
            const plan::FogState clear = fog_of(FogMode::Exp, 0, 1, 0, fog_colour);
            EXPECT_EQ(pixel_of(fogged_colour_plan(clear, in, model), coordinate_bindings(200)), in) << name_of(model);
        }
    }
}

// Fog comes after the last unit: (A·B) fogged, not A·(B fogged); and before the alpha test,
// which sees the unfogged alpha.
TEST(Fog, AppliesAfterTheLastUnitAndBeforeTheAlphaTest) {
    plan::Plan plan;
    plan.textures = {"A", "B"};
    plan::Pass pass;
    plan::TextureStage first, second;
    first.texture = "A";
    first.mode = TexEnvMode::Replace;
    second.texture = "B";
    second.mode = TexEnvMode::Modulate;
    pass.stages = {first, second};
    pass.fog = fog_of(FogMode::Linear, 0, 1, 1, Rgba8{255, 255, 255, 0});
    pass.alpha_test.enabled = true;
    pass.alpha_test.function = CompareFunction::Gequal;
    pass.alpha_test.reference = 100;
    plan.steps = {pass};
    Bindings bindings;
    bindings.textures["A"] = texture_of(2, 1, [](int x, int) { return Rgba8{100, 100, 100, std::uint8_t(x ? 99 : 100)}; });
    bindings.textures["B"] = texture_of(2, 1, [](int, int) { return Rgba8{51, 51, 51, 255}; });
    bindings.fog_coordinate = constant_coordinate(51); // f = 0.8
    Framebuffer framebuffer = make_framebuffer(2, 1, PixelFormat::Rgba8888);
    execute(plan, bindings, framebuffer);
    const Texture result = read_rgba8(framebuffer);
    // A·B = round(100·51/255) = 20; fogged towards white: 0.8·20 + 0.2·255 = 67.
    EXPECT_EQ(result.at(0, 0), (Rgba8{67, 67, 67, 100}));
    EXPECT_EQ(result.at(1, 0), (Rgba8{0, 0, 0, 0})); // alpha 99 fails GEQUAL 100: not written
}

TEST(Fog, ReadsTheCoordinateOfEachPixel) {
    const plan::Plan plan = fogged_colour_plan(fog_of(FogMode::Linear, 0, 1, 1, Rgba8{0, 0, 0, 0}), Rgba8{255, 255, 255, 255});
    Bindings bindings;
    bindings.fog_coordinate = texture_of(256, 1, [](int x, int) { return Rgba8{std::uint8_t(x), 0, 0, 0}; });
    Framebuffer framebuffer = make_framebuffer(256, 1, PixelFormat::Rgba8888);
    execute(plan, bindings, framebuffer);
    const Texture result = read_rgba8(framebuffer);
    for (int x = 0; x < 256; ++x) EXPECT_EQ(result.at(x, 0)[0], 255 - x); // f = 1 − x/255 of white
}

TEST(Fog, NeedsTheFogCoordinateOfTheFramebuffersSize) {
    const plan::Plan plan = fogged_colour_plan(fog_of(FogMode::Exp, 0, 1, 1, fog_colour), colour);
    Framebuffer framebuffer = make_framebuffer(4, 4, PixelFormat::Rgba8888);
    try {
        execute(plan, Bindings{}, framebuffer);
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_NE(std::string(error.what()).find("no binding for the fog coordinate"), std::string::npos);
    }
    Bindings bindings;
    bindings.fog_coordinate = texture_of(2, 2, [](int, int) { return Rgba8{}; });
    try {
        execute(plan, bindings, framebuffer);
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_NE(std::string(error.what()).find("the fog coordinate 'fog_coordinate' is 2x2 but the framebuffer is 4x4"), std::string::npos);
    }
}

// The clamped reference fogs in real arithmetic: the pipeline is within half an LSB of it on
// a pass without units (the colour itself is exact).
TEST(Fog, ClampedReferenceIsTheRealBlend) {
    plan::Plan plan = fogged_colour_plan(fog_of(FogMode::Exp2, 0, 1, 1.7, fog_colour), colour);
    Bindings bindings;
    bindings.fog_coordinate = texture_of(256, 1, [](int x, int) { return Rgba8{std::uint8_t(x), 0, 0, 0}; });
    Framebuffer framebuffer = make_framebuffer(256, 1, PixelFormat::Rgba8888);
    execute(plan, bindings, framebuffer);
    const ImageF reference = reference_clamped(plan, bindings, 256, 1);
    const Texture result = read_rgba8(framebuffer);
    for (int x = 0; x < 256; ++x) {
        const double f = fog_factor(*std::get<plan::Pass>(plan.steps[0]).fog, x / 255.0);
        for (int channel = 0; channel < 3; ++channel) {
            const double real = f * colour[std::size_t(channel)] / 255.0 + (1 - f) * fog_colour[std::size_t(channel)] / 255.0;
            EXPECT_NEAR(reference.at(x, 0, channel), real, 1e-12);
            EXPECT_LE(std::fabs(result.at(x, 0)[std::size_t(channel)] - 255 * real), 0.5 + 1e-9);
        }
    }
}

// The polynomial's relative error, which the static bound takes as at most 5·10⁻⁷: 2^x depends
// on x's fraction alone up to an exact power of two, checked on 2^24 fractions k·2^−24 of [−1, 0).
TEST(Fog, LlvmpipeExp2IsWithinItsBoundOfExp2AndExactAtIntegers) {
    for (int k = -20; k <= 20; ++k) EXPECT_EQ(llvmpipe_exp2(float(k)), std::ldexp(1.0f, k)) << k;
    double worst = 0;
    for (std::uint32_t k = 1; k <= (1u << 24); ++k) {
        const float x = -float(k) * 0x1p-24f;
        worst = std::max(worst, std::fabs(double(llvmpipe_exp2(x)) / std::exp2(double(x)) - 1.0));
    }
    EXPECT_LT(worst, 5e-7);
    for (int i = 0; i <= 4000; ++i) {
        const float x = -20.0f + float(i) * 0.005f;
        EXPECT_NEAR(llvmpipe_exp2(x) / std::exp2(double(x)), 1.0, 5e-7) << x;
    }
    EXPECT_EQ(llvmpipe_exp2(-200.0f), 0.0f); // below 2^−126: flushed
}

TEST(Fog, MesaParametersAreFloats) {
    const MesaFogParameters parameters = mesa_fog_parameters(fog_of(FogMode::Linear, 0.25, 0.75, 3, {}));
    EXPECT_EQ(parameters.linear_scale, -2.0f);
    EXPECT_EQ(parameters.linear_offset, 1.5f);
    EXPECT_EQ(parameters.exp_scale, float(3.0 * 1.4426950408889634074));
}

} // namespace
} // namespace passplan::runtime
