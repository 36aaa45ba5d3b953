#include "gl/execute.hpp"

#include "compiler/base_format.hpp"
#include "compiler/pixel_format.hpp"
#include "runtime/binding_check.hpp"
#include "support/diagnostic.hpp"

#include <GLES/gl.h>
#include <GLES/glext.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace passplan::gl {

namespace {

using plan::Clear;
using plan::Copy;
using plan::Pass;
using plan::Plan;
using plan::Rgba8;

bool is_power_of_two(int n) { return n > 0 && (n & (n - 1)) == 0; }

// The renderbuffer format of a framebuffer format, and the extension it needs (or none).
struct ColorStorage {
    GLenum internal_format;
    const char* extension;
};

std::optional<ColorStorage> color_storage(PixelFormat format) {
    switch (format) {
    case PixelFormat::Rgba8888: return ColorStorage{GL_RGBA8_OES, "GL_OES_rgb8_rgba8"};
    case PixelFormat::Rgb888: return ColorStorage{GL_RGB8_OES, "GL_OES_rgb8_rgba8"};
    case PixelFormat::Rgb565: return ColorStorage{GL_RGB565_OES, nullptr};
    case PixelFormat::Rgba4444: return ColorStorage{GL_RGBA4_OES, nullptr};
    case PixelFormat::Rgba5551: return ColorStorage{GL_RGB5_A1_OES, nullptr};
    default: return std::nullopt;
    }
}

// Every enumerator of compiler/gl_enums.hpp is its GL value (FUNC_ADD_OES, MIN_EXT,
// INCR_WRAP_OES included), so state is passed as GLenum(value); a crossbar source is
// TEXTURE0 + its unit.
static_assert(GLenum(BlendEquation::Min) == GL_MIN_EXT && GLenum(BlendEquation::ReverseSubtract) == GL_FUNC_REVERSE_SUBTRACT_OES);
static_assert(GLenum(StencilOp::IncrWrap) == GL_INCR_WRAP_OES && GLenum(StencilOp::DecrWrap) == GL_DECR_WRAP_OES);
static_assert(GLenum(CombineSource::TextureUnit) == GL_TEXTURE0);

GLenum source_enum(const plan::CombineArgument& argument) {
    if (argument.source == CombineSource::TextureUnit) return GLenum(GL_TEXTURE0 + argument.unit);
    return GLenum(argument.source);
}

// Texels in the layout glTexImage2D reads for `base_format`, rows bottom-up (window order)
// or, with top_row_first, as the image stores them.
std::vector<std::uint8_t> upload_bytes(const runtime::Texture& texture, TextureFormat base_format, bool top_row_first) {
    const int components = base_format == TextureFormat::Rgba             ? 4
                           : base_format == TextureFormat::Rgb            ? 3
                           : base_format == TextureFormat::LuminanceAlpha ? 2
                                                                          : 1;
    std::vector<std::uint8_t> bytes;
    bytes.reserve(std::size_t(texture.width) * std::size_t(texture.height) * std::size_t(components));
    for (int index = 0; index < texture.height; ++index) {
        const int row = top_row_first ? index : texture.height - 1 - index;
        for (int x = 0; x < texture.width; ++x) {
            const Rgba8& texel = texture.at(x, row);
            switch (base_format) {
            case TextureFormat::Rgba: bytes.insert(bytes.end(), texel.begin(), texel.end()); break;
            case TextureFormat::Rgb: bytes.insert(bytes.end(), texel.begin(), texel.begin() + 3); break;
            case TextureFormat::LuminanceAlpha: bytes.insert(bytes.end(), {texel[0], texel[3]}); break;
            case TextureFormat::Luminance: bytes.push_back(texel[0]); break;
            case TextureFormat::Alpha: bytes.push_back(texel[3]); break;
            }
        }
    }
    return bytes;
}

GLint filter_enum(raster::SampleFilter filter) {
    switch (filter) {
    case raster::SampleFilter::Nearest: return GL_NEAREST;
    case raster::SampleFilter::Linear: return GL_LINEAR;
    case raster::SampleFilter::NearestMipmapNearest: return GL_NEAREST_MIPMAP_NEAREST;
    case raster::SampleFilter::LinearMipmapNearest: return GL_LINEAR_MIPMAP_NEAREST;
    case raster::SampleFilter::NearestMipmapLinear: return GL_NEAREST_MIPMAP_LINEAR;
    case raster::SampleFilter::LinearMipmapLinear: return GL_LINEAR_MIPMAP_LINEAR;
    }
    return GL_NEAREST;
}

GLint wrap_enum(raster::WrapMode wrap) { return wrap == raster::WrapMode::Repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE; }

bool is_uniform(const runtime::Texture& texture) {
    return std::all_of(texture.texels.begin(), texture.texels.end(),
                       [&](const Rgba8& texel) { return texel == texture.texels.front(); });
}

class Executor {
public:
    Executor(Device& device, const Plan& plan, const runtime::Bindings& bindings, int width, int height,
             std::optional<bool> dither_override, const SceneGeometry* geometry = nullptr)
        : device_(device), plan_(plan), bindings_(bindings), width_(width), height_(height),
          dither_override_(dither_override), units_enabled_(device.info().texture_units), geometry_(geometry) {}

    GlRun run() {
        return execute([&] {
            std::size_t number = 0;
            for (const plan::Step& step : plan_.steps) {
                ++number;
                if (scratch_framebuffer_)
                    bind_framebuffer_(GL_FRAMEBUFFER_OES,
                                      geometry_->into_scratch.contains(number - 1) ? scratch_framebuffer_ : framebuffer_);
                if (const auto* pass = std::get_if<Pass>(&step)) draw(*pass, number - 1);
                else if (const auto* copy = std::get_if<Copy>(&step)) copy_to(*copy);
                else clear(std::get<Clear>(step));
                check_error("step " + std::to_string(number));
                // Each step's result is stored in the framebuffer's format before the next step
                // reads it: softpipe keeps blended tiles in float until it flushes them.
                glFinish();
            }
        });
    }

