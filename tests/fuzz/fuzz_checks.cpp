#include "tests/fuzz/fuzz_checks.hpp"

#include "analysis/bench_suite.hpp"
#include "compiler/bound.hpp"
#include "compiler/compile.hpp"
#include "compiler/emit_c.hpp"
#include "compiler/emit_m3g.hpp"
#include "compiler/emit_text.hpp"
#include "compiler/plan_json.hpp"
#include "compiler/target.hpp"
#include "grammar/ast_json.hpp"
#include "grammar/parse.hpp"
#include "grammar/printer.hpp"
#include "raster/sampler.hpp"
#include "scene/prepare.hpp"
#include "scene/render.hpp"
#include "scene/scene_json.hpp"
#include "support/diagnostic.hpp"
#include "support/json_document.hpp"

#include <array>
#include <cstdio>
#include <set>

namespace passplan::fuzz {

namespace {

// Where relative paths of a fuzzed scene resolve: nowhere, so that the check does not
// depend on the files around the process.
constexpr const char* scene_directory = "/nonexistent/passplan-fuzz";

// Expressions a fuzzed target must compile, or reject with an InputError.
constexpr std::array<std::string_view, 2> target_expressions{"AB + CD", "lerp(A, B, C.a) * (1 - D) + color"};

// `text` with bytes outside printable ASCII as \xNN, so that a finding prints legibly.
std::string escaped(std::string_view text) {
    std::string out;
    for (unsigned char c : text) {
        if (c == '\n' || (c >= 0x20 && c < 0x7f)) {
            out += char(c);
        } else {
            char code[5];
            std::snprintf(code, sizeof code, "\\x%02x", c);
            out += code;
        }
    }
    return out;
}

// A written plan loads back equal, and writing what was loaded gives the same text.
Finding plan_round_trip(const plan::Plan& plan, const std::string& what) {
    const std::string json = plan::plan_to_json(plan);
    plan::Plan loaded;
    try {
        loaded = plan::load_plan(json, "<written plan>");
    } catch (const InputError& error) {
        return what + ": the written plan does not load:\n" + error.diagnostic().render() + "\n" + escaped(json);
    }
    if (!(loaded == plan)) {
        return what + ": the written plan loads back different:\nwritten:\n" + escaped(json) +
               "\nloaded and written again:\n" + escaped(plan::plan_to_json(loaded));
    }
    const std::string again = plan::plan_to_json(loaded);
    if (again != json)
        return what + ": writing is no fixed point:\nfirst:\n" + escaped(json) + "\nsecond:\n" + escaped(again);
    return {};
}

// What every compiled plan must allow: its JSON round trip, its listings and its bound.
Finding check_compiled(const plan::Plan& plan, const std::string& what) {
    if (Finding finding = plan_round_trip(plan, what)) return finding;
    plan::emit_text(plan);
    try {
        plan::emit_c(plan); // refuses plans GL ES 1.1 cannot express
    } catch (const InputError&) {
    }
    try {
        plan::emit_m3g(plan); // refuses plans M3G cannot express
    } catch (const InputError&) {
    }
    try {
        compiler::bound_plan(plan);
    } catch (const InputError& error) {
        return what + ": the compiler's plan has no bound:\n" + error.diagnostic().render();
    }
    return {};
}

const compiler::Target& builtin(std::string_view name) {
    static const compiler::Target gles11 = compiler::builtin_target("gles11");
    static const compiler::Target gl13 = compiler::builtin_target("gl13");
    static const compiler::Target m3g = compiler::builtin_target("m3g");
    return name == "gles11" ? gles11 : name == "gl13" ? gl13 : m3g;
}

} // namespace

Finding check_parse(std::string_view input) {
    ast::Program program;
    try {
        program = grammar::parse_program(input, "<fuzz>");
    } catch (const InputError&) {
        return {};
    }
    const std::string printed = grammar::print_program(program);
    ast::Program reparsed;
    try {
        reparsed = grammar::parse_program(printed, "<printed>");
    } catch (const InputError& error) {
        return "the printed program does not parse:\n" + escaped(printed) + "\n" + error.diagnostic().render();
    }
    if (!ast::structurally_equal(program, reparsed))
        return "the printed program parses to another tree:\n" + escaped(printed);
    const std::string reprinted = grammar::print_program(reparsed);
    if (reprinted != printed)
        return "printing is no fixed point:\nfirst:\n" + escaped(printed) + "\nsecond:\n" + escaped(reprinted);
    grammar::program_to_json(program);
    return {};
}

Finding check_compile(std::string_view input) {
    // A search budget a tenth of the default: under the sanitizers an input is checked in
    // tens of milliseconds rather than seconds, and the search still runs out of budget and
    // finishes greedily, the path a large budget reaches only on larger inputs.
    compiler::CompileOptions options;
    options.schedule.search_budget = 2000;
    // And a tenth of the search limit: a search that cannot succeed gives up in seconds
    // under the sanitizers, not in the 40 s the default limit takes there.
    options.schedule.search_limit = 20000;
    // m3g: classic modes and blend presets, whose plans the M3G emitter writes.
    for (std::string_view name : {"gles11", "gl13", "m3g"}) {
        compiler::Compiled compiled;
        try {
            compiled = compiler::compile(input, "<fuzz>", builtin(name), options);
        } catch (const InputError&) {
            continue;
        }
        if (Finding finding = check_compiled(compiled.plan, "compiled for " + std::string(name))) return finding;
    }
    return {};
}

Finding check_plan(std::string_view input) {
    plan::Plan plan;
    try {
        plan = plan::load_plan(std::string(input), "<fuzz>");
    } catch (const InputError&) {
        return {};
    }
    if (Finding finding = plan_round_trip(plan, "loaded plan")) return finding;
    plan::emit_text(plan);
    try {
        plan::emit_c(plan);
    } catch (const InputError&) {
    }
    try {
        plan::emit_m3g(plan);
    } catch (const InputError&) {
    }
    try {
        compiler::bound_plan(plan); // a loaded plan may read what it never wrote
    } catch (const InputError&) {
    }
    return {};
}

Finding check_target(std::string_view input) {
    compiler::Target target;
    try {
        target = compiler::load_target(JsonDocument(std::string(input), "<fuzz>"));
    } catch (const InputError&) {
        return {};
    }
    for (std::string_view expression : target_expressions) {
        compiler::Compiled compiled;
        try {
            compiled = compiler::compile(expression, "<expr>", target);
        } catch (const InputError&) {
            continue;
        }
        if (Finding finding = check_compiled(compiled.plan, "'" + std::string(expression) + "' on the loaded target"))
            return finding;
    }
    return {};
}

Finding check_scene(std::string_view input) {
    scene::Scene scene;
    try {
        scene = scene::parse_scene(input, "<fuzz>", scene_directory);
    } catch (const InputError&) {
        return {};
    }
    for (std::size_t i = 1; i < scene.textures.size(); ++i)
        if (!(scene.textures[i - 1].name < scene.textures[i].name)) return "the scene's textures are not sorted by name";
    for (const scene::SceneTexture& texture : scene.textures) {
        const std::string what = "texture " + texture.json_pointer;
        if (raster::uses_mipmaps(texture.sampler.mag_filter)) return what + ": a mipmap magnification filter";
        if (raster::uses_mipmaps(texture.sampler.min_filter) && !texture.has_mipmaps())
            return what + ": a mipmap filter without levels";
        if (texture.generate_mipmaps && !texture.level_sources.empty()) return what + ": levels both given and generated";
        if (texture.level_source_at.size() != texture.level_sources.size()) return what + ": levels without their places";
    }
    for (const scene::SceneObject& object : scene.objects) {
        const std::string what = "object " + object.json_pointer;
        if (object.vertices.size() < 3) return what + ": fewer than 3 vertices";
        for (const auto& triangle : object.triangles)
            for (int index : triangle)
                if (index < 0 || std::size_t(index) >= object.vertices.size())
                    return what + ": vertex index " + std::to_string(index) + " out of range";
        for (const auto& [material_name, scene_name] : object.material_textures) {
            const scene::SceneTexture* texture = scene.find_texture(scene_name);
            if (!texture) return what + ": material texture '" + material_name + "' is no scene texture";
            for (const scene::SceneVertex& vertex : object.vertices)
                if (vertex.texcoords.size() <= std::size_t(texture->coordinate_set))
                    return what + ": a vertex lacks the coordinate set texture '" + scene_name + "' reads";
        }
        try {
            compiler::lower_source(object.material, object.material_where);
        } catch (const InputError& error) {
            return what + ": a loaded material does not parse:\n" + error.diagnostic().render();
        }
    }
    return {};
}

Finding check_render(std::string_view input) {
    // Small enough that a scene draws in milliseconds under the sanitizers.
    constexpr int max_side = 32, max_texture_side = 64;
    scene::Scene scene;
    try {
        scene = scene::parse_scene(input, "<fuzz>", scene_directory);
    } catch (const InputError&) {
        return {};
    }
    for (const scene::SceneTexture& texture : scene.textures)
        if (texture.size && (texture.size->width > max_texture_side || texture.size->height > max_texture_side)) return {};
    scene.width = std::min(scene.width, max_side);
    scene.height = std::min(scene.height, max_side);
    scene::PreparedScene prepared;
    try {
        prepared = scene::prepare_scene(scene);
    } catch (const InputError&) {
        return {};
    }
    auto drawn = [&](bool skip, int threads) {
        scene::RenderOptions options;
        options.skip = skip;
        options.threads = threads;
        return scene::render_scene(prepared, options).framebuffer;
    };
    auto same_image = [](const runtime::Framebuffer& a, const runtime::Framebuffer& b) {
        return a.color == b.color && a.color_float == b.color_float;
    };
    const runtime::Framebuffer skipped = drawn(true, 1);
    if (!same_image(skipped, drawn(false, 1))) return "skipping changed the image's bytes";
    if (!same_image(skipped, drawn(true, 2))) return "two threads drew other bytes than one";
    return {};
}

Finding check_suite(std::string_view input) {
    analysis::BenchSuite suite;
    try {
        suite = analysis::parse_bench_suite(std::string(input), "<fuzz>");
    } catch (const InputError&) {
        return {};
    }
    if (suite.entries.empty()) return "a suite without entries loaded";
    std::set<std::string> names;
    for (const analysis::BenchEntry& entry : suite.entries) {
        if (!names.insert(entry.name).second) return "entry name '" + escaped(entry.name) + "' is given twice";
        try {
            compiler::lower_source(entry.expression, "<expr>");
        } catch (const InputError& error) {
            return "entry '" + escaped(entry.name) + "': a loaded expression does not parse:\n" +
                   error.diagnostic().render();
        }
    }
    return {};
}

const std::vector<NamedCheck>& all_checks() {
    static const std::vector<NamedCheck> checks{{"parse", check_parse},   {"compile", check_compile},
                                                {"plan", check_plan},     {"target", check_target},
                                                {"scene", check_scene},   {"render", check_render},
                                                {"suite", check_suite}};
    return checks;
}

} // namespace passplan::fuzz
