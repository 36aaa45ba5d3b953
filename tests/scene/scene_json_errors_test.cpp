// Every mistake in a scene file is an InputError located at the offending value, whose
// message starts with its JSON pointer.

#include "tests/scene/scene_text.hpp"

#include <gtest/gtest.h>

namespace passplan::scene {
namespace {

TEST(SceneJsonErrors, AnUnknownFieldIsShownAtItsNameWithTheClosestName) {
    EXPECT_EQ(error_of(with(R"("size": "32x16")", R"("size": "32x16", "stencil_bit": 8)")),
              "s.json:3:36: error: /framebuffer/stencil_bit: unknown field 'stencil_bit' in the framebuffer; "
              "did you mean 'stencil_bits'? (accepted: size, format, depth_bits, stencil_bits or dither)\n"
              "  \"framebuffer\": {\"size\": \"32x16\", \"stencil_bit\": 8},\n"
              "                                   ^\n");
    EXPECT_EQ(header_of(with(R"("passplan_scene": 1,)", R"("passplan_scene": 1, "zzz": 0,)")),
              "s.json:2:24: error: /zzz: unknown field 'zzz' in the scene (accepted: passplan_scene, description, "
              "framebuffer, target, rounding, clear, fog, textures or objects)");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "transparant": true})")),
              "s.json:5:55: error: /objects/0/transparant: unknown field 'transparant' in an object; did you mean "
              "'transparent'? (accepted: name, material, textures, space, color, vertices, triangles, rect, z, uv_rects, "
              "cull, front_face, transparent, blend, depth, stencil or alpha_test)");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "frontface": "cw"})")),
              "s.json:5:55: error: /objects/0/frontface: unknown field 'frontface' in an object; did you mean "
              "'front_face'? (accepted: name, material, textures, space, color, vertices, triangles, rect, z, "
              "uv_rects, cull, front_face, transparent, blend, depth, stencil or alpha_test)");
    EXPECT_EQ(header_of(with(R"("size": "8x8")", R"("size": "8x8", "wrap_s": "repeat")")),
              "s.json:4:60: error: /textures/A/wrap_s: unknown field 'wrap_s' in texture 'A'; did you mean 'wrap'? "
              "(accepted: source, levels, generate_mipmaps, size, format, filter, min_filter, wrap or set)");
}

