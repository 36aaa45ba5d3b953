#pragma once
// A real GL ES 1.1 device through EGL: the ground truth the emulator's models are measured
// against. The context renders into a framebuffer object, so no window or surface is needed.
//
// The EGL platform is the surfaceless one (Mesa's llvmpipe or softpipe when no GPU is there)
// unless PASSPLAN_EGL_PLATFORM says otherwise: "surfaceless", "device" (the first EGL device,
// EGL_EXT_platform_device) or "default" (eglGetDisplay(EGL_DEFAULT_DISPLAY), the platform
// EGL picks: a machine's real ES 1.x GPU). Mesa's own variables (LIBGL_ALWAYS_SOFTWARE,
// GALLIUM_DRIVER=llvmpipe|softpipe) choose its driver.

#include <memory>
#include <set>
#include <string>

namespace passplan::gl {

// What the device is, as GL reports it.
struct DeviceInfo {
    std::string platform; // the EGL platform: "surfaceless", "device" or "default"
    std::string vendor, renderer, version;
    std::set<std::string> extensions;
    int texture_units = 0; // GL_MAX_TEXTURE_UNITS
    int max_texture_size = 0;

    bool has(const std::string& extension) const { return extensions.count(extension) > 0; }
};

class Device {
public:
    // Opens the display and makes an ES 1.1 context current on this thread. Throws
    // std::runtime_error naming what failed (no display, no ES 1 context): an installation
    // problem, not bad input.
    Device();
    ~Device();
    Device(const Device&) = delete;
    Device& operator=(const Device&) = delete;

    const DeviceInfo& info() const { return info_; }

    // An extension entry point (eglGetProcAddress); throws when the driver lacks it.
    void* entry_point(const char* name) const;

private:
    struct Egl;
    std::unique_ptr<Egl> egl_;
    DeviceInfo info_;
};

} // namespace passplan::gl
