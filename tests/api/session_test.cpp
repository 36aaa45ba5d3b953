// The public facade (api/session.hpp through <passplan/passplan.hpp>): compile or load,
// bind from memory (packed and strided) and from specs, execute into the caller's buffer,
// metrics, the version, and the exact message of every bad input. Also checks that docs/api.md
// shows examples/api/main.cpp as it is and that the public headers include no stage header.

#include <passplan/passplan.hpp>

// The stage types the accessors hand out, as a program with a stage of its own sees them.
#include "compiler/plan.hpp"
#include "compiler/target.hpp"
#include "runtime/image.hpp"
#include "runtime/image_io.hpp"
#include "support/input_file.hpp"
#include "support/output_files.hpp"
#include "tests/common/run_command.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace passplan::api {
namespace {

// round(a·b/255) for codes: a product of two 8-bit values never ties.
int modulate(int a, int b) { return (a * b + 127) / 255; }

// RGBA8 bytes of a width × height image whose every channel at (x, y) is value(x, y).
template <class Value> std::vector<std::uint8_t> grey_image(int width, int height, Value value) {
    std::vector<std::uint8_t> bytes;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const auto code = std::uint8_t(value(x, y));
            bytes.insert(bytes.end(), {code, code, code, code});
        }
    return bytes;
}

std::string message_of(const std::function<void()>& action) {
    try {
        action();
    } catch (const InputError& error) {
        return error.diagnostic().message;
    }
    return "(no InputError)";
}

std::vector<std::uint8_t> run_ab(const Program& program, const RunOptions& options = {}) {
    Inputs inputs(256, 256);
    inputs.bind("A", "gradient:x").bind("B", "gradient:y");
    std::vector<std::uint8_t> image(output_bytes(inputs));
    execute(program, inputs, image, options);
    return image;
}

TEST(Session, AbOnGles11IsRoundedProductForAllPairsWithItsMetrics) {
    Program program = compile("AB", "gles11");
    EXPECT_EQ(program.textures(), (std::vector<std::string>{"A", "B"}));
    EXPECT_FALSE(program.uses_primary_color());
    EXPECT_EQ(program.target(), "gles11");
    EXPECT_EQ(program.expression(), program.plan().expression);
    Inputs inputs(256, 256);
    inputs.bind("A", "gradient:x").bind("B", "gradient:y");
    std::vector<std::uint8_t> image(output_bytes(inputs));
    ASSERT_EQ(image.size(), 256u * 256u * 4u);
    RunResult result = execute(program, inputs, image);

    double sum = 0, sum_squares = 0, max = 0;
    for (int b = 0; b < 256; ++b)
        for (int a = 0; a < 256; ++a) {
            const std::size_t at = (std::size_t(b) * 256 + std::size_t(a)) * 4; // row y = b, column x = a
            for (int channel = 0; channel < 4; ++channel)
                ASSERT_EQ(image[at + std::size_t(channel)], modulate(a, b)) << "a=" << a << " b=" << b;
            const double error = std::abs(modulate(a, b) - a * b / 255.0);
            sum += error;
            sum_squares += error * error;
            max = std::max(max, error);
        }
    const double pairs = 65536.0;
    EXPECT_EQ(result.counters.passes_run, 1);
    EXPECT_EQ(result.counters.fragments, 65536u);
    EXPECT_GE(result.execute_ms, 0.0);
    ASSERT_TRUE(result.error.has_value());
    const ErrorMetrics& error = *result.error;
    EXPECT_EQ(error.pixels, 65536u);
    EXPECT_EQ(error.samples, 4u * 65536u);
    EXPECT_NEAR(error.max_lsb, 127.0 / 255.0, 1e-9);
    EXPECT_NEAR(error.max_lsb, max, 1e-9);
    EXPECT_NEAR(error.mean_lsb, sum / pairs, 1e-9);
    EXPECT_NEAR(error.rms_lsb, std::sqrt(sum_squares / pairs), 1e-9);
    ASSERT_TRUE(error.psnr_db.has_value());
    EXPECT_NEAR(*error.psnr_db, 10 * std::log10(1 / (sum_squares / pairs / (255.0 * 255.0))), 1e-6);
    EXPECT_TRUE(error.has_split);
    EXPECT_EQ(error.saturated_pixels, 0u);
    EXPECT_NEAR(error.rounding_max_lsb, error.max_lsb, 1e-12);
    EXPECT_EQ(error.saturation_max_lsb, 0.0);
}

