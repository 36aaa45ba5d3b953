#include "compiler/emit_c.hpp"

#include "compiler/emit_support.hpp"

#include "support/diagnostic.hpp"
#include "support/identifier.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

namespace passplan::plan {
namespace {

// --- C spelling --------------------------------------------------------------------------

bool is_reserved_word(const std::string& name) {
    static const std::set<std::string> words = {
        "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else", "enum",
        "extern", "float", "for", "goto", "if", "inline", "int", "long", "register", "restrict", "return",
        "short", "signed", "sizeof", "static", "struct", "switch", "typedef", "union", "unsigned", "void",
        "volatile", "while", "_Bool", "_Complex", "_Imaginary"};
    return words.count(name) > 0;
}

std::string unorm_literal(std::uint8_t value) { return std::to_string(value) + " / 255.0f"; }

std::string hex_literal(std::uint32_t value) {
    char text[16];
    std::snprintf(text, sizeof text, "0x%xu", value);
    return text;
}

std::string gl(std::string_view name) { return "GL_" + std::string(name); }

std::string gl_boolean(bool value) { return value ? "GL_TRUE" : "GL_FALSE"; }

std::string source_enum(const CombineArgument& argument) {
    if (argument.source == CombineSource::TextureUnit) return "GL_TEXTURE" + std::to_string(argument.unit);
    return gl(name_of(argument.source));
}

std::string equation_enum(BlendEquation equation) {
    switch (equation) {
    case BlendEquation::Add: return "GL_FUNC_ADD_OES";
    case BlendEquation::Subtract: return "GL_FUNC_SUBTRACT_OES";
    case BlendEquation::ReverseSubtract: return "GL_FUNC_REVERSE_SUBTRACT_OES";
    case BlendEquation::Min: return "GL_MIN_EXT";
    case BlendEquation::Max: return "GL_MAX_EXT";
    }
    return "GL_FUNC_ADD_OES";
}

std::string stencil_op_enum(StencilOp op) {
    if (op == StencilOp::IncrWrap) return "GL_INCR_WRAP_OES"; // OES_stencil_wrap
    if (op == StencilOp::DecrWrap) return "GL_DECR_WRAP_OES";
    return gl(name_of(op));
}

bool reads_constant(const Combiner& combiner) {
    for (int i = 0; i < combine_argument_count(combiner.function); ++i)
        if (combiner.arguments[std::size_t(i)].source == CombineSource::Constant) return true;
    return false;
}

// The extension entry points the emitter may call, with their pointer types: libGLESv1_CM
// does not export them, so the emitted C looks them up through eglGetProcAddress.
const std::map<std::string, std::string>& extension_entry_points() {
    static const std::map<std::string, std::string> points = {
        {"glBlendEquationOES", "PFNGLBLENDEQUATIONOESPROC"},
        {"glBlendEquationSeparateOES", "PFNGLBLENDEQUATIONSEPARATEOESPROC"},
        {"glBlendFuncSeparateOES", "PFNGLBLENDFUNCSEPARATEOESPROC"},
    };
    return points;
}

// --- GL calls with state tracking --------------------------------------------------------

// Remembers the value each piece of GL state was last given, so that a call is written only
// when the state changes. State never set by the function is unknown and always written.
class GlCalls {
public:
    explicit GlCalls(std::string& out) : out_(out) {
        known_["blend equation"] = "FUNC_ADD FUNC_ADD"; // GL's initial state (documented)
    }

    void line(const std::string& text) { out_ += "    " + text + "\n"; }

    // Writes `call` when `key` did not already hold `value`; true when it did.
    bool set(const std::string& key, const std::string& value, const std::string& call) {
        if (!changes(key, value)) return false;
        line(call);
        return true;
    }
    bool set(const std::string& key, const std::string& call) { return set(key, call, call); }
    bool set(const std::string& key, const std::string& value, const std::vector<std::string>& calls) {
        if (!changes(key, value)) return false;
        for (const auto& call : calls) line(call);
        return true;
    }

    void enable(const std::string& capability, bool on) {
        set(capability, (on ? "glEnable(" : "glDisable(") + capability + ");");
    }

    // Texture-unit state: selects the unit first when it is not the active one.
    void unit_set(int unit, const std::string& key, const std::string& value, const std::vector<std::string>& calls) {
        if (!changes("unit " + std::to_string(unit) + " " + key, value)) return;
        activate(unit);
        for (const auto& call : calls) line(call);
    }
    void unit_set(int unit, const std::string& key, const std::string& call) { unit_set(unit, key, call, {call}); }

