#include "cli/metrics_json.hpp"

#include "cli/report.hpp"

namespace passplan::cli {

nlohmann::ordered_json error_json(const runtime::ErrorMetrics& metrics) {
    nlohmann::ordered_json error;
    error["max_lsb"] = metrics.max_lsb;
    error["mean_lsb"] = metrics.mean_lsb;
    error["rms_lsb"] = metrics.rms_lsb;
    error["psnr_db"] = metrics.psnr_db ? report_number(*metrics.psnr_db) : nullptr;
    error["saturated_pixels"] = metrics.saturated_pixels;
    error["rounding_max_lsb"] = metrics.rounding_max_lsb;
    error["rounding_mean_lsb"] = metrics.rounding_mean_lsb;
    error["saturation_max_lsb"] = metrics.saturation_max_lsb;
    error["saturation_mean_lsb"] = metrics.saturation_mean_lsb;
    nlohmann::ordered_json histogram = nlohmann::ordered_json::array();
    for (const auto& bin : metrics.histogram) {
        nlohmann::ordered_json entry;
        entry["lower_lsb"] = bin.lower_lsb;
        entry["upper_lsb"] = report_number(bin.upper_lsb);
        entry["samples"] = bin.samples;
        histogram.push_back(entry);
    }
    error["histogram"] = histogram;
    return error;
}

} // namespace passplan::cli