TEST(Session, TexturesFromMemoryEqualTheSameSpecs) {
    Program program = compile("AB", "gles11");
    const auto a = grey_image(256, 256, [](int x, int) { return x; });
    const auto b = grey_image(256, 256, [](int, int y) { return y; });
    Inputs inputs(256, 256);
    inputs.bind("A", a, 256, 256).bind("B", b, 256, 256);
    std::vector<std::uint8_t> image(output_bytes(inputs));
    execute(program, inputs, image);
    EXPECT_EQ(image, run_ab(program));
}

TEST(Session, CallersMemoryIsCopiedAtBind) {
    Program program = compile("A", "gles11");
    auto a = grey_image(4, 4, [](int x, int y) { return 16 * y + x; });
    const auto expected = a;
    Inputs inputs(4, 4);
    inputs.bind("A", a, 4, 4);
    a.assign(a.size(), 0);
    std::vector<std::uint8_t> image(output_bytes(inputs));
    execute(program, inputs, image);
    EXPECT_EQ(image, expected);
}

// A 3×2 texture whose rows are `stride` bytes apart, texel (x, y) = (10y + x, 100 + …, …, 200 + …),
// every padding byte 0xEE, and `tail` bytes of padding after the last row too.
std::vector<std::uint8_t> strided_texture(std::size_t stride, std::size_t tail) {
    std::vector<std::uint8_t> bytes(stride + 12 + tail, 0xEE);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) {
            const int value = 10 * y + x;
            const std::size_t at = std::size_t(y) * stride + std::size_t(x) * 4;
            bytes[at] = std::uint8_t(value);
            bytes[at + 1] = std::uint8_t(100 + value);
            bytes[at + 2] = std::uint8_t(200 + value);
            bytes[at + 3] = std::uint8_t(50 + value);
        }
    return bytes;
}

TEST(Session, StridedRowsAreReadAtTheirOffsetsAndPaddingIsIgnored) {
    // What the texels are when packed: 12 bytes per row.
    const std::vector<std::uint8_t> packed = strided_texture(12, 0);
    ASSERT_EQ(packed.size(), 24u);
    ASSERT_EQ(std::count(packed.begin(), packed.end(), 0xEE), 0);
    Program program = compile("A", "gles11");
    for (const auto& [stride, tail] : {std::pair<std::size_t, std::size_t>{12, 0}, {20, 0}, {20, 8}, {13, 5}, {64, 0}}) {
        const std::vector<std::uint8_t> bytes = strided_texture(stride, tail);
        Inputs inputs(3, 2);
        inputs.bind("A", bytes, 3, 2, stride);
        const std::vector<plan::Rgba8>& texels = inputs.bindings().textures.at("A").texels;
        ASSERT_EQ(texels.size(), 6u);
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 3; ++x) {
                const auto value = std::uint8_t(10 * y + x);
                EXPECT_EQ(texels[std::size_t(y * 3 + x)],
                          (plan::Rgba8{value, std::uint8_t(100 + value), std::uint8_t(200 + value),
                                       std::uint8_t(50 + value)}))
                    << "stride " << stride << " texel (" << x << ", " << y << ")";
            }
        std::vector<std::uint8_t> image(output_bytes(inputs));
        execute(program, inputs, image);
        EXPECT_EQ(image, packed) << "stride " << stride << " tail " << tail;
    }

    // The base format applies to strided rows as to packed ones.
    Inputs rgb(3, 2);
    rgb.bind("A", strided_texture(20, 0), 3, 2, 20, TextureFormat::Rgb);
    EXPECT_EQ(rgb.bindings().textures.at("A").base_format, passplan::TextureFormat::Rgb);
    EXPECT_EQ(rgb.bindings().textures.at("A").texels.at(4), (plan::Rgba8{11, 111, 211, 255}));
    // A row stride of width·4 is the packed overload.
    Inputs packed_inputs(3, 2), stride_inputs(3, 2);
    packed_inputs.bind("A", packed, 3, 2);
    stride_inputs.bind("A", packed, 3, 2, 12);
    EXPECT_EQ(packed_inputs.bindings().textures.at("A").texels, stride_inputs.bindings().textures.at("A").texels);
}