    // draw_quad may select another unit (for its texture coordinates, say).
    void forget_active_unit() { active_unit_ = -1; }

    void activate(int unit) {
        if (active_unit_ == unit) return;
        line("glActiveTexture(GL_TEXTURE" + std::to_string(unit) + ");");
        active_unit_ = unit;
    }

private:
    bool changes(const std::string& key, const std::string& value) {
        auto [slot, inserted] = known_.try_emplace(key, value);
        if (!inserted && slot->second == value) return false;
        slot->second = value;
        return true;
    }

    std::string& out_;
    std::map<std::string, std::string> known_;
    int active_unit_ = -1;
};

class CWriter {
public:
    CWriter(const Plan& plan, std::string function_name) : plan_(plan), function_(std::move(function_name)) {}

    std::string write() {
        check_supported();
        name_members();
        std::string body;
        GlCalls calls(body);
        int passes = 0, copies = 0;
        for (const auto& step : plan_.steps) {
            if (!body.empty()) body += "\n";
            if (const auto* pass = std::get_if<Pass>(&step)) write_pass(calls, *pass, ++passes);
            else if (const auto* copy = std::get_if<Copy>(&step)) write_copy(calls, *copy, ++copies);
            else write_clear(calls, std::get<Clear>(step));
        }
        std::string text = preamble();
        text += "void " + function_ + "(const struct " + function_ + "_textures *textures, GLsizei width, GLsizei height,\n" +
                std::string(function_.size() + 6, ' ') + function_ + "_quad_fn draw_quad, void *user_data)\n{\n";
        std::string unused;
        if (!entry_points_.empty()) unused += "    " + function_ + "_load_entry_points();\n";
        if (copies == 0) unused += "    (void)width;\n    (void)height;\n";
        if (passes == 0) unused += "    (void)draw_quad;\n    (void)user_data;\n";
        if (!reads_textures_) unused += "    (void)textures;\n";
        if (!unused.empty() && !body.empty()) unused += "\n";
        return text + unused + body + "}\n";
    }

private:
    const Plan& plan_;
    std::string function_;
    std::map<std::string, std::string> member_; // texture or temporary → struct member
    std::string no_texture_member_;             // for units that read no texture
    std::vector<std::pair<std::string, std::string>> temporaries_; // member, format
    int max_units_ = 0;
    bool reads_textures_ = false;
    std::set<std::string> entry_points_; // extension entry points the body calls

    // The name the body calls an extension entry point by: a pointer loaded at the start.
    std::string extension_call(const std::string& name) const { return function_ + "_" + name; }

    void check_supported() const {
        if (!is_identifier(function_) || is_reserved_word(function_))
            throw InputError("'" + function_ + "' is not a C identifier, so it cannot name the emitted function");
        int number = 0;
        for (const auto& step : plan_.steps) {
            const auto* pass = std::get_if<Pass>(&step);
            if (!pass) continue;
            ++number;
            const BlendState& blend = pass->blend;
            for (BlendFactor factor : {blend.source_rgb, blend.destination_rgb, blend.source_alpha, blend.destination_alpha})
                if (blend.enabled && is_constant_blend_factor(factor))
                    throw InputError("pass " + std::to_string(number) + " blends with " + std::string(name_of(factor)) +
                                     ", but GL ES 1.1 has no constant blend colour; the C emitter writes GL ES 1.1 calls");
        }
    }

    void name_members() {
        IdentifierNames names(is_reserved_word);
        for (const TextureMember& member : texture_members(plan_)) {
            switch (member.kind) {
            case TextureMember::Kind::Input: member_[member.name] = names.add(member.name); break;
            case TextureMember::Kind::Temporary:
                member_[member.name] = names.add(member.name);
                temporaries_.emplace_back(member_[member.name], gl(name_of(member.format)));
                break;
            case TextureMember::Kind::AnyTexture: no_texture_member_ = names.add("no_texture"); break;
            }
        }
        for (const auto& step : plan_.steps) {
            if (std::holds_alternative<Copy>(step)) reads_textures_ = true;
            if (const auto* pass = std::get_if<Pass>(&step)) {
                max_units_ = std::max(max_units_, int(pass->stages.size()));
                if (!pass->stages.empty()) reads_textures_ = true;
            }
        }
    }