// Mipmap levels: given in 'levels' (level 0 first) or generated, never both, and a mipmap
// filter needs them (GL would call the texture incomplete and disable it).
TEST(SceneJsonErrors, MipmapFieldsAreCheckedWhereTheyAreWritten) {
    EXPECT_EQ(error_of(with(R"("size": "8x8")", R"("size": "8x8", "min_filter": "linear_mipmap_linear")")),
              "s.json:4:74: error: /textures/A/min_filter: 'linear_mipmap_linear' reads mipmap levels: give the texture "
              "'levels' or \"generate_mipmaps\": true\n"
              "  \"textures\": {\"A\": {\"source\": \"checker:4\", \"size\": \"8x8\", \"min_filter\": "
              "\"linear_mipmap_linear\"}},\n"
              "                                                                         ^\n");
    EXPECT_EQ(header_of(with(R"("size": "8x8")", R"("size": "8x8", "levels": ["checker:2"])")),
              "s.json:4:70: error: /textures/A/levels: give 'source' or 'levels' (level 0 first), not both");
    EXPECT_EQ(header_of(with(R"("source": "checker:4", "size": "8x8")", R"("levels": [], "size": "8x8")")),
              "s.json:4:32: error: /textures/A/levels: 'levels' must be an array of texture sources, level 0 first, "
              "not an empty array");
    EXPECT_EQ(header_of(with(R"("source": "checker:4", "size": "8x8")", R"("levels": "checker:4", "size": "8x8")")),
              "s.json:4:32: error: /textures/A/levels: 'levels' must be an array of texture sources, level 0 first, "
              "not a string");
    EXPECT_EQ(header_of(with(R"("source": "checker:4", "size": "8x8")", R"("levels": ["checker:4", 7], "size": "8x8")")),
              "s.json:4:46: error: /textures/A/levels/1: level 1 must be a string, not an integer");
    EXPECT_EQ(header_of(with(R"("source": "checker:4", "size": "8x8")", R"("levels": ["checker:4", "nope.png"], "size": "8x8")")),
              "s.json:4:46: error: /textures/A/levels/1: no such image file 'nope.png' (" + source_dir + "/nope.png)");
    EXPECT_EQ(header_of(with(R"("source": "checker:4", "size": "8x8")", R"("levels": ["checker:4"])")),
              "s.json:4:21: error: /textures/A: procedural texture 'checker:4' needs a 'size', such as \"64x64\"");
    EXPECT_EQ(header_of(with(R"("source": "checker:4", "size": "8x8")",
                             R"("levels": ["checker:4", "#000000"], "size": "8x8", "generate_mipmaps": true)")),
              "s.json:4:93: error: /textures/A/generate_mipmaps: \"generate_mipmaps\": true makes levels 1 and on from "
              "level 0; it cannot go with 'levels', which gives them");
    EXPECT_EQ(header_of(with(R"("size": "8x8")", R"("size": "8x8", "generate_mipmaps": "yes")")),
              "s.json:4:80: error: /textures/A/generate_mipmaps: 'generate_mipmaps' must be true or false, not a string");
}

// Fog is checked as plans check it: its mode by name, density ≥ 0, LINEAR end ≠ start, and a
// colour of numbers in [0,1].
TEST(SceneJsonErrors, FogStateIsChecked) {
    const std::string framebuffer = R"("framebuffer": {"size": "32x16"},)";
    auto with_fog = [&](const std::string& fog) { return with(framebuffer, framebuffer + "\n  \"fog\": " + fog + ","); };
    EXPECT_EQ(header_of(with_fog(R"({"mode": "FOGGY"})")),
              "s.json:4:19: error: /fog/mode: unknown fog mode 'FOGGY'; expected LINEAR, EXP or EXP2");
    EXPECT_EQ(header_of(with_fog(R"({"mode": "EXP", "density": -1})")),
              "s.json:4:37: error: /fog/density: 'density' must be between 0 and 1000000000, not -1");
    EXPECT_EQ(header_of(with_fog(R"({"mode": "LINEAR", "start": 2, "end": 2})")),
              "s.json:4:48: error: /fog/end: LINEAR fog needs 'end' different from 'start' (f = (end - c)/(end - start)); "
              "both are 2.0");
    EXPECT_EQ(header_of(with_fog(R"({"mode": "EXP2", "color": [0.5, 1.5, 0]})")),
              "s.json:4:42: error: /fog/color/1: each colour component must be between 0 and 1, not 1.5");
    EXPECT_EQ(header_of(with_fog(R"({"mode": "EXP", "thickness": 1})")),
              "s.json:4:26: error: /fog/thickness: unknown field 'thickness' in the fog (accepted: mode, start, end, "
              "density or color)");
    const Scene scene = parse(with_fog(R"({"mode": "LINEAR", "start": 1, "end": 11, "color": "#8c99b3"})"));
    ASSERT_TRUE(scene.fog.has_value());
    EXPECT_EQ(scene.fog->mode, FogMode::Linear);
    EXPECT_EQ(scene.fog->end, 11);
    EXPECT_EQ(scene.fog->color_code(), (plan::Rgba8{0x8c, 0x99, 0xb3, 255}));
    EXPECT_FALSE(parse(minimal).fog.has_value());
}

TEST(SceneJsonErrors, TheVersionComesFirst) {
    EXPECT_EQ(error_of(R"({"version": 1})"),
              "s.json:1:1: error: missing field 'passplan_scene': a scene file starts with {\"passplan_scene\": 1, ...}\n"
              "{\"version\": 1}\n"
              "^\n");
    EXPECT_EQ(header_of(with(R"("passplan_scene": 1)", R"("passplan_scene": 2)")),
              "s.json:2:21: error: /passplan_scene: scene version 2 is not supported; this passplan reads scene version 1");
    EXPECT_EQ(header_of(with(R"("passplan_scene": 1)", R"("passplan_scene": "1")")),
              "s.json:2:21: error: /passplan_scene: 'passplan_scene' must be an integer (this passplan reads scene "
              "version 1), not a string");
    EXPECT_EQ(header_of("[1]"), "s.json:1:1: error: a scene file must be a JSON object, not an array");
    EXPECT_EQ(header_of("{"), "s.json:1:2: error: expected a member name in double quotes");
}

TEST(SceneJsonErrors, WrongTypes) {
    EXPECT_EQ(header_of(with(R"("framebuffer": {"size": "32x16"})", R"("framebuffer": "32x16")")),
              "s.json:3:18: error: /framebuffer: the framebuffer must be a JSON object, not a string");
    EXPECT_EQ(header_of(with(R"("size": "32x16")", R"("size": "32x16", "dither": 1)")),
              "s.json:3:46: error: /framebuffer/dither: 'dither' must be true or false, not an integer");
    EXPECT_EQ(header_of(with(R"("size": "32x16")", R"("size": "32x16", "depth_bits": 16.5)")),
              "s.json:3:50: error: /framebuffer/depth_bits: 'depth_bits' must be an integer, not a fractional number");
    EXPECT_EQ(header_of(with(R"("objects": [)", R"("target": 11, "objects": [)")),
              "s.json:5:13: error: /target: 'target' must be a string, not an integer");
    EXPECT_EQ(header_of(with(R"([{"material": "A", "rect": [0, 0, 32, 16]}])", "{}")),
              "s.json:5:14: error: /objects: 'objects' must be an array, not an object");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, "1", 1]})")),
              "s.json:5:48: error: /objects/0/rect/2: each coordinate must be a number, not a string");
    EXPECT_EQ(header_of(with_object(R"({"material": ["A"], "rect": [0, 0, 1, 1]})")),
              "s.json:5:28: error: /objects/0/material: 'material' must be a string, not an array");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "color": "red"})")),
              "s.json:5:64: error: /objects/0/color: 'color' must be \"#rrggbb\", \"#rrggbbaa\" or [r, g, b] / "
              "[r, g, b, a] in [0,1], not 'red'");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "color": [1, 1, 2]})")),
              "s.json:5:71: error: /objects/0/color/2: each colour component must be between 0 and 1, not 2");
}

