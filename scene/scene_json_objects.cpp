// One object of a scene file: material (parsed here, its texture names matched to scene
// textures), geometry (explicit triangles or a rect) and fragment state.

#include "scene/scene_json_objects.hpp"

#include "compiler/compile.hpp"
#include "scene/scene_json_fields.hpp"

#include <set>

namespace passplan::scene::detail {

namespace {

// Coordinates beyond this are surely a mistake, and keep the rasterizer's arithmetic exact.
constexpr double max_coordinate = 1e6;

// The texture names a material reads (after `let` bindings are resolved).
std::set<std::string> material_texture_names(const ir::Graph& graph) {
    std::set<std::string> names;
    for (ir::NodeId id : ir::live_nodes(graph))
        if (graph[id].op == ir::Op::Texture) names.insert(graph[id].name);
    return names;
}

std::string texture_list(const Scene& scene) {
    if (scene.textures.empty()) return "the scene has no textures";
    std::string list = "scene textures: ";
    for (std::size_t i = 0; i < scene.textures.size(); ++i) list += (i ? ", " : "") + scene.textures[i].name;
    return list;
}

std::string sets_phrase(std::size_t count) {
    return std::to_string(count) + " texture coordinate set" + (count == 1 ? "" : "s");
}

class ObjectReader {
public:
    ObjectReader(const JsonDocument& document, const Scene& scene, std::size_t index)
        : document_(document), scene_(scene), index_(index),
          pointer_(json_pointer_child(json_pointer_child("", "objects"), index)),
          fields_(scene_object(document, document.root().at("objects").at(index), pointer_, "an object",
                               {"name", "material", "textures", "space", "color", "vertices", "triangles", "rect",
                                "z", "uv_rects", "cull", "front_face", "transparent", "blend", "depth", "stencil",
                                "alpha_test"})) {}

    SceneObject read() {
        SceneObject object;
        object.json_pointer = pointer_;
        object.name = fields_.string("name", "object " + std::to_string(index_));
        read_material(object);
        object.space = read_space();
        if (fields_.has("rect")) read_rect(object);
        else read_vertices(object);
        check_coordinate_sets(object);
        read_cull(object);
        object.transparent = fields_.boolean("transparent", false);
        read_blend(object);
        read_depth(object);
        read_stencil(object);
        read_alpha_test(object);
        return object;
    }

private:
    const JsonDocument& document_;
    const Scene& scene_;
    std::size_t index_;
    std::string pointer_;
    JsonObjectReader fields_;
    bool from_rect_ = false;

    void read_material(SceneObject& object) const {
        if (!fields_.has("material")) fields_.fail("missing field 'material' in an object");
        object.material = fields_.string("material", "");
        object.material_where = document_.where() + ":" + fields_.child("material");
        const ir::Graph graph = compiler::lower_source(object.material, object.material_where);
        const std::set<std::string> names = material_texture_names(graph);

        if (const Json* mapping = fields_.find("textures")) {
            const std::string mapping_pointer = fields_.child("textures");
            fields_.object_at(*mapping, mapping_pointer, "'textures'");
            for (auto it = mapping->begin(); it != mapping->end(); ++it) {
                const std::string entry_pointer = json_pointer_child(mapping_pointer, it.key());
                if (!names.contains(it.key()))
                    fields_.fail_at(entry_pointer, "the material does not read a texture '" + it.key() + "'");
                if (!it.value().is_string())
                    fields_.fail_at(entry_pointer,
                            "'" + it.key() + "' must name a scene texture, not " + json_type_phrase(it.value()));
                const std::string& target = it.value().get_ref<const std::string&>();
                if (!scene_.find_texture(target))
                    fields_.fail_at(entry_pointer, "no scene texture '" + target + "' (" + texture_list(scene_) + ")");
                object.texture_names.emplace(it.key(), target);
            }
        }
        for (const std::string& name : names) {
            auto mapped = object.texture_names.find(name);
            const std::string scene_name = mapped == object.texture_names.end() ? name : mapped->second;
            if (!scene_.find_texture(scene_name))
                fields_.fail("material", "the material reads texture '" + name + "', which is no scene texture (" +
                                             texture_list(scene_) + "; or map it with \"textures\": {\"" + name +
                                             "\": \"NAME\"})");
            object.material_textures.emplace(name, scene_name);
        }
    }