    // The plan run by `body` on the same framebuffer and inputs, from GL's default state for
    // what the emitted C does not set.
    GlRun run_hosted(const HostedBody& body) {
        return execute([&] {
            HostedContext context;
            glActiveTexture(GL_TEXTURE0);
            for (const plan::Step& step : plan_.steps) {
                const auto* copy = std::get_if<Copy>(&step);
                if (!copy || textures_.count(copy->temporary)) continue;
                textures_[copy->temporary] = new_texture();
                temporaries_made_.insert(copy->temporary);
                const GLenum format = GLenum(copy->format);
                glTexImage2D(GL_TEXTURE_2D, 0, GLint(format), width_, height_, 0, format, GL_UNSIGNED_BYTE, nullptr);
            }
            for (const auto& [name, texture] : textures_) context.textures[name] = texture;
            context.any_texture = white_;
            context.draw_quad = &Executor::hosted_draw_quad;
            context.user_data = this;
            for (int unit = 0; unit < device_.info().texture_units; ++unit) {
                glActiveTexture(GLenum(GL_TEXTURE0 + unit));
                glDisable(GL_TEXTURE_2D);
            }
            glActiveTexture(GL_TEXTURE0);
            if (blend_equation_) blend_equation_(GL_FUNC_ADD_OES);
            glDisable(GL_FOG);
            check_error("the set-up of the hosted plan");
            body(context);
            check_error("the hosted plan");
        });
    }

private:
    template <class Steps> GlRun execute(const Steps& steps) {
        check_supported();
        load_entry_points();
        make_framebuffer();
        if (geometry_ && !geometry_->into_scratch.empty()) make_scratch_framebuffer();
        upload_inputs();
        const auto start = std::chrono::steady_clock::now();
        steps();
        if (scratch_framebuffer_) bind_framebuffer_(GL_FRAMEBUFFER_OES, framebuffer_);
        glFinish();
        GlRun result;
        result.execute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        result.framebuffer = read_back();
        result.extensions_used = extensions_needed(plan_);
        release();
        return result;
    }

    Device& device_;
    const Plan& plan_;
    const runtime::Bindings& bindings_;
    int width_, height_;
    std::optional<bool> dither_override_;
    // Units that may have texturing enabled: at first every unit, since an earlier run on the
    // same context may have left any of them on.
    int units_enabled_;
    const SceneGeometry* geometry_;

    PFNGLGENFRAMEBUFFERSOESPROC gen_framebuffers_ = nullptr;
    PFNGLBINDFRAMEBUFFEROESPROC bind_framebuffer_ = nullptr;
    PFNGLDELETEFRAMEBUFFERSOESPROC delete_framebuffers_ = nullptr;
    PFNGLGENRENDERBUFFERSOESPROC gen_renderbuffers_ = nullptr;
    PFNGLBINDRENDERBUFFEROESPROC bind_renderbuffer_ = nullptr;
    PFNGLDELETERENDERBUFFERSOESPROC delete_renderbuffers_ = nullptr;
    PFNGLRENDERBUFFERSTORAGEOESPROC renderbuffer_storage_ = nullptr;
    PFNGLFRAMEBUFFERRENDERBUFFEROESPROC framebuffer_renderbuffer_ = nullptr;
    PFNGLCHECKFRAMEBUFFERSTATUSOESPROC check_framebuffer_status_ = nullptr;
    PFNGLBLENDFUNCSEPARATEOESPROC blend_func_separate_ = nullptr;
    PFNGLBLENDEQUATIONOESPROC blend_equation_ = nullptr;
    PFNGLBLENDEQUATIONSEPARATEOESPROC blend_equation_separate_ = nullptr;

    GLuint framebuffer_ = 0;
    GLuint scratch_framebuffer_ = 0; // 0: none
    GLuint depth_renderbuffer_ = 0, stencil_renderbuffer_ = 0; // 0: none; one name when packed
    std::vector<GLuint> renderbuffers_;
    std::map<std::string, GLuint> textures_; // inputs and temporaries
    std::set<std::string> temporaries_made_;
    GLuint white_ = 0; // bound to units that combine without reading a texture

    [[noreturn]] void refuse(const std::string& why) const {
        throw InputError("the GL device (" + device_.info().renderer + ") cannot run this plan: " + why);
    }

    void check_supported() const {
        const DeviceInfo& info = device_.info();
        for (const std::string& extension : extensions_needed(plan_))
            if (!info.has(extension)) refuse("it needs " + extension + ", which the driver does not offer");
        if (!color_storage(plan_.framebuffer))
            refuse("it has no " + std::string(info_of_format().name) +
                   " framebuffer (rgba8888, rgb888, rgb565, rgba4444 and rgba5551 render to a framebuffer object)");
        if (width_ > info.max_texture_size || height_ > info.max_texture_size)
            refuse(std::to_string(width_) + "x" + std::to_string(height_) + " is larger than its textures (" +
                   std::to_string(info.max_texture_size) + ")");
        std::size_t number = 0;
        for (const plan::Step& step : plan_.steps) {
            ++number;
            const auto* pass = std::get_if<Pass>(&step);
            if (!pass) continue;
            if (int(pass->stages.size()) > info.texture_units)
                refuse("step " + std::to_string(number) + " uses " + std::to_string(pass->stages.size()) +
                       " texture units, and the device has " + std::to_string(info.texture_units));
            const plan::BlendState& blend = pass->blend;
            for (BlendFactor factor : {blend.source_rgb, blend.destination_rgb, blend.source_alpha, blend.destination_alpha})
                if (blend.enabled && is_constant_blend_factor(factor))
                    refuse("step " + std::to_string(number) + " blends with " + std::string(name_of(factor)) +
                           ", and GL ES 1.1 has no constant blend colour");
            for (BlendFactor factor : {blend.destination_rgb, blend.destination_alpha})
                if (blend.enabled && factor == BlendFactor::SrcAlphaSaturate)
                    refuse("step " + std::to_string(number) +
                           " has SRC_ALPHA_SATURATE as a destination factor, which GL ES 1.1 allows only as a source factor");
        }
    }