TEST(Session, BadStridesAreInputErrors) {
    Inputs inputs(3, 2);
    const std::vector<std::uint8_t> bytes = strided_texture(20, 0); // 32 bytes
    EXPECT_EQ(message_of([&] { inputs.bind("A", bytes, 3, 2, 11); }),
              "binding 'A': row stride of 11 bytes is less than a row of 3 RGBA8 texels (12 bytes)");
    EXPECT_EQ(message_of([&] { inputs.bind("A", bytes, 3, 2, 0); }),
              "binding 'A': row stride of 0 bytes is less than a row of 3 RGBA8 texels (12 bytes)");
    EXPECT_EQ(message_of([&] { inputs.bind("A", std::span(bytes).first(31), 3, 2, 20); }),
              "binding 'A': 31 bytes given, but a 3x2 RGBA8 texture with rows 20 bytes apart needs at least 32");
    EXPECT_EQ(message_of([&] { inputs.bind("A", bytes, 3, 2, 21); }),
              "binding 'A': 32 bytes given, but a 3x2 RGBA8 texture with rows 21 bytes apart needs at least 33");
    EXPECT_EQ(message_of([&] { inputs.bind("A", bytes, 3, 2, std::numeric_limits<std::size_t>::max()); }),
              "binding 'A': row stride of " + std::to_string(std::numeric_limits<std::size_t>::max()) +
                  " bytes is too large");
    EXPECT_EQ(message_of([&] { inputs.bind("A", bytes, 4, 2, 20); }),
              "binding 'A': texture is 4x2, but the inputs are 3x2");
    EXPECT_FALSE(inputs.is_bound("A"));
    // One row needs no stride beyond its own texels.
    Inputs one_row(3, 1);
    one_row.bind("A", std::span(bytes).first(12), 3, 1, std::numeric_limits<std::size_t>::max());
    EXPECT_EQ(one_row.bindings().textures.at("A").texels.at(2), (plan::Rgba8{2, 102, 202, 52}));
}

TEST(Session, CopiesOfProgramsShareAndCopiesOfInputsAreIndependent) {
    Program program = compile("AB", "gles11");
    Program copy = program;
    EXPECT_EQ(&copy.plan(), &program.plan());
    Program moved = std::move(copy);
    EXPECT_EQ(moved.textures(), program.textures()); // a move copies: `copy` still holds the plan
    EXPECT_EQ(copy.textures(), program.textures());
    copy = compile("A * color", "gles11");
    EXPECT_TRUE(copy.uses_primary_color());
    EXPECT_FALSE(moved.uses_primary_color());

    Inputs inputs(4, 4);
    inputs.bind("A", "gradient:x");
    Inputs other = inputs;
    other.bind("B", "gradient:y");
    EXPECT_TRUE(other.is_bound("A"));
    EXPECT_FALSE(inputs.is_bound("B"));
    Inputs assigned(1, 1);
    assigned = other;
    EXPECT_EQ(assigned.width(), 4);
    EXPECT_TRUE(assigned.is_bound("B"));
    Inputs taken = std::move(assigned);
    EXPECT_TRUE(taken.is_bound("B"));
}

TEST(Session, VersionIsTheProjectVersion) {
    const std::string cmake = read_file(std::string(PASSPLAN_SOURCE_DIR) + "/CMakeLists.txt");
    std::smatch match;
    ASSERT_TRUE(std::regex_search(cmake, match, std::regex(R"(project\(passplan VERSION ([0-9]+)\.([0-9]+)\.([0-9]+))")));
    EXPECT_EQ(PASSPLAN_VERSION_MAJOR, std::stoi(match[1]));
    EXPECT_EQ(PASSPLAN_VERSION_MINOR, std::stoi(match[2]));
    EXPECT_EQ(PASSPLAN_VERSION_PATCH, std::stoi(match[3]));
    const std::string expected = match[1].str() + "." + match[2].str() + "." + match[3].str();
    EXPECT_EQ(std::string(PASSPLAN_VERSION_STRING), expected);
    EXPECT_EQ(std::string(version()), expected);
    EXPECT_EQ(PASSPLAN_VERSION_NUMBER, PASSPLAN_VERSION_MAJOR * 10000 + PASSPLAN_VERSION_MINOR * 100 + PASSPLAN_VERSION_PATCH);
}