    CoordinateSpace read_space() const {
        const std::string space = fields_.string("space", "pixels");
        if (space == "pixels") return CoordinateSpace::Pixels;
        if (space == "clip") return CoordinateSpace::Clip;
        fields_.fail("space", "unknown coordinate space '" + space + "'; expected pixels or clip");
    }

    std::array<double, 4> default_colour() const {
        if (const Json* colour = fields_.find("color")) return colour_at(fields_, *colour, fields_.child("color"), "'color'");
        return {1, 1, 1, 1};
    }

    // A fixed-length array of numbers, each within ±max_coordinate.
    std::vector<double> numbers_at(const Json& value, const std::string& pointer, const std::string& what,
                                   std::size_t lowest_count, std::size_t highest_count, const std::string& shape) const {
        if (!value.is_array()) fields_.fail_at(pointer, what + " must be " + shape + ", not " + json_type_phrase(value));
        if (value.size() < lowest_count || value.size() > highest_count)
            fields_.fail_at(pointer, what + " must be " + shape + ", not an array of " + std::to_string(value.size()));
        std::vector<double> numbers;
        for (std::size_t i = 0; i < value.size(); ++i)
            numbers.push_back(fields_.number_at(value[i], json_pointer_child(pointer, i), "each coordinate",
                                        -max_coordinate, max_coordinate));
        return numbers;
    }

    void read_rect(SceneObject& object) {
        from_rect_ = true;
        for (const char* key : {"vertices", "triangles"})
            if (fields_.has(key))
                fields_.fail(key, "an object gives either 'rect' or 'vertices' and 'triangles', not both");
        const auto rect = numbers_at(fields_.required("rect"), fields_.child("rect"), "'rect'", 4, 4, "[x0, y0, x1, y1]");
        if (!(rect[0] < rect[2] && rect[1] < rect[3]))
            fields_.fail("rect", "a rect [x0, y0, x1, y1] needs x0 < x1 and y0 < y1");
        const bool pixels = object.space == CoordinateSpace::Pixels;
        const double z = pixels ? fields_.number("z", 0.0, 0.0, 1.0) : fields_.number("z", 0.0, -max_coordinate, max_coordinate);

        std::vector<std::array<double, 4>> uv_rects;
        if (const Json* list = fields_.find("uv_rects")) {
            const std::string list_pointer = fields_.child("uv_rects");
            const std::string shape = "an array of 1 to 4 [s0, t0, s1, t1]";
            if (!list->is_array()) fields_.fail_at(list_pointer, "'uv_rects' must be " + shape + ", not " + json_type_phrase(*list));
            if (list->empty() || list->size() > std::size_t(max_coordinate_sets))
                fields_.fail_at(list_pointer, "'uv_rects' must be " + shape + ", not an array of " + std::to_string(list->size()));
            for (std::size_t i = 0; i < list->size(); ++i) {
                const auto uv = numbers_at((*list)[i], json_pointer_child(list_pointer, i), "each uv rect", 4, 4, "[s0, t0, s1, t1]");
                uv_rects.push_back({uv[0], uv[1], uv[2], uv[3]});
            }
        } else {
            uv_rects.push_back({0, 0, 1, 1});
        }

        // Corners clockwise on screen from the top-left; (s0, t0) is the top-left corner's
        // texcoord, so an image appears upright. In clip space y points up, so the top is y1.
        const double top = pixels ? rect[1] : rect[3], bottom = pixels ? rect[3] : rect[1];
        const std::array<std::array<double, 2>, 4> corners{{{rect[0], top}, {rect[2], top}, {rect[2], bottom}, {rect[0], bottom}}};
        const std::array<std::array<int, 2>, 4> uv_corner{{{0, 1}, {2, 1}, {2, 3}, {0, 3}}};
        const auto colour = default_colour();
        for (std::size_t corner = 0; corner < 4; ++corner) {
            SceneVertex vertex;
            vertex.position = {corners[corner][0], corners[corner][1], z, 1.0};
            vertex.color = colour;
            for (const auto& uv : uv_rects)
                vertex.texcoords.push_back({uv[std::size_t(uv_corner[corner][0])], uv[std::size_t(uv_corner[corner][1])]});
            object.vertices.push_back(vertex);
        }
        object.triangles = {{0, 1, 2}, {0, 2, 3}};
    }

