// Mesa's softpipe against the softpipe model, value for value: 1,000 random plans (as
// tests/gl/random_plans_test.cpp draws them) and the pass-count table's ES rows. softpipe
// runs in a program of its own: Mesa picks its driver once, when the EGL display opens.
// Where Mesa is installed these never skip; when no display opens they fail with the reason.

#include "compiler/compile.hpp"
#include "tests/common/pass_count_table.hpp"
#include "tests/gl/device_comparison.hpp"

namespace passplan::gl::testing {
namespace {

Device& softpipe() {
    Device& device = device_on("softpipe");
    EXPECT_NE(device.info().renderer.find("softpipe"), std::string::npos) << device.info().renderer;
    return device;
}

TEST(RandomPlansOnSoftpipe, MatchTheSoftpipeModelValueForValue) {
    expect_random_plans_match(softpipe(), RoundingModel::Softpipe, 1000, 20261221);
}

TEST(RandomPlansOnSoftpipe, WithFogMatchTheSoftpipeModelValueForValue) {
    expect_random_plans_match(softpipe(), RoundingModel::Softpipe, 300, 20261223, true);
}

// The fog states of tests/gl/execute_test.cpp on every fog coordinate code: softpipe's powf and
// its lerp f·(C − Cf) + Cf.
TEST(FogOnSoftpipe, ManyStatesMatchTheSoftpipeModel) {
    std::size_t differing = 0, values = 0;
    for (const auto& [fog, with_unit] : many_fog_states()) {
        const Comparison comparison = compare_fog(softpipe(), fog, with_unit, RoundingModel::Softpipe);
        differing += comparison.differing;
        values += comparison.values;
        EXPECT_EQ(comparison.differing, 0u) << name_of(fog.mode) << " " << fog.start << " " << fog.end << " "
                                            << fog.density << ": " << comparison.first;
    }
    std::printf("fog on softpipe: %zu of %zu values differ\n", differing, values);
}

class PassCountTableOnSoftpipe : public ::testing::TestWithParam<test_support::PassCountRow> {};

TEST_P(PassCountTableOnSoftpipe, MatchesTheSoftpipeModel) {
    const test_support::PassCountRow& row = GetParam();
    const compiler::Compiled compiled = compiler::compile(row.expression, "<expr>", compiler::builtin_target(row.target));
    const int width = 32, height = 32;
    const runtime::Bindings bindings = noise_bindings(compiled.plan, width, height);
    const GlRun run = execute_on_device(softpipe(), compiled.plan, bindings, width, height);
    EXPECT_EQ(differences(run.framebuffer, emulate(compiled.plan, bindings, width, height, RoundingModel::Softpipe)), "")
        << row.expression << " on " << row.target;
}

INSTANTIATE_TEST_SUITE_P(EsTargets, PassCountTableOnSoftpipe, ::testing::ValuesIn(test_support::es_pass_count_rows()));

} // namespace
} // namespace passplan::gl::testing
