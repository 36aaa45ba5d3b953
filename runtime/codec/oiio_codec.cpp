// The image module (runtime/image_codec.hpp) on OpenImageIO. It is built as a shared module
// and loaded on first use; it depends on nothing of passplan but that header.

#include "runtime/image_codec.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fcntl.h>
#include <unistd.h>

namespace {

using passplan::runtime::ImageCodec;

// round(clamp(v, 0, 1)·255), half up; NaN and negatives give 0.
std::uint8_t code_from_unit(float value) {
    if (!(value > 0.0f)) return 0;
    if (value >= 1.0f) return 255;
    return std::uint8_t(std::floor(double(value) * 255.0 + 0.5));
}

std::string trimmed(std::string message) {
    while (!message.empty() && (message.back() == '\n' || message.back() == '.')) message.pop_back();
    return message.empty() ? "unknown error" : message;
}

// A library's error text as one line of passplan's: its first line, without a trailing period.
std::string first_line(const std::string& message) { return trimmed(message.substr(0, message.find('\n'))); }

// libpng writes "libpng error: ..." to standard error before OpenImageIO reports the same
// error to us: standard error is closed to the libraries while they read, and the reason
// comes back through the return value alone.
class QuietStandardError {
public:
    QuietStandardError() : saved_(::dup(STDERR_FILENO)) {
        const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
        if (saved_ >= 0 && null >= 0) ::dup2(null, STDERR_FILENO);
        if (null >= 0) ::close(null);
    }
    ~QuietStandardError() {
        if (saved_ < 0) return;
        ::dup2(saved_, STDERR_FILENO);
        ::close(saved_);
    }
    QuietStandardError(const QuietStandardError&) = delete;
    QuietStandardError& operator=(const QuietStandardError&) = delete;

private:
    int saved_;
};

bool read_image(const char* path, std::int64_t max_pixels, int required_width, int required_height, int* width,
                int* height, int* channels, std::vector<std::uint8_t>* samples, std::string* reason) {
    const QuietStandardError quiet;
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1); // keep stored colours, never premultiply
    auto input = OIIO::ImageInput::open(path, &config);
    if (!input) {
        const std::string error = OIIO::geterror();
        *reason = error.empty() ? "not an image file of a known format" : first_line(error);
        return false;
    }
    std::string format = input->format_name();
    std::transform(format.begin(), format.end(), format.begin(), [](unsigned char c) { return char(std::toupper(c)); });
    const OIIO::ImageSpec& spec = input->spec();
    if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1 || std::int64_t(spec.width) * spec.height > max_pixels) {
        *reason = "unsupported size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " with " +
                  std::to_string(spec.nchannels) + " channels";
        return false;
    }
    if (required_width > 0 && (spec.width != required_width || spec.height != required_height)) {
        *width = spec.width;
        *height = spec.height;
        reason->clear();
        return false;
    }
    const int kept = std::min(spec.nchannels, 4);
    const std::size_t sample_count = std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(kept);
    samples->assign(sample_count, 0);
    const bool eight_bit = spec.channelformats.empty() && spec.format == OIIO::TypeDesc::UINT8;
    bool read = false;
    if (eight_bit) {
        read = input->read_image(0, 0, 0, kept, OIIO::TypeDesc::UINT8, samples->data());
    } else {
        std::vector<float> values(sample_count);
        read = input->read_image(0, 0, 0, kept, OIIO::TypeDesc::FLOAT, values.data());
        std::transform(values.begin(), values.end(), samples->begin(), code_from_unit);
    }
    if (!read) {
        *reason = "not a valid " + format + " file (" + first_line(input->geterror()) + ")";
        return false;
    }
    input->close();
    *width = spec.width;
    *height = spec.height;
    *channels = kept;
    return true;
}

bool encode_image(const char* format, const char* name, int width, int height, int channels, bool float_samples,
                  const void* samples, std::vector<unsigned char>* bytes, std::string* reason) {
    OIIO::Filesystem::IOVecOutput memory(*bytes);
    auto output = OIIO::ImageOutput::create(format, &memory);
    if (!output) {
        *reason = trimmed(OIIO::geterror());
        return false;
    }
    const OIIO::TypeDesc type = float_samples ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
    OIIO::ImageSpec spec(width, height, channels, type);
    // Samples are written as given: no premultiplication, no colour conversion.
    spec.attribute("oiio:UnassociatedAlpha", 1);
    const std::string kind = format;
    if (kind == "jpg" || kind == "jpeg") spec.attribute("Compression", "jpeg:100");
    if (!output->open(name, spec) || !output->write_image(type, samples) || !output->close()) {
        *reason = trimmed(output->geterror());
        return false;
    }
    return true;
}

bool stores_alpha(const char* format) {
    const auto probe = OIIO::ImageOutput::create(format);
    return probe && probe->supports("alpha") != 0;
}

const ImageCodec codec{read_image, encode_image, stores_alpha};

} // namespace

extern "C" __attribute__((visibility("default"))) const ImageCodec* passplan_image_codec() { return &codec; }