    void read_vertices(SceneObject& object) const {
        for (const char* key : {"z", "uv_rects"})
            if (fields_.has(key))
                fields_.fail(key, "'" + std::string(key) + "' belongs to a 'rect'; give it with each vertex instead");
        if (!fields_.has("vertices")) fields_.fail("missing field 'vertices' in an object (or give a 'rect')");
        if (!fields_.has("triangles")) fields_.fail("missing field 'triangles' in an object with 'vertices'");
        const Json& vertices = fields_.array("vertices", true);
        if (vertices.size() < 3)
            fields_.fail("vertices", "an object needs at least 3 vertices, not " + std::to_string(vertices.size()));
        const auto colour = default_colour();
        for (std::size_t i = 0; i < vertices.size(); ++i)
            object.vertices.push_back(read_vertex(vertices[i], json_pointer_child(fields_.child("vertices"), i),
                                                  object.space, colour));

        const Json& triangles = fields_.array("triangles", false);
        for (std::size_t i = 0; i < triangles.size(); ++i) {
            const std::string triangle_pointer = json_pointer_child(fields_.child("triangles"), i);
            const Json& triangle = triangles[i];
            const std::string shape = "each triangle must be [i, j, k] with three vertex indices";
            if (!triangle.is_array()) fields_.fail_at(triangle_pointer, shape + ", not " + json_type_phrase(triangle));
            if (triangle.size() != 3)
                fields_.fail_at(triangle_pointer, shape + ", not an array of " + std::to_string(triangle.size()));
            std::array<int, 3> indices{};
            for (std::size_t corner = 0; corner < 3; ++corner) {
                const std::string index_pointer = json_pointer_child(triangle_pointer, corner);
                const Json& index = triangle[corner];
                if (!index.is_number_integer())
                    fields_.fail_at(index_pointer, "a vertex index must be an integer, not " + json_type_phrase(index));
                const bool in_range = index.is_number_unsigned() ? index.get<std::uint64_t>() < vertices.size()
                                                                 : index.get<std::int64_t>() >= 0 &&
                                                                       std::uint64_t(index.get<std::int64_t>()) < vertices.size();
                if (!in_range)
                    fields_.fail_at(index_pointer, "vertex index " + index.dump() + " is out of range: the object has " +
                                                          std::to_string(vertices.size()) + " vertices (0.." +
                                                          std::to_string(vertices.size() - 1) + ")");
                indices[corner] = int(index.get<std::int64_t>());
            }
            object.triangles.push_back(indices);
        }
    }