TEST(SceneJsonErrors, MissingFields) {
    EXPECT_EQ(header_of(with(R"("framebuffer": {"size": "32x16"},)", "")),
              "s.json:1:1: error: missing field 'framebuffer' in the scene");
    EXPECT_EQ(header_of(with(R"({"size": "32x16"})", R"({"format": "rgb565"})")),
              "s.json:3:18: error: /framebuffer: missing field 'size' in the framebuffer");
    EXPECT_EQ(header_of(with(R"({"material": "A", "rect": [0, 0, 32, 16]})", R"({"rect": [0, 0, 32, 16]})")),
              "s.json:5:15: error: /objects/0: missing field 'material' in an object");
    EXPECT_EQ(header_of(with_object(R"({"material": "A"})")),
              "s.json:5:15: error: /objects/0: missing field 'vertices' in an object (or give a 'rect')");
    EXPECT_EQ(header_of(with(R"({"source": "checker:4", "size": "8x8"})", R"({"size": "8x8"})")),
              "s.json:4:21: error: /textures/A: missing field 'source' in texture 'A'");
}

TEST(SceneJsonErrors, SizesOutOfRange) {
    EXPECT_EQ(header_of(with(R"("size": "32x16")", R"("size": "32x0")")),
              "s.json:3:27: error: /framebuffer/size: 'size' '32x0' is out of range: width and height must be between 1 "
              "and 16384");
    EXPECT_EQ(header_of(with(R"("size": "32x16")", R"("size": "20000x16")")),
              "s.json:3:27: error: /framebuffer/size: 'size' '20000x16' is out of range: width and height must be "
              "between 1 and 16384");
    EXPECT_EQ(header_of(with(R"("size": "32x16")", R"("size": "32 x 16")")),
              "s.json:3:27: error: /framebuffer/size: 'size' must be a string \"WxH\", such as \"256x256\", not '32 x 16'");
    EXPECT_EQ(header_of(with(R"("size": "8x8")", R"("size": [8, 8])")),
              "s.json:4:53: error: /textures/A/size: 'size' must be a string \"WxH\", such as \"256x256\", not an array");
    EXPECT_EQ(header_of(with(R"("size": "32x16")", R"("size": "32x16", "depth_bits": 32)")),
              "s.json:3:50: error: /framebuffer/depth_bits: 'depth_bits' must be 0, 16 or 24, not 32");
    EXPECT_EQ(header_of(with(R"("size": "32x16")", R"("size": "32x16", "stencil_bits": 4)")),
              "s.json:3:52: error: /framebuffer/stencil_bits: 'stencil_bits' must be 0 or 8, not 4");
    EXPECT_EQ(header_of(with(R"("objects": [)", R"("clear": {"depth": 1.5}, "objects": [)")),
              "s.json:5:22: error: /clear/depth: 'depth' must be between 0 and 1, not 1.5");
}

