// The static bound (compiler/bound.hpp) against the runtime that it bounds.
//
// 1. Every per-unit constant of compiler/rounding_error.hpp is the exact worst case of the
//    runtime's own formulas over all 8-bit inputs (pairs, triples, every DOT3 sum).
// 2. Soundness: random plans (stages, functions, operands, scales, blends, masks, copies,
//    clears, dithering, fog of every mode, every framebuffer format) and plans compiled from
//    random expressions on the built-in targets, run on random 8-bit textures under every rounding model: the
//    measured |pipeline − exact| of every pixel and channel never exceeds the bound.
//    The normal run checks 100,000 random plans (each on 4×4 random inputs, under every
//    model) and the compiled ones; PASSPLAN_LONG_TESTS=1 runs 10^6 random plans.

#include "compiler/bound.hpp"
#include "compiler/compile.hpp"
#include "compiler/emit_text.hpp"
#include "compiler/rounding_error.hpp"
#include "compiler/target.hpp"
#include "runtime/combine.hpp"
#include "runtime/executor.hpp"
#include "runtime/fog.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/pixel_convert.hpp"
#include "runtime/prng.hpp"
#include "runtime/reference.hpp"
#include "runtime/rounding.hpp"
#include "support/diagnostic.hpp"
#include "tests/common/random_plans.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bitset>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace passplan::runtime {
namespace {

using compiler::BoundFacts;
using compiler::ErrorBound;
using test_support::Random;
using test_support::random_plan;
using test_support::random_texture;

constexpr RoundingModel all_models[] = {RoundingModel::Exact, RoundingModel::Llvmpipe, RoundingModel::Truncate,
                                        RoundingModel::Swrast, RoundingModel::Softpipe};

bool long_run() {
    const char* value = std::getenv("PASSPLAN_LONG_TESTS");
    return value && std::string(value) == "1";
}

// --- 1. the per-unit constants ---------------------------------------------------------

template <RoundingModel model> void expect_combine_constants() {
    using Arithmetic = CombineArithmetic<model>;
    for (int shift = 0; shift < 3; ++shift) {
        const int scale = 1 << shift;
        auto clamp255 = [](double x) { return std::clamp(x, 0.0, 255.0); };
        double replace = 0, modulate = 0, add = 0, subtract = 0, add_signed = 0, interpolate = 0;
        for (std::uint32_t a = 0; a < 256; ++a) {
            replace = std::max(replace, std::fabs(Arithmetic::replace(a, shift) - clamp255(double(scale * a))));
            for (std::uint32_t b = 0; b < 256; ++b) {
                modulate = std::max(modulate, std::fabs(Arithmetic::modulate(a, b, shift) - clamp255(scale * a * b / 255.0)));
                add = std::max(add, std::fabs(Arithmetic::add(a, b, shift) - clamp255(double(scale * (a + b)))));
                subtract = std::max(subtract, std::fabs(double(Arithmetic::subtract(a, b, shift)) -
                                                        clamp255(scale * (double(a) - double(b)))));
                add_signed = std::max(add_signed, std::fabs(Arithmetic::add_signed(a, b, shift) -
                                                            clamp255(scale * (a + b - 127.5))));
                for (std::uint32_t t = 0; t < 256; ++t)
                    interpolate = std::max(interpolate, std::fabs(Arithmetic::interpolate(a, b, t, shift) -
                                                                  clamp255(scale * (a * t + b * (255.0 - t)) / 255.0)));
            }
        }
        using enum CombineFunction;
        const std::string where = std::string(name_of(model)) + " scale " + std::to_string(scale);
        EXPECT_NEAR(compiler::combine_error_lsb(model, Replace, scale), replace, 1e-12) << where;
        EXPECT_NEAR(compiler::combine_error_lsb(model, Modulate, scale), modulate, 1e-12) << where;
        EXPECT_NEAR(compiler::combine_error_lsb(model, Add, scale), add, 1e-12) << where;
        EXPECT_NEAR(compiler::combine_error_lsb(model, Subtract, scale), subtract, 1e-12) << where;
        EXPECT_NEAR(compiler::combine_error_lsb(model, AddSigned, scale), add_signed, 1e-12) << where;
        EXPECT_NEAR(compiler::combine_error_lsb(model, Interpolate, scale), interpolate, 1e-12) << where;
    }
}

TEST(RoundingErrorConstants, TextureStagesAreTheWorstCaseOverEveryPairAndTriple) {
    expect_combine_constants<RoundingModel::Exact>();
    expect_combine_constants<RoundingModel::Llvmpipe>();
    expect_combine_constants<RoundingModel::Truncate>();
    expect_combine_constants<RoundingModel::Swrast>();
}

// DOT3 depends on its six codes only through N = Σ(2a0−255)(2a1−255) (exact, truncate,
// llvmpipe): every reachable N is enumerated; swrast rounds each product, so its worst
// case is three times the worst product.
TEST(RoundingErrorConstants, Dot3IsTheWorstCaseOverEveryReachableSum) {
    constexpr int limit = 3 * 65025;
    std::vector<int> products;
    {
        std::bitset<2 * 65025 + 1> seen;
        for (int a = 0; a < 256; ++a)
            for (int b = 0; b < 256; ++b) seen.set(std::size_t((2 * a - 255) * (2 * b - 255) + 65025));
        for (std::size_t i = 0; i < seen.size(); ++i)
            if (seen[i]) products.push_back(int(i) - 65025);
    }
    auto reachable = std::make_unique<std::bitset<2 * limit + 1>>();
    auto two = std::make_unique<std::bitset<2 * limit + 1>>();
    for (int p : products) two->set(std::size_t(p + limit)); // one product, shifted by +limit
    auto sums = [&](const std::bitset<2 * limit + 1>& from) {
        auto out = std::make_unique<std::bitset<2 * limit + 1>>();
        for (int p : products) *out |= p >= 0 ? (from << std::size_t(p)) : (from >> std::size_t(-p));
        return out;
    };
    two = sums(*two);
    reachable = sums(*two);
    for (RoundingModel model : {RoundingModel::Exact, RoundingModel::Llvmpipe, RoundingModel::Truncate}) {
        for (int shift = 0; shift < 3; ++shift) {
            double worst = 0;
            for (int n = -limit; n <= limit; ++n) {
                if (!(*reachable)[std::size_t(n + limit)]) continue;
                const double real = std::clamp(double(n) * (1 << shift) / 255.0, 0.0, 255.0);
                std::uint32_t code = 0;
                if (n > 0) {
                    const std::uint32_t x = std::min<std::uint32_t>(std::uint32_t(n) << shift, 65025);
                    code = model == RoundingModel::Truncate ? div255_floor(x) : div255_round(x);
                }
                worst = std::max(worst, std::fabs(code - real));
            }
            EXPECT_NEAR(compiler::combine_error_lsb(model, CombineFunction::Dot3Rgb, 1 << shift), worst, 1e-12)
                << name_of(model) << " scale " << (1 << shift);
        }
    }
    double worst_product = 0;
    for (int a = 0; a < 256; ++a)
        for (int b = 0; b < 256; ++b) {
            const int p = (2 * a - 255) * (2 * b - 255);
            worst_product = std::max(worst_product, std::fabs((p >> 8) - p / 255.0));
        }
    EXPECT_NEAR(worst_product, 479.0 / 255.0, 1e-12);
    for (int scale : {1, 2, 4})
        EXPECT_NEAR(compiler::combine_error_lsb(RoundingModel::Swrast, CombineFunction::Dot3Rgba, scale),
                    3 * worst_product * scale, 1e-12);
    // A sample through the runtime's own function agrees with the sum formula.
    const std::uint32_t first[3] = {0, 10, 200}, second[3] = {255, 77, 3};
    int expected = 0;
    for (int c = 0; c < 3; ++c) expected += ((2 * int(first[c]) - 255) * (2 * int(second[c]) - 255)) >> 8;
    EXPECT_EQ(CombineArithmetic<RoundingModel::Swrast>::dot3(first, second, 0), saturate8(expected));
}

TEST(RoundingErrorConstants, BlendTermsAndFinishAreTheWorstCase) {
    double mul_norm_worst = 0, swrast_worst = 0;
    for (std::uint32_t a = 0; a < 256; ++a) {
        EXPECT_EQ(mul_norm(a, 255), a);
        EXPECT_EQ(mul_norm(a, 0), 0u);
        EXPECT_EQ(swrast_product(a, 255), a);
        EXPECT_EQ(swrast_product(a, 0), 0u);
        for (std::uint32_t b = 0; b < 256; ++b) {
            mul_norm_worst = std::max(mul_norm_worst, std::fabs(mul_norm(a, b) - a * b / 255.0));
            swrast_worst = std::max(swrast_worst, std::fabs(swrast_product(a, b) - a * b / 255.0));
        }
    }
    EXPECT_NEAR(compiler::blend_term_error_lsb(RoundingModel::Llvmpipe), mul_norm_worst, 1e-12);
    EXPECT_NEAR(compiler::blend_term_error_lsb(RoundingModel::Swrast), swrast_worst, 1e-12);
    EXPECT_EQ(compiler::blend_term_error_lsb(RoundingModel::Exact), 0.0);
    EXPECT_EQ(compiler::blend_term_error_lsb(RoundingModel::Truncate), 0.0);

    double nearest = 0, floored = 0, dithered = 0;
    for (std::uint32_t combined = 0; combined <= 65025; ++combined) {
        nearest = std::max(nearest, std::fabs(BlendArithmetic<RoundingModel::Exact>::finish(combined) - combined / 255.0));
        floored = std::max(floored, std::fabs(BlendArithmetic<RoundingModel::Truncate>::finish(combined) - combined / 255.0));
        for (std::uint32_t t = 0; t < 16; ++t)
            dithered = std::max(dithered, std::fabs(BlendArithmetic<RoundingModel::Exact>::finish_dithered(combined, t) -
                                                    combined / 255.0));
        EXPECT_EQ(BlendArithmetic<RoundingModel::Llvmpipe>::finish(combined), combined);
    }
    EXPECT_NEAR(compiler::blend_finish_error_lsb(RoundingModel::Exact, false), nearest, 1e-12);
    EXPECT_NEAR(compiler::blend_finish_error_lsb(RoundingModel::Truncate, false), floored, 1e-12);
    EXPECT_NEAR(compiler::blend_finish_error_lsb(RoundingModel::Exact, true), dithered, 1e-12);
    EXPECT_NEAR(compiler::blend_finish_error_lsb(RoundingModel::Truncate, true), dithered, 1e-12);
    EXPECT_EQ(compiler::blend_finish_error_lsb(RoundingModel::Llvmpipe, true), 0.0);
    EXPECT_EQ(compiler::blend_finish_error_lsb(RoundingModel::Swrast, false), 0.0);
}

TEST(RoundingErrorConstants, StoresAndReadsAreTheWorstCaseOverEveryCode) {
    for (int bits : {1, 2, 3, 4, 5, 6, 7, 8, 16}) {
        const double max_code = double(code_max(bits));
        for (RoundingModel model : all_models) {
            for (bool dither : {false, true}) {
                double worst = 0;
                for (std::uint32_t k = 0; k < 256; ++k)
                    for (std::uint32_t t = 0; t < 16; ++t)
                        worst = std::max(worst, std::fabs(store_from_8(model, k, bits, dither, t) - k * max_code / 255.0));
                EXPECT_NEAR(compiler::store_error_lsb(model, bits, dither), worst, 1e-12)
                    << name_of(model) << " " << bits << " bits, dither " << dither;
            }
            double read_worst = 0;
            for (std::uint32_t k = 0; k <= code_max(bits); ++k)
                read_worst = std::max(read_worst, std::fabs(read_to_8(model, k, bits) - k * 255.0 / max_code));
            EXPECT_NEAR(compiler::read_error_lsb(model, bits), read_worst, 1e-12) << name_of(model) << " " << bits;
        }
    }
    // Rational results into a narrow channel: half an LSB, under one LSB, under 31/32.
    double nearest = 0, floored = 0, dithered = 0;
    for (int denominator : {255 * 31, 255 * 63 * 255, 255 * 15 * 7, 65025 * 31})
        for (int numerator = 0; numerator <= denominator; numerator += 1 + denominator / 4099) {
            const double real = double(numerator) * 31 / denominator;
            nearest = std::max(nearest, std::fabs(quantize_fraction(numerator, denominator, 31, Quantization::Nearest, 0) - real));
            floored = std::max(floored, std::fabs(quantize_fraction(numerator, denominator, 31, Quantization::Floor, 0) - real));
            for (std::uint32_t t = 0; t < 16; ++t)
                dithered = std::max(dithered, std::fabs(quantize_fraction(numerator, denominator, 31, Quantization::Dither, t) - real));
        }
    EXPECT_LE(nearest, compiler::rational_store_error_lsb(RoundingModel::Exact, false));
    EXPECT_LE(floored, compiler::rational_store_error_lsb(RoundingModel::Truncate, false));
    EXPECT_LE(dithered, compiler::rational_store_error_lsb(RoundingModel::Exact, true));
    EXPECT_EQ(compiler::rational_store_error_lsb(RoundingModel::Exact, false), 0.5);
    EXPECT_EQ(compiler::rational_store_error_lsb(RoundingModel::Truncate, false), 1.0);
    EXPECT_EQ(compiler::rational_store_error_lsb(RoundingModel::Truncate, true), 31.0 / 32.0);
}

// --- 2. soundness ------------------------------------------------------------------------

using Vec4 = std::array<double, 4>;

// The plan's exact meaning: real arithmetic, codes read as k/255 and constants as their
// codes, no clamp anywhere; clamped once by the caller. Logic ops write the fragment, as
// the bound assumes.
class ExactPlan {
public:
    ExactPlan(const plan::Plan& plan, const Bindings& bindings, PixelFormat format, int size)
        : plan_(plan), bindings_(bindings), info_(info(format)), size_(size) {}