    SceneVertex read_vertex(const Json& value, const std::string& pointer, CoordinateSpace space,
                            const std::array<double, 4>& colour) const {
        const JsonObjectReader fields =
            scene_object(document_, value, pointer, "a vertex", {"position", "color", "uv"});
        SceneVertex vertex;
        const auto position = numbers_at(fields.required("position"), fields.child("position"), "'position'", 2, 4,
                                         "[x, y], [x, y, z] or [x, y, z, w]");
        for (std::size_t i = 0; i < position.size(); ++i) vertex.position[i] = position[i];
        if (space == CoordinateSpace::Pixels) {
            if (position.size() > 2 && !(position[2] >= 0.0 && position[2] <= 1.0))
                fields_.fail_at(json_pointer_child(fields.child("position"), 2),
                        "z of a pixel-space position is window depth and must be between 0 and 1, not " +
                            fields.required("position")[2].dump());
            if (position.size() > 3 && !(position[3] > 0.0))
                fields_.fail_at(json_pointer_child(fields.child("position"), 3),
                        "w of a pixel-space position must be positive, not " + fields.required("position")[3].dump());
        }
        vertex.color = colour;
        if (const Json* own = fields.find("color")) vertex.color = colour_at(fields_, *own, fields.child("color"), "'color'");
        if (const Json* uv = fields.find("uv")) {
            const std::string uv_pointer = fields.child("uv");
            const std::string shape = "[s, t] or an array of 1 to 4 [s, t] (one per coordinate set)";
            if (uv->is_array() && !uv->empty() && (*uv)[0].is_number()) {
                const auto st = numbers_at(*uv, uv_pointer, "'uv'", 2, 2, shape);
                vertex.texcoords.push_back({st[0], st[1]});
            } else {
                if (!uv->is_array()) fields_.fail_at(uv_pointer, "'uv' must be " + shape + ", not " + json_type_phrase(*uv));
                if (uv->empty() || uv->size() > std::size_t(max_coordinate_sets))
                    fields_.fail_at(uv_pointer, "'uv' must be " + shape + ", not an array of " + std::to_string(uv->size()));
                for (std::size_t set = 0; set < uv->size(); ++set) {
                    const auto st = numbers_at((*uv)[set], json_pointer_child(uv_pointer, set), "each coordinate set", 2, 2, "[s, t]");
                    vertex.texcoords.push_back({st[0], st[1]});
                }
            }
        }
        return vertex;
    }

    // Every vertex carries the coordinate set of every texture the material reads.
    void check_coordinate_sets(const SceneObject& object) const {
        for (const auto& [material_name, scene_name] : object.material_textures) {
            const SceneTexture& texture = *scene_.find_texture(scene_name);
            const std::string reads = "texture '" + scene_name + "'" +
                                      (material_name != scene_name ? " (the material's '" + material_name + "')" : "") +
                                      " reads coordinate set " + std::to_string(texture.coordinate_set);
            for (std::size_t i = 0; i < object.vertices.size(); ++i) {
                const std::size_t sets = object.vertices[i].texcoords.size();
                if (sets > std::size_t(texture.coordinate_set)) continue;
                if (from_rect_)
                    fields_.fail_at(fields_.has("uv_rects") ? fields_.child("uv_rects") : pointer_,
                            "the rect has " + sets_phrase(sets) + " ('uv_rects'), but " + reads);
                fields_.fail_at(json_pointer_child(fields_.child("vertices"), i),
                        "vertex " + std::to_string(i) + " has " + sets_phrase(sets) + ", but " + reads);
            }
        }
    }

    void read_cull(SceneObject& object) const {
        object.cull.mode = fields_.name("cull", raster::CullMode::None, raster::cull_mode_names(), "cull mode");
        object.cull.front_face =
            fields_.name("front_face", raster::FrontFace::Ccw, raster::front_face_names(), "winding");
    }

