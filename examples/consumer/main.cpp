// The smallest program against an installed passplan: AB on gles11 over the 16×16 grid of
// gradient pairs must give round(a·b/255) in every channel of every pixel. It sees only the
// public headers: it links passplan::api alone, whose include path holds no stage header.

#include <passplan/passplan.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

int main() {
    // The headers and the library installed together.
    if (passplan::api::version() != PASSPLAN_VERSION_STRING) {
        std::printf("consumer: library %s, headers %s\n", std::string(passplan::api::version()).c_str(),
                    PASSPLAN_VERSION_STRING);
        return 1;
    }
    try {
        constexpr int size = 16;
        const passplan::api::Program program = passplan::api::compile("AB", "gles11");
        passplan::api::Inputs inputs(size, size);
        inputs.bind("A", "gradient:x").bind("B", "gradient:y");
        std::vector<std::uint8_t> image(passplan::api::output_bytes(inputs));
        const passplan::api::RunResult result = passplan::api::execute(program, inputs, image);

        int wrong = 0;
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x)
                for (int channel = 0; channel < 4; ++channel) {
                    const int a = 17 * x, b = 17 * y; // gradient codes round(255·i/15)
                    if (image[std::size_t((y * size + x) * 4 + channel)] != (a * b + 127) / 255) ++wrong;
                }
        std::printf("consumer: passplan %s, AB on gles11, %dx%d, %d passes, max error %.3f LSB, %d wrong samples\n",
                    PASSPLAN_VERSION_STRING, size, size, result.counters.passes_run, result.error->max_lsb, wrong);
        return wrong == 0 ? 0 : 1;
    } catch (const passplan::InputError& failure) {
        std::fprintf(stderr, "%s", failure.diagnostic().render().c_str());
        return 2;
    }
}