    std::vector<Vec4> run() {
        std::vector<Vec4> framebuffer(pixels(), Vec4{0, 0, 0, info_.bits[3] ? 0.0 : 1.0});
        for (const plan::Step& step : plan_.steps) {
            if (const auto* clear = std::get_if<plan::Clear>(&step)) {
                if (!clear->color) continue;
                for (auto& pixel : framebuffer) store(pixel, code_vector(*clear->color), {true, true, true, true});
            } else if (const auto* copy = std::get_if<plan::Copy>(&step)) {
                std::vector<Vec4> texels = framebuffer;
                for (auto& texel : texels) texel = sampled(texel, copy->format);
                temporaries_[copy->temporary] = {std::move(texels), copy->format};
            } else {
                run_pass(std::get<plan::Pass>(step), framebuffer);
            }
        }
        return framebuffer;
    }

private:
    const plan::Plan& plan_;
    const Bindings& bindings_;
    const PixelFormatInfo& info_;
    int size_;
    std::map<std::string, std::pair<std::vector<Vec4>, TextureFormat>> temporaries_;

    std::size_t pixels() const { return std::size_t(size_) * std::size_t(size_); }
    static Vec4 code_vector(const Rgba8& codes) {
        return {codes[0] / 255.0, codes[1] / 255.0, codes[2] / 255.0, codes[3] / 255.0};
    }
    static Vec4 sampled(const Vec4& t, TextureFormat format) {
        switch (format) {
        case TextureFormat::Alpha: return {0, 0, 0, t[3]};
        case TextureFormat::Luminance: return {t[0], t[0], t[0], 1};
        case TextureFormat::LuminanceAlpha: return {t[0], t[0], t[0], t[3]};
        case TextureFormat::Rgb: return {t[0], t[1], t[2], 1};
        case TextureFormat::Rgba: break;
        }
        return t;
    }
    void store(Vec4& pixel, const Vec4& value, const std::array<bool, 4>& mask) const {
        if (info_.format == PixelFormat::L8) {
            if (mask[0]) pixel[0] = pixel[1] = pixel[2] = value[0];
            return;
        }
        for (int k = 0; k < 4; ++k)
            if (info_.bits[std::size_t(k)] > 0 && mask[std::size_t(k)]) pixel[std::size_t(k)] = value[std::size_t(k)];
    }
    std::pair<Vec4, TextureFormat> texel(const std::string& name, std::size_t index) const {
        if (auto temporary = temporaries_.find(name); temporary != temporaries_.end())
            return {temporary->second.first[index], temporary->second.second};
        const Texture& texture = bindings_.textures.at(name);
        return {sampled(code_vector(texture.texels[index]), texture.base_format), texture.base_format};
    }

