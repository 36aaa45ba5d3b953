#include "runtime/reference.hpp"

#include "compiler/base_format.hpp"
#include "compiler/evaluate.hpp"
#include "runtime/binding_check.hpp"
#include "runtime/fog.hpp"
#include "support/diagnostic.hpp"

#include <algorithm>
#include <cmath>

namespace passplan::runtime {

using ir::Op;
using ir::Vec4;

ir::Vec4 texel_value(const Texture& texture, int x, int y) {
    const Rgba8& texel = texture.at(x, y);
    const Vec4 value{texel[0] / 255.0, texel[1] / 255.0, texel[2] / 255.0, texel[3] / 255.0};
    return texel_as_read(texture.base_format, value, 0.0, 1.0);
}

const Texture& bound_texture(const Bindings& bindings, const std::string& name, int width, int height) {
    auto found = bindings.textures.find(name);
    if (found == bindings.textures.end())
        throw InputError(unbound_input_message(name));
    if (found->second.width != width || found->second.height != height)
        throw InputError("texture '" + name + "' is " + std::to_string(found->second.width) + "x" +
                         std::to_string(found->second.height) + ", the framebuffer " + std::to_string(width) + "x" +
                         std::to_string(height));
    return found->second;
}

static const Texture& primary_for(const Bindings& bindings, int width, int height) {
    if (!bindings.primary_color) throw InputError(unbound_input_message(primary_color_name));
    if (bindings.primary_color->width != width || bindings.primary_color->height != height)
        throw InputError("the vertex colour binding does not have the framebuffer's size");
    return *bindings.primary_color;
}

const plan::FogState* output_fog(const plan::Plan& plan) {
    for (const plan::Step& step : plan.steps)
        if (const auto* pass = std::get_if<plan::Pass>(&step); pass && pass->fog) return &*pass->fog;
    return nullptr;
}

double fog_coordinate_at(const Bindings& bindings, int width, int height, int x, int y) {
    if (!bindings.fog_coordinate) throw InputError(unbound_input_message(fog_coordinate_name));
    const Texture& image = *bindings.fog_coordinate;
    if (image.width == 1 && image.height == 1) return image.texels.front()[0] / 255.0;
    if (image.width != width || image.height != height)
        throw InputError("the fog coordinate binding does not have the framebuffer's size");
    return image.at(x, y)[0] / 255.0;
}

void fog_exact_rows(ImageF& image, const plan::FogState& fog, const Bindings& bindings, int width, int height,
                    int row_begin) {
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < width; ++x) {
            const double f = fog_factor(fog, fog_coordinate_at(bindings, width, height, x, row_begin + y));
            double* pixel = &image.rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
            for (int channel = 0; channel < 3; ++channel)
                pixel[channel] = fog_blend(f, pixel[channel], fog.color[std::size_t(channel)] / 255.0);
        }
}

ImageF reference_exact(const ir::Graph& graph, const Bindings& bindings, int width, int height) {
    return reference_exact_rows(graph, bindings, width, height, 0, height);
}

ImageF reference_exact_rows(const ir::Graph& graph, const Bindings& bindings, int width, int height, int row_begin,
                            int row_end) {
    ir::Evaluator evaluator(graph);
    // Resolve the leaves once.
    std::vector<const Texture*> leaf_texture;
    for (ir::NodeId id : evaluator.leaves()) {
        const ir::Node& node = graph[id];
        leaf_texture.push_back(node.op == Op::Texture ? &bound_texture(bindings, node.name, width, height)
                                                      : &primary_for(bindings, width, height));
    }
    ImageF image{width, row_end - row_begin, std::vector<double>(std::size_t(width) * std::size_t(row_end - row_begin) * 4)};
    std::vector<Vec4> leaf_values(leaf_texture.size());
    for (int y = row_begin; y < row_end; ++y) {
        for (int x = 0; x < width; ++x) {
            for (std::size_t leaf = 0; leaf < leaf_texture.size(); ++leaf)
                leaf_values[leaf] = texel_value(*leaf_texture[leaf], x, y);
            const Vec4 value = evaluator.evaluate(leaf_values);
            std::copy(value.begin(), value.end(),
                      &image.rgba[(std::size_t(y - row_begin) * std::size_t(width) + std::size_t(x)) * 4]);
        }
    }
    return image;
}

} // namespace passplan::runtime
