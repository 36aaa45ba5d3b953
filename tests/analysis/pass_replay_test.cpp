// replay_passes: the error after every pass against the plan so far, on the same bytes a
// plain execution gives.

#include "analysis/pass_replay.hpp"

#include "compiler/compile.hpp"
#include "runtime/binding_spec.hpp"
#include "runtime/reference.hpp"

#include <gtest/gtest.h>

namespace passplan::analysis {
namespace {

const std::vector<std::string> gradient_pairs = {"A=gradient:x", "B=gradient:y", "C=checker:32", "D=#404040"};

TEST(PassReplay, PassNumbersSkipCopiesAndClears) {
    plan::Plan plan;
    plan.steps = {plan::Clear{}, plan::Pass{}, plan::Copy{}, plan::Pass{}, plan::Pass{}};
    EXPECT_EQ(pass_numbers(plan), (std::vector<int>{0, 1, 0, 2, 3}));
}

TEST(PassReplay, MeasuresEveryPassAndEndsWithTheExecutedImage) {
    const compiler::Target target = compiler::resolve_target("gles11");
    const compiler::Compiled compiled = compiler::compile("AB + CD", "<expr>", target, {});
    const runtime::ImageSize size{256, 256};
    const runtime::Bindings bindings = runtime::build_bindings(gradient_pairs, size);
    const PassReplay replay = replay_passes(compiled.plan, bindings, size, {});

    ASSERT_EQ(replay.passes.size(), 2u);
    EXPECT_EQ(replay.passes[0].pass, 1);
    EXPECT_EQ(replay.passes[1].pass, 2);
    // One rounded product over every pair of codes: the largest fraction of ab/255 is 127/255.
    EXPECT_NEAR(replay.passes[0].error.max_lsb, 127.0 / 255, 1e-9);
    EXPECT_EQ(replay.passes[0].error.pixels, 65536u);

    runtime::Framebuffer plain = runtime::make_framebuffer(256, 256, compiled.plan.framebuffer, 0, 0);
    runtime::execute(compiled.plan, bindings, plain, {});
    EXPECT_EQ(runtime::read_rgba8(replay.framebuffer).texels, runtime::read_rgba8(plain).texels);
    EXPECT_EQ(replay.counters.passes_run, 2u);

    // The last pass's error is the whole plan's against its clamped reference.
    const runtime::ImageF clamped = runtime::reference_clamped(compiled.plan, bindings, 256, 256);
    EXPECT_EQ(replay.passes[1].error.max_lsb, runtime::measure_error(plain, clamped).max_lsb);
}

} // namespace
} // namespace passplan::analysis