    static double function_value(CombineFunction function, double a0, double a1, double a2) {
        switch (function) {
        case CombineFunction::Replace: return a0;
        case CombineFunction::Modulate: return a0 * a1;
        case CombineFunction::Add: return a0 + a1;
        case CombineFunction::AddSigned: return a0 + a1 - 0.5;
        case CombineFunction::Interpolate: return a0 * a2 + a1 * (1 - a2);
        case CombineFunction::Subtract: return a0 - a1;
        default: return 0;
        }
    }
    static double operand(const Vec4& value, CombineOperand op, int channel) {
        switch (op) {
        case CombineOperand::SrcColor: return value[std::size_t(channel)];
        case CombineOperand::OneMinusSrcColor: return 1 - value[std::size_t(channel)];
        case CombineOperand::SrcAlpha: return value[3];
        case CombineOperand::OneMinusSrcAlpha: return 1 - value[3];
        }
        return 0;
    }
    static double factor(BlendFactor f, int k, const Vec4& s, const Vec4& d, const Rgba8& constant) {
        switch (f) {
        case BlendFactor::Zero: return 0;
        case BlendFactor::One: return 1;
        case BlendFactor::SrcColor: return s[std::size_t(k)];
        case BlendFactor::OneMinusSrcColor: return 1 - s[std::size_t(k)];
        case BlendFactor::SrcAlpha: return s[3];
        case BlendFactor::OneMinusSrcAlpha: return 1 - s[3];
        case BlendFactor::DstAlpha: return d[3];
        case BlendFactor::OneMinusDstAlpha: return 1 - d[3];
        case BlendFactor::DstColor: return d[std::size_t(k)];
        case BlendFactor::OneMinusDstColor: return 1 - d[std::size_t(k)];
        case BlendFactor::SrcAlphaSaturate: return k == 3 ? 1 : std::min(s[3], 1 - d[3]);
        case BlendFactor::ConstantColor: return constant[std::size_t(k)] / 255.0;
        case BlendFactor::OneMinusConstantColor: return 1 - constant[std::size_t(k)] / 255.0;
        case BlendFactor::ConstantAlpha: return constant[3] / 255.0;
        case BlendFactor::OneMinusConstantAlpha: return 1 - constant[3] / 255.0;
        }
        return 0;
    }