// The public headers include only each other and the standard library, so that a program
// that includes <passplan/passplan.hpp> needs no stage header (the consumer test builds one
// that cannot see them).
TEST(Session, PublicHeadersIncludeNoStageHeader) {
    for (const char* header :
         {"api/passplan.hpp", "api/session.hpp", "api/frame_queue.hpp", "api/version.hpp.in", "support/diagnostic.hpp"}) {
        std::istringstream text(read_file(std::string(PASSPLAN_SOURCE_DIR) + "/" + header));
        int includes = 0;
        for (std::string line; std::getline(text, line);) {
            if (line.rfind("#include", 0) != 0) continue;
            ++includes;
            EXPECT_TRUE(std::regex_match(line, std::regex(R"(#include <(passplan/[a-z_]+\.hpp|[a-z_]+)>)")))
                << header << ": " << line;
        }
        if (std::string(header) == "api/passplan.hpp") {
            EXPECT_EQ(includes, 4);
        }
    }
}

TEST(Session, BaseFormatDecidesWhatIsReadAndTheReferenceAgrees) {
    // r, g, b, a all different: (10, 20, 30, 40) everywhere.
    const std::vector<std::uint8_t> texels{10, 20, 30, 40, 10, 20, 30, 40, 10, 20, 30, 40, 10, 20, 30, 40};
    Program program = compile("A", "gles11");
    const struct {
        TextureFormat format;
        std::array<std::uint8_t, 4> pixel;
    } cases[] = {
        {TextureFormat::Rgba, {10, 20, 30, 40}},      {TextureFormat::Rgb, {10, 20, 30, 255}},
        {TextureFormat::Luminance, {10, 10, 10, 255}}, {TextureFormat::LuminanceAlpha, {10, 10, 10, 40}},
        {TextureFormat::Alpha, {0, 0, 0, 40}},
    };
    for (const auto& test : cases) {
        Inputs inputs(2, 2);
        inputs.bind("A", texels, 2, 2, test.format);
        EXPECT_EQ(inputs.bindings().textures.at("A").base_format, passplan::TextureFormat(test.format));
        std::vector<std::uint8_t> image(output_bytes(inputs));
        RunResult result = execute(program, inputs, image);
        for (std::size_t byte = 0; byte < image.size(); ++byte)
            EXPECT_EQ(image[byte], test.pixel[byte % 4]) << int(test.format) << " byte " << byte;
        EXPECT_EQ(result.error->max_lsb, 0.0) << int(test.format);
    }
}

TEST(Session, PrimaryColorBindsUnderTheNameColor) {
    Program program = compile("A * color", "gles11");
    ASSERT_TRUE(program.uses_primary_color());
    Inputs inputs(256, 256);
    inputs.bind("A", "gradient:x").bind("color", "gradient:y");
    EXPECT_TRUE(inputs.is_bound("color"));
    EXPECT_FALSE(inputs.bindings().textures.contains("color"));
    std::vector<std::uint8_t> image(output_bytes(inputs));
    execute(program, inputs, image);
    EXPECT_EQ(image, run_ab(compile("AB", "gles11")));
}

TEST(Session, LoadedPlanGivesTheSameBytesAsTheCompiledOne) {
    Program compiled = compile("AB + CD", "gles11");
    const std::string json = compiled.to_json();
    Program loaded = load_plan(json, "ab_cd.json");
    EXPECT_EQ(loaded.plan(), compiled.plan());
    EXPECT_EQ(loaded.to_json(), json);
    const std::string path = passplan::testing::scratch_directory("session-plan") + "/plan.json";
    write_file_atomically(path, json);
    Program from_file = load_plan_file(path);
    EXPECT_EQ(from_file.plan(), compiled.plan());

    auto run = [](const Program& program) {
        Inputs inputs(256, 256);
        inputs.bind("A", "gradient:x").bind("B", "gradient:y").bind("C", "checker:8").bind("D", "noise:1");
        std::vector<std::uint8_t> image(output_bytes(inputs));
        RunResult result = execute(program, inputs, image);
        EXPECT_EQ(result.counters.passes_run, 2);
        return std::make_pair(image, result.error->max_lsb);
    };
    const auto expected = run(compiled);
    EXPECT_EQ(run(loaded), expected);
    EXPECT_EQ(run(from_file), expected);
    EXPECT_LE(expected.second, 1.0); // two roundings of at most half an LSB each
}