TEST(SceneJsonErrors, UnknownNames) {
    EXPECT_EQ(header_of(with(R"("size": "32x16")", R"("size": "32x16", "format": "rgba8")")),
              "s.json:3:46: error: /framebuffer/format: unknown framebuffer format 'rgba8'; expected rgba8888, rgb888, "
              "rgb565, rgba4444, rgba5551, l8, a8, rgba16 or float32");
    EXPECT_EQ(header_of(with(R"("objects": [)", R"("target": "gles2", "objects": [)")),
              "s.json:5:13: error: /target: unknown target 'gles2' (built-in targets: gl11, gl13, gl14, gles11, "
              "gles11-ext, m3g, mesa-gles11; or give a file ending in .json)");
    EXPECT_EQ(header_of(with(R"("objects": [)", R"("target": "mine.json", "objects": [)")),
              "s.json:5:13: error: /target: no such target file 'mine.json' (" + source_dir + "/mine.json)");
    EXPECT_EQ(header_of(with(R"("objects": [)", R"("rounding": "nearest", "objects": [)")),
              "s.json:5:15: error: /rounding: unknown rounding model 'nearest'; expected exact, llvmpipe, truncate, "
              "swrast or softpipe");
    EXPECT_EQ(header_of(with(R"("size": "8x8")", R"("size": "8x8", "filter": "bilinear")")),
              "s.json:4:70: error: /textures/A/filter: unknown filter 'bilinear'; expected nearest or linear");
    EXPECT_EQ(header_of(with(R"("size": "8x8")", R"("size": "8x8", "filter": "linear_mipmap_linear")")),
              "s.json:4:70: error: /textures/A/filter: 'linear_mipmap_linear' is a minification filter: give it as "
              "'min_filter' ('filter' magnifies, with nearest or linear)");
    EXPECT_EQ(error_of(with(R"("size": "8x8")", R"("size": "8x8", "generate_mipmaps": true, "min_filter": "trilinear")")),
              "s.json:4:100: error: /textures/A/min_filter: unknown minification filter 'trilinear'; expected nearest, "
              "linear, nearest_mipmap_nearest, linear_mipmap_nearest, nearest_mipmap_linear or linear_mipmap_linear\n"
              "  \"textures\": {\"A\": {\"source\": \"checker:4\", \"size\": \"8x8\", \"generate_mipmaps\": true, "
              "\"min_filter\": \"trilinear\"}},\n"
              "                                                                                                   ^\n");
    EXPECT_EQ(header_of(with(R"("size": "8x8")", R"("size": "8x8", "min_filter": 3)")),
              "s.json:4:74: error: /textures/A/min_filter: 'min_filter' must be one of nearest, linear, "
              "nearest_mipmap_nearest, linear_mipmap_nearest, nearest_mipmap_linear or linear_mipmap_linear, not an integer");
    EXPECT_EQ(header_of(with(R"("size": "8x8")", R"("size": "8x8", "wrap": ["repeat", "clamp"])")),
              "s.json:4:79: error: /textures/A/wrap/1: unknown wrap mode 'clamp'; expected repeat or clamp_to_edge");
    EXPECT_EQ(header_of(with(R"("size": "8x8")", R"("size": "8x8", "format": "rgba")")),
              "s.json:4:70: error: /textures/A/format: unknown texture format 'rgba'; expected ALPHA, RGB, RGBA, "
              "LUMINANCE or LUMINANCE_ALPHA");
    EXPECT_EQ(header_of(with_object(
                  R"({"material": "A", "rect": [0, 0, 1, 1], "transparent": true, "blend": {"source": "SRC_APLHA"}})")),
              "s.json:5:96: error: /objects/0/blend/source: unknown blend factor 'SRC_APLHA'; expected ZERO, ONE, "
              "SRC_COLOR, ONE_MINUS_SRC_COLOR, SRC_ALPHA, ONE_MINUS_SRC_ALPHA, DST_ALPHA, ONE_MINUS_DST_ALPHA, "
              "DST_COLOR, ONE_MINUS_DST_COLOR, SRC_ALPHA_SATURATE, CONSTANT_COLOR, ONE_MINUS_CONSTANT_COLOR, "
              "CONSTANT_ALPHA or ONE_MINUS_CONSTANT_ALPHA");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "depth": {"function": "LESSER"}})")),
              "s.json:5:77: error: /objects/0/depth/function: unknown comparison function 'LESSER'; expected NEVER, "
              "LESS, EQUAL, LEQUAL, GREATER, NOTEQUAL, GEQUAL or ALWAYS");
    EXPECT_EQ(error_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "cull": "backs"})")),
              "s.json:5:63: error: /objects/0/cull: unknown cull mode 'backs'; expected none, back, front or "
              "front_and_back\n"
              "  \"objects\": [{\"material\": \"A\", \"rect\": [0, 0, 1, 1], \"cull\": \"backs\"}]\n"
              "                                                              ^\n");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "cull": "BACK"})")),
              "s.json:5:63: error: /objects/0/cull: unknown cull mode 'BACK'; expected none, back, front or "
              "front_and_back");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "cull": true})")),
              "s.json:5:63: error: /objects/0/cull: 'cull' must be the name of a cull mode, not a boolean");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "front_face": "clockwise"})")),
              "s.json:5:69: error: /objects/0/front_face: unknown winding 'clockwise'; expected ccw or cw");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "front_face": 1})")),
              "s.json:5:69: error: /objects/0/front_face: 'front_face' must be the name of a winding, not an integer");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "space": "screen"})")),
              "s.json:5:64: error: /objects/0/space: unknown coordinate space 'screen'; expected pixels or clip");
    EXPECT_EQ(header_of(with_object(
                  R"({"material": "A", "rect": [0, 0, 1, 1], "transparent": true, "blend": {"destination": "SRC_ALPHA_SATURATE"}})")),
              "s.json:5:101: error: /objects/0/blend/destination: SRC_ALPHA_SATURATE is a source factor only");
}