    const PixelFormatInfo& info_of_format() const { return info(plan_.framebuffer); }

    template <class Function>
    void load(Function& function, const char* name) {
        function = reinterpret_cast<Function>(device_.entry_point(name));
    }

    void load_entry_points() {
        load(gen_framebuffers_, "glGenFramebuffersOES");
        load(bind_framebuffer_, "glBindFramebufferOES");
        load(delete_framebuffers_, "glDeleteFramebuffersOES");
        load(gen_renderbuffers_, "glGenRenderbuffersOES");
        load(bind_renderbuffer_, "glBindRenderbufferOES");
        load(delete_renderbuffers_, "glDeleteRenderbuffersOES");
        load(renderbuffer_storage_, "glRenderbufferStorageOES");
        load(framebuffer_renderbuffer_, "glFramebufferRenderbufferOES");
        load(check_framebuffer_status_, "glCheckFramebufferStatusOES");
        const DeviceInfo& info = device_.info();
        if (info.has("GL_OES_blend_func_separate")) load(blend_func_separate_, "glBlendFuncSeparateOES");
        if (info.has("GL_OES_blend_subtract")) load(blend_equation_, "glBlendEquationOES");
        if (info.has("GL_OES_blend_equation_separate")) load(blend_equation_separate_, "glBlendEquationSeparateOES");
    }

    GLuint renderbuffer(GLenum internal_format, GLenum attachment) {
        GLuint name = 0;
        gen_renderbuffers_(1, &name);
        bind_renderbuffer_(GL_RENDERBUFFER_OES, name);
        renderbuffer_storage_(GL_RENDERBUFFER_OES, internal_format, width_, height_);
        framebuffer_renderbuffer_(GL_FRAMEBUFFER_OES, attachment, GL_RENDERBUFFER_OES, name);
        renderbuffers_.push_back(name);
        return name;
    }

    void make_framebuffer() {
        gen_framebuffers_(1, &framebuffer_);
        bind_framebuffer_(GL_FRAMEBUFFER_OES, framebuffer_);
        renderbuffer(color_storage(plan_.framebuffer)->internal_format, GL_COLOR_ATTACHMENT0_OES);
        if (plan_.depth_bits > 0 && plan_.stencil_bits > 0) {
            const GLuint both = renderbuffer(GL_DEPTH24_STENCIL8_OES, GL_DEPTH_ATTACHMENT_OES);
            framebuffer_renderbuffer_(GL_FRAMEBUFFER_OES, GL_STENCIL_ATTACHMENT_OES, GL_RENDERBUFFER_OES, both);
            depth_renderbuffer_ = stencil_renderbuffer_ = both;
        } else if (plan_.depth_bits > 0) {
            depth_renderbuffer_ = renderbuffer(plan_.depth_bits == 24 ? GL_DEPTH_COMPONENT24_OES : GL_DEPTH_COMPONENT16_OES,
                                               GL_DEPTH_ATTACHMENT_OES);
        } else if (plan_.stencil_bits > 0) {
            stencil_renderbuffer_ = renderbuffer(GL_STENCIL_INDEX8_OES, GL_STENCIL_ATTACHMENT_OES);
        }
        const GLenum status = check_framebuffer_status_(GL_FRAMEBUFFER_OES);
        if (status != GL_FRAMEBUFFER_COMPLETE_OES)
            refuse("its framebuffer object is incomplete (status 0x" + hex(status) + ")");
        glViewport(0, 0, width_, height_);
        glMatrixMode(GL_PROJECTION);
        glLoadIdentity();
        glMatrixMode(GL_MODELVIEW);
        glLoadIdentity();
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        // The emulator's framebuffer starts at colour 0, depth 1 (the largest code), stencil 0.
        glDisable(GL_SCISSOR_TEST);
        glDisable(GL_DITHER);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glDepthMask(GL_TRUE);
        glStencilMask(0xFFFFFFFFu);
        glClearColor(0, 0, 0, 0);
        glClearDepthf(1.0f);
        glClearStencil(0);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
        check_error("the framebuffer's set-up");
    }

    // The scratch framebuffer: its own colour buffer, the framebuffer's depth and stencil.
    void make_scratch_framebuffer() {
        gen_framebuffers_(1, &scratch_framebuffer_);
        bind_framebuffer_(GL_FRAMEBUFFER_OES, scratch_framebuffer_);
        renderbuffer(color_storage(plan_.framebuffer)->internal_format, GL_COLOR_ATTACHMENT0_OES);
        if (depth_renderbuffer_)
            framebuffer_renderbuffer_(GL_FRAMEBUFFER_OES, GL_DEPTH_ATTACHMENT_OES, GL_RENDERBUFFER_OES, depth_renderbuffer_);
        if (stencil_renderbuffer_)
            framebuffer_renderbuffer_(GL_FRAMEBUFFER_OES, GL_STENCIL_ATTACHMENT_OES, GL_RENDERBUFFER_OES,
                                      stencil_renderbuffer_);
        const GLenum status = check_framebuffer_status_(GL_FRAMEBUFFER_OES);
        if (status != GL_FRAMEBUFFER_COMPLETE_OES)
            refuse("its scratch framebuffer object is incomplete (status 0x" + hex(status) + ")");
        glClearColor(0, 0, 0, 0);
        glClear(GL_COLOR_BUFFER_BIT);
        bind_framebuffer_(GL_FRAMEBUFFER_OES, framebuffer_);
        check_error("the scratch framebuffer's set-up");
    }

