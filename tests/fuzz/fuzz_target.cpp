// The libFuzzer entry point of one fuzz target. tests/fuzz/CMakeLists.txt builds this file
// once per target with PASSPLAN_FUZZ_CHECK naming its check (tests/fuzz/fuzz_checks.hpp).

#include "tests/fuzz/fuzz_checks.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const passplan::fuzz::Finding finding = PASSPLAN_FUZZ_CHECK({reinterpret_cast<const char*>(data), size});
    if (finding) {
        // libFuzzer saves the input when the process aborts.
        std::fprintf(stderr, "passplan fuzz finding: %s\n", finding->c_str());
        std::abort();
    }
    return 0;
}