TEST(SceneJsonErrors, Geometry) {
    const std::string triangle = R"("vertices": [{"position": [0, 0]}, {"position": [1, 0]}, {"position": [0, 1]}])";
    EXPECT_EQ(header_of(with_object(R"({"material": "color", )" + triangle + R"(, "triangles": [[0, 1, 3]]})")),
              "s.json:5:138: error: /objects/0/triangles/0/2: vertex index 3 is out of range: the object has 3 vertices "
              "(0..2)");
    EXPECT_EQ(header_of(with_object(R"({"material": "color", )" + triangle + R"(, "triangles": [[0, -1, 2]]})")),
              "s.json:5:135: error: /objects/0/triangles/0/1: vertex index -1 is out of range: the object has 3 "
              "vertices (0..2)");
    EXPECT_EQ(header_of(with_object(R"({"material": "color", )" + triangle + R"(, "triangles": [[0, 1]]})")),
              "s.json:5:131: error: /objects/0/triangles/0: each triangle must be [i, j, k] with three vertex indices, "
              "not an array of 2");
    EXPECT_EQ(header_of(with_object(R"({"material": "color", )" + triangle + R"(, "triangles": []})")),
              "s.json:5:130: error: /objects/0/triangles: 'triangles' must not be empty");
    EXPECT_EQ(header_of(with_object(R"({"material": "color", )" + triangle + "}")),
              "s.json:5:15: error: /objects/0: missing field 'triangles' in an object with 'vertices'");
    EXPECT_EQ(header_of(with_object(R"({"material": "color", "vertices": [{"position": [0, 0]}], "triangles": [[0, 0, 0]]})")),
              "s.json:5:49: error: /objects/0/vertices: an object needs at least 3 vertices, not 1");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "triangles": [[0, 1, 2]]})")),
              "s.json:5:68: error: /objects/0/triangles: an object gives either 'rect' or 'vertices' and 'triangles', "
              "not both");
    EXPECT_EQ(header_of(with_object(R"({"material": "color", "z": 0.5, )" + triangle + R"(, "triangles": [[0, 1, 2]]})")),
              "s.json:5:42: error: /objects/0/z: 'z' belongs to a 'rect'; give it with each vertex instead");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [4, 0, 1, 1]})")),
              "s.json:5:41: error: /objects/0/rect: a rect [x0, y0, x1, y1] needs x0 < x1 and y0 < y1");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1]})")),
              "s.json:5:41: error: /objects/0/rect: 'rect' must be [x0, y0, x1, y1], not an array of 3");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "z": 2})")),
              "s.json:5:60: error: /objects/0/z: 'z' must be between 0 and 1, not 2");
    EXPECT_EQ(header_of(with_object(R"({"material": "color", "vertices": [{"position": [0, 0, 1.5]}, {"position": [1, 0]},
        {"position": [0, 1]}], "triangles": [[0, 1, 2]]})")),
              "s.json:5:70: error: /objects/0/vertices/0/position/2: z of a pixel-space position is window depth and "
              "must be between 0 and 1, not 1.5");
    EXPECT_EQ(header_of(with_object(R"({"material": "color", "vertices": [{"position": [0, 0, 0.5, -1]}, {"position": [1, 0]},
        {"position": [0, 1]}], "triangles": [[0, 1, 2]]})")),
              "s.json:5:75: error: /objects/0/vertices/0/position/3: w of a pixel-space position must be positive, not -1");
    EXPECT_EQ(header_of(with_object(R"({"material": "color", "vertices": [{"position": [0, 0], "uv": [[0, 0], [1]]},
        {"position": [1, 0]}, {"position": [0, 1]}], "triangles": [[0, 1, 2]]})")),
              "s.json:5:86: error: /objects/0/vertices/0/uv/1: each coordinate set must be [s, t], not an array of 1");
    EXPECT_EQ(header_of(with_object(R"({"material": "color", "vertices": [{"position": [0, 0], "uv": [[0, 0], [0, 0], [0, 0], [0, 0], [0, 0]]},
        {"position": [1, 0]}, {"position": [0, 1]}], "triangles": [[0, 1, 2]]})")),
              "s.json:5:77: error: /objects/0/vertices/0/uv: 'uv' must be [s, t] or an array of 1 to 4 [s, t] (one per "
              "coordinate set), not an array of 5");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1e7, 1]})")),
              "s.json:5:48: error: /objects/0/rect/2: each coordinate must be between -1000000 and 1000000, not 10000000");
}

