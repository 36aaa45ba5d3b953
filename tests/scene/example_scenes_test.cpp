// The example scenes in examples/scenes/ and the complete example of docs/scene-format.md
// load, every material compiles for its scene's target, and each scene is what it claims.

#include "compiler/compile.hpp"
#include "compiler/target.hpp"
#include "scene/scene_json.hpp"
#include "scene/scene_textures.hpp"
#include "support/input_file.hpp"
#include "tests/scene/scene_text.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

namespace passplan::scene {
namespace {

const std::string examples_dir = source_dir + "/examples/scenes";

Scene load_example(const std::string& name) { return load_scene_file(examples_dir + "/" + name); }

std::set<std::string> example_names() {
    std::set<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(examples_dir))
        if (entry.path().extension() == ".json") names.insert(entry.path().filename().string());
    return names;
}

// Every material compiles for the scene's target, and every texture can be made.
void expect_drawable(const Scene& scene) {
    const compiler::Target target = compiler::resolve_target(scene.target);
    for (const SceneObject& object : scene.objects) {
        EXPECT_NO_THROW(compiler::compile(object.material, object.material_where, target)) << object.name;
    }
    const auto textures = load_scene_textures(scene);
    EXPECT_EQ(textures.size(), scene.textures.size());
}

// The axis-aligned bounds of an object's vertices: x0, y0, x1, y1.
std::array<double, 4> bounds(const SceneObject& object) {
    std::array<double, 4> box{1e300, 1e300, -1e300, -1e300};
    for (const SceneVertex& vertex : object.vertices) {
        box[0] = std::min(box[0], vertex.position[0]);
        box[1] = std::min(box[1], vertex.position[1]);
        box[2] = std::max(box[2], vertex.position[0]);
        box[3] = std::max(box[3], vertex.position[1]);
    }
    return box;
}

bool covers(const SceneObject& object, double x, double y) {
    const auto box = bounds(object);
    return object.vertices.size() == 4 && box[0] <= x && x <= box[2] && box[1] <= y && y <= box[3];
}

const SceneObject& object_named(const Scene& scene, const std::string& name) {
    for (const SceneObject& object : scene.objects)
        if (object.name == name) return object;
    throw std::runtime_error("no object " + name);
}

double factor(BlendFactor factor, double source_alpha) {
    switch (factor) {
    case BlendFactor::One: return 1;
    case BlendFactor::Zero: return 0;
    case BlendFactor::SrcAlpha: return source_alpha;
    case BlendFactor::OneMinusSrcAlpha: return 1 - source_alpha;
    default: throw std::runtime_error("factor not modelled by this test");
    }
}

// The exact colour at (x, y) of objects of constant colour (material "color"), drawn in
// `order` with their blend state: opaque replace, transparent blend. Depth is not tested:
// these objects are drawn back to front.
std::array<double, 3> composite(const std::vector<const SceneObject*>& order, double x, double y) {
    std::array<double, 3> colour{0, 0, 0};
    for (const SceneObject* object : order) {
        if (!covers(*object, x, y)) continue;
        EXPECT_EQ(object->material, "color");
        const auto& source = object->vertices[0].color;
        for (std::size_t c = 0; c < 3; ++c)
            colour[c] = object->blend.enabled ? source[c] * factor(object->blend.source_rgb, source[3]) +
                                                    colour[c] * factor(object->blend.destination_rgb, source[3])
                                              : source[c];
    }
    return colour;
}

TEST(ExampleScenes, EveryExampleIsTestedHere) {
    EXPECT_EQ(example_names(), (std::set<std::string>{"ab_plus_cd.json", "culled_mesh.json", "decal.json",
                                                      "fogged_corridor.json", "glass.json", "lightmap_room.json",
                                                      "mipmapped_floor.json", "multipass_glass.json", "overdraw.json", "perspective.json",
                                                      "transparent_over_opaque.json"}));
    for (const std::string& name : example_names()) {
        const Scene scene = load_example(name);
        EXPECT_FALSE(scene.description.empty()) << name;
        EXPECT_LE(scene.width, 256) << name;
        EXPECT_LE(scene.height, 256) << name;
        expect_drawable(scene);
    }
}

TEST(ExampleScenes, TheDocumentedExampleLoads) {
    const std::string doc = read_file(source_dir + "/docs/scene-format.md");
    const std::string heading = "## A complete example";
    const auto section = doc.find(heading);
    ASSERT_NE(section, std::string::npos);
    const auto start = doc.find("```json\n", section);
    ASSERT_NE(start, std::string::npos);
    const auto end = doc.find("```\n", start + 8);
    const Scene scene = parse_scene(doc.substr(start + 8, end - start - 8), "docs/scene-format.md", source_dir);
    EXPECT_EQ(scene.width, 128);
    EXPECT_EQ(scene.height, 96);
    EXPECT_EQ(scene.textures.size(), 3u);
    ASSERT_EQ(scene.objects.size(), 3u);
    EXPECT_EQ(scene.objects[0].material_textures, (std::map<std::string, std::string>{{"A", "A"}, {"B", "light"}}));
    EXPECT_EQ(scene.objects[1].depth.offset_units, -1);
    EXPECT_TRUE(scene.objects[2].transparent);
    expect_drawable(scene);
}

TEST(ExampleScenes, GlassComesOutAsTheBookSaysOnlyBackToFront) {
    const Scene scene = load_example("glass.json");
    ASSERT_EQ(scene.objects.size(), 3u);
    const SceneObject& red = object_named(scene, "red glass");
    const SceneObject& blue = object_named(scene, "blue glass");
    const SceneObject& white = object_named(scene, "white wall");
    EXPECT_EQ(&scene.objects[0], &red); // listed front to back: the renderer must sort
    EXPECT_TRUE(red.transparent && blue.transparent && !white.transparent);
    EXPECT_LT(red.vertices[0].position[2], blue.vertices[0].position[2]);
    EXPECT_LT(blue.vertices[0].position[2], white.vertices[0].position[2]);
    EXPECT_EQ(red.vertices[0].color, (std::array<double, 4>{1, 0, 0, 0.5}));
    EXPECT_EQ(blue.vertices[0].color, (std::array<double, 4>{0, 0, 1, 0.5}));
    EXPECT_EQ(white.vertices[0].color, (std::array<double, 4>{1, 1, 1, 1}));

    // The pixel at (30, 30) lies under all three.
    EXPECT_EQ(composite({&white, &blue, &red}, 30.5, 30.5), (std::array<double, 3>{0.75, 0.25, 0.5}));
    EXPECT_EQ(composite({&red, &blue, &white}, 30.5, 30.5), (std::array<double, 3>{1, 1, 1}));
    // Transparent objects in file order after the opaque one: what not sorting them gives.
    EXPECT_EQ(composite({&white, &red, &blue}, 30.5, 30.5), (std::array<double, 3>{0.5, 0.25, 0.75}));
    // Under one glass only, and under none.
    EXPECT_EQ(composite({&white, &blue, &red}, 20.5, 20.5), (std::array<double, 3>{0.5, 0.5, 1}));
    EXPECT_EQ(composite({&white, &blue, &red}, 4.5, 4.5), (std::array<double, 3>{1, 1, 1}));
    EXPECT_EQ(composite({&white, &blue, &red}, 60.5, 60.5), (std::array<double, 3>{0.5, 0, 0}));
}

TEST(ExampleScenes, TheDecalIsCoplanarAndOffsetTowardsTheViewer) {
    const Scene scene = load_example("decal.json");
    ASSERT_EQ(scene.objects.size(), 2u);
    const SceneObject& wall = object_named(scene, "wall");
    const SceneObject& decal = object_named(scene, "decal");
    EXPECT_EQ(wall.vertices[0].position[2], decal.vertices[0].position[2]);
    EXPECT_EQ(wall.depth.offset_factor, 0);
    EXPECT_EQ(wall.depth.offset_units, 0);
    EXPECT_EQ(decal.depth.offset_factor, -1);
    EXPECT_EQ(decal.depth.offset_units, -1);
    EXPECT_EQ(decal.depth.function, CompareFunction::Less);
    EXPECT_TRUE(decal.depth.enabled && decal.depth.write && !decal.transparent);
    const auto wall_box = bounds(wall), decal_box = bounds(decal);
    EXPECT_TRUE(wall_box[0] <= decal_box[0] && wall_box[1] <= decal_box[1] && decal_box[2] <= wall_box[2] &&
                decal_box[3] <= wall_box[3]);
}

TEST(ExampleScenes, AbPlusCdSamplesEveryTexelOnce) {
    const Scene scene = load_example("ab_plus_cd.json");
    ASSERT_EQ(scene.objects.size(), 1u);
    const SceneObject& screen = scene.objects[0];
    EXPECT_EQ(screen.material, "AB + CD");
    EXPECT_EQ(bounds(screen), (std::array<double, 4>{0, 0, 256, 256}));
    ASSERT_EQ(scene.textures.size(), 4u);
    for (const SceneTexture& texture : scene.textures) {
        EXPECT_EQ(texture.size, (runtime::ImageSize{scene.width, scene.height})) << texture.name;
        EXPECT_EQ(texture.sampler.mag_filter, raster::SampleFilter::Nearest) << texture.name;
    }
    EXPECT_EQ(screen.vertices[2].texcoords, (std::vector<std::array<double, 2>>{{1, 1}}));
}

TEST(ExampleScenes, TheLightmappedRoomUsesThreeCoordinateSets) {
    const Scene scene = load_example("lightmap_room.json");
    ASSERT_EQ(scene.objects.size(), 5u);
    EXPECT_EQ(scene.find_texture("A")->coordinate_set, 0);
    EXPECT_EQ(scene.find_texture("tiles")->coordinate_set, 0);
    EXPECT_EQ(scene.find_texture("B")->coordinate_set, 1);
    EXPECT_EQ(scene.find_texture("B")->sampler.mag_filter, raster::SampleFilter::Linear);
    EXPECT_EQ(scene.find_texture("C")->coordinate_set, 2);
    for (const SceneObject& object : scene.objects) {
        EXPECT_EQ(object.material, "AB(0.5 + 0.5C)") << object.name;
        for (const SceneVertex& vertex : object.vertices) EXPECT_EQ(vertex.texcoords.size(), 3u) << object.name;
    }
    EXPECT_EQ(object_named(scene, "floor").material_textures,
              (std::map<std::string, std::string>{{"A", "tiles"}, {"B", "B"}, {"C", "C"}}));
    EXPECT_EQ(object_named(scene, "back wall").material_textures,
              (std::map<std::string, std::string>{{"A", "A"}, {"B", "B"}, {"C", "C"}}));
}

TEST(ExampleScenes, TransparentObjectsLieOverOpaqueOnes) {
    const Scene scene = load_example("transparent_over_opaque.json");
    ASSERT_EQ(scene.objects.size(), 4u);
    const auto opaque = std::count_if(scene.objects.begin(), scene.objects.end(),
                                      [](const SceneObject& object) { return !object.transparent; });
    EXPECT_EQ(opaque, 2);
    for (const SceneObject& object : scene.objects) {
        if (!object.transparent) continue;
        EXPECT_FALSE(object.depth.write) << object.name;
        for (const SceneObject& other : scene.objects) {
            if (other.transparent) continue;
            EXPECT_LT(object.vertices[0].position[2], other.vertices[0].position[2]) << object.name;
        }
    }
    const SceneObject& glow = object_named(scene, "glow");
    EXPECT_EQ(glow.blend.source_rgb, BlendFactor::One);
    EXPECT_EQ(glow.blend.destination_rgb, BlendFactor::One);
    EXPECT_EQ(glow.blend.source_alpha, BlendFactor::One);
    EXPECT_EQ(object_named(scene, "pane").blend.source_rgb, BlendFactor::SrcAlpha);
}

TEST(ExampleScenes, OverdrawListsItsLayersBackToFront) {
    const Scene scene = load_example("overdraw.json");
    ASSERT_EQ(scene.objects.size(), 32u);
    double previous_z = 1.0;
    for (const SceneObject& object : scene.objects) {
        EXPECT_FALSE(object.transparent);
        EXPECT_EQ(object.material, "AB color");
        EXPECT_EQ(bounds(object), (std::array<double, 4>{0, 0, double(scene.width), double(scene.height)}));
        EXPECT_LT(object.vertices[0].position[2], previous_z) << object.name;
        previous_z = object.vertices[0].position[2];
    }
    EXPECT_EQ(scene.objects.back().vertices[0].color, (std::array<double, 4>{1, 1, 1, 1}));
}

TEST(ExampleScenes, ThePerspectiveFloorIsInsideTheClipVolumeWithVaryingW) {
    const Scene scene = load_example("perspective.json");
    ASSERT_EQ(scene.objects.size(), 1u);
    const SceneObject& floor = scene.objects[0];
    EXPECT_EQ(floor.space, CoordinateSpace::Clip);
    std::set<double> ws;
    for (const SceneVertex& vertex : floor.vertices) {
        const auto& [x, y, z, w] = vertex.position;
        EXPECT_TRUE(std::abs(x) <= w && std::abs(y) <= w && std::abs(z) <= w);
        ws.insert(w);
    }
    EXPECT_EQ(ws, (std::set<double>{1.25, 8}));
}

TEST(ExampleScenes, TheMipmappedFloorIsAGrazingCheckerboardWithGeneratedLevels) {
    const Scene scene = load_example("mipmapped_floor.json");
    ASSERT_EQ(scene.objects.size(), 1u);
    ASSERT_EQ(scene.textures.size(), 1u);
    const SceneTexture& checker = scene.textures[0];
    EXPECT_TRUE(checker.generate_mipmaps);
    EXPECT_EQ(checker.sampler, (raster::SamplerState{raster::SampleFilter::Linear, raster::WrapMode::Repeat,
                                                     raster::WrapMode::Repeat, raster::SampleFilter::LinearMipmapLinear}));
    EXPECT_EQ(load_scene_texture_levels(scene, checker).size(), 7u); // 64x64 down to 1x1
    const SceneObject& floor = scene.objects[0];
    EXPECT_EQ(floor.space, CoordinateSpace::Clip);
    std::set<double> ws;
    for (const SceneVertex& vertex : floor.vertices) {
        EXPECT_EQ(vertex.position[1], -1.0); // the plane y = −1 seen from y = 0: a grazing view far off
        ws.insert(vertex.position[3]);
    }
    EXPECT_EQ(ws, (std::set<double>{1, 16}));
}

TEST(ExampleScenes, TheFoggedCorridorRecedesIntoItsFog) {
    const Scene scene = load_example("fogged_corridor.json");
    expect_drawable(scene);
    ASSERT_TRUE(scene.fog.has_value());
    EXPECT_EQ(scene.fog->mode, FogMode::Linear);
    EXPECT_EQ(scene.fog->start, 1.0);
    EXPECT_EQ(scene.fog->end, 11.0);
    // The frame is cleared to the fog colour, so the corridor fades into its background.
    EXPECT_EQ(scene.clear.color, scene.fog->color_code());
    std::set<double> ws;
    for (const SceneObject& object : scene.objects) {
        EXPECT_EQ(object.space, CoordinateSpace::Clip) << object.name;
        for (const SceneVertex& vertex : object.vertices) {
            const auto& [x, y, z, w] = vertex.position;
            EXPECT_TRUE(std::abs(x) <= w && std::abs(y) <= w && std::abs(z) <= w) << object.name;
            ws.insert(w);
        }
    }
    EXPECT_EQ(*ws.begin(), 1.25);
    EXPECT_GE(*ws.rbegin(), 9.0);
}

TEST(ExampleScenes, TheMultipassGlassIsATwoPassPaneOverAFloorWithATemporary) {
    const Scene scene = load_example("multipass_glass.json");
    ASSERT_EQ(scene.objects.size(), 2u);
    const compiler::Target target = compiler::resolve_target(scene.target);
    const SceneObject& pane = object_named(scene, "pane");
    const SceneObject& floor = object_named(scene, "floor");
    EXPECT_TRUE(pane.transparent);
    EXPECT_FALSE(floor.transparent);
    EXPECT_EQ(pane.blend.source_rgb, BlendFactor::SrcAlpha);
    EXPECT_EQ(pane.blend.destination_rgb, BlendFactor::OneMinusSrcAlpha);
    EXPECT_LT(pane.vertices[0].position[2], floor.vertices[0].position[2]);
    const plan::PlanSummary pane_plan = plan::summarize(compiler::compile(pane.material, pane.material_where, target).plan);
    EXPECT_EQ(pane_plan.passes, 2);
    EXPECT_EQ(pane_plan.copies, 0);
    const plan::PlanSummary floor_plan = plan::summarize(compiler::compile(floor.material, floor.material_where, target).plan);
    EXPECT_EQ(floor_plan.passes, 3);
    EXPECT_EQ(floor_plan.copies, 1);
    // The pane's textures are its own size, so pixel (8 + u, 8 + v) reads texel (u, v).
    EXPECT_EQ(bounds(pane), (std::array<double, 4>{8, 8, 56, 56}));
    for (const char* name : {"A", "B", "C"})
        EXPECT_EQ(scene.find_texture(name)->size, (runtime::ImageSize{48, 48})) << name;
}

TEST(ExampleScenes, TheCulledMeshIsAClosedCubeCulledBack) {
    const Scene scene = load_example("culled_mesh.json");
    ASSERT_EQ(scene.objects.size(), 1u);
    const SceneObject& cube = scene.objects[0];
    EXPECT_EQ(cube.space, CoordinateSpace::Clip);
    EXPECT_EQ(cube.cull, (raster::CullState{raster::CullMode::Back, raster::FrontFace::Ccw}));
    EXPECT_FALSE(cube.transparent);
    EXPECT_EQ(cube.triangles.size(), 12u);
    for (const SceneVertex& vertex : cube.vertices) {
        const auto& [x, y, z, w] = vertex.position;
        EXPECT_TRUE(std::abs(x) <= w && std::abs(y) <= w && std::abs(z) <= w); // nothing is clipped
    }
    // Closed and consistently wound: every edge, by position, is walked once each way.
    std::map<std::pair<std::array<double, 4>, std::array<double, 4>>, int> edges;
    for (const auto& triangle : cube.triangles)
        for (std::size_t k = 0; k < 3; ++k) {
            const auto& from = cube.vertices[std::size_t(triangle[k])].position;
            const auto& to = cube.vertices[std::size_t(triangle[(k + 1) % 3])].position;
            ++edges[{from, to}];
        }
    for (const auto& [edge, count] : edges) {
        EXPECT_EQ(count, 1);
        EXPECT_EQ(edges.count({edge.second, edge.first}), 1u);
    }
    EXPECT_EQ(edges.size(), 36u); // 18 edges (12 of the cube, 6 diagonals), both ways
}

} // namespace
} // namespace passplan::scene
