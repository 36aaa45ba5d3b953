// The emitted C of compiler/emit_c.hpp, built with the system's C compiler and linked with
// -lGLESv1_CM -lEGL alone, called in the GL backend's context on the framebuffer and inputs
// execute_on_device sets up: its bytes must be the plan's own execution on the device, for
// the pass-count table on every ES target, 200 random plans (copies, clears, every test
// and blend state, all five framebuffer formats, per-pixel vertex colours) and 40 with fog.

#include "compiler/compile.hpp"
#include "compiler/emit_c.hpp"
#include "support/output_files.hpp"
#include "tests/common/pass_count_table.hpp"
#include "tests/common/run_command.hpp"
#include "tests/gl/device_comparison.hpp"

#include <dlfcn.h>

#include <fstream>
#include <sstream>
#include <vector>

namespace passplan::gl::testing {
namespace {

using EmittedFunction = void (*)(const unsigned* textures, int width, int height,
                                 void (*draw_quad)(float, int, unsigned char, void*), void* user_data);

struct Case {
    std::string what;
    plan::Plan plan;
    runtime::Bindings bindings;
    int size = 16;
};

std::vector<Case> cases() {
    std::vector<Case> all;
    for (const auto& row : test_support::es_pass_count_rows()) {
        Case item;
        item.what = std::string(row.expression) + " on " + row.target;
        item.plan = compiler::compile(row.expression, "<expr>", compiler::builtin_target(row.target)).plan;
        item.plan.rounding = RoundingModel::Llvmpipe;
        item.bindings = noise_bindings(item.plan, item.size, item.size);
        all.push_back(std::move(item));
    }
    static constexpr PixelFormat formats[] = {PixelFormat::Rgba8888, PixelFormat::Rgb888, PixelFormat::Rgb565,
                                              PixelFormat::Rgba4444, PixelFormat::Rgba5551};
    static constexpr TextureFormat input_formats[] = {TextureFormat::Rgba, TextureFormat::Rgb, TextureFormat::Alpha,
                                                      TextureFormat::Luminance, TextureFormat::LuminanceAlpha};
    test_support::RandomPlanOptions options;
    options.es_blend_factors = true;
    options.depth_stencil = true;
    Random random(20261222);
    for (int index = 0; index < 200; ++index) {
        Case item;
        item.what = "random plan " + std::to_string(index);
        item.plan = test_support::random_plan(random, random.pick(formats), options);
        item.size = 8;
        for (const std::string& name : item.plan.textures)
            item.bindings.textures[name] = test_support::random_texture(random, item.size, random.pick(input_formats));
        item.bindings.primary_color = test_support::random_texture(random, random.chance(0.5) ? 1 : item.size, TextureFormat::Rgba);
        all.push_back(std::move(item));
    }
    // Fog of every mode, with a fog coordinate a pixel or one for all.
    options.fog = true;
    Random fog_random(20261224);
    for (int index = 0; index < 40; ++index) {
        Case item;
        item.what = "random plan with fog " + std::to_string(index);
        item.plan = test_support::random_plan(fog_random, fog_random.pick(formats), options);
        item.size = 8;
        for (const std::string& name : item.plan.textures)
            item.bindings.textures[name] = test_support::random_texture(fog_random, item.size, fog_random.pick(input_formats));
        item.bindings.primary_color = test_support::random_texture(fog_random, fog_random.chance(0.5) ? 1 : item.size, TextureFormat::Rgba);
        item.bindings.fog_coordinate = test_support::random_texture(fog_random, fog_random.chance(0.3) ? 1 : item.size, TextureFormat::Rgba);
        all.push_back(std::move(item));
    }
    return all;
}

// Builds every case's C into one shared library and returns its handle.
void* build_library(const std::vector<Case>& all) {
    const std::string directory = passplan::testing::scratch_directory("emitted_c_runs");
    std::string source;
    for (std::size_t index = 0; index < all.size(); ++index)
        source += plan::emit_c(all[index].plan, "plan_" + std::to_string(index)) + "\n";
    write_file_atomically(directory + "/plans.c", source);
    const std::string command = "cd " + passplan::testing::shell_quote(directory) +
                                " && cc -std=c99 -Wall -Wextra -Werror -shared -fPIC plans.c -lGLESv1_CM -lEGL -o plans.so "
                                "2>messages";
    const int status = std::system(command.c_str());
    std::ifstream messages(directory + "/messages");
    std::stringstream text;
    text << messages.rdbuf();
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text.str();
    void* library = dlopen((directory + "/plans.so").c_str(), RTLD_NOW | RTLD_LOCAL);
    EXPECT_NE(library, nullptr) << dlerror();
    return library;
}

TEST(EmittedC, BuildsAndComputesThePlansOwnBytesOnTheDevice) {
    Device& device = device_on("llvmpipe");
    const std::vector<Case> all = cases();
    void* library = build_library(all);
    ASSERT_NE(library, nullptr);
    std::size_t failed = 0;
    for (std::size_t index = 0; index < all.size(); ++index) {
        const Case& item = all[index];
        const auto function = reinterpret_cast<EmittedFunction>(dlsym(library, ("plan_" + std::to_string(index)).c_str()));
        ASSERT_NE(function, nullptr) << item.what;
        const GlRun own = execute_on_device(device, item.plan, item.bindings, item.size, item.size);
        const GlRun emitted = execute_hosted(device, item.plan, item.bindings, item.size, item.size,
                                             [&](const HostedContext& context) {
            std::vector<unsigned> members;
            for (const plan::TextureMember& member : plan::texture_members(item.plan))
                members.push_back(member.kind == plan::TextureMember::Kind::AnyTexture ? context.any_texture
                                                                                       : context.textures.at(member.name));
            members.push_back(0); // the struct is never empty
            function(members.data(), item.size, item.size, context.draw_quad, context.user_data);
        });
        const std::string difference = differences(emitted.framebuffer, own.framebuffer);
        if (!difference.empty() && ++failed <= 5)
            ADD_FAILURE() << item.what << " into " << info(item.plan.framebuffer).name << ": " << difference << "\n"
                          << plan::emit_text(item.plan);
    }
    EXPECT_EQ(failed, 0u) << "of " << all.size() << " plans";
}

} // namespace
} // namespace passplan::gl::testing
