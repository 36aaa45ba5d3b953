#pragma once
// A small, deterministic SVG writer for the scatter and line plots that `passplan bench` and
// `passplan stress` leave beside their reports: two axes with ticks (linear or log10),
// points with a tooltip each (<title>, shown on hover by every browser), polyline series
// (solid or dashed) and a legend. The same plot always gives the same bytes, so a plot can be
// compared and checked in tests.
//
// A log axis cannot place 0; errors of exactly 0 LSB are common (exact plans), so a log axis
// draws values ≤ 0 on a separate tick labelled "0" one decade below the smallest decade.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace passplan {

struct PlotAxis {
    std::string label;
    bool log_scale = false;
};

// One marker; `style` picks its colour from the palette (and the legend entry of that style).
struct PlotPoint {
    double x = 0;
    double y = 0;
    std::string tooltip; // shown on hover; empty: none
    std::size_t style = 0;
};

// A polyline through `points` in the given order.
struct PlotLine {
    std::vector<std::pair<double, double>> points;
    std::size_t style = 0;
    bool dashed = false;
    bool thick = false; // the Pareto front and other lines to stand out
    std::string tooltip;
};

struct LegendEntry {
    std::string label;
    std::size_t style = 0;
    bool line = false; // a line sample instead of a marker
    bool dashed = false;
};

struct Plot {
    std::string title;
    PlotAxis x;
    PlotAxis y;
    std::vector<PlotPoint> points;
    std::vector<PlotLine> lines;
    std::vector<LegendEntry> legend;
    int width = 900;
    int height = 600;
};

// The palette's colour for `style` ("#1f77b4", …); styles past its end wrap around.
std::string plot_color(std::size_t style);

// The whole SVG document, UTF-8, ending in a newline.
std::string render_svg(const Plot& plot);

// Indices of the points no other point dominates when both coordinates are to be small:
// (x, y) is dominated by (x', y') when x' ≤ x and y' ≤ y and one is smaller. Sorted by x
// (then y); of equal points the first is kept.
std::vector<std::size_t> pareto_front(const std::vector<std::pair<double, double>>& points);

// Tick positions for [low, high]: 1-2-5 steps for a linear axis (about five ticks, the
// range widened to whole steps), whole decades for a log axis (low, high > 0).
std::vector<double> axis_ticks(double low, double high, bool log_scale);

} // namespace passplan
