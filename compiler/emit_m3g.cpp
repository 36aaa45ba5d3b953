#include "compiler/emit_m3g.hpp"

#include "compiler/emit_support.hpp"

#include "support/diagnostic.hpp"
#include "support/identifier.hpp"

#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

namespace passplan::plan {
namespace {

// Java's keywords and literals, and the names the emitted method uses for its own locals.
bool is_reserved_java_word(const std::string& name) {
    static const std::set<std::string> words = {
        "abstract", "assert", "boolean", "break", "byte", "case", "catch", "char", "class", "const", "continue",
        "default", "do", "double", "else", "enum", "extends", "final", "finally", "float", "for", "goto", "if",
        "implements", "import", "instanceof", "int", "interface", "long", "native", "new", "package", "private",
        "protected", "public", "return", "short", "static", "strictfp", "super", "switch", "synchronized", "this",
        "throw", "throws", "transient", "try", "void", "volatile", "while", "true", "false", "null", "var", "yield",
        "record", "sealed", "permits", "_",
        // locals and members of the emitted class
        "steps", "appearance", "compositing", "fog", "background", "texture", "Step", "DITHER"};
    return words.count(name) > 0;
}

// 0xAARRGGBB (or 0xRRGGBB) as a Java int literal; hex literals may set the sign bit.
std::string argb_literal(std::uint32_t value) {
    char text[16];
    std::snprintf(text, sizeof text, "0x%08X", value);
    return text;
}

std::uint32_t argb(const Rgba8& colour) {
    return std::uint32_t(colour[3]) << 24 | std::uint32_t(colour[0]) << 16 | std::uint32_t(colour[1]) << 8 | colour[2];
}

std::uint32_t rgb(const Rgba8& colour) { return argb(colour) & 0xFFFFFFu; }

const char* texture_function(TexEnvMode mode) {
    switch (mode) {
    case TexEnvMode::Replace: return "Texture2D.FUNC_REPLACE";
    case TexEnvMode::Modulate: return "Texture2D.FUNC_MODULATE";
    case TexEnvMode::Decal: return "Texture2D.FUNC_DECAL";
    case TexEnvMode::Blend: return "Texture2D.FUNC_BLEND";
    case TexEnvMode::Add: return "Texture2D.FUNC_ADD";
    case TexEnvMode::Combine: break;
    }
    return nullptr;
}

// Image2D's name of a base format.
const char* m3g_image_format(TextureFormat format) {
    switch (format) {
    case TextureFormat::Alpha: return "ALPHA";
    case TextureFormat::Luminance: return "LUMINANCE";
    case TextureFormat::LuminanceAlpha: return "LUMINANCE_ALPHA";
    case TextureFormat::Rgb: return "RGB";
    case TextureFormat::Rgba: break;
    }
    return "RGBA";
}

// The CompositingMode preset of one (source, destination) pair, or null.
const char* blend_preset(BlendFactor source, BlendFactor destination) {
    using F = BlendFactor;
    static const std::map<std::pair<F, F>, const char*> presets = {
        {{F::One, F::Zero}, "CompositingMode.REPLACE"},
        {{F::SrcAlpha, F::OneMinusSrcAlpha}, "CompositingMode.ALPHA"},
        {{F::SrcAlpha, F::One}, "CompositingMode.ALPHA_ADD"},
        {{F::Zero, F::SrcColor}, "CompositingMode.MODULATE"},
        {{F::DstColor, F::SrcColor}, "CompositingMode.MODULATE_X2"},
    };
    auto found = presets.find({source, destination});
    return found == presets.end() ? nullptr : found->second;
}

class JavaWriter {
public:
    JavaWriter(const Plan& plan, std::string class_name) : plan_(plan), class_(std::move(class_name)) {}

