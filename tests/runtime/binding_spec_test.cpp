#include "runtime/binding_spec.hpp"

#include "runtime/image_io.hpp"
#include "support/diagnostic.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

namespace passplan::runtime {
namespace {

// The message of the InputError that `action` throws, or "" when it throws none.
template <class Action> std::string error_message(Action action) {
    try {
        action();
    } catch (const InputError& error) {
        return error.diagnostic().message;
    }
    return "";
}

template <class Action> std::string rendered_error(Action action) {
    try {
        action();
    } catch (const InputError& error) {
        return error.diagnostic().render();
    }
    return "";
}

std::string source_error(std::string_view spec) {
    return error_message([&] { parse_texture_source("A", spec); });
}

ProceduralTexture procedural(std::string_view spec) {
    return std::get<ProceduralTexture>(parse_texture_source("A", spec));
}

Rgba8 constant_color(std::string_view spec) { return std::get<SolidColor>(procedural(spec)).color; }

// --- --size ------------------------------------------------------------------------------

TEST(ParseSize, ReadsWidthAndHeight) {
    EXPECT_EQ(parse_size("256x256"), (ImageSize{256, 256}));
    EXPECT_EQ(parse_size("1x16384"), (ImageSize{1, 16384}));
    EXPECT_EQ(parse_size("640x480"), (ImageSize{640, 480}));
}

TEST(ParseSize, RejectsMalformedSizes) {
    for (const char* text : {"256", "x4", "4x", "4x4x4", "-4x4", " 4x4", "4X4", "4x4 ", "axb", ""})
        EXPECT_EQ(error_message([&] { parse_size(text); }), "expected WxH, such as 256x256") << text;
    EXPECT_EQ(rendered_error([] { parse_size("256"); }),
              "--size:1:1: error: expected WxH, such as 256x256\n256\n^\n");
}

TEST(ParseSize, RejectsSizesOutOfRange) {
    for (const char* text : {"0x4", "4x0", "16385x1", "1x99999999999"})
        EXPECT_EQ(error_message([&] { parse_size(text); }), "width and height must be between 1 and 16384") << text;
}

// --- --bind NAME=SPEC --------------------------------------------------------------------

TEST(ParseBindingArgument, SplitsAtTheFirstEquals) {
    EXPECT_EQ(parse_binding_argument("A=gradient:x"), (BindingArgument{"A", "gradient:x"}));
    EXPECT_EQ(parse_binding_argument("color=#ff0000"), (BindingArgument{"color", "#ff0000"}));
    EXPECT_EQ(parse_binding_argument("base_2=a=b.png"), (BindingArgument{"base_2", "a=b.png"}));
}

TEST(ParseBindingArgument, RejectsMissingPartsAndBadNames) {
    EXPECT_EQ(error_message([] { parse_binding_argument("A"); }), "expected NAME=SPEC, such as A=gradient:x");
    EXPECT_EQ(error_message([] { parse_binding_argument("=gradient:x"); }), "binding name '' is not an identifier");
    EXPECT_EQ(error_message([] { parse_binding_argument("1A=gradient:x"); }), "binding name '1A' is not an identifier");
    EXPECT_EQ(error_message([] { parse_binding_argument("A B=gradient:x"); }), "binding name 'A B' is not an identifier");
    EXPECT_EQ(rendered_error([] { parse_binding_argument("A="); }),
              "--bind:1:3: error: binding 'A' has an empty spec\nA=\n  ^\n");
}

// --- procedural specs --------------------------------------------------------------------

TEST(ParseTextureSource, Gradients) {
    EXPECT_EQ(procedural("gradient:x"), ProceduralTexture(Gradient{GradientAxis::X}));
    EXPECT_EQ(procedural("gradient:y"), ProceduralTexture(Gradient{GradientAxis::Y}));
    EXPECT_EQ(source_error("gradient:z"), "binding 'A': gradient: expected gradient:x or gradient:y");
    EXPECT_EQ(source_error("gradient:X"), "binding 'A': gradient: expected gradient:x or gradient:y");
    EXPECT_EQ(source_error("gradient:"), "binding 'A': gradient: expected gradient:x or gradient:y");
}

TEST(ParseTextureSource, ConstantsRoundToNearestHalfUp) {
    EXPECT_EQ(constant_color("const:0.5,0,1"), (Rgba8{128, 0, 255, 255}));
    EXPECT_EQ(constant_color("const:1,1,1,0"), (Rgba8{255, 255, 255, 0}));
    EXPECT_EQ(constant_color("const:.25,1.,0.0,1.000"), (Rgba8{64, 255, 0, 255}));
    // The decimals that are exact ties k + 0.5 in 8 bits all round up.
    EXPECT_EQ(constant_color("const:0.1,0.3,0.7,0.9"), (Rgba8{26, 77, 179, 230}));
}

TEST(ParseTextureSource, ConstantOfEveryCodeOver255GivesTheCode) {
    for (int code = 0; code <= 255; ++code) {
        char spec[64];
        std::snprintf(spec, sizeof spec, "const:%.17f,0,0", code / 255.0);
        ASSERT_EQ(constant_color(spec)[0], code) << spec;
    }
}

TEST(ParseTextureSource, ConstantErrors) {
    EXPECT_EQ(source_error("const:1.5"), "binding 'A': const: component '1.5' is outside [0,1]");
    EXPECT_EQ(source_error("const:0.5,0.5"), "binding 'A': const: expected 3 or 4 components r,g,b[,a], got 2");
    EXPECT_EQ(source_error("const:0.1,0.2,0.3,0.4,0.5"),
              "binding 'A': const: expected 3 or 4 components r,g,b[,a], got 5");
    EXPECT_EQ(source_error("const:1e-3,0,0"), "binding 'A': const: component '1e-3' is not a decimal number");
    EXPECT_EQ(source_error("const:-0.1,0,0"), "binding 'A': const: component '-0.1' is not a decimal number");
    EXPECT_EQ(source_error("const:0.5,,0.5"), "binding 'A': const: component '' is not a decimal number");
    EXPECT_EQ(source_error("const:."), "binding 'A': const: component '.' is not a decimal number");
    EXPECT_EQ(source_error("const:1.2.3,0,0"), "binding 'A': const: component '1.2.3' is not a decimal number");
    // The caret points at the offending component.
    EXPECT_EQ(rendered_error([] { parse_texture_source("A", "const:0,1.5,0"); }),
              "--bind:1:11: error: binding 'A': const: component '1.5' is outside [0,1]\nA=const:0,1.5,0\n          ^\n");
}

TEST(ParseTextureSource, HexColours) {
    EXPECT_EQ(constant_color("#ff8000"), (Rgba8{255, 128, 0, 255}));
    EXPECT_EQ(constant_color("#0A0b0C80"), (Rgba8{10, 11, 12, 128}));
    for (const char* spec : {"#12345", "#1234567", "#gg0000", "#", "#123456789"})
        EXPECT_EQ(source_error(spec), "binding 'A': expected #rrggbb or #rrggbbaa, got '" + std::string(spec) + "'");
}

TEST(ParseTextureSource, Checkers) {
    EXPECT_EQ(procedural("checker:8"), ProceduralTexture(Checker{8}));
    EXPECT_EQ(procedural("checker:1"), ProceduralTexture(Checker{1}));
    for (const char* size : {"0", "-1", "", "8px", "99999999999", "+3"})
        EXPECT_EQ(source_error(std::string("checker:") + size),
                  "binding 'A': checker: the square size must be a positive integer, got '" + std::string(size) + "'");
}

TEST(ParseTextureSource, Noise) {
    EXPECT_EQ(procedural("noise:0"), ProceduralTexture(Noise{0}));
    EXPECT_EQ(procedural("noise:18446744073709551615"), ProceduralTexture(Noise{18446744073709551615ull}));
    for (const char* seed : {"abc", "18446744073709551616", "-1", "", "1.5"})
        EXPECT_EQ(source_error(std::string("noise:") + seed),
                  "binding 'A': noise: the seed must be an unsigned 64-bit integer, got '" + std::string(seed) + "'");
    EXPECT_EQ(rendered_error([] { parse_texture_source("D", "noise:abc"); }),
              "--bind:1:9: error: binding 'D': noise: the seed must be an unsigned 64-bit integer, got 'abc'\n"
              "D=noise:abc\n        ^\n");
}

TEST(ParseTextureSource, AnythingElseIsAFilePath) {
    for (const char* spec : {"photo.png", "textures/const.png", "./#1.png", "gradientx", "noise", "C:/x.tga"})
        EXPECT_EQ(std::get<ImageFile>(parse_texture_source("A", spec)).path, spec);
}

// --- building bindings -------------------------------------------------------------------

TEST(BuildBindings, GeneratesProceduralTexturesAndThePrimaryColour) {
    const Bindings bindings = build_bindings(std::vector<std::string>{"A=gradient:x", "B=checker:1", "color=#ff000080"},
                                             ImageSize{3, 2});
    ASSERT_EQ(bindings.textures.size(), 2u);
    EXPECT_EQ(bindings.textures.at("A").texels, gradient_texture(GradientAxis::X, 3, 2).texels);
    EXPECT_EQ(bindings.textures.at("B").texels, checker_texture(1, 3, 2).texels);
    ASSERT_TRUE(bindings.primary_color.has_value());
    EXPECT_EQ(bindings.primary_color->width, 3);
    EXPECT_EQ(bindings.primary_color->texels, std::vector<Rgba8>(6, Rgba8{255, 0, 0, 128}));
}

TEST(BuildBindings, ReadsImageFilesOfTheRightSize) {
    const std::string folder = passplan::testing::scratch_directory("binding_spec_image");
    Texture picture = noise_texture(3, 4, 2);
    picture.base_format = TextureFormat::Rgb;
    for (Rgba8& texel : picture.texels) texel[3] = 255;
    write_texture_file(folder + "/picture.png", picture);

    const Bindings bindings = build_bindings(std::vector<std::string>{"T=" + folder + "/picture.png"}, ImageSize{4, 2});
    const Texture& texture = bindings.textures.at("T");
    EXPECT_EQ(texture.base_format, TextureFormat::Rgb);
    EXPECT_EQ(texture.texels, picture.texels);

    const Bindings colour = build_bindings(std::vector<std::string>{"color=" + folder + "/picture.png"}, ImageSize{4, 2});
    EXPECT_TRUE(colour.textures.empty());
    EXPECT_EQ(colour.primary_color->texels, picture.texels);

    EXPECT_EQ(error_message([&] { build_bindings(std::vector<std::string>{"T=" + folder + "/picture.png"}, ImageSize{4, 4}); }),
              "binding 'T': image " + folder + "/picture.png is 4x2, but --size is 4x4");
}

TEST(BuildBindings, ReportsMissingAndUnreadableFiles) {
    EXPECT_EQ(error_message([] { build_bindings(std::vector<std::string>{"A=missing.png"}, ImageSize{4, 4}); }),
              "binding 'A': no such file 'missing.png'");
    EXPECT_EQ(error_message([] { build_bindings(std::vector<std::string>{"A=gradiant:x"}, ImageSize{4, 4}); }),
              "binding 'A': no such file 'gradiant:x' (nor a procedural spec: gradient:x, gradient:y, "
              "const:r,g,b[,a], #rrggbb[aa], checker:N, noise:SEED)");

    const std::string folder = passplan::testing::scratch_directory("binding_spec_unreadable");
    const std::string path = folder + "/not_an_image.png";
    std::ofstream(path) << "hello, not pixels\n";
    const std::string message = error_message([&] { build_bindings(std::vector<std::string>{"A=" + path}, ImageSize{4, 4}); });
    const std::string prefix = "binding 'A': " + path + ": cannot read image: ";
    EXPECT_EQ(message.substr(0, prefix.size()), prefix);
    EXPECT_GT(message.size(), prefix.size());
}

TEST(BuildBindings, RejectsDuplicatesBeforeReadingAnyFile) {
    EXPECT_EQ(error_message([] { build_bindings(std::vector<std::string>{"A=gradient:x", "A=checker:2"}, ImageSize{4, 4}); }),
              "binding 'A' is given twice");
    EXPECT_EQ(error_message([] { build_bindings(std::vector<std::string>{"A=missing.png", "A=gradient:x"}, ImageSize{4, 4}); }),
              "binding 'A' is given twice");
    EXPECT_EQ(error_message([] { build_bindings(std::vector<std::string>{"color=#000000", "color=#ffffff"}, ImageSize{4, 4}); }),
              "binding 'color' is given twice");
    // Syntax is checked for all arguments before the first file is read.
    EXPECT_EQ(error_message([] { build_bindings(std::vector<std::string>{"A=missing.png", "B=checker:0"}, ImageSize{4, 4}); }),
              "binding 'B': checker: the square size must be a positive integer, got '0'");
}

TEST(CheckBindingsCover, NamesTheFirstMissingTexture) {
    const Bindings bindings = build_bindings(std::vector<std::string>{"A=gradient:x", "B=gradient:y"}, ImageSize{2, 2});
    EXPECT_NO_THROW(check_bindings_cover(bindings, {"A", "B"}, false));
    EXPECT_EQ(error_message([&] { check_bindings_cover(bindings, {"A", "C", "D"}, false); }),
              "no binding for texture 'C'");
    EXPECT_EQ(error_message([&] { check_bindings_cover(bindings, {"A"}, true); }),
              "no binding for the primary colour");
    Bindings with_colour = bindings;
    with_colour.primary_color = solid_color_texture({1, 2, 3, 4}, 2, 2);
    EXPECT_NO_THROW(check_bindings_cover(with_colour, {"B"}, true));
}

} // namespace
} // namespace passplan::runtime