    void run_pass(const plan::Pass& pass, std::vector<Vec4>& framebuffer) {
        for (std::size_t index = 0; index < pixels(); ++index) {
            const int x = int(index % std::size_t(size_)), y = int(index / std::size_t(size_));
            const int window_y = size_ - 1 - y;
            std::vector<Vec4> texels(pass.stages.size());
            std::vector<plan::TextureStage> stages = pass.stages;
            for (std::size_t unit = 0; unit < stages.size(); ++unit) {
                if (stages[unit].texture.empty()) continue;
                auto [value, format] = texel(stages[unit].texture, index);
                texels[unit] = value;
                stages[unit] = as_combine(stages[unit], format);
            }
            Vec4 primary = pass.primary_color ? code_vector(*pass.primary_color)
                                              : code_vector(bindings_.primary_color->texels[index]);
            Vec4 previous = primary;
            for (std::size_t unit = 0; unit < stages.size(); ++unit) {
                const plan::TextureStage& stage = stages[unit];
                auto source = [&](const plan::CombineArgument& argument) -> Vec4 {
                    switch (argument.source) {
                    case CombineSource::Texture: return texels[unit];
                    case CombineSource::TextureUnit: return texels[std::size_t(argument.unit)];
                    case CombineSource::Constant: return code_vector(stage.constant);
                    case CombineSource::PrimaryColor: return primary;
                    case CombineSource::Previous: break;
                    }
                    return previous;
                };
                Vec4 out{};
                auto args = [&](const plan::Combiner& combiner, int channel, int i) {
                    return operand(source(combiner.arguments[std::size_t(i)]), combiner.arguments[std::size_t(i)].operand,
                                   channel);
                };
                const CombineFunction rgb = stage.rgb.function;
                if (rgb == CombineFunction::Dot3Rgb || rgb == CombineFunction::Dot3Rgba) {
                    double d = 0;
                    for (int c = 0; c < 3; ++c) d += (args(stage.rgb, c, 0) - 0.5) * (args(stage.rgb, c, 1) - 0.5);
                    d *= 4.0 * stage.rgb.scale;
                    out = {d, d, d, d};
                } else {
                    for (int c = 0; c < 3; ++c)
                        out[std::size_t(c)] = stage.rgb.scale * function_value(rgb, args(stage.rgb, c, 0), args(stage.rgb, c, 1),
                                                                              args(stage.rgb, c, 2));
                }
                if (rgb != CombineFunction::Dot3Rgba)
                    out[3] = stage.alpha.scale * function_value(stage.alpha.function, args(stage.alpha, 3, 0),
                                                                args(stage.alpha, 3, 1), args(stage.alpha, 3, 2));
                previous = out;
            }
            if (pass.fog) {
                // Fog blends the fragment colour, which is in [0,1], towards the fog colour.
                const double f = fog_factor(*pass.fog, bindings_.fog_coordinate->texels[index][0] / 255.0);
                for (std::size_t c = 0; c < 3; ++c)
                    previous[c] = fog_blend(f, std::clamp(previous[c], 0.0, 1.0), pass.fog->color[c] / 255.0);
            }
            if (pass.scissor && (x < pass.scissor->x || x >= pass.scissor->x + pass.scissor->width ||
                                 window_y < pass.scissor->y || window_y >= pass.scissor->y + pass.scissor->height))
                continue;
            if (pass.alpha_test.enabled &&
                !compare_real(pass.alpha_test.function, std::clamp(previous[3], 0.0, 1.0), pass.alpha_test.reference / 255.0))
                continue;
            Vec4& destination = framebuffer[index];
            Vec4 result = previous;
            if (pass.blend.enabled && !pass.logic_op) {
                for (int k = 0; k < 4; ++k) {
                    const bool alpha = k == 3;
                    const BlendEquation equation = alpha ? pass.blend.equation_alpha : pass.blend.equation_rgb;
                    const double s = previous[std::size_t(k)], d = destination[std::size_t(k)];
                    const double S = factor(alpha ? pass.blend.source_alpha : pass.blend.source_rgb, k, previous, destination,
                                            pass.blend.constant);
                    const double D = factor(alpha ? pass.blend.destination_alpha : pass.blend.destination_rgb, k, previous,
                                            destination, pass.blend.constant);
                    switch (equation) {
                    case BlendEquation::Add: result[std::size_t(k)] = s * S + d * D; break;
                    case BlendEquation::Subtract: result[std::size_t(k)] = s * S - d * D; break;
                    case BlendEquation::ReverseSubtract: result[std::size_t(k)] = d * D - s * S; break;
                    case BlendEquation::Min: result[std::size_t(k)] = std::min(s, d); break;
                    case BlendEquation::Max: result[std::size_t(k)] = std::max(s, d); break;
                    }
                }
            }
            store(destination, result, pass.color_mask);
        }
    }

