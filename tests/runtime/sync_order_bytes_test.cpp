// A plan whose pieces the compiler reordered (compiler/sync_order.hpp) computes the same bytes
// as the plan in the order it was planned.
#include "compiler/compile.hpp"
#include "compiler/sync_order.hpp"
#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "tests/common/random_plans.hpp"

#include <gtest/gtest.h>

namespace passplan::runtime {
namespace {

TEST(SyncOrderBytes, TheReorderedPlanComputesWhatThePlannedOrderComputes) {
    const compiler::Compiled compiled =
        compiler::compile("dot3(A + B, N) * dot3(C + D, M)", "<expr>", compiler::builtin_target("gles11"));
    const plan::Plan& reordered = compiled.plan;
    ASSERT_EQ(reordered.steps.size(), 6u);
    ASSERT_EQ(compiler::copies_read_at_once(reordered), 0);
    // The order as planned: the two copied sums swapped back, so that the DOT3 of the sum
    // copied last reads it right after its copy.
    plan::Plan planned = reordered;
    planned.steps = {reordered.steps[2], reordered.steps[3], reordered.steps[0], reordered.steps[1],
                     reordered.steps[4], reordered.steps[5]};
    ASSERT_EQ(compiler::copies_read_at_once(planned), 1);
    test_support::Random random(7);
    Bindings bindings;
    for (const std::string& name : reordered.textures)
        bindings.textures[name] = test_support::random_texture(random, 64, TextureFormat::Rgba);
    Framebuffer first = make_framebuffer(64, 64, PixelFormat::Rgba8888);
    Framebuffer second = make_framebuffer(64, 64, PixelFormat::Rgba8888);
    execute(reordered, bindings, first);
    execute(planned, bindings, second);
    EXPECT_EQ(first.color, second.color);
}

} // namespace
} // namespace passplan::runtime
