// Random plans on Mesa's llvmpipe against the llvmpipe model, value for value: units,
// functions, operands, sources and scales, classic modes, blending (every factor GL ES 1.1
// has, every equation), dithering, colour masks, alpha, stencil and depth tests, scissors,
// logic ops, clears, copies and fog, into rgba8888, rgb888, rgb565, rgba4444 and rgba5551. Where
// Mesa is installed these never skip; when no display opens they fail with the reason.

#include "tests/gl/device_comparison.hpp"

namespace passplan::gl::testing {
namespace {

TEST(RandomPlansOnLlvmpipe, MatchTheLlvmpipeModelValueForValue) {
    Device& device = device_on("llvmpipe");
    ASSERT_NE(device.info().renderer.find("llvmpipe"), std::string::npos) << device.info().renderer;
    expect_random_plans_match(device, RoundingModel::Llvmpipe, 1000, 20261220);
}

TEST(RandomPlansOnLlvmpipe, WithFogMatchTheLlvmpipeModelValueForValue) {
    expect_random_plans_match(device_on("llvmpipe"), RoundingModel::Llvmpipe, 100, 20261222, true);
}

} // namespace
} // namespace passplan::gl::testing