    std::string write() {
        if (!is_identifier(class_) || is_reserved_java_word(class_))
            throw InputError("'" + class_ + "' is not a Java identifier, so it cannot name the emitted class");
        IdentifierNames names(is_reserved_java_word);
        for (const auto& texture : plan_.textures) parameter_[texture] = names.add(texture);
        std::string body;
        int number = 0, emitted = 0, passes = 0;
        for (const auto& step : plan_.steps) {
            ++number;
            if (const auto* pass = std::get_if<Pass>(&step)) body += pass_step(*pass, number, ++passes, emitted++);
            else if (std::holds_alternative<Copy>(step))
                fail(number, "is a copy to a temporary, which M3G plans cannot make (compile for a target without temporaries)");
            else if (auto text = clear_step(std::get<Clear>(step), number, emitted); !text.empty()) {
                body += text;
                ++emitted;
            }
        }
        return preamble() + "    public static Step[] steps(" + parameters() + ") {\n" + "        Step[] steps = new Step[" +
               std::to_string(emitted) + "];\n" + body + "        return steps;\n    }\n}\n";
    }

private:
    const Plan& plan_;
    std::string class_;
    std::map<std::string, std::string> parameter_; // input → parameter name
    std::optional<bool> dither_;                   // every pass's, once one is seen
    std::set<std::string> imports_ = {"Appearance", "Background", "CompositingMode", "Image2D", "Texture2D"};

    [[noreturn]] static void fail(int step, const std::string& what) {
        throw InputError("step " + std::to_string(step) + " " + what + "; the M3G emitter writes M3G 1.1 calls");
    }

    std::string parameters() const {
        std::string text;
        for (const auto& texture : plan_.textures) text += (text.empty() ? "Image2D " : ", Image2D ") + parameter_.at(texture);
        return text;
    }

    std::string preamble() const {
        PlanSummary summary = summarize(plan_);
        std::string text;
        text += "/* " + comment_text(plan_.expression.empty() ? "(no expression)" : plan_.expression, SourceLanguage::Java) + "\n";
        text += " * passplan plan for target " + comment_text(plan_.target.empty() ? "-" : plan_.target, SourceLanguage::Java) +
                ", " + std::string(info(plan_.framebuffer).name) + " framebuffer: " +
                counted(summary.passes, "pass", "passes") + ", " + counted(summary.stages, "texture stage", "texture stages") +
                ".\n";
        text += " *\n"
                " * steps() returns the plan's steps in order. For a pass, render (immediate mode) one quad\n"
                " * covering the viewport at window depth step.windowDepth, with texture coordinates 0..1\n"
                " * across it on every texture unit, using step.appearance. When step.vertexColor is false\n"
                " * the quad has no colour array and its VertexBuffer's default colour is step.defaultColor;\n"
                " * when true its vertex colours are the `color` input. For a clear, call\n"
                " * Graphics3D.clear(step.clear). Inputs are Image2D images of power-of-two size, RGBA\n"
                " * unless listed here:\n";
        bool any = false;
        for (const auto& [name, format] : plan_.texture_formats) {
            text += " *   " + comment_text(name, SourceLanguage::Java) + ": Image2D." + m3g_image_format(format) + "\n";
            any = true;
        }
        if (!any) text += " *   (none)\n";
        if (uses_fog(plan_))
            text += " * Where a pass fogs, the quad's vertices lie at the fog coordinate c as their eye distance.\n";
        text += " */\n";
        for (const auto& name : imports_) text += "import javax.microedition.m3g." + name + ";\n";
        text += "\npublic final class " + class_ + " {\n";
        text += "    /** Whether the plan dithers: bind the target with the Graphics3D.DITHER hint. */\n";
        text += std::string("    public static final boolean DITHER = ") + (dither_.value_or(false) ? "true" : "false") + ";\n\n";
        text += "    /** A pass (appearance) or a clear (background). */\n"
                "    public static final class Step {\n"
                "        public final Appearance appearance;\n"
                "        public final Background clear;\n"
                "        public final boolean vertexColor;\n"
                "        public final int defaultColor;\n"
                "        public final float windowDepth;\n\n"
                "        Step(Appearance appearance, Background clear, boolean vertexColor, int defaultColor, float windowDepth) {\n"
                "            this.appearance = appearance;\n"
                "            this.clear = clear;\n"
                "            this.vertexColor = vertexColor;\n"
                "            this.defaultColor = defaultColor;\n"
                "            this.windowDepth = windowDepth;\n"
                "        }\n"
                "    }\n\n";
        text += "    private " + class_ + "() {}\n\n";
        text += "    private static Texture2D texture(Image2D image, int function) {\n"
                "        Texture2D texture = new Texture2D(image);\n"
                "        texture.setBlending(function);\n"
                "        texture.setFiltering(Texture2D.FILTER_BASE_LEVEL, Texture2D.FILTER_NEAREST);\n"
                "        texture.setWrapping(Texture2D.WRAP_CLAMP, Texture2D.WRAP_CLAMP);\n"
                "        return texture;\n"
                "    }\n\n";
        return text;
    }