    std::string member_of(const std::string& texture) const {
        if (texture.empty()) return no_texture_member_;
        auto found = member_.find(texture);
        if (found == member_.end())
            throw InputError("the plan reads texture '" + texture +
                             "', which it neither lists in 'textures' nor writes by a copy");
        return found->second;
    }

    std::string preamble() const {
        PlanSummary summary = summarize(plan_);
        std::string text;
        text += "/* " + comment_text(plan_.expression.empty() ? "(no expression)" : plan_.expression) + "\n";
        text += " * passplan plan for target " + comment_text(plan_.target.empty() ? "-" : plan_.target) + ", " +
                std::string(info(plan_.framebuffer).name) + " framebuffer: " +
                counted(summary.passes, "pass", "passes") + ", " + counted(summary.copies, "copy", "copies") + ", " +
                counted(summary.stages, "texture stage", "texture stages") + ".\n";
        text += " *\n"
                " * The caller provides the textures below and draw_quad, which draws one quad covering the\n"
                " * width x height viewport at window depth window_z, with texture coordinates (0..1 across\n"
                " * the quad) on units 0 .. texture_units-1. When vertex_color is GL_TRUE the quad carries the\n"
                " * bound colour input as its vertex colour; when GL_FALSE it must use the current colour\n"
                " * (the pass has just set it with glColor4ub), so no colour array may be enabled.\n"
                " * draw_quad may change the active texture unit but no other GL state.\n";
        if (uses_fog(plan_))
            text += " * With GL_FOG on, the quad's vertices lie at the caller's fog coordinate c as their eye\n"
                    " * distance (eye z = -c), at window depth window_z all the same.\n";
        text += " * Entry state: GL's defaults for what the plan does not set (blend equation FUNC_ADD,\n"
                " * texturing off on units the plan does not use). The function leaves the state of its last step.\n"
                " */\n";
        if (!entry_points_.empty()) text += "#include <EGL/egl.h>\n";
        text += "#include <GLES/gl.h>\n#include <GLES/glext.h>\n\n";
        if (!entry_points_.empty()) {
            text += "/* Extension entry points: libGLESv1_CM does not export them, so they are looked up once\n"
                    " * through eglGetProcAddress (link with -lGLESv1_CM -lEGL). */\n";
            for (const std::string& name : entry_points_)
                text += "static " + extension_entry_points().at(name) + " " + extension_call(name) + ";\n";
            text += "\nstatic void " + function_ + "_load_entry_points(void)\n{\n";
            for (const std::string& name : entry_points_)
                text += "    if (!" + extension_call(name) + ")\n        " + extension_call(name) + " = (" +
                        extension_entry_points().at(name) + ")eglGetProcAddress(\"" + name + "\");\n";
            text += "}\n\n";
        }
        text += "/* Inputs are complete GL_TEXTURE_2D textures (a single-level texture needs a non-mipmap\n"
                " * GL_TEXTURE_MIN_FILTER, or its unit does nothing). Temporaries are allocated by the caller,\n"
                " * at least width x height, in the format noted; the copies fill them. */\n";
        text += "struct " + function_ + "_textures {\n";
        bool any = false;
        for (const auto& texture : plan_.textures) {
            const std::string& member = member_.at(texture);
            std::string note = member != texture ? comment_text(texture) : "";
            if (auto format = plan_.texture_formats.find(texture); format != plan_.texture_formats.end())
                note += (note.empty() ? "" : ", ") + std::string("a ") + gl(name_of(format->second)) + " texture";
            text += "    GLuint " + member + ";" + (note.empty() ? "" : " /* " + note + " */") + "\n";
            any = true;
        }
        for (const auto& [member, format] : temporaries_) {
            text += "    GLuint " + member + "; /* temporary, " + format + " */\n";
            any = true;
        }
        if (!no_texture_member_.empty()) {
            text += "    GLuint " + no_texture_member_ +
                    "; /* any complete texture: bound to units that combine without reading one */\n";
            any = true;
        }
        if (!any) text += "    GLuint unused; /* this plan reads no texture */\n";
        text += "};\n\n";
        text += "typedef void (*" + function_ +
                "_quad_fn)(GLfloat window_z, GLint texture_units, GLboolean vertex_color, void *user_data);\n\n";
        return text;
    }

