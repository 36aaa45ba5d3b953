#include "cli/analyze_report.hpp"

#include "support/markup.hpp"
#include "support/png_encode.hpp"
#include "support/wording.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace passplan::cli {

namespace {

using Json = nlohmann::ordered_json;

std::string number(const Json& value, int decimals = 3) {
    if (!value.is_number()) return "-";
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value.get<double>());
    return buffer;
}

std::string text_of(const Json& value) {
    if (value.is_string()) return value.get<std::string>();
    if (value.is_null()) return "-";
    return value.dump();
}

std::string padded(std::string text, std::size_t width) {
    if (text.size() < width) text.append(width - text.size(), ' ');
    return text;
}

std::string bin_label(const Json& bin) {
    const double lower = bin.at("lower_lsb").get<double>();
    if (bin.at("upper_lsb").is_null()) return "> " + number(bin.at("lower_lsb"), 0);
    const double upper = bin.at("upper_lsb").get<double>();
    if (lower == 0 && upper == 0) return "0";
    auto short_number = [](double v) {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%g", v);
        return std::string(buffer);
    };
    return "(" + short_number(lower) + ", " + short_number(upper) + "]";
}

std::string worst_input_text(const Json& worst) {
    std::string text;
    for (const auto& [name, value] : worst.items()) {
        if (!text.empty()) text += ", ";
        text += name + " = (" + std::to_string(value[0].get<int>()) + ", " + std::to_string(value[1].get<int>()) +
                ", " + std::to_string(value[2].get<int>()) + ", " + std::to_string(value[3].get<int>()) + ")";
    }
    return text.empty() ? "(no inputs)" : text;
}

std::string bindings_text(const Json& bindings) {
    std::string text;
    for (const auto& [name, spec] : bindings.items()) text += (text.empty() ? "" : ", ") + name + "=" + text_of(spec);
    return text.empty() ? "no inputs" : text;
}

std::string plan_line(const Json& report) {
    return counted(report.at("passes").get<int>(), "pass", "passes") + ", " +
           counted(report.at("copies").get<int>(), "copy", "copies") + ", " +
           counted(report.at("stages").get<int>(), "stage", "stages") + ", " +
           counted(report.at("sync_points").get<int>(), "sync point", "sync points");
}

} // namespace