    // Step `number` of the plan, its pass `pass_number`, element `index` of the array.
    std::string pass_step(const Pass& pass, int number, int pass_number, int index) {
        if (pass.stencil.enabled) fail(number, "tests stencil, which M3G has not");
        if (pass.scissor) fail(number, "has a scissor rectangle, which M3G's CompositingMode has not");
        if (pass.logic_op) fail(number, "uses a logic op, which M3G has not");
        if (dither_ && *dither_ != pass.dither)
            fail(number, std::string(pass.dither ? "dithers" : "does not dither") +
                             " unlike an earlier pass, but M3G dithers a whole render target or none of it");
        dither_ = pass.dither;
        const auto& mask = pass.color_mask;
        if (mask[0] != mask[1] || mask[0] != mask[2])
            fail(number, "writes only some of red, green and blue, but M3G's colour write enable covers all three");

        std::string text = "        // pass " + std::to_string(pass_number) + " -> framebuffer: " + comment_text(pass.result, SourceLanguage::Java) + "\n";
        text += "        {\n            Appearance appearance = new Appearance();\n";
        for (std::size_t unit = 0; unit < pass.stages.size(); ++unit) text += texture_stage(pass.stages[unit], int(unit), number);
        text += "            CompositingMode compositing = new CompositingMode();\n";
        text += "            compositing.setBlending(" + std::string(preset(pass.blend, number)) + ");\n";
        text += alpha_threshold(pass.alpha_test, number);
        text += depth(pass.depth, number);
        if (!mask[0]) text += "            compositing.setColorWriteEnable(false);\n";
        if (!mask[3]) text += "            compositing.setAlphaWriteEnable(false);\n";
        text += "            appearance.setCompositingMode(compositing);\n";
        if (pass.fog) text += fog(*pass.fog, number);
        // Without a constant the quad carries `color`, where the plan has one; else GL's and
        // M3G's default colour, white.
        const std::string vertex_color = !pass.primary_color && plan_.uses_primary_color ? "true" : "false";
        const std::string colour = pass.primary_color ? argb_literal(argb(*pass.primary_color)) : "0xFFFFFFFF";
        text += "            steps[" + std::to_string(index) + "] = new Step(appearance, null, " + vertex_color + ", " + colour +
                ", " + float_literal(pass.depth.quad_depth) + ");\n        }\n";
        return text;
    }

    std::string texture_stage(const TextureStage& stage, int unit, int number) {
        const char* function = texture_function(stage.mode);
        if (!function) fail(number, "combines unit " + std::to_string(unit) + " with GL_COMBINE, which M3G's Texture2D has not");
        if (stage.texture.empty()) fail(number, "runs unit " + std::to_string(unit) + " without a texture, which M3G cannot");
        auto found = parameter_.find(stage.texture);
        if (found == parameter_.end())
            fail(number, "reads texture '" + stage.texture + "', which the plan does not list in 'textures'");
        const std::string made = "texture(" + found->second + ", " + function + ")";
        if (stage.mode != TexEnvMode::Blend)
            return "            appearance.setTexture(" + std::to_string(unit) + ", " + made + ");\n";
        // setBlendColor takes 0xRRGGBB: the classic BLEND mode never reads the constant's alpha.
        return "            {\n                Texture2D texture = " + made + ";\n" +
               "                texture.setBlendColor(" + argb_literal(rgb(stage.constant)) + ");\n" +
               "                appearance.setTexture(" + std::to_string(unit) + ", texture);\n            }\n";
    }

    static const char* preset(const BlendState& blend, int number) {
        if (!blend.enabled) return "CompositingMode.REPLACE";
        if (blend.equation_rgb != BlendEquation::Add || blend.equation_alpha != BlendEquation::Add)
            fail(number, "blends by " + std::string(name_of(blend.equation_rgb == BlendEquation::Add ? blend.equation_alpha
                                                                                                      : blend.equation_rgb)) +
                             ", but M3G's presets only add");
        const char* preset = blend_preset(blend.source_rgb, blend.destination_rgb);
        if (!preset || blend.source_alpha != blend.source_rgb || blend.destination_alpha != blend.destination_rgb)
            fail(number, "blends by (" + std::string(name_of(blend.source_rgb)) + ", " +
                             std::string(name_of(blend.destination_rgb)) +
                             (blend.source_alpha != blend.source_rgb || blend.destination_alpha != blend.destination_rgb
                                  ? ") for RGB and (" + std::string(name_of(blend.source_alpha)) + ", " +
                                        std::string(name_of(blend.destination_alpha)) + ") for alpha"
                                  : ")") +
                             ", which is none of M3G's presets REPLACE, ALPHA, ALPHA_ADD, MODULATE, MODULATE_X2");
        return preset;
    }