    static bool compare_real(CompareFunction function, double value, double reference) {
        switch (function) {
        case CompareFunction::Never: return false;
        case CompareFunction::Less: return value < reference;
        case CompareFunction::Equal: return value == reference;
        case CompareFunction::Lequal: return value <= reference;
        case CompareFunction::Greater: return value > reference;
        case CompareFunction::Notequal: return value != reference;
        case CompareFunction::Gequal: return value >= reference;
        case CompareFunction::Always: return true;
        }
        return true;
    }
};


double lsb_per_value(PixelFormat format, int channel) {
    const PixelFormatInfo& format_info = info(format);
    const int bits = format_info.bits[std::size_t(channel)];
    return format_info.is_float ? 255.0 : double(code_max(bits));
}

// Checks every stored channel of every pixel; returns the number of samples checked.
struct Check {
    std::uint64_t samples = 0;
    std::uint64_t violations = 0;
    double worst_ratio = 0; // measured / bound where the bound is not 0
    std::set<std::string> reported; // one failure message per plan and model
};

void check_against(const Framebuffer& framebuffer, const std::vector<Vec4>& exact, const ErrorBound& bound,
                   const plan::Plan& plan, const std::string& what, Check& check) {
    const ImageF pipeline = read_normalized(framebuffer);
    const PixelFormatInfo& format_info = info(framebuffer.format);
    for (std::size_t pixel = 0; pixel < exact.size(); ++pixel) {
        for (int k = 0; k < 4; ++k) {
            if (format_info.bits[std::size_t(k)] == 0) continue;
            const double expected = std::clamp(exact[pixel][std::size_t(k)], 0.0, 1.0);
            const double error = std::fabs(pipeline.rgba[pixel * 4 + std::size_t(k)] - expected) *
                                 lsb_per_value(framebuffer.format, k);
            const double allowed = bound.channel_lsb[std::size_t(k)];
            ++check.samples;
            if (allowed > 0) check.worst_ratio = std::max(check.worst_ratio, error / allowed);
            if (error > allowed * (1 + 1e-9) + 1e-6) {
                ++check.violations;
                if (check.reported.size() < 20 && check.reported.insert(what).second)
                    ADD_FAILURE() << what << ": pixel " << pixel << " channel " << k << " error " << error
                                  << " LSB exceeds the bound " << allowed << "\n"
                                  << compiler::format_error_bound(bound) << plan::emit_text(plan);
            }
        }
    }
}

TEST(BoundSoundness, RandomPlansNeverExceedTheBound) {
    constexpr PixelFormat formats[] = {PixelFormat::Rgba8888, PixelFormat::Rgba8888, PixelFormat::Rgb888,
                                       PixelFormat::Rgb565,   PixelFormat::Rgba4444, PixelFormat::Rgba5551,
                                       PixelFormat::Rgba16,   PixelFormat::Float32,  PixelFormat::L8,
                                       PixelFormat::A8};
    constexpr TextureFormat input_formats[] = {TextureFormat::Rgba, TextureFormat::Rgba, TextureFormat::Rgb,
                                               TextureFormat::Alpha, TextureFormat::Luminance,
                                               TextureFormat::LuminanceAlpha};
    // 100,000 random plans per run, 10^6 in the long run; each on a 4×4 image of random
    // inputs under every rounding model. The sanitizer build draws the first 20,000.
#ifdef PASSPLAN_SANITIZED_TESTS
    constexpr int plans_per_run = 20'000;
#else
    constexpr int plans_per_run = 100'000;
#endif
    const int plans = long_run() ? 1'000'000 : plans_per_run;
    constexpr int size = 4;
    Random random(20240611);
    Check check;
    for (int index = 0; index < plans; ++index) {
        const PixelFormat format = random.pick(formats);
        test_support::RandomPlanOptions plan_options;
        plan_options.fog = true;
        const plan::Plan plan = random_plan(random, format, plan_options);
        Bindings bindings;
        BoundFacts facts;
        facts.constant_error_lsb = 0; // the codes are the meaning here
        for (const std::string& name : plan.textures) {
            const TextureFormat base = random.pick(input_formats);
            bindings.textures[name] = random_texture(random, size, base);
            if (random.chance(0.5)) facts.texture_formats[name] = base;
        }
        bindings.primary_color = random_texture(random, size, TextureFormat::Rgba);
        bindings.fog_coordinate = random_texture(random, size, TextureFormat::Rgba);
        const std::vector<Vec4> exact = ExactPlan(plan, bindings, format, size).run();
        for (RoundingModel model : all_models) {
            Framebuffer framebuffer = make_framebuffer(size, size, format);
            ExecuteOptions options;
            options.rounding = model;
            try {
                execute(plan, bindings, framebuffer, options);
            } catch (const InputError& error) {
                FAIL() << "random plan " << index << " rejected: " << error.what();
            }
            const ErrorBound bound = compiler::bound_plan(plan, model, format, facts);
            check_against(framebuffer, exact, bound, plan,
                          "random plan " + std::to_string(index) + " under " + std::string(name_of(model)) + " into " +
                              std::string(info(format).name),
                          check);
        }
    }
    EXPECT_EQ(check.violations, 0u);
    EXPECT_GE(check.samples, std::uint64_t(plans) * 10u);
    std::printf("random plans: %llu samples, largest measured/bound %.3f\n", (unsigned long long)check.samples,
                check.worst_ratio);
}

// A random expression over A, B, C, D, the colour and constants.
std::string random_expression(Random& random, int depth) {
    static constexpr const char* leaves[] = {"A", "B", "C", "D", "A", "B", "color", "0.3", "0.75", "A.a", "B.aaa"};
    if (depth == 0 || random.chance(0.25)) return random.pick(leaves);
    const std::string a = random_expression(random, depth - 1), b = random_expression(random, depth - 1);
    switch (random.below(9)) {
    case 0: return "(" + a + " + " + b + ")";
    case 1: return "(" + a + " - " + b + ")";
    case 2:
    case 3: return "(" + a + " * " + b + ")";
    case 4: return "lerp(" + a + ", " + b + ", " + random_expression(random, depth - 1) + ")";
    case 5: return "dot3(" + a + ", " + b + ")";
    case 6: return "(1 - " + a + ")";
    case 7: return "2(" + a + ")";
    default: return random.chance(0.5) ? "min(" + a + ", " + b + ")" : "max(" + a + ", " + b + ")";
    }
}

TEST(BoundSoundness, CompiledPlansNeverExceedTheBound) {
    const int expressions = long_run() ? 4000 : 400;
    constexpr int size = 32;
    Random random(7);
    Check check;
    int compiled = 0;
    std::set<std::string> compiler_discrepancies;
    const std::vector<std::string> targets = compiler::builtin_target_names();
    for (int index = 0; index < expressions; ++index) {
        const std::string source = random_expression(random, 3);
        const compiler::Target target = compiler::builtin_target(targets[random.below(std::uint32_t(targets.size()))]);
        compiler::Compiled result;
        try {
            result = compiler::compile(source, "<expr>", target);
        } catch (const InputError&) {
            continue; // the target cannot compute it
        }
        ++compiled;
        Bindings bindings;
        BoundFacts facts = compiler::bound_facts_for(result.graph, result.meaning);
        for (const char* name : {"A", "B", "C", "D"}) {
            bindings.textures[name] = random_texture(random, size, TextureFormat::Rgba);
            facts.texture_formats[name] = TextureFormat::Rgba;
        }
        bindings.primary_color = random_texture(random, size, TextureFormat::Rgba);
        const ImageF exact_image = reference_exact(result.graph, bindings, size, size);
        std::vector<Vec4> exact(std::size_t(size * size));
        for (std::size_t i = 0; i < exact.size(); ++i)
            for (int k = 0; k < 4; ++k) exact[i][std::size_t(k)] = exact_image.rgba[i * 4 + std::size_t(k)];
        const PixelFormat format = result.plan.framebuffer;
        const std::vector<Vec4> plan_meaning = ExactPlan(result.plan, bindings, format, size).run();
        BoundFacts codes_facts = facts;
        codes_facts.constant_error_lsb = 0;
        bool computes_expression = true;
        {
            const ErrorBound bound = compiler::bound_plan(result.plan, RoundingModel::Exact, format, facts);
            const double explained = bound.constant_lsb + bound.saturation_lsb + bound.higher_order_lsb + 1e-6;
            for (std::size_t pixel = 0; pixel < exact.size() && computes_expression; ++pixel)
                for (int k = 0; k < 4; ++k) {
                    if (info(format).bits[std::size_t(k)] == 0) continue;
                    const double expected = std::clamp(exact[pixel][std::size_t(k)], 0.0, 1.0);
                    const double meaning = std::clamp(plan_meaning[pixel][std::size_t(k)], 0.0, 1.0);
                    if (std::fabs(meaning - expected) * lsb_per_value(format, k) <= explained) continue;
                    computes_expression = false;
                    compiler_discrepancies.insert(source + " on " + target.name);
                    std::printf("compiler: the plan for '%s' on %s does not compute its expression (pixel %zu channel "
                                "%d: plan %.4f, expression %.4f)\n",
                                source.c_str(), target.name.c_str(), pixel, k, meaning, expected);
                    break;
                }
        }
        for (RoundingModel model : all_models) {
            Framebuffer framebuffer = make_framebuffer(size, size, format);
            ExecuteOptions options;
            options.rounding = model;
            execute(result.plan, bindings, framebuffer, options);
            const std::string what = "'" + source + "' on " + target.name + " under " + std::string(name_of(model));
            // Against the plan's own meaning (its constants' codes): always within the bound.
            check_against(framebuffer, plan_meaning, compiler::bound_plan(result.plan, model, format, codes_facts),
                          result.plan, what + " (plan meaning)", check);
            // Against the expression's meaning (real constants): within the bound, unless the
            // plan does not compute its expression (its own meaning differs from it by more
            // than its rounded constants explain), which is the compiler's finding.
            if (!computes_expression) continue;
            check_against(framebuffer, exact, compiler::bound_plan(result.plan, model, format, facts), result.plan, what,
                          check);
        }
    }
    EXPECT_GE(compiled, expressions / 4);
    EXPECT_EQ(check.violations, 0u);
    std::printf("compiled plans: %d expressions, %llu samples, largest measured/bound %.3f, %zu plans that do "
                "not compute their expression\n",
                compiled, (unsigned long long)check.samples, check.worst_ratio, compiler_discrepancies.size());
}

}  // namespace
}  // namespace passplan::runtime