    static std::string hex(unsigned value) {
        char text[16];
        std::snprintf(text, sizeof text, "%04x", value);
        return text;
    }

    GLuint new_texture() {
        GLuint name = 0;
        glGenTextures(1, &name);
        glBindTexture(GL_TEXTURE_2D, name);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        return name;
    }

    void upload_inputs() {
        glActiveTexture(GL_TEXTURE0);
        for (const std::string& name : plan_.textures) {
            const auto found = bindings_.textures.find(name);
            if (found == bindings_.textures.end()) throw InputError("no binding for texture '" + name + "'");
            const runtime::Texture& texture = found->second;
            // Uploaded in the base format the plan binds it as (Plan::texture_formats).
            const TextureFormat base_format = runtime::planned_base_format(plan_, name, texture);
            if (!geometry_ && (texture.width != width_ || texture.height != height_))
                throw InputError("texture '" + name + "' is " + std::to_string(texture.width) + "x" +
                                 std::to_string(texture.height) + ", not the framebuffer's size");
            // A plan's quad has t = 0 at the bottom, window row 0; a scene's coordinates put
            // t = 0 at the texture's first, top row.
            const std::vector<std::uint8_t> bytes = upload_bytes(texture, base_format, geometry_ != nullptr);
            textures_[name] = new_texture();
            const TextureSampling* sampling = nullptr;
            if (geometry_)
                if (const auto found = geometry_->sampling.find(name); found != geometry_->sampling.end())
                    sampling = &found->second;
            if (sampling) {
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter_enum(sampling->sampler.min_filter));
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter_enum(sampling->sampler.mag_filter));
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap_enum(sampling->sampler.wrap_s));
                glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap_enum(sampling->sampler.wrap_t));
            }
            const GLenum format = GLenum(base_format);
            glTexImage2D(GL_TEXTURE_2D, 0, GLint(format), texture.width, texture.height, 0, format, GL_UNSIGNED_BYTE,
                         bytes.data());
            // The levels the scene gives or passplan generated, not GL_GENERATE_MIPMAP's: the
            // device samples the emulator's own levels.
            if (!sampling) continue;
            GLint level = 0;
            for (const runtime::Texture& mipmap : sampling->mipmaps) {
                const std::vector<std::uint8_t> level_bytes = upload_bytes(mipmap, base_format, true);
                glTexImage2D(GL_TEXTURE_2D, ++level, GLint(format), mipmap.width, mipmap.height, 0, format,
                             GL_UNSIGNED_BYTE, level_bytes.data());
            }
        }
        white_ = new_texture();
        const std::uint8_t white[4] = {255, 255, 255, 255};
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, white);
        check_error("the texture uploads");
    }

    void set_combiner(const plan::Combiner& combiner, bool alpha) {
        glTexEnvi(GL_TEXTURE_ENV, alpha ? GL_COMBINE_ALPHA : GL_COMBINE_RGB, GLint(combiner.function));
        static constexpr GLenum rgb_sources[] = {GL_SRC0_RGB, GL_SRC1_RGB, GL_SRC2_RGB};
        static constexpr GLenum alpha_sources[] = {GL_SRC0_ALPHA, GL_SRC1_ALPHA, GL_SRC2_ALPHA};
        static constexpr GLenum rgb_operands[] = {GL_OPERAND0_RGB, GL_OPERAND1_RGB, GL_OPERAND2_RGB};
        static constexpr GLenum alpha_operands[] = {GL_OPERAND0_ALPHA, GL_OPERAND1_ALPHA, GL_OPERAND2_ALPHA};
        for (int i = 0; i < combine_argument_count(combiner.function); ++i) {
            const plan::CombineArgument& argument = combiner.arguments[std::size_t(i)];
            glTexEnvi(GL_TEXTURE_ENV, (alpha ? alpha_sources : rgb_sources)[i], GLint(source_enum(argument)));
            glTexEnvi(GL_TEXTURE_ENV, (alpha ? alpha_operands : rgb_operands)[i], GLint(argument.operand));
        }
        glTexEnvf(GL_TEXTURE_ENV, alpha ? GL_ALPHA_SCALE : GL_RGB_SCALE, GLfloat(combiner.scale));
    }

    void set_stage(const plan::TextureStage& stage, int unit) {
        glActiveTexture(GLenum(GL_TEXTURE0 + unit));
        glClientActiveTexture(GLenum(GL_TEXTURE0 + unit));
        glEnable(GL_TEXTURE_2D);
        glBindTexture(GL_TEXTURE_2D, stage.texture.empty() ? white_ : textures_.at(stage.texture));
        glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GLint(stage.mode));
        if (stage.mode == TexEnvMode::Combine) {
            set_combiner(stage.rgb, false);
            // DOT3_RGBA writes alpha; Mesa scales that alpha by ALPHA_SCALE, which must equal RGB_SCALE
            // for alpha to be the RGB result (and not a scale left by an earlier pass).
            if (stage.rgb.function != CombineFunction::Dot3Rgba) set_combiner(stage.alpha, true);
            else glTexEnvf(GL_TEXTURE_ENV, GL_ALPHA_SCALE, GLfloat(stage.rgb.scale));
        }
        const GLfloat constant[4] = {stage.constant[0] / 255.0f, stage.constant[1] / 255.0f, stage.constant[2] / 255.0f,
                                     stage.constant[3] / 255.0f};
        glTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, constant);
    }

    void set_blend(const plan::BlendState& blend) {
        if (!blend.enabled) {
            glDisable(GL_BLEND);
            return;
        }
        glEnable(GL_BLEND);
        if (blend.source_rgb == blend.source_alpha && blend.destination_rgb == blend.destination_alpha)
            glBlendFunc(GLenum(blend.source_rgb), GLenum(blend.destination_rgb));
        else
            blend_func_separate_(GLenum(blend.source_rgb), GLenum(blend.destination_rgb), GLenum(blend.source_alpha),
                                 GLenum(blend.destination_alpha));
        if (blend.equation_rgb != blend.equation_alpha)
            blend_equation_separate_(GLenum(blend.equation_rgb), GLenum(blend.equation_alpha));
        else if (blend_equation_)
            blend_equation_(GLenum(blend.equation_rgb));
    }

    // GL_FOG and its state, as glFog takes it: the mode as a float enum, the colour k/255.
    static void set_fog(const Pass& pass) {
        if (!pass.fog) {
            glDisable(GL_FOG);
            return;
        }
        const plan::FogState& fog = *pass.fog;
        glEnable(GL_FOG);
        glFogf(GL_FOG_MODE, GLfloat(GLenum(fog.mode)));
        glFogf(GL_FOG_START, GLfloat(fog.start));
        glFogf(GL_FOG_END, GLfloat(fog.end));
        glFogf(GL_FOG_DENSITY, GLfloat(fog.density));
        const GLfloat colour[4] = {fog.color[0] / 255.0f, fog.color[1] / 255.0f, fog.color[2] / 255.0f,
                                   fog.color[3] / 255.0f};
        glFogfv(GL_FOG_COLOR, colour);
    }

    void set_tests(const Pass& pass) {
        if (pass.scissor) {
            glEnable(GL_SCISSOR_TEST);
            glScissor(pass.scissor->x, pass.scissor->y, pass.scissor->width, pass.scissor->height);
        } else {
            glDisable(GL_SCISSOR_TEST);
        }
        if (pass.alpha_test.enabled) {
            glEnable(GL_ALPHA_TEST);
            glAlphaFunc(GLenum(pass.alpha_test.function), pass.alpha_test.reference / 255.0f);
        } else {
            glDisable(GL_ALPHA_TEST);
        }
        const plan::StencilState& stencil = pass.stencil;
        if (stencil.enabled && plan_.stencil_bits > 0) {
            glEnable(GL_STENCIL_TEST);
            glStencilFunc(GLenum(stencil.function), GLint(stencil.reference), stencil.value_mask);
            glStencilOp(GLenum(stencil.fail), GLenum(stencil.depth_fail), GLenum(stencil.depth_pass));
            glStencilMask(stencil.write_mask);
        } else {
            glDisable(GL_STENCIL_TEST);
        }
        const plan::DepthState& depth = pass.depth;
        if (depth.enabled && plan_.depth_bits > 0) {
            glEnable(GL_DEPTH_TEST);
            glDepthFunc(GLenum(depth.function));
            glDepthMask(depth.write ? GL_TRUE : GL_FALSE);
            if (depth.offset_factor != 0.0 || depth.offset_units != 0.0) {
                glEnable(GL_POLYGON_OFFSET_FILL);
                glPolygonOffset(GLfloat(depth.offset_factor), GLfloat(depth.offset_units));
            } else {
                glDisable(GL_POLYGON_OFFSET_FILL);
            }
        } else {
            glDisable(GL_DEPTH_TEST);
            glDisable(GL_POLYGON_OFFSET_FILL);
        }
        if (pass.logic_op) {
            glEnable(GL_COLOR_LOGIC_OP);
            glLogicOp(GLenum(*pass.logic_op));
        } else {
            glDisable(GL_COLOR_LOGIC_OP);
        }
        if (dither_override_.value_or(pass.dither)) glEnable(GL_DITHER);
        else glDisable(GL_DITHER);
        glColorMask(pass.color_mask[0], pass.color_mask[1], pass.color_mask[2], pass.color_mask[3]);
    }

    void draw(const Pass& pass, std::size_t step) {
        const int units = int(pass.stages.size());
        for (int unit = 0; unit < units; ++unit) set_stage(pass.stages[std::size_t(unit)], unit);
        for (int unit = units; unit < units_enabled_; ++unit) {
            glActiveTexture(GLenum(GL_TEXTURE0 + unit));
            glDisable(GL_TEXTURE_2D);
        }
        units_enabled_ = std::max(units_enabled_, units);
        Rgba8 colour{255, 255, 255, 255};
        if (pass.primary_color) colour = *pass.primary_color;
        else if (bindings_.primary_color) colour = bindings_.primary_color->texels.front();
        glColor4ub(colour[0], colour[1], colour[2], colour[3]);
        set_tests(pass);
        set_fog(pass);
        set_blend(pass.blend);
        if (geometry_) {
            if (const auto found = geometry_->passes.find(step); found != geometry_->passes.end()) {
                draw_triangles(found->second, units, !pass.primary_color, pass.fog.has_value());
                return;
            }
        }
        // A colour that varies per pixel goes with the vertices; a uniform one is the current colour.
        const bool per_pixel = !pass.primary_color && bindings_.primary_color && !is_uniform(*bindings_.primary_color);
        draw_quad(GLfloat(pass.depth.quad_depth), units, per_pixel);
    }

    // GL_CULL_FACE for a scene's triangles; off again after them (a quad is never culled).
    static void set_culling(const raster::CullState& cull) {
        if (cull.mode == raster::CullMode::None) {
            glDisable(GL_CULL_FACE);
            return;
        }
        glEnable(GL_CULL_FACE);
        glCullFace(cull.mode == raster::CullMode::Back    ? GL_BACK
                   : cull.mode == raster::CullMode::Front ? GL_FRONT
                                                          : GL_FRONT_AND_BACK);
        glFrontFace(cull.front_face == raster::FrontFace::Cw ? GL_CW : GL_CCW);
    }

    // With fog, each triangle is drawn from eye coordinates (X, Y, −W, 1), so that Mesa's fog
    // coordinate |z_e| is the eye distance w, through a projection of its own that gives back
    // its clip coordinates (X, Y, W·z, W): z is affine in the window over a triangle,
    // z = α·x + β·y + γ, so clip z = α·X + β·Y + γ·W.
    void draw_triangles(const PassGeometry& geometry, int units, bool vertex_color, bool fog) {
        set_culling(geometry.cull);
        const GLsizei stride = sizeof(GlVertex);
        const GlVertex* first = geometry.vertices.data();
        std::vector<GLfloat> eye;
        glEnableClientState(GL_VERTEX_ARRAY);
        if (fog) {
            for (const GlVertex& vertex : geometry.vertices)
                eye.insert(eye.end(), {vertex.position[0], vertex.position[1], -vertex.position[3], 1.0f});
            glVertexPointer(4, GL_FLOAT, 0, eye.data());
        } else {
            glVertexPointer(4, GL_FLOAT, stride, first->position);
        }
        if (vertex_color) {
            glEnableClientState(GL_COLOR_ARRAY);
            glColorPointer(4, GL_FLOAT, stride, first->colour);
        }
        std::vector<GLfloat> window_coordinates;
        for (int unit = 0; unit < device_.info().texture_units; ++unit) {
            glClientActiveTexture(GLenum(GL_TEXTURE0 + unit));
            if (unit < units) {
                const int set = std::size_t(unit) < geometry.unit_coordinate_set.size()
                                    ? geometry.unit_coordinate_set[std::size_t(unit)]
                                    : 0;
                glEnableClientState(GL_TEXTURE_COORD_ARRAY);
                if (set != window_position_set) {
                    glTexCoordPointer(2, GL_FLOAT, stride, first->texcoord[std::size_t(set)]);
                    continue;
                }
                // (x/w + 1)/2 and (y/w + 1)/2 run 0..1 across the window, row 0 at the bottom,
                // as a copy of the framebuffer lies in its texture.
                if (window_coordinates.empty())
                    for (const GlVertex& vertex : geometry.vertices) {
                        const GLfloat w = vertex.position[3];
                        window_coordinates.insert(window_coordinates.end(), {(vertex.position[0] + w) / 2,
                                                                             (vertex.position[1] + w) / 2, 0, w});
                    }
                glTexCoordPointer(4, GL_FLOAT, 0, window_coordinates.data());
            } else {
                glDisableClientState(GL_TEXTURE_COORD_ARRAY);
            }
        }
        if (fog) {
            glMatrixMode(GL_PROJECTION);
            for (std::size_t vertex = 0; vertex + 3 <= geometry.vertices.size(); vertex += 3) {
                const auto projection = fog_projection(&geometry.vertices[vertex]);
                if (!projection) continue; // no area on screen: nothing to draw
                glLoadMatrixf(projection->data());
                glDrawArrays(GL_TRIANGLES, GLint(vertex), 3);
            }
            glLoadIdentity();
            glMatrixMode(GL_MODELVIEW);
        } else {
            glDrawArrays(GL_TRIANGLES, 0, GLsizei(geometry.vertices.size()));
        }
        if (vertex_color) glDisableClientState(GL_COLOR_ARRAY);
        glDisable(GL_CULL_FACE);
    }

    // The column-major projection taking (X, Y, −W, 1) to (X, Y, W·z, W) for the three vertices
    // of a triangle; empty when the triangle has no area on screen.
    static std::optional<std::array<GLfloat, 16>> fog_projection(const GlVertex* vertices) {
        double m[3][4];
        for (int k = 0; k < 3; ++k) {
            const double w = vertices[k].position[3];
            m[k][0] = vertices[k].position[0] / w;
            m[k][1] = vertices[k].position[1] / w;
            m[k][2] = 1.0;
            m[k][3] = vertices[k].position[2] / w;
        }
        // [x y 1]·(α, β, γ) = z by Cramer's rule.
        auto det = [&](int a, int b, int c) {
            return m[0][a] * (m[1][b] * m[2][c] - m[1][c] * m[2][b]) - m[0][b] * (m[1][a] * m[2][c] - m[1][c] * m[2][a]) +
                   m[0][c] * (m[1][a] * m[2][b] - m[1][b] * m[2][a]);
        };
        const double d = det(0, 1, 2);
        if (std::abs(d) < 1e-300) return std::nullopt;
        const double alpha = det(3, 1, 2) / d, beta = det(0, 3, 2) / d, gamma = det(0, 1, 3) / d;
        return std::array<GLfloat, 16>{1, 0, GLfloat(alpha), 0, 0, 1, GLfloat(beta), 0, 0, 0, GLfloat(-gamma), -1, 0, 0, 0, 0};
    }

    // The quad over the viewport at window depth window_z, texture coordinates 0..1 on units
    // 0 .. units − 1; with vertex_color, the bound colour as its vertex colour, else the
    // current colour. A colour that varies per pixel is drawn as one small quad a pixel,
    // each carrying its pixel's colour: a constant over a triangle interpolates to itself.
    //
    // With a fog coordinate bound, a vertex lies at eye z = −c (fog reads |z_e|), and the
    // projection puts every vertex at clip z = 2·window_z − 1 whatever its eye z; a coordinate
    // that varies per pixel is drawn one quad a pixel too.
    void draw_quad(GLfloat window_z, int units, bool vertex_color) {
        const runtime::Texture* fog = bindings_.fog_coordinate ? &*bindings_.fog_coordinate : nullptr;
        const bool per_pixel_colour = vertex_color && bindings_.primary_color && !is_uniform(*bindings_.primary_color);
        const bool per_pixel_fog = fog && !is_uniform(*fog);
        const bool per_pixel = per_pixel_colour || per_pixel_fog;
        const int columns = per_pixel ? width_ : 1, rows = per_pixel ? height_ : 1;
        const GLfloat z = 2.0f * window_z - 1.0f;
        if (fog) {
            const GLfloat projection[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, z, 1}; // column-major
            glMatrixMode(GL_PROJECTION);
            glLoadMatrixf(projection);
            glMatrixMode(GL_MODELVIEW);
        }
        // Colours as floats k/255, as Mesa stores a glColor4ub (an unsigned-byte array would
        // be converted as k·(1/255), one rounding apart).
        std::vector<GLfloat> positions, coordinates, colours;
        const std::size_t vertices = std::size_t(columns) * std::size_t(rows) * 6;
        positions.reserve(vertices * 3);
        coordinates.reserve(vertices * 2);
        colours.reserve(vertices * 4);
        for (int row = 0; row < rows; ++row) {
            for (int column = 0; column < columns; ++column) {
                // Window row `row` from the bottom is image row rows − 1 − row.
                const Rgba8 colour = !bindings_.primary_color ? Rgba8{255, 255, 255, 255}
                                     : per_pixel_colour ? bindings_.primary_color->at(column, rows - 1 - row)
                                                        : bindings_.primary_color->texels.front();
                const GLfloat eye_z = !fog ? z
                                      : -GLfloat((per_pixel_fog ? fog->at(column, rows - 1 - row) : fog->texels.front())[0] /
                                                 255.0);
                const GLfloat s0 = GLfloat(column) / GLfloat(columns), s1 = GLfloat(column + 1) / GLfloat(columns);
                const GLfloat t0 = GLfloat(row) / GLfloat(rows), t1 = GLfloat(row + 1) / GLfloat(rows);
                for (const auto& [s, t] : {std::pair{s0, t0}, {s1, t0}, {s0, t1}, {s0, t1}, {s1, t0}, {s1, t1}}) {
                    positions.insert(positions.end(), {2 * s - 1, 2 * t - 1, eye_z});
                    coordinates.insert(coordinates.end(), {s, t});
                    for (const std::uint8_t code : colour) colours.push_back(GLfloat(code) / 255.0f);
                }
            }
        }
        glEnableClientState(GL_VERTEX_ARRAY);
        glVertexPointer(3, GL_FLOAT, 0, positions.data());
        if (vertex_color) {
            glEnableClientState(GL_COLOR_ARRAY);
            glColorPointer(4, GL_FLOAT, 0, colours.data());
        }
        for (int unit = 0; unit < device_.info().texture_units; ++unit) {
            glClientActiveTexture(GLenum(GL_TEXTURE0 + unit));
            if (unit < units) {
                glEnableClientState(GL_TEXTURE_COORD_ARRAY);
                glTexCoordPointer(2, GL_FLOAT, 0, coordinates.data());
            } else {
                glDisableClientState(GL_TEXTURE_COORD_ARRAY);
            }
        }
        glDrawArrays(GL_TRIANGLES, 0, GLsizei(vertices));
        if (vertex_color) glDisableClientState(GL_COLOR_ARRAY);
        if (fog) {
            glMatrixMode(GL_PROJECTION);
            glLoadIdentity();
            glMatrixMode(GL_MODELVIEW);
        }
    }

    static void hosted_draw_quad(float window_z, int texture_units, unsigned char vertex_color, void* user_data) {
        static_cast<Executor*>(user_data)->draw_quad(window_z, texture_units, vertex_color != 0);
    }

    void copy_to(const Copy& copy) {
        glActiveTexture(GL_TEXTURE0);
        const GLenum format = GLenum(copy.format);
        if (!temporaries_made_.count(copy.temporary)) {
            textures_[copy.temporary] = new_texture();
            temporaries_made_.insert(copy.temporary);
            glCopyTexImage2D(GL_TEXTURE_2D, 0, format, 0, 0, width_, height_, 0);
        } else {
            glBindTexture(GL_TEXTURE_2D, textures_.at(copy.temporary));
            glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 0, 0, width_, height_);
        }
    }

    // A clear writes every pixel and channel it clears: full masks, no scissor, and the
    // emulator's clears are not dithered unless dithering is forced on.
    void clear(const Clear& clear) {
        glDisable(GL_SCISSOR_TEST);
        if (dither_override_.value_or(false)) glEnable(GL_DITHER);
        else glDisable(GL_DITHER);
        GLbitfield buffers = 0;
        if (clear.color) {
            glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
            glClearColor((*clear.color)[0] / 255.0f, (*clear.color)[1] / 255.0f, (*clear.color)[2] / 255.0f,
                         (*clear.color)[3] / 255.0f);
            buffers |= GL_COLOR_BUFFER_BIT;
        }
        if (clear.depth && plan_.depth_bits > 0) {
            glDepthMask(GL_TRUE);
            glClearDepthf(GLfloat(*clear.depth));
            buffers |= GL_DEPTH_BUFFER_BIT;
        }
        if (clear.stencil && plan_.stencil_bits > 0) {
            glStencilMask(0xFFFFFFFFu);
            glClearStencil(GLint(*clear.stencil));
            buffers |= GL_STENCIL_BUFFER_BIT;
        }
        if (buffers) glClear(buffers);
    }

    // The colour buffer as the emulator keeps it: each channel's code in the format's bits.
    // glReadPixels widens a b-bit code k by bit replication, so its top b bits are k.
    runtime::Framebuffer read_back() {
        std::vector<std::uint8_t> bytes(std::size_t(width_) * std::size_t(height_) * 4);
        glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
        check_error("the read-back");
        runtime::Framebuffer framebuffer;
        framebuffer.width = width_;
        framebuffer.height = height_;
        framebuffer.format = plan_.framebuffer;
        framebuffer.color = runtime::ColorCodes(bytes.size(), runtime::has_wide_codes(plan_.framebuffer));
        const auto& bits = info_of_format().bits;
        for (int y = 0; y < height_; ++y) {
            const std::size_t source_row = std::size_t(height_ - 1 - y) * std::size_t(width_) * 4;
            const std::size_t target_row = std::size_t(y) * std::size_t(width_) * 4;
            for (std::size_t i = 0; i < std::size_t(width_) * 4; ++i) {
                const int channel_bits = bits[i % 4];
                framebuffer.color.set(target_row + i, channel_bits > 0 ? bytes[source_row + i] >> (8 - channel_bits) : 0);
            }
        }
        return framebuffer;
    }

    void check_error(const std::string& where) const {
        const GLenum error = glGetError();
        if (error != GL_NO_ERROR) refuse("the driver reports GL error 0x" + hex(error) + " at " + where);
    }

    void release() {
        std::vector<GLuint> names;
        for (const auto& [name, texture] : textures_) names.push_back(texture);
        names.push_back(white_);
        glDeleteTextures(GLsizei(names.size()), names.data());
        delete_renderbuffers_(GLsizei(renderbuffers_.size()), renderbuffers_.data());
        delete_framebuffers_(1, &framebuffer_);
        if (scratch_framebuffer_) delete_framebuffers_(1, &scratch_framebuffer_);
    }
};

} // namespace