TEST(SceneJsonErrors, TexcoordSets) {
    const std::string textures = R"("textures": {"A": {"source": "checker:4", "size": "8x8"}})";
    const std::string two_sets =
        R"("textures": {"A": {"source": "checker:4", "size": "8x8"}, "L": {"source": "gradient:x", "size": "4x4", "set": 1}})";
    EXPECT_EQ(header_of(with(textures, two_sets,
                             with_object(R"({"material": "AB", "textures": {"B": "L"}, "vertices": [
        {"position": [0, 0], "uv": [[0, 0], [0, 0]]}, {"position": [1, 0], "uv": [0, 0]}, {"position": [0, 1], "uv": [[0, 0], [1, 1]]}],
        "triangles": [[0, 1, 2]]})"))),
              "s.json:6:55: error: /objects/0/vertices/1: vertex 1 has 1 texture coordinate set, but texture 'L' (the "
              "material's 'B') reads coordinate set 1");
    EXPECT_EQ(header_of(with(textures, two_sets, with_object(R"({"material": "L", "rect": [0, 0, 1, 1]})"))),
              "s.json:5:15: error: /objects/0: the rect has 1 texture coordinate set ('uv_rects'), but texture 'L' "
              "reads coordinate set 1");
    EXPECT_EQ(header_of(with(textures, two_sets,
                             with_object(R"({"material": "AL", "rect": [0, 0, 1, 1], "uv_rects": [[0, 0, 1, 1]]})"))),
              "s.json:5:68: error: /objects/0/uv_rects: the rect has 1 texture coordinate set ('uv_rects'), but texture "
              "'L' reads coordinate set 1");
    EXPECT_EQ(header_of(with(R"("size": "8x8")", R"("size": "8x8", "set": 4)")),
              "s.json:4:67: error: /textures/A/set: 'set' must be between 0 and 3, not 4");
}