    void write_stage(GlCalls& calls, const TextureStage& stage, int unit) {
        calls.unit_set(unit, "binding", "glBindTexture(GL_TEXTURE_2D, textures->" + member_of(stage.texture) + ");");
        calls.unit_set(unit, "enable", "glEnable(GL_TEXTURE_2D);");
        const std::string env = "glTexEnvi(GL_TEXTURE_ENV, ";
        calls.unit_set(unit, "mode", env + "GL_TEXTURE_ENV_MODE, " + gl(name_of(stage.mode)) + ");");
        bool uses_constant = stage.mode == TexEnvMode::Blend;
        if (stage.mode == TexEnvMode::Combine) {
            write_combiner(calls, stage.rgb, unit, "RGB");
            uses_constant = reads_constant(stage.rgb);
            if (stage.rgb.function != CombineFunction::Dot3Rgba) {
                write_combiner(calls, stage.alpha, unit, "ALPHA");
                uses_constant = uses_constant || reads_constant(stage.alpha);
            } else {
                // DOT3_RGBA overrides alpha; drivers that scale it by ALPHA_SCALE (Mesa) must scale
                // it as RGB for alpha to be the RGB result.
                calls.unit_set(unit, "ALPHA_SCALE",
                               "glTexEnvf(GL_TEXTURE_ENV, GL_ALPHA_SCALE, " + float_literal(stage.rgb.scale) + ");");
            }
        }
        if (uses_constant) {
            std::string values;
            for (std::size_t i = 0; i < 4; ++i) values += (i ? ", " : "") + unorm_literal(stage.constant[i]);
            calls.unit_set(unit, "constant", values,
                           {"{",
                            "    static const GLfloat constant[4] = {" + values + "};",
                            "    glTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, constant);",
                            "}"});
        }
    }

    void write_combiner(GlCalls& calls, const Combiner& combiner, int unit, const std::string& channel) {
        const std::string env = "glTexEnvi(GL_TEXTURE_ENV, ";
        calls.unit_set(unit, "COMBINE_" + channel,
                       env + "GL_COMBINE_" + channel + ", " + gl(name_of(combiner.function)) + ");");
        for (int i = 0; i < combine_argument_count(combiner.function); ++i) {
            const CombineArgument& argument = combiner.arguments[std::size_t(i)];
            std::string index = std::to_string(i);
            calls.unit_set(unit, "SRC" + index + "_" + channel,
                           env + "GL_SRC" + index + "_" + channel + ", " + source_enum(argument) + ");");
            calls.unit_set(unit, "OPERAND" + index + "_" + channel,
                           env + "GL_OPERAND" + index + "_" + channel + ", " + gl(name_of(argument.operand)) + ");");
        }
        calls.unit_set(unit, channel + "_SCALE",
                       "glTexEnvf(GL_TEXTURE_ENV, GL_" + channel + "_SCALE, " + float_literal(combiner.scale) + ");");
    }

    void write_blend(GlCalls& calls, const BlendState& blend) {
        calls.enable("GL_BLEND", blend.enabled);
        if (!blend.enabled) return;
        std::string factors = std::string(name_of(blend.source_rgb)) + " " + std::string(name_of(blend.destination_rgb)) +
                              " " + std::string(name_of(blend.source_alpha)) + " " +
                              std::string(name_of(blend.destination_alpha));
        if (blend.source_rgb == blend.source_alpha && blend.destination_rgb == blend.destination_alpha)
            calls.set("blend factors", factors,
                      "glBlendFunc(" + gl(name_of(blend.source_rgb)) + ", " + gl(name_of(blend.destination_rgb)) + ");");
        else
            if (calls.set("blend factors", factors,
                          extension_call("glBlendFuncSeparateOES") + "(" + gl(name_of(blend.source_rgb)) + ", " +
                              gl(name_of(blend.destination_rgb)) + ", " + gl(name_of(blend.source_alpha)) + ", " +
                              gl(name_of(blend.destination_alpha)) + ");"))
                entry_points_.insert("glBlendFuncSeparateOES");
        std::string equations = std::string(name_of(blend.equation_rgb)) + " " + std::string(name_of(blend.equation_alpha));
        if (blend.equation_rgb == blend.equation_alpha) {
            if (calls.set("blend equation", equations,
                          extension_call("glBlendEquationOES") + "(" + equation_enum(blend.equation_rgb) + ");"))
                entry_points_.insert("glBlendEquationOES");
        } else if (calls.set("blend equation", equations,
                             extension_call("glBlendEquationSeparateOES") + "(" + equation_enum(blend.equation_rgb) + ", " +
                                 equation_enum(blend.equation_alpha) + ");")) {
            entry_points_.insert("glBlendEquationSeparateOES");
        }
    }