std::string render_analyze_text(const Json& report) {
    std::ostringstream out;
    const Json& bound = report.at("bound");
    const Json& found = report.at("found");
    const Json& error = report.at("error");
    out << "passplan analyze: " << text_of(report.at("expression")) << " on " << text_of(report.at("target")) << " ("
        << text_of(report.at("rounding")) << ", " << text_of(report.at("framebuffer")) << ")\n";
    out << "plan: " << plan_line(report) << " (optimize " << text_of(report.at("optimize")) << ")\n";
    out << "error interval [found, bound]: [" << number(found.at("max_lsb")) << ", " << number(bound.at("max_lsb"))
        << "] LSB\n";
    out << "  found: " << text_of(found.at("method")) << ", " << found.at("samples").get<std::uint64_t>()
        << " samples, worst in " << text_of(found.at("channel")) << " at " << worst_input_text(found.at("worst_input"))
        << (found.value("source", "") == "bound inputs" ? " (a pixel of the bound inputs)" : "") << "\n";
    out << "  bound: rounding " << number(bound.at("rounding_lsb")) << ", saturation " << number(bound.at("saturation_lsb"))
        << ", constants " << number(bound.at("constant_lsb")) << ", higher order " << number(bound.at("higher_order_lsb"), 6)
        << "; " << bound.at("rounding_steps").get<int>() << " rounding steps\n";
    out << "measured on the bound inputs (" << report.at("width").get<int>() << "x" << report.at("height").get<int>()
        << ", " << bindings_text(report.at("bindings")) << "): max " << number(error.at("max_lsb")) << ", mean "
        << number(error.at("mean_lsb")) << ", rms " << number(error.at("rms_lsb")) << " LSB; saturated pixels "
        << error.at("saturated_pixels").get<std::uint64_t>() << "\n";
    if (report.contains("device"))
        out << "  measured on the GL device " << report.at("device").at("renderer").get<std::string>() << "; it differs from "
            << "the emulator's " << report.at("rounding").get<std::string>() << " model in "
            << report.at("device_differing_values").get<std::size_t>() << " values (found and the per-pass figures are the emulator's)\n";

    out << "\n" << padded("pass", 6) << padded("function", 34) << padded("blend", 22) << padded("roundings", 11)
        << padded("bound", 9) << padded("rounding", 10) << "measured\n";
    for (const auto& pass : report.at("per_pass"))
        out << padded(std::to_string(pass.at("pass").get<int>()), 6) << padded(text_of(pass.at("function")), 34)
            << padded(text_of(pass.at("blend")), 22) << padded(std::to_string(pass.at("rounding_steps").get<int>()), 11)
            << padded(number(pass.at("bound_lsb")), 9) << padded(number(pass.at("rounding_bound_lsb")), 10)
            << number(pass.at("measured_rounding_max_lsb")) << "\n";
    out << "  (bound: |framebuffer − exact| after the pass; rounding: its rounding part; measured: the rounding"
           " error seen on the bound inputs)\n";

    out << "\nattribution (first-order share of the bound, LSB)\n";
    if (report.at("attribution").empty()) out << "  (no error source)\n";
    for (const auto& entry : report.at("attribution"))
        out << "  " << padded(number(entry.at("lsb")), 8) << text_of(entry.at("source")) << "\n";
    for (const auto& site : bound.at("saturation_sites"))
        out << "  may clamp: step " << site.at("step").get<int>() << ", "
            << (site.at("unit").get<int>() < 0 ? std::string("blend") : "unit " + std::to_string(site.at("unit").get<int>()))
            << ", up to " << number(site.at("distance_lsb")) << " LSB outside [0,1]\n";

    out << "\nhistogram of |error| on the bound inputs (LSB: samples)\n";
    std::uint64_t largest = 1;
    for (const auto& bin : error.at("histogram")) largest = std::max(largest, bin.at("samples").get<std::uint64_t>());
    for (const auto& bin : error.at("histogram")) {
        const auto samples = bin.at("samples").get<std::uint64_t>();
        if (samples == 0) continue;
        out << "  " << padded(bin_label(bin), 12) << padded(std::to_string(samples), 10)
            << std::string(std::size_t(std::ceil(40.0 * double(samples) / double(largest))), '#') << "\n";
    }
    if (report.contains("heat_map")) out << "heat map: " << text_of(report.at("heat_map").at("path")) << "\n";

    if (report.contains("candidates")) {
        out << "\nnon-dominated plans (passes, copies, bound)\n";
        for (const auto& candidate : report.at("candidates"))
            out << "  " << (candidate.at("chosen").get<bool>() ? "* " : "  ")
                << padded(std::to_string(candidate.at("passes").get<int>()) + " passes", 10)
                << padded(std::to_string(candidate.at("copies").get<int>()) + " copies", 10)
                << padded(number(candidate.at("bound_8bit_lsb")) + " LSB", 12) << padded(text_of(candidate.at("framebuffer")), 10)
                << "objective " << text_of(candidate.at("objectives")) << "\n";
    }
    return out.str();
}