TEST(SceneJsonErrors, MaterialsAndTheirTextures) {
    // A bad material is located in its own text, named by the object's JSON pointer.
    EXPECT_EQ(error_of(with_object(R"({"material": "A + ", "rect": [0, 0, 1, 1]})")),
              "s.json:/objects/0/material:1:4: error: expected an operand after '+'\n"
              "A + \n"
              "   ^\n");
    EXPECT_EQ(header_of(with_object(R"({"material": "AB", "rect": [0, 0, 1, 1]})")),
              "s.json:5:28: error: /objects/0/material: the material reads texture 'B', which is no scene texture "
              "(scene textures: A; or map it with \"textures\": {\"B\": \"NAME\"})");
    EXPECT_EQ(header_of(with_object(R"({"material": "AB", "textures": {"B": "C"}, "rect": [0, 0, 1, 1]})")),
              "s.json:5:52: error: /objects/0/textures/B: no scene texture 'C' (scene textures: A)");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "textures": {"B": "A"}, "rect": [0, 0, 1, 1]})")),
              "s.json:5:51: error: /objects/0/textures/B: the material does not read a texture 'B'");
    EXPECT_EQ(header_of(with(R"("textures": {"A": {"source": "checker:4", "size": "8x8"}},)", "",
                             with_object(R"({"material": "A", "rect": [0, 0, 1, 1]})"))),
              "s.json:5:28: error: /objects/0/material: the material reads texture 'A', which is no scene texture (the "
              "scene has no textures; or map it with \"textures\": {\"A\": \"NAME\"})");
}

TEST(SceneJsonErrors, Textures) {
    EXPECT_EQ(header_of(with(R"("source": "checker:4", "size": "8x8")", R"("source": "checker:4")")),
              "s.json:4:21: error: /textures/A: procedural texture 'checker:4' needs a 'size', such as \"64x64\"");
    EXPECT_EQ(header_of(with(R"("source": "checker:4")", R"("source": "checker:0")")),
              "s.json:4:32: error: /textures/A/source: checker: the square size must be a positive integer, got '0'");
    EXPECT_EQ(header_of(with(R"("source": "checker:4")", R"("source": "missing.png")")),
              "s.json:4:32: error: /textures/A/source: no such image file 'missing.png' (" + source_dir + "/missing.png)");
    EXPECT_EQ(header_of(with(R"("textures": {"A")", R"("textures": {"Ab")")),
              "s.json:4:22: error: /textures/Ab: 'Ab' is not a texture name a material can use: texture letters (A, T0) "
              "or a long name (brick, light_map) that is not a reserved word");
    EXPECT_EQ(header_of(with(R"("textures": {"A")", R"("textures": {"color")")),
              "s.json:4:25: error: /textures/color: 'color' is not a texture name a material can use: texture letters "
              "(A, T0) or a long name (brick, light_map) that is not a reserved word");
}

TEST(SceneJsonErrors, StateNeedsItsBuffer) {
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "stencil": {"function": "EQUAL"}})")),
              "s.json:5:66: error: /objects/0/stencil: 'stencil' needs a stencil buffer, but the framebuffer's "
              "'stencil_bits' is 0");
    EXPECT_EQ(header_of(with(R"("objects": [)", R"("clear": {"stencil": 1}, "objects": [)")),
              "s.json:5:24: error: /clear/stencil: 'stencil' needs a stencil buffer, but the framebuffer's 'stencil_bits' "
              "is 0");
    EXPECT_EQ(header_of(with(R"({"size": "32x16"})", R"({"size": "32x16", "depth_bits": 0})",
                             with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "depth": {"write": false}})"))),
              "s.json:5:64: error: /objects/0/depth: 'depth' needs a depth buffer, but the framebuffer's 'depth_bits' is 0");
    EXPECT_EQ(header_of(with(R"({"size": "32x16"})", R"({"size": "32x16", "stencil_bits": 8})",
                             with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "stencil": {"reference": 256}})"))),
              "s.json:5:80: error: /objects/0/stencil/reference: 'reference' must be between 0 and 255, not 256");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "blend": {"source": "ONE"}})")),
              "s.json:5:64: error: /objects/0/blend: 'blend' needs \"transparent\": true (an opaque object replaces what "
              "it covers)");
    EXPECT_EQ(header_of(with_object(R"({"material": "A", "rect": [0, 0, 1, 1], "alpha_test": {"reference": 9}})")),
              "s.json:5:69: error: /objects/0/alpha_test: missing field 'function' in the alpha test");
}

} // namespace
} // namespace passplan::scene