    void write_tests(GlCalls& calls, const Pass& pass) {
        calls.enable("GL_SCISSOR_TEST", pass.scissor.has_value());
        if (pass.scissor)
            calls.set("scissor", "glScissor(" + std::to_string(pass.scissor->x) + ", " + std::to_string(pass.scissor->y) +
                                     ", " + std::to_string(pass.scissor->width) + ", " +
                                     std::to_string(pass.scissor->height) + ");");
        calls.enable("GL_ALPHA_TEST", pass.alpha_test.enabled);
        if (pass.alpha_test.enabled)
            calls.set("alpha func", "glAlphaFunc(" + gl(name_of(pass.alpha_test.function)) + ", " +
                                        unorm_literal(pass.alpha_test.reference) + ");");
        const StencilState& stencil = pass.stencil;
        calls.enable("GL_STENCIL_TEST", stencil.enabled);
        if (stencil.enabled) {
            std::string reference = stencil.reference <= 0x7FFFFFFFu ? std::to_string(stencil.reference)
                                                                     : "(GLint)" + hex_literal(stencil.reference);
            calls.set("stencil func", "glStencilFunc(" + gl(name_of(stencil.function)) + ", " + reference + ", " +
                                          hex_literal(stencil.value_mask) + ");");
            calls.set("stencil op", "glStencilOp(" + stencil_op_enum(stencil.fail) + ", " +
                                        stencil_op_enum(stencil.depth_fail) + ", " + stencil_op_enum(stencil.depth_pass) +
                                        ");");
            calls.set("stencil mask", "glStencilMask(" + hex_literal(stencil.write_mask) + ");");
        }
        const DepthState& depth = pass.depth;
        calls.enable("GL_DEPTH_TEST", depth.enabled);
        if (depth.enabled) {
            calls.set("depth func", "glDepthFunc(" + gl(name_of(depth.function)) + ");");
            calls.set("depth mask", "glDepthMask(" + gl_boolean(depth.write) + ");");
            bool offset = depth.offset_factor != 0.0 || depth.offset_units != 0.0;
            calls.enable("GL_POLYGON_OFFSET_FILL", offset);
            if (offset)
                calls.set("polygon offset", "glPolygonOffset(" + float_literal(depth.offset_factor) + ", " +
                                                float_literal(depth.offset_units) + ");");
        }
    }

    // Only plans with fog touch it, so that the C of every other plan stays as it was.
    void write_fog(GlCalls& calls, const Pass& pass) {
        calls.enable("GL_FOG", pass.fog.has_value());
        if (!pass.fog) return;
        const FogState& fog = *pass.fog;
        calls.set("fog mode", "glFogf(GL_FOG_MODE, (GLfloat)" + gl(name_of(fog.mode)) + ");");
        if (fog.mode == FogMode::Linear) {
            calls.set("fog start", "glFogf(GL_FOG_START, " + float_literal(fog.start) + ");");
            calls.set("fog end", "glFogf(GL_FOG_END, " + float_literal(fog.end) + ");");
        } else {
            calls.set("fog density", "glFogf(GL_FOG_DENSITY, " + float_literal(fog.density) + ");");
        }
        std::string values;
        for (std::size_t i = 0; i < 4; ++i) values += (i ? ", " : "") + unorm_literal(fog.color[i]);
        calls.set("fog colour", values,
                  {"{", "    static const GLfloat fog_color[4] = {" + values + "};", "    glFogfv(GL_FOG_COLOR, fog_color);",
                   "}"});
    }

    void set_color_mask(GlCalls& calls, const std::array<bool, 4>& mask) {
        calls.set("color mask", "glColorMask(" + gl_boolean(mask[0]) + ", " + gl_boolean(mask[1]) + ", " +
                                    gl_boolean(mask[2]) + ", " + gl_boolean(mask[3]) + ");");
    }