std::string render_analyze_html(const Json& report, std::string_view heat_map_png) {
    std::ostringstream out;
    const Json& bound = report.at("bound");
    const Json& found = report.at("found");
    const Json& error = report.at("error");
    const std::string title = "passplan analyze: " + text_of(report.at("expression"));
    out << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << escape_markup(title) << "</title>\n"
        << "<style>body{font:14px/1.4 system-ui,sans-serif;margin:2em;color:#222;max-width:70em}"
           "table{border-collapse:collapse;margin:4px 0 12px}th,td{border:1px solid #ccc;padding:2px 8px;"
           "text-align:left;vertical-align:top}th{background:#f4f4f4;font-weight:600}td.n{text-align:right;"
           "font-variant-numeric:tabular-nums}img{image-rendering:pixelated;border:1px solid #ccc}"
           ".interval{font-size:1.3em}pre{background:#f8f8f8;padding:8px;overflow:auto}</style></head><body>\n";
    out << "<h1>" << escape_markup(title) << "</h1>\n";
    out << "<p>" << escape_markup(text_of(report.at("target"))) << ", rounding " << escape_markup(text_of(report.at("rounding")))
        << ", framebuffer " << escape_markup(text_of(report.at("framebuffer"))) << "; " << escape_markup(plan_line(report))
        << "; optimize " << escape_markup(text_of(report.at("optimize"))) << ".</p>\n";
    out << "<p class=\"interval\">error interval [found, bound] = <b>[" << number(found.at("max_lsb")) << ", "
        << number(bound.at("max_lsb")) << "] LSB</b></p>\n";
    out << "<p>found: " << escape_markup(text_of(found.at("method"))) << ", " << found.at("samples").get<std::uint64_t>()
        << " samples; worst in channel " << escape_markup(text_of(found.at("channel"))) << " at "
        << escape_markup(worst_input_text(found.at("worst_input"))) << ".<br>bound: rounding " << number(bound.at("rounding_lsb"))
        << ", saturation " << number(bound.at("saturation_lsb")) << ", constants " << number(bound.at("constant_lsb"))
        << ", higher order " << number(bound.at("higher_order_lsb"), 6) << " LSB; " << bound.at("rounding_steps").get<int>()
        << " rounding steps.</p>\n";

    out << "<h2>Passes</h2>\n<table><tr><th>pass</th><th>function</th><th>blend</th><th>rounding steps</th>"
           "<th>bound (LSB)</th><th>rounding bound</th><th>measured rounding max</th><th>measured rounding mean</th>"
           "<th>may saturate</th></tr>\n";
    for (const auto& pass : report.at("per_pass"))
        out << "<tr><td class=\"n\">" << pass.at("pass").get<int>() << "</td><td>" << escape_markup(text_of(pass.at("function")))
            << "</td><td>" << escape_markup(text_of(pass.at("blend"))) << "</td><td class=\"n\">"
            << pass.at("rounding_steps").get<int>() << "</td><td class=\"n\">" << number(pass.at("bound_lsb"))
            << "</td><td class=\"n\">" << number(pass.at("rounding_bound_lsb")) << "</td><td class=\"n\">"
            << number(pass.at("measured_rounding_max_lsb")) << "</td><td class=\"n\">"
            << number(pass.at("measured_rounding_mean_lsb")) << "</td><td>"
            << (pass.at("may_saturate").get<bool>() ? "yes" : "no") << "</td></tr>\n";
    out << "</table>\n";

    out << "<h2>Attribution</h2>\n<table><tr><th>share (LSB)</th><th>source</th><th>kind</th></tr>\n";
    for (const auto& entry : report.at("attribution"))
        out << "<tr><td class=\"n\">" << number(entry.at("lsb")) << "</td><td>" << escape_markup(text_of(entry.at("source")))
            << "</td><td>" << escape_markup(text_of(entry.at("kind"))) << "</td></tr>\n";
    out << "</table>\n";
    if (!bound.at("saturation_sites").empty()) {
        out << "<p>May clamp:</p><ul>";
        for (const auto& site : bound.at("saturation_sites"))
            out << "<li>step " << site.at("step").get<int>() << ", "
                << (site.at("unit").get<int>() < 0 ? std::string("blend") : "unit " + std::to_string(site.at("unit").get<int>()))
                << ": up to " << number(site.at("distance_lsb")) << " LSB outside [0,1]</li>";
        out << "</ul>\n";
    }

    out << "<h2>Measured on the bound inputs</h2>\n<p>" << report.at("width").get<int>() << "×"
        << report.at("height").get<int>() << ", " << escape_markup(bindings_text(report.at("bindings"))) << ": max "
        << number(error.at("max_lsb")) << ", mean " << number(error.at("mean_lsb")) << ", rms " << number(error.at("rms_lsb"))
        << " LSB; saturated pixels " << error.at("saturated_pixels").get<std::uint64_t>() << ".</p>\n";

    // The histogram as bars, drawn here so the page needs nothing else.
    const Json& histogram = error.at("histogram");
    std::uint64_t largest = 1;
    for (const auto& bin : histogram) largest = std::max(largest, bin.at("samples").get<std::uint64_t>());
    const int bar = 36, chart_height = 160, label_height = 40;
    const int chart_width = int(histogram.size()) * bar + 20;
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << chart_width << "\" height=\""
        << chart_height + label_height + 20 << "\" font-size=\"10\" role=\"img\" aria-label=\"histogram of |error|\">\n";
    for (std::size_t i = 0; i < histogram.size(); ++i) {
        const auto samples = histogram[i].at("samples").get<std::uint64_t>();
        const int height = samples == 0 ? 0 : std::max(1, int(std::lround(double(chart_height) * double(samples) / double(largest))));
        const int x = 10 + int(i) * bar;
        out << "<rect x=\"" << x + 2 << "\" y=\"" << 10 + chart_height - height << "\" width=\"" << bar - 4 << "\" height=\""
            << height << "\" fill=\"#c0392b\"><title>" << escape_markup(bin_label(histogram[i])) << " LSB: " << samples
            << " samples</title></rect>";
        out << "<text x=\"" << x + bar / 2 << "\" y=\"" << 10 + chart_height + 14 << "\" text-anchor=\"middle\">"
            << escape_markup(bin_label(histogram[i])) << "</text>";
        if (samples > 0)
            out << "<text x=\"" << x + bar / 2 << "\" y=\"" << 10 + chart_height - height - 2 << "\" text-anchor=\"middle\">"
                << samples << "</text>";
        out << "\n";
    }
    out << "<text x=\"10\" y=\"" << chart_height + label_height + 12 << "\">|error| in LSB (bins), samples = pixels × channels</text>";
    out << "</svg>\n";

    if (!heat_map_png.empty()) {
        const Json& heat = report.at("heat_map");
        out << "<h2>Error heat map</h2>\n<p>Each pixel's largest channel error: black 0, red, yellow, white at "
            << number(heat.at("full_scale_lsb")) << " LSB (the bound).</p>\n<img alt=\"error heat map\" width=\""
            << heat.at("width").get<int>() * (heat.at("width").get<int>() < 256 ? 2 : 1) << "\" src=\""
            << png_data_uri(heat_map_png) << "\">\n";
    }

    if (report.contains("candidates")) {
        out << "<h2>Non-dominated plans</h2>\n<table><tr><th></th><th>passes</th><th>copies</th><th>stages</th>"
               "<th>bound (8-bit LSB)</th><th>framebuffer</th><th>objective</th></tr>\n";
        for (const auto& candidate : report.at("candidates"))
            out << "<tr><td>" << (candidate.at("chosen").get<bool>() ? "chosen" : "") << "</td><td class=\"n\">"
                << candidate.at("passes").get<int>() << "</td><td class=\"n\">" << candidate.at("copies").get<int>()
                << "</td><td class=\"n\">" << candidate.at("stages").get<int>() << "</td><td class=\"n\">"
                << number(candidate.at("bound_8bit_lsb")) << "</td><td>" << escape_markup(text_of(candidate.at("framebuffer")))
                << "</td><td>" << escape_markup(text_of(candidate.at("objectives"))) << "</td></tr>\n";
        out << "</table>\n";
    }
    out << "<h2>Report (JSON)</h2>\n<details><summary>every field</summary><pre>" << escape_markup(report.dump(2))
        << "</pre></details>\n</body></html>\n";
    return out.str();
}

std::vector<std::uint8_t> heat_map_pixels(const runtime::ImageF& error_lsb, double full_scale_lsb) {
    std::vector<std::uint8_t> pixels(std::size_t(error_lsb.width) * std::size_t(error_lsb.height) * 4);
    for (std::size_t i = 0; i * 4 < error_lsb.rgba.size(); ++i) {
        double largest = 0;
        for (std::size_t c = 0; c < 4; ++c) largest = std::max(largest, error_lsb.rgba[i * 4 + c]);
        const double t = largest <= 0 ? 0.0 : full_scale_lsb <= 0 ? 1.0 : std::min(1.0, largest / full_scale_lsb);
        // Three equal segments: black → red, red → yellow, yellow → white.
        auto ramp = [&](double from) { return std::uint8_t(std::lround(255.0 * std::clamp((t - from) * 3.0, 0.0, 1.0))); };
        pixels[i * 4 + 0] = ramp(0.0);
        pixels[i * 4 + 1] = ramp(1.0 / 3.0);
        pixels[i * 4 + 2] = ramp(2.0 / 3.0);
        pixels[i * 4 + 3] = 255;
    }
    return pixels;
}

} // namespace passplan::cli