TEST(Session, TargetObjectOverloadUsesItsFramebufferFormat) {
    compiler::Target target = compiler::builtin_target("gles11");
    target.framebuffer.format = PixelFormat::Rgb565;
    Program program = compile("A", target);
    EXPECT_EQ(program.plan().framebuffer, PixelFormat::Rgb565);
    Inputs inputs(256, 1);
    inputs.bind("A", "gradient:x");
    std::vector<std::uint8_t> image(output_bytes(inputs));
    RunResult result = execute(program, inputs, image);
    for (int x = 0; x < 256; ++x) {
        // Stored in 5/6/5 bits by rounding to nearest, read back as round(k·255/(2^b − 1)).
        const int red = (x * 31 + 127) / 255, green = (x * 63 + 127) / 255;
        EXPECT_EQ(image[std::size_t(x) * 4 + 0], (red * 255 * 2 + 31) / 62) << x;
        EXPECT_EQ(image[std::size_t(x) * 4 + 1], (green * 255 * 2 + 63) / 126) << x;
        EXPECT_EQ(image[std::size_t(x) * 4 + 3], 255) << x;
    }
    EXPECT_NEAR(result.error->max_lsb, 0.5, 0.02); // in LSB of 5 and 6 bits
}

TEST(Session, RoundingOptionReplacesThePlansModel) {
    Program program = compile("AB", "gles11");
    RunOptions options;
    options.rounding = RoundingModel::Truncate;
    const auto image = run_ab(program, options);
    for (int b = 0; b < 256; ++b)
        for (int a = 0; a < 256; ++a)
            ASSERT_EQ(image[(std::size_t(b) * 256 + std::size_t(a)) * 4], a * b / 255) << a << " " << b;
}

TEST(Session, EveryTileSizeGivesTheSameBytes) {
    Program program = compile("AB + CD", "gles11");
    auto run = [&](int tile_size) {
        Inputs inputs(97, 61);
        inputs.bind("A", "gradient:x").bind("B", "noise:7").bind("C", "checker:3").bind("D", "gradient:y");
        std::vector<std::uint8_t> image(output_bytes(inputs));
        RunOptions options;
        options.tile_size = tile_size;
        options.measure_error = false;
        RunResult result = execute(program, inputs, image, options);
        EXPECT_FALSE(result.error.has_value());
        return image;
    };
    const auto expected = run(64);
    EXPECT_EQ(run(1), expected);
    EXPECT_EQ(run(7), expected);
    EXPECT_EQ(run(1000), expected);
}

TEST(Session, BadBuffersAndBindingsAreInputErrorsAndLeaveTheBufferAlone) {
    Program program = compile("AB", "gles11");
    Inputs inputs(4, 4);
    inputs.bind("A", "gradient:x");
    std::vector<std::uint8_t> image(output_bytes(inputs), 0xAB);
    EXPECT_EQ(message_of([&] { execute(program, inputs, image); }),
              "no binding for texture 'B' (bind it in the Inputs)");
    inputs.bind("B", "gradient:y");
    std::vector<std::uint8_t> short_buffer(60, 0xAB);
    EXPECT_EQ(message_of([&] { execute(program, inputs, short_buffer); }),
              "output buffer holds 60 bytes, but a 4x4 RGBA8 image needs 64");
    RunOptions options;
    options.tile_size = 0;
    EXPECT_EQ(message_of([&] { execute(program, inputs, image, options); }), "tile size 0 is not at least 1");
    EXPECT_EQ(image, std::vector<std::uint8_t>(64, 0xAB));
    EXPECT_EQ(short_buffer, std::vector<std::uint8_t>(60, 0xAB));

    Program colored = compile("A * color", "gles11");
    EXPECT_EQ(message_of([&] { execute(colored, inputs, image); }),
              "no binding for the primary colour (bind 'color' in the Inputs)");
}

