#pragma once
// The forms of a `passplan analyze` report. The JSON document (built by the command, its
// fields listed in docs/cli.md) is the single source: the text form and the self-contained
// HTML page (tables, an inline SVG histogram, the heat map as a data: URI) are rendered
// from it, so the three always show the same figures.

#include "runtime/image.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace passplan::cli {

// Aligned text: summary, [found, bound], per-pass table, attribution, histogram, candidates.
std::string render_analyze_text(const nlohmann::ordered_json& report);

// One HTML page with everything in it; `heat_map_png` (PNG bytes, may be empty) is embedded.
std::string render_analyze_html(const nlohmann::ordered_json& report, std::string_view heat_map_png);

// The heat map of an error image (LSB per pixel and channel): each pixel shows its largest
// channel error e as a colour of the ramp black → red → yellow → white over [0, full_scale_lsb]
// (white: at full scale or above; full_scale_lsb ≤ 0 makes every pixel with error white).
// RGBA8, top row first, alpha 255.
std::vector<std::uint8_t> heat_map_pixels(const runtime::ImageF& error_lsb, double full_scale_lsb);

} // namespace passplan::cli
