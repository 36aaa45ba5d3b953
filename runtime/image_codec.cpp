#include "runtime/image_codec.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace passplan::runtime {

namespace {

constexpr const char* module_file = "libpassplan_image_codec.so";

// Where the module may be, first found wins: PASSPLAN_IMAGE_CODEC (a path), beside the
// running program's lib folder (bin/../lib, as in the build tree and an installed tree), the
// build tree and the install tree this library was built for, then the loader's search path.
std::vector<std::string> candidates() {
    std::vector<std::string> paths;
    if (const char* given = std::getenv("PASSPLAN_IMAGE_CODEC"); given && *given) paths.emplace_back(given);
    std::error_code error;
    const auto program = std::filesystem::read_symlink("/proc/self/exe", error);
    if (!error) paths.push_back((program.parent_path().parent_path() / "lib" / module_file).string());
#ifdef PASSPLAN_IMAGE_CODEC_BUILD_PATH
    paths.emplace_back(PASSPLAN_IMAGE_CODEC_BUILD_PATH);
#endif
#ifdef PASSPLAN_IMAGE_CODEC_INSTALL_PATH
    paths.emplace_back(PASSPLAN_IMAGE_CODEC_INSTALL_PATH);
#endif
    paths.emplace_back(module_file);
    return paths;
}

const ImageCodec* load() {
    std::string reasons;
    for (const std::string& path : candidates()) {
        if (path.find('/') != std::string::npos && !std::filesystem::exists(path)) continue;
        void* module = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!module) {
            reasons += std::string("; ") + ::dlerror();
            continue;
        }
        const auto entry = reinterpret_cast<ImageCodecEntry>(::dlsym(module, image_codec_entry_name));
        if (entry) return entry();
        reasons += "; " + path + " has no " + image_codec_entry_name;
    }
    throw std::runtime_error(std::string("cannot load the image library ") + module_file +
                             " (set PASSPLAN_IMAGE_CODEC to its path)" + reasons);
}

} // namespace

const ImageCodec& image_codec() {
    static const ImageCodec* const codec = load();
    return *codec;
}

} // namespace passplan::runtime
