#pragma once
// Measured error as report fields (docs/cli.md): max/mean/rms LSB, PSNR, the
// rounding/saturation split and the histogram, the same for every command that measures.

#include "runtime/metrics.hpp"

#include <nlohmann/json.hpp>

namespace passplan::cli {

nlohmann::ordered_json error_json(const runtime::ErrorMetrics& metrics);

} // namespace passplan::cli
