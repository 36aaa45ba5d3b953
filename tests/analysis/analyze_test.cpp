// analyze_plan: the chosen plan, the completed bindings, the measured error, the search and
// the interval [found, bound], with the values known for AB and AB + CD on gles11.

#include "analysis/analyze.hpp"

#include "support/diagnostic.hpp"

#include <gtest/gtest.h>

namespace passplan::analysis {
namespace {

AnalyzeRequest request_for(const std::string& source) {
    AnalyzeRequest request;
    request.source = source;
    request.where = "<expr>";
    request.named = source;
    request.target = compiler::resolve_target("gles11");
    request.formats = {request.target.framebuffer.format};
    return request;
}

TEST(Analyze, DefaultBindingsEnumerateEveryPairThenNoise) {
    EXPECT_EQ(default_binding(0), "gradient:x");
    EXPECT_EQ(default_binding(1), "gradient:y");
    EXPECT_EQ(default_binding(2), "noise:1");
    EXPECT_EQ(default_binding(5), "noise:4");
}

TEST(Analyze, OneProductIsSearchedExhaustively) {
    const AnalysisResult result = analyze_plan(request_for("AB"));
    EXPECT_EQ(result.chosen_candidate().passes, 1);
    ASSERT_EQ(result.bindings.size(), 2u);
    EXPECT_EQ(result.bindings[0], (runtime::BindingArgument{"A", "gradient:x"}));
    EXPECT_EQ(result.bindings[1], (runtime::BindingArgument{"B", "gradient:y"}));
    EXPECT_EQ(result.worst.method, SearchMethod::Exhaustive);
    EXPECT_EQ(result.worst.samples, 65536u);
    // round(ab/255) is off by at most 127/255, first reached at a = 127, b = 1.
    EXPECT_NEAR(result.found.max_lsb, 127.0 / 255, 1e-9);
    EXPECT_NEAR(result.error.max_lsb, 127.0 / 255, 1e-9);
    EXPECT_NEAR(result.chosen_candidate().bound.max_lsb, 127.0 / 255, 1e-9);
    EXPECT_FALSE(result.found.from_bound_inputs);
    EXPECT_EQ(result.found.worst_input.at("A")[0], 127);
    EXPECT_EQ(result.found.worst_input.at("B")[0], 1);
    ASSERT_EQ(result.replay.passes.size(), 1u);
}

// (A + B)·C − A·C is planned as B·C, which reads no A; the exact value is the program's as
// written, so A is bound too (after the plan's own textures), and the error is the product's.
TEST(Analyze, ATextureAnEqualFormCancelsIsStillBound) {
    const AnalysisResult result = analyze_plan(request_for("(A + B)*C - A*C"));
    EXPECT_EQ(result.chosen_candidate().passes, 1);
    EXPECT_EQ(result.plan().textures, (std::vector<std::string>{"B", "C"}));
    ASSERT_EQ(result.bindings.size(), 3u);
    EXPECT_EQ(result.bindings[2].name, "A");
    EXPECT_NEAR(result.chosen_candidate().bound.max_lsb, 127.0 / 255, 1e-9);
}

TEST(Analyze, TheBookSumReachesItsBound) {
    AnalyzeRequest request = request_for("AB + CD");
    request.bindings = {"C=checker:2"};
    const AnalysisResult result = analyze_plan(request);
    EXPECT_EQ(result.chosen_candidate().passes, 2);
    ASSERT_EQ(result.bindings.size(), 4u);
    EXPECT_EQ(result.bindings[0], (runtime::BindingArgument{"C", "checker:2"}));
    EXPECT_EQ(result.bindings[1], (runtime::BindingArgument{"A", "gradient:x"}));
    EXPECT_EQ(result.bindings[3], (runtime::BindingArgument{"D", "noise:1"}));
    // Two rounded products added: 254/255 LSB, which the search finds.
    EXPECT_NEAR(result.chosen_candidate().bound.max_lsb, 254.0 / 255, 1e-9);
    EXPECT_NEAR(result.found.max_lsb, 254.0 / 255, 1e-6);
    EXPECT_EQ(result.replay.passes.size(), 2u);
    EXPECT_LE(result.error.max_lsb, result.found.max_lsb);
}

TEST(Analyze, NoPlanWithinTheRequestedErrorIsAnInputError) {
    AnalyzeRequest request = request_for("AB + CD");
    request.max_error_lsb = 0.2;
    EXPECT_THROW(analyze_plan(request), InputError);
}

} // namespace
} // namespace passplan::analysis