    // M3G discards fragments whose alpha is below the threshold (GEQUAL), and threshold 0 keeps all.
    static std::string alpha_threshold(const AlphaTest& test, int number) {
        if (!test.enabled || test.function == CompareFunction::Always) return "";
        if (test.function != CompareFunction::Gequal)
            fail(number, "tests alpha by " + std::string(name_of(test.function)) + ", but M3G's alpha threshold is GEQUAL");
        if (test.reference == 0) return "";
        return "            compositing.setAlphaThreshold(" + std::to_string(test.reference) + " / 255.0f);\n";
    }

    // M3G's depth test is LEQUAL when enabled; disabled, it passes and still writes (M3G
    // implementations on GL set DepthFunc(ALWAYS)), so a pass without a depth test writes none.
    static std::string depth(const DepthState& depth, int number) {
        bool test = false, write = false;
        if (depth.enabled) {
            if (depth.function != CompareFunction::Lequal && depth.function != CompareFunction::Always)
                fail(number, "tests depth by " + std::string(name_of(depth.function)) + ", but M3G's depth test is LEQUAL");
            test = depth.function == CompareFunction::Lequal;
            write = depth.write;
        }
        std::string text;
        if (!test) text += "            compositing.setDepthTestEnable(false);\n";
        if (!write) text += "            compositing.setDepthWriteEnable(false);\n";
        if (depth.enabled && (depth.offset_factor != 0.0 || depth.offset_units != 0.0))
            text += "            compositing.setDepthOffset(" + float_literal(depth.offset_factor) + ", " +
                    float_literal(depth.offset_units) + ");\n";
        return text;
    }

    std::string fog(const FogState& fog, int number) {
        if (fog.mode == FogMode::Exp2) fail(number, "fogs by EXP2, but M3G's Fog is LINEAR or EXPONENTIAL");
        imports_.insert("Fog");
        std::string text = "            Fog fog = new Fog();\n";
        if (fog.mode == FogMode::Linear)
            text += "            fog.setMode(Fog.LINEAR);\n            fog.setLinear(" + float_literal(fog.start) + ", " +
                    float_literal(fog.end) + ");\n";
        else
            text += "            fog.setMode(Fog.EXPONENTIAL);\n            fog.setDensity(" + float_literal(fog.density) +
                    ");\n";
        text += "            fog.setColor(" + argb_literal(rgb(fog.color)) + ");\n";
        return text + "            appearance.setFog(fog);\n";
    }

    // A clear of colour and of depth to 1 is a Background; one that clears nothing is left out.
    std::string clear_step(const Clear& clear, int number, int index) {
        if (clear.stencil) fail(number, "clears stencil, which M3G has not");
        if (clear.depth && *clear.depth != 1.0) fail(number, "clears depth to other than 1, which M3G's Background cannot");
        if (!clear.color && !clear.depth) return "";
        std::string text = "        // clear\n        {\n            Background background = new Background();\n";
        if (clear.color) text += "            background.setColor(" + argb_literal(argb(*clear.color)) + ");\n";
        else text += "            background.setColorClearEnable(false);\n";
        if (!clear.depth) text += "            background.setDepthClearEnable(false);\n";
        return text + "            steps[" + std::to_string(index) + "] = new Step(null, background, false, 0xFFFFFFFF, 0.0f);\n" +
               "        }\n";
    }

};

} // namespace

std::string emit_m3g(const Plan& plan, const std::string& class_name) { return JavaWriter(plan, class_name).write(); }

std::string m3g_class_name_for(const std::string& output_path) {
    const std::filesystem::path path(output_path);
    const std::string stem = path.stem().string();
    if (path.extension() == ".java" && is_identifier(stem) && !is_reserved_java_word(stem)) return stem;
    return "PassplanPlan";
}

} // namespace passplan::plan