std::vector<std::string> extensions_needed(const Plan& plan) {
    std::set<std::string> needed{"GL_OES_framebuffer_object"};
    if (const auto storage = color_storage(plan.framebuffer); storage && storage->extension) needed.insert(storage->extension);
    if (plan.depth_bits > 0 && plan.stencil_bits > 0) needed.insert("GL_OES_packed_depth_stencil");
    else if (plan.depth_bits == 24) needed.insert("GL_OES_depth24");
    else if (plan.stencil_bits > 0) needed.insert("GL_OES_stencil8");
    for (const plan::Step& step : plan.steps) {
        const auto* pass = std::get_if<Pass>(&step);
        if (!pass) continue;
        const plan::BlendState& blend = pass->blend;
        if (blend.enabled) {
            if (blend.source_rgb != blend.source_alpha || blend.destination_rgb != blend.destination_alpha)
                needed.insert("GL_OES_blend_func_separate");
            if (blend.equation_rgb != blend.equation_alpha) needed.insert("GL_OES_blend_equation_separate");
            for (BlendEquation equation : {blend.equation_rgb, blend.equation_alpha}) {
                if (equation == BlendEquation::Subtract || equation == BlendEquation::ReverseSubtract)
                    needed.insert("GL_OES_blend_subtract");
                if (equation == BlendEquation::Min || equation == BlendEquation::Max) {
                    needed.insert("GL_EXT_blend_minmax");
                    needed.insert("GL_OES_blend_subtract"); // glBlendEquationOES sets MIN and MAX
                }
            }
        }
        if (pass->stencil.enabled)
            for (StencilOp op : {pass->stencil.fail, pass->stencil.depth_fail, pass->stencil.depth_pass})
                if (op == StencilOp::IncrWrap || op == StencilOp::DecrWrap) needed.insert("GL_OES_stencil_wrap");
        for (const plan::TextureStage& stage : pass->stages)
            if (stage.mode == TexEnvMode::Combine)
                for (const plan::Combiner* combiner : {&stage.rgb, &stage.alpha})
                    for (const plan::CombineArgument& argument : combiner->arguments)
                        if (argument.source == CombineSource::TextureUnit) needed.insert("GL_OES_texture_env_crossbar");
    }
    return {needed.begin(), needed.end()};
}

GlRun execute_on_device(Device& device, const Plan& plan, const runtime::Bindings& bindings, int width, int height,
                        std::optional<bool> dither_override) {
    if (!is_power_of_two(width) || !is_power_of_two(height))
        if (!device.info().has("GL_OES_texture_npot"))
            throw InputError("the GL device (" + device.info().renderer + ") needs power-of-two sizes (no GL_OES_texture_npot), not " +
                             std::to_string(width) + "x" + std::to_string(height));
    return Executor(device, plan, bindings, width, height, dither_override).run();
}

GlRun execute_geometry_on_device(Device& device, const Plan& plan, const runtime::Bindings& bindings, int width,
                                 int height, const SceneGeometry& geometry, std::optional<bool> dither_override) {
    return Executor(device, plan, bindings, width, height, dither_override, &geometry).run();
}

GlRun execute_hosted(Device& device, const Plan& plan, const runtime::Bindings& bindings, int width, int height,
                     const HostedBody& body) {
    return Executor(device, plan, bindings, width, height, std::nullopt).run_hosted(body);
}

} // namespace passplan::gl
