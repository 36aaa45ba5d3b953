// How tight the static bound is: for a fixed suite of expressions, compiled for gles11 and
// run under every rounding model, the bound (compiler/bound.hpp) beside the largest error
// measured on 256×256 inputs, and the median bound/measured ratio per model.
//
// Inputs: with two textures, A = gradient x and B = gradient y, so every 8-bit pair occurs in
// every channel; with more, uniform random bytes (SplitMix64) with a quarter of the texels at
// the extremes 0, 1, 254, 255. A ratio of 1 means the bound is reached.
//
//   bin/bound_tightness_bench [--example]   (--example: print the AB + CD bound table)

#include "compiler/bound.hpp"
#include "compiler/compile.hpp"
#include "compiler/target.hpp"
#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/metrics.hpp"
#include "runtime/prng.hpp"
#include "runtime/reference.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

using namespace passplan;

namespace {

constexpr int size = 256;

runtime::Texture gradient(bool along_x) {
    runtime::Texture texture;
    texture.width = texture.height = size;
    texture.texels.resize(std::size_t(size) * size);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const auto code = std::uint8_t(along_x ? x : y);
            texture.at(x, y) = {code, code, code, code};
        }
    return texture;
}

runtime::Texture noise(std::uint64_t seed) {
    runtime::SplitMix64 random(seed);
    runtime::Texture texture;
    texture.width = texture.height = size;
    texture.texels.resize(std::size_t(size) * size);
    constexpr std::uint8_t extremes[] = {0, 1, 254, 255};
    for (auto& texel : texture.texels)
        for (auto& channel : texel) {
            const std::uint64_t bits = random.next();
            channel = (bits & 3) == 0 ? extremes[(bits >> 2) & 3] : std::uint8_t(bits >> 8);
        }
    return texture;
}

double median(std::vector<double> values) {
    if (values.empty()) return 0;
    std::sort(values.begin(), values.end());
    const std::size_t middle = values.size() / 2;
    return values.size() % 2 ? values[middle] : (values[middle - 1] + values[middle]) / 2;
}

} // namespace

int main(int argc, char** argv) {
    const compiler::Target target = compiler::builtin_target("gles11");
    if (argc > 1 && std::strcmp(argv[1], "--example") == 0) {
        const compiler::Compiled compiled = compiler::compile("AB + CD", "<expr>", target);
        std::printf("%s", compiler::format_error_bound(compiler::bound_plan(compiled.plan)).c_str());
        return 0;
    }
    const char* suite[] = {"AB",          "AB + CD",     "lerp(A, B, C)", "dot3(A, B)", "ABCD",
                           "2AB",         "A - B",       "1 - AB",        "A + B + C",  "AB + CD + EF",
                           "4AB",         "lerp(A, B, 0.25)", "0.3A + 0.7B", "lerp(A, B, C.a)", "(A - B)C"};
    constexpr RoundingModel models[] = {RoundingModel::Exact, RoundingModel::Llvmpipe, RoundingModel::Truncate,
                                        RoundingModel::Swrast};
    std::map<RoundingModel, std::vector<double>> ratios;
    std::printf("%-18s %-9s %6s %10s %10s %7s\n", "expression", "model", "passes", "bound_lsb", "found_lsb", "ratio");
    for (const char* expression : suite) {
        compiler::Compiled compiled;
        try {
            compiled = compiler::compile(expression, "<expr>", target);
        } catch (const InputError& error) {
            std::printf("%-18s cannot compile on gles11: %s\n", expression, error.what());
            continue;
        }
        runtime::Bindings bindings;
        const auto& names = compiled.plan.textures;
        for (std::size_t i = 0; i < names.size(); ++i)
            bindings.textures[names[i]] = names.size() <= 2 ? gradient(i == 0) : noise(1000 + i);
        bindings.primary_color = noise(99);
        compiler::BoundFacts facts = compiler::bound_facts_for(compiled.graph);
        for (const auto& name : names) facts.texture_formats[name] = TextureFormat::Rgba;
        const runtime::ImageF exact = runtime::reference_exact(compiled.graph, bindings, size, size);
        for (RoundingModel model : models) {
            runtime::Framebuffer framebuffer = runtime::make_framebuffer(size, size, compiled.plan.framebuffer);
            runtime::ExecuteOptions options;
            options.rounding = model;
            runtime::execute(compiled.plan, bindings, framebuffer, options);
            const double found = runtime::measure_error(framebuffer, exact).max_lsb;
            const double bound = compiler::bound_plan(compiled.plan, model, compiled.plan.framebuffer, facts).max_lsb;
            double ratio = 0;
            if (found > 0) ratio = bound / found;
            else if (bound == 0) ratio = 1; // both exact
            if (ratio > 0) ratios[model].push_back(ratio);
            std::printf("%-18s %-9s %6d %10.3f %10.3f %7s\n", expression, std::string(name_of(model)).c_str(),
                        plan::summarize(compiled.plan).passes, bound, found,
                        ratio > 0 ? std::to_string(ratio).substr(0, 5).c_str() : "-");
        }
    }
    std::vector<double> all;
    for (RoundingModel model : models) {
        std::printf("median bound/found under %-8s %.3f (%zu expressions)\n", std::string(name_of(model)).c_str(),
                    median(ratios[model]), ratios[model].size());
        all.insert(all.end(), ratios[model].begin(), ratios[model].end());
    }
    std::printf("median bound/found overall  %.3f\n", median(all));
    return 0;
}