    void write_pass(GlCalls& calls, const Pass& pass, int number) {
        calls.line("/* pass " + std::to_string(number) + " -> framebuffer: " + comment_text(pass.result) + " */");
        for (std::size_t unit = 0; unit < pass.stages.size(); ++unit) write_stage(calls, pass.stages[unit], int(unit));
        for (int unit = int(pass.stages.size()); unit < max_units_; ++unit)
            calls.unit_set(unit, "enable", "glDisable(GL_TEXTURE_2D);");
        if (pass.primary_color) {
            const Rgba8& colour = *pass.primary_color;
            calls.line("glColor4ub(" + std::to_string(colour[0]) + ", " + std::to_string(colour[1]) + ", " +
                       std::to_string(colour[2]) + ", " + std::to_string(colour[3]) + ");");
        }
        write_tests(calls, pass);
        if (uses_fog(plan_)) write_fog(calls, pass);
        calls.enable("GL_COLOR_LOGIC_OP", pass.logic_op.has_value());
        if (pass.logic_op) calls.set("logic op", "glLogicOp(" + gl(name_of(*pass.logic_op)) + ");");
        write_blend(calls, pass.blend);
        calls.enable("GL_DITHER", pass.dither);
        set_color_mask(calls, pass.color_mask);
        calls.line("draw_quad(" + float_literal(pass.depth.quad_depth) + ", " + std::to_string(pass.stages.size()) +
                   ", " + gl_boolean(!pass.primary_color) + ", user_data);");
        calls.forget_active_unit();
    }

    void write_copy(GlCalls& calls, const Copy& copy, int number) {
        calls.line("/* copy " + std::to_string(number) + " -> " + comment_text(copy.temporary) + " (" +
                   gl(name_of(copy.format)) + "): " + comment_text(copy.result) + " */");
        calls.activate(0);
        calls.unit_set(0, "binding", "glBindTexture(GL_TEXTURE_2D, textures->" + member_of(copy.temporary) + ");");
        calls.line("glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 0, 0, width, height);");
    }

    // A clear writes every pixel and channel it clears: full masks, no scissor, no dithering.
    void write_clear(GlCalls& calls, const Clear& clear) {
        calls.line("/* clear */");
        std::vector<std::string> buffers;
        if (clear.color || clear.depth || clear.stencil) calls.enable("GL_SCISSOR_TEST", false);
        // GL dithers a clear when GL_DITHER is on, as it is by default; a plan's clears are not.
        if (clear.color) calls.enable("GL_DITHER", false);
        if (clear.color) {
            set_color_mask(calls, {true, true, true, true});
            const Rgba8& colour = *clear.color;
            calls.line("glClearColor(" + unorm_literal(colour[0]) + ", " + unorm_literal(colour[1]) + ", " +
                       unorm_literal(colour[2]) + ", " + unorm_literal(colour[3]) + ");");
            buffers.push_back("GL_COLOR_BUFFER_BIT");
        }
        if (clear.depth) {
            calls.set("depth mask", "glDepthMask(GL_TRUE);");
            calls.line("glClearDepthf(" + float_literal(*clear.depth) + ");");
            buffers.push_back("GL_DEPTH_BUFFER_BIT");
        }
        if (clear.stencil) {
            calls.set("stencil mask", "glStencilMask(0xffffffffu);");
            calls.line("glClearStencil(" + std::to_string(std::int32_t(*clear.stencil)) + ");");
            buffers.push_back("GL_STENCIL_BUFFER_BIT");
        }
        if (buffers.empty()) return;
        std::string mask;
        for (const auto& buffer : buffers) mask += (mask.empty() ? "" : " | ") + buffer;
        calls.line("glClear(" + mask + ");");
    }
};

} // namespace

std::vector<TextureMember> texture_members(const Plan& plan) {
    std::vector<TextureMember> members;
    std::set<std::string> named(plan.textures.begin(), plan.textures.end());
    for (const auto& texture : plan.textures) members.push_back({TextureMember::Kind::Input, texture, TextureFormat::Rgba});
    bool any_texture = false;
    for (const auto& step : plan.steps) {
        if (const auto* copy = std::get_if<Copy>(&step)) {
            if (named.insert(copy->temporary).second)
                members.push_back({TextureMember::Kind::Temporary, copy->temporary, copy->format});
        } else if (const auto* pass = std::get_if<Pass>(&step)) {
            for (const auto& stage : pass->stages) any_texture = any_texture || stage.texture.empty();
        }
    }
    if (any_texture) members.push_back({TextureMember::Kind::AnyTexture, "", TextureFormat::Rgba});
    return members;
}

std::string emit_c(const Plan& plan, std::string function_name) {
    return CWriter(plan, std::move(function_name)).write();
}

} // namespace passplan::plan