TEST(Session, BadTexturesAreInputErrors) {
    Inputs inputs(4, 4);
    const auto texels = grey_image(4, 4, [](int x, int) { return x; });
    const auto larger = grey_image(8, 8, [](int x, int) { return x; });
    EXPECT_EQ(message_of([&] { inputs.bind("A", larger, 8, 8); }), "binding 'A': texture is 8x8, but the inputs are 4x4");
    EXPECT_EQ(message_of([&] { inputs.bind("A", std::span(texels).first(60), 4, 4); }),
              "binding 'A': 60 bytes given, but a 4x4 RGBA8 texture has 64");
    EXPECT_EQ(message_of([&] { inputs.bind("2A", texels, 4, 4); }), "binding name '2A' is not an identifier");
    EXPECT_EQ(message_of([&] { inputs.bind("A=B", "gradient:x"); }), "binding name 'A=B' is not an identifier");
    EXPECT_EQ(message_of([&] { inputs.bind("", "gradient:x"); }), "binding name '' is not an identifier");
    EXPECT_EQ(message_of([&] { inputs.bind("A", ""); }), "binding 'A' has an empty spec");
    EXPECT_EQ(message_of([&] { inputs.bind("A", "checker:0"); }),
              "binding 'A': checker: the square size must be a positive integer, got '0'");
    EXPECT_FALSE(inputs.is_bound("A"));

    const std::string folder = passplan::testing::scratch_directory("session-images");
    const std::string small = folder + "/small.png";
    runtime::write_image_file(small, 2, 3, std::vector<plan::Rgba8>(6, plan::Rgba8{1, 2, 3, 4}));
    EXPECT_EQ(message_of([&] { inputs.bind("A", small); }),
              "binding 'A': image " + small + " is 2x3, but the inputs are 4x4");
    EXPECT_EQ(message_of([&] { inputs.bind("A", folder + "/absent.png"); }), folder + "/absent.png: no such file");
    Inputs right(2, 3);
    right.bind("A", small);
    EXPECT_EQ(right.bindings().textures.at("A").texels.at(5), (plan::Rgba8{1, 2, 3, 4}));

    EXPECT_EQ(message_of([] { Inputs(0, 4); }), "inputs of 0x4: width and height must be between 1 and 16384");
    EXPECT_EQ(message_of([] { Inputs(4, 16385); }), "inputs of 4x16385: width and height must be between 1 and 16384");
}

TEST(Session, BadProgramsTargetsAndPlansAreLocatedInputErrors) {
    try {
        compile("A +", "gles11");
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()), "<expr>:1:4: error: expected an operand after '+'\nA +\n   ^\n");
    }
    EXPECT_EQ(message_of([] { compile("AB", "nosuch"); }),
              "unknown target 'nosuch' (built-in targets: gl11, gl13, gl14, gles11, gles11-ext, m3g, mesa-gles11; or give a file "
              "ending in .json)");
    try {
        load_plan("not json", "p.json");
        FAIL() << "no error";
    } catch (const InputError& error) {
        EXPECT_EQ(error.diagnostic().render(), "p.json:1:1: error: expected a value\nnot json\n^\n");
    }
    EXPECT_EQ(message_of([] { load_plan_file("/nonexistent/plan.json"); }),
              "/nonexistent/plan.json: no such file");
}

// docs/api.md promises that its complete example is examples/api/main.cpp, which CTest runs
// (api_example); this keeps the two the same text.
TEST(Session, DocumentedExampleIsTheProgramTheTestsRun) {
    const std::string documentation = read_file(std::string(PASSPLAN_SOURCE_DIR) + "/docs/api.md");
    const std::string example = read_file(std::string(PASSPLAN_SOURCE_DIR) + "/examples/api/main.cpp");
    ASSERT_FALSE(example.empty());
    EXPECT_NE(documentation.find("```cpp\n" + example + "```\n"), std::string::npos)
        << "docs/api.md must show examples/api/main.cpp verbatim in a ```cpp block";
}

} // namespace
} // namespace passplan::api
