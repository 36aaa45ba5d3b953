#include "runtime/reference.hpp"

#include "support/diagnostic.hpp"

#include <algorithm>
#include <cmath>

namespace passplan::runtime {

using ir::Op;
using ir::Vec4;

ir::Vec4 texel_value(const Texture& texture, int x, int y) {
    const Rgba8& texel = texture.at(x, y);
    Vec4 value{texel[0] / 255.0, texel[1] / 255.0, texel[2] / 255.0, texel[3] / 255.0};
    switch (texture.base_format) {
    case TextureFormat::Rgba: break;
    case TextureFormat::Rgb: value[3] = 1.0; break;
    case TextureFormat::Luminance: value = {value[0], value[0], value[0], 1.0}; break;
    case TextureFormat::LuminanceAlpha: value = {value[0], value[0], value[0], value[3]}; break;
    case TextureFormat::Alpha: value = {0.0, 0.0, 0.0, value[3]}; break;
    }
    return value;
}

const Texture& bound_texture(const Bindings& bindings, const std::string& name, int width, int height) {
    auto found = bindings.textures.find(name);
    if (found == bindings.textures.end())
        throw InputError("no binding for texture '" + name + "' (use --bind " + name + "=SPEC)");
    if (found->second.width != width || found->second.height != height)
        throw InputError("texture '" + name + "' is " + std::to_string(found->second.width) + "x" +
                         std::to_string(found->second.height) + ", the framebuffer " + std::to_string(width) + "x" +
                         std::to_string(height));
    return found->second;
}

static const Texture& primary_for(const Bindings& bindings, int width, int height) {
    if (!bindings.primary_color) throw InputError("no binding for the vertex colour (use --bind color=SPEC)");
    if (bindings.primary_color->width != width || bindings.primary_color->height != height)
        throw InputError("the vertex colour binding does not have the framebuffer's size");
    return *bindings.primary_color;
}

ImageF reference_exact(const ir::Graph& graph, const Bindings& bindings, int width, int height) {
    const std::vector<ir::NodeId> live = ir::live_nodes(graph);
    // Resolve the leaves once.
    std::vector<const Texture*> leaf_texture(graph.size(), nullptr);
    for (ir::NodeId id : live) {
        const ir::Node& node = graph[id];
        if (node.op == Op::Texture) leaf_texture[id] = &bound_texture(bindings, node.name, width, height);
        if (node.op == Op::PrimaryColor) leaf_texture[id] = &primary_for(bindings, width, height);
    }
    ImageF image{width, height, std::vector<double>(std::size_t(width) * std::size_t(height) * 4)};
    std::vector<Vec4> values(graph.size());
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            for (ir::NodeId id : live) {
                const ir::Node& node = graph[id];
                const Vec4& a = values[node.operands[0]];
                const Vec4& b = values[node.operands[1]];
                const Vec4& c = values[node.operands[2]];
                Vec4& out = values[id];
                switch (node.op) {
                case Op::Texture:
                case Op::PrimaryColor: out = texel_value(*leaf_texture[id], x, y); break;
                case Op::Constant: out = node.value; break;
                case Op::Add: for (int k = 0; k < 4; ++k) out[k] = a[k] + b[k]; break;
                case Op::Subtract: for (int k = 0; k < 4; ++k) out[k] = a[k] - b[k]; break;
                case Op::Multiply: for (int k = 0; k < 4; ++k) out[k] = a[k] * b[k]; break;
                case Op::Lerp: for (int k = 0; k < 4; ++k) out[k] = a[k] * (1.0 - c[k]) + b[k] * c[k]; break;
                case Op::Dot3: {
                    double d = 4.0 * ((a[0] - 0.5) * (b[0] - 0.5) + (a[1] - 0.5) * (b[1] - 0.5) + (a[2] - 0.5) * (b[2] - 0.5));
                    out = {d, d, d, d};
                    break;
                }
                case Op::Min: for (int k = 0; k < 4; ++k) out[k] = std::min(a[k], b[k]); break;
                case Op::Max: for (int k = 0; k < 4; ++k) out[k] = std::max(a[k], b[k]); break;
                case Op::Swizzle: {
                    Vec4 source = a;
                    for (int k = 0; k < 4; ++k) out[k] = source[node.pattern[k]];
                    break;
                }
                }
            }
            double* pixel = &image.rgba[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4];
            const Vec4& rgb = values[graph.output.rgb];
            const Vec4& alpha = values[graph.output.alpha];
            for (int k = 0; k < 3; ++k) pixel[k] = std::clamp(rgb[k], 0.0, 1.0);
            pixel[3] = std::clamp(alpha[3], 0.0, 1.0);
        }
    }
    return image;
}

} // namespace passplan::runtime
