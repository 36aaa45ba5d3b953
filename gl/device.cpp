#include "gl/device.hpp"

#include "support/diagnostic.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES/gl.h>

#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace passplan::gl {

struct Device::Egl {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
};

namespace {

std::string egl_error_text() {
    char text[16];
    std::snprintf(text, sizeof text, "0x%04x", unsigned(eglGetError()));
    return text;
}

EGLDisplay open_display(const std::string& platform) {
    if (platform == "surfaceless") return eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (platform == "default") return eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (platform == "device") {
        auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
        if (!query_devices) throw std::runtime_error("EGL has no EGL_EXT_device_enumeration, so no 'device' platform");
        EGLDeviceEXT device = nullptr;
        EGLint count = 0;
        if (!query_devices(1, &device, &count) || count < 1) throw std::runtime_error("EGL lists no device");
        return eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
    }
    throw InputError("PASSPLAN_EGL_PLATFORM must be surfaceless, device or default, not '" + platform + "'");
}

std::set<std::string> words(const char* text) {
    std::set<std::string> result;
    std::istringstream in(text ? text : "");
    for (std::string word; in >> word;) result.insert(word);
    return result;
}

std::string gl_string(GLenum name) {
    const GLubyte* text = glGetString(name);
    return text ? reinterpret_cast<const char*>(text) : "";
}

} // namespace

Device::Device() : egl_(std::make_unique<Egl>()) {
    const char* chosen = std::getenv("PASSPLAN_EGL_PLATFORM");
    info_.platform = chosen && *chosen ? chosen : "surfaceless";
    egl_->display = open_display(info_.platform);
    EGLint major = 0, minor = 0;
    if (egl_->display == EGL_NO_DISPLAY || !eglInitialize(egl_->display, &major, &minor))
        throw std::runtime_error("no EGL display opens on the " + info_.platform + " platform (EGL error " +
                                 egl_error_text() + "); Mesa's EGL (libegl-mesa0, libgl1-mesa-dri) provides one");
    if (!eglBindAPI(EGL_OPENGL_ES_API)) throw std::runtime_error("EGL has no OpenGL ES API");
    // Rendering goes to a framebuffer object: any config serves, or none (EGL_KHR_no_config_context).
    const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES_BIT, EGL_NONE};
    EGLConfig config = EGL_NO_CONFIG_KHR;
    EGLint configs = 0;
    if (!eglChooseConfig(egl_->display, wanted, &config, 1, &configs) || configs < 1) config = EGL_NO_CONFIG_KHR;
    const EGLint attributes[] = {EGL_CONTEXT_CLIENT_VERSION, 1, EGL_NONE};
    egl_->context = eglCreateContext(egl_->display, config, EGL_NO_CONTEXT, attributes);
    if (egl_->context == EGL_NO_CONTEXT)
        throw std::runtime_error("EGL creates no OpenGL ES 1 context on the " + info_.platform + " platform (EGL error " +
                                 egl_error_text() + ")");
    if (!eglMakeCurrent(egl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl_->context))
        throw std::runtime_error("the OpenGL ES 1 context cannot be made current without a surface (EGL error " +
                                 egl_error_text() + ")");
    info_.vendor = gl_string(GL_VENDOR);
    info_.renderer = gl_string(GL_RENDERER);
    info_.version = gl_string(GL_VERSION);
    info_.extensions = words(reinterpret_cast<const char*>(glGetString(GL_EXTENSIONS)));
    glGetIntegerv(GL_MAX_TEXTURE_UNITS, &info_.texture_units);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &info_.max_texture_size);
}

// The display stays initialised: eglTerminate unloads Mesa's driver, which leaves some of its
// own allocations behind unreachable (LeakSanitizer reports them as leaks of an unknown
// module). Initialising it again is allowed, and EGL releases it at exit.
Device::~Device() {
    if (egl_->display == EGL_NO_DISPLAY) return;
    eglMakeCurrent(egl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (egl_->context != EGL_NO_CONTEXT) eglDestroyContext(egl_->display, egl_->context);
}

void* Device::entry_point(const char* name) const {
    void* function = reinterpret_cast<void*>(eglGetProcAddress(name));
    if (!function) throw std::runtime_error(std::string("the GL driver has no ") + name);
    return function;
}

} // namespace passplan::gl