    void read_blend(SceneObject& object) const {
        if (!object.transparent) {
            if (fields_.has("blend"))
                fields_.fail("blend", "'blend' needs \"transparent\": true (an opaque object replaces what it covers)");
            return;
        }
        object.blend.enabled = true;
        object.blend.source_rgb = BlendFactor::SrcAlpha;
        object.blend.destination_rgb = BlendFactor::OneMinusSrcAlpha;
        if (fields_.has("blend")) {
            const JsonObjectReader blend = fields_.object("blend", "the blend state",
                                                          {"source", "destination", "source_alpha", "destination_alpha",
                                                           "equation", "equation_alpha", "constant"});
            object.blend.source_rgb = enumerator(blend, "source", object.blend.source_rgb);
            object.blend.destination_rgb = enumerator(blend, "destination", object.blend.destination_rgb);
            object.blend.source_alpha = enumerator(blend, "source_alpha", object.blend.source_rgb);
            object.blend.destination_alpha = enumerator(blend, "destination_alpha", object.blend.destination_rgb);
            object.blend.equation_rgb = enumerator(blend, "equation", BlendEquation::Add);
            object.blend.equation_alpha = enumerator(blend, "equation_alpha", object.blend.equation_rgb);
            if (const Json* constant = blend.find("constant"))
                object.blend.constant = colour8_at(fields_, *constant, blend.child("constant"), "'constant'");
            for (const char* key : {"destination", "destination_alpha"})
                if (blend.has(key) && enumerator(blend, key, BlendFactor::Zero) == BlendFactor::SrcAlphaSaturate)
                    blend.fail(key, "SRC_ALPHA_SATURATE is a source factor only");
        } else {
            object.blend.source_alpha = object.blend.source_rgb;
            object.blend.destination_alpha = object.blend.destination_rgb;
        }
    }

    void read_depth(SceneObject& object) const {
        object.depth.enabled = scene_.depth_bits > 0;
        object.depth.write = !object.transparent;
        if (!fields_.has("depth")) return;
        if (scene_.depth_bits == 0)
            fields_.fail("depth", "'depth' needs a depth buffer, but the framebuffer's 'depth_bits' is 0");
        const JsonObjectReader depth =
            fields_.object("depth", "the depth state", {"enabled", "function", "write", "offset_factor", "offset_units"});
        object.depth.enabled = depth.boolean("enabled", true);
        object.depth.function = enumerator(depth, "function", object.depth.function);
        object.depth.write = depth.boolean("write", object.depth.write);
        object.depth.offset_factor = depth.number("offset_factor", 0.0, -max_coordinate, max_coordinate);
        object.depth.offset_units = depth.number("offset_units", 0.0, -max_coordinate, max_coordinate);
    }

    void read_stencil(SceneObject& object) const {
        if (!fields_.has("stencil")) return;
        if (scene_.stencil_bits == 0)
            fields_.fail("stencil", "'stencil' needs a stencil buffer, but the framebuffer's 'stencil_bits' is 0");
        const JsonObjectReader stencil =
            fields_.object("stencil", "the stencil state",
                           {"enabled", "function", "reference", "value_mask", "write_mask", "fail", "depth_fail",
                            "depth_pass"});
        auto& state = object.stencil;
        state.enabled = stencil.boolean("enabled", true);
        state.function = enumerator(stencil, "function", state.function);
        state.reference = std::uint32_t(stencil.integer("reference", 0, 0, (1 << scene_.stencil_bits) - 1));
        state.value_mask = std::uint32_t(stencil.integer("value_mask", state.value_mask, 0, 0xFFFFFFFFll));
        state.write_mask = std::uint32_t(stencil.integer("write_mask", state.write_mask, 0, 0xFFFFFFFFll));
        state.fail = enumerator(stencil, "fail", state.fail);
        state.depth_fail = enumerator(stencil, "depth_fail", state.depth_fail);
        state.depth_pass = enumerator(stencil, "depth_pass", state.depth_pass);
    }

    void read_alpha_test(SceneObject& object) const {
        if (!fields_.has("alpha_test")) return;
        const JsonObjectReader alpha_test =
            fields_.object("alpha_test", "the alpha test", {"enabled", "function", "reference"});
        if (!alpha_test.has("function")) alpha_test.fail("missing field 'function' in the alpha test");
        object.alpha_test.enabled = alpha_test.boolean("enabled", true);
        object.alpha_test.function = enumerator(alpha_test, "function", CompareFunction::Always);
        object.alpha_test.reference = std::uint8_t(alpha_test.integer("reference", 0, 0, 255));
    }
};

} // namespace

SceneObject read_scene_object(const JsonDocument& document, const Scene& scene, std::size_t index) {
    return ObjectReader(document, scene, index).read();
}

} // namespace passplan::scene::detail
