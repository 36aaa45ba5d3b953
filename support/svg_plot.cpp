#include "support/svg_plot.hpp"

#include "support/markup.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace passplan {

namespace {

// Tableau 10: distinct in print and for the common colour-vision deficiencies.
constexpr const char* palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

constexpr int margin_left = 80;
constexpr int margin_right = 230; // the legend
constexpr int margin_top = 48;
constexpr int margin_bottom = 64;

std::string coordinate(double value) { return fmt::format("{:.2f}", value); }

std::string tick_label(double value) {
    if (value == 0) return "0";
    return fmt::format("{:g}", value);
}

double nice_step(double range) {
    const double raw = range / 5;
    const double decade = std::pow(10.0, std::floor(std::log10(raw)));
    for (double factor : {1.0, 2.0, 5.0})
        if (factor * decade >= raw * (1 - 1e-12)) return factor * decade;
    return 10 * decade;
}

// Where values of one axis go: [domain_low, domain_high] in the axis's own units (values,
// or decades for a log axis) onto [0, 1].
struct AxisMap {
    bool log_scale = false;
    double domain_low = 0;
    double domain_high = 1;
    bool zero_lane = false; // log axis: values ≤ 0 drawn at domain_low
    std::vector<double> ticks;

    double unit(double value) const {
        double t = value;
        if (log_scale) t = value > 0 ? std::log10(value) : domain_low;
        return (t - domain_low) / (domain_high - domain_low);
    }
};

AxisMap map_axis(const std::vector<double>& values, bool log_scale) {
    AxisMap map;
    map.log_scale = log_scale;
    if (log_scale) {
        double low = std::numeric_limits<double>::infinity(), high = 0;
        for (double value : values) {
            if (value > 0) {
                low = std::min(low, value);
                high = std::max(high, value);
            } else {
                map.zero_lane = true;
            }
        }
        if (high == 0) low = high = 1; // nothing positive: one decade around 1
        double decade_low = std::floor(std::log10(low) + 1e-12);
        double decade_high = std::ceil(std::log10(high) - 1e-12);
        if (decade_high <= decade_low) decade_high = decade_low + 1;
        map.ticks = axis_ticks(std::pow(10.0, decade_low), std::pow(10.0, decade_high), true);
        map.domain_low = decade_low - (map.zero_lane ? 1 : 0);
        map.domain_high = decade_high;
        return map;
    }
    double low = std::numeric_limits<double>::infinity(), high = -std::numeric_limits<double>::infinity();
    for (double value : values) {
        low = std::min(low, value);
        high = std::max(high, value);
    }
    if (values.empty()) low = 0, high = 1;
    if (low == high) {
        if (low == 0) high = 1;
        else low -= std::fabs(low) / 2, high += std::fabs(high) / 2;
    }
    map.ticks = axis_ticks(low, high, false);
    map.domain_low = map.ticks.front();
    map.domain_high = map.ticks.back();
    return map;
}

} // namespace

std::string plot_color(std::size_t style) { return palette[style % std::size(palette)]; }

std::vector<double> axis_ticks(double low, double high, bool log_scale) {
    std::vector<double> ticks;
    if (log_scale) {
        const int first = int(std::floor(std::log10(low) + 1e-12));
        const int last = std::max(first + 1, int(std::ceil(std::log10(high) - 1e-12)));
        const int stride = (last - first) > 10 ? 2 : 1;
        for (int decade = first; decade <= last; decade += stride) ticks.push_back(std::pow(10.0, decade));
        return ticks;
    }
    if (!(high > low)) high = low + 1;
    const double step = nice_step(high - low);
    const double first = std::floor(low / step + 1e-9);
    const double last = std::ceil(high / step - 1e-9);
    for (double k = first; k <= last + 0.5; k += 1) ticks.push_back(k == 0 ? 0.0 : k * step);
    return ticks;
}

std::vector<std::size_t> pareto_front(const std::vector<std::pair<double, double>>& points) {
    std::vector<std::size_t> order(points.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return points[a] < points[b]; });
    std::vector<std::size_t> front;
    double best_y = std::numeric_limits<double>::infinity();
    for (std::size_t index : order) {
        if (points[index].second < best_y) {
            front.push_back(index);
            best_y = points[index].second;
        }
    }
    return front;
}

std::string render_svg(const Plot& plot) {
    std::vector<double> xs, ys;
    for (const auto& point : plot.points) xs.push_back(point.x), ys.push_back(point.y);
    for (const auto& line : plot.lines)
        for (const auto& [x, y] : line.points) xs.push_back(x), ys.push_back(y);
    const AxisMap x_map = map_axis(xs, plot.x.log_scale);
    const AxisMap y_map = map_axis(ys, plot.y.log_scale);

    const double left = margin_left, top = margin_top;
    const double area_width = std::max(100, plot.width - margin_left - margin_right);
    const double area_height = std::max(100, plot.height - margin_top - margin_bottom);
    auto screen_x = [&](double x) { return left + x_map.unit(x) * area_width; };
    auto screen_y = [&](double y) { return top + (1 - y_map.unit(y)) * area_height; };

    std::string svg;
    svg += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    svg += fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
                       "font-family=\"sans-serif\" font-size=\"12\">\n",
                       plot.width, plot.height, plot.width, plot.height);
    svg += "<title>" + escape_markup(plot.title) + "</title>\n";
    svg += fmt::format("<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"white\"/>\n", plot.width, plot.height);
    svg += fmt::format("<text x=\"{}\" y=\"24\" font-size=\"15\" font-weight=\"bold\">{}</text>\n", margin_left,
                       escape_markup(plot.title));

    // Grid, ticks and tick labels.
    svg += "<g class=\"axes\" stroke=\"#ccc\" stroke-width=\"1\">\n";
    for (double tick : x_map.ticks) {
        const std::string x = coordinate(screen_x(tick));
        svg += "<line x1=\"" + x + "\" y1=\"" + coordinate(top) + "\" x2=\"" + x + "\" y2=\"" +
               coordinate(top + area_height) + "\"/>\n";
    }
    for (double tick : y_map.ticks) {
        const std::string y = coordinate(screen_y(tick));
        svg += "<line x1=\"" + coordinate(left) + "\" y1=\"" + y + "\" x2=\"" + coordinate(left + area_width) +
               "\" y2=\"" + y + "\"/>\n";
    }
    svg += "</g>\n";
    svg += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333\"/>\n",
                       coordinate(left), coordinate(top), coordinate(area_width), coordinate(area_height));
    svg += "<g class=\"tick-labels\" fill=\"#333\">\n";
    for (double tick : x_map.ticks)
        svg += "<text x=\"" + coordinate(screen_x(tick)) + "\" y=\"" + coordinate(top + area_height + 16) +
               "\" text-anchor=\"middle\">" + escape_markup(tick_label(tick)) + "</text>\n";
    if (x_map.zero_lane)
        svg += "<text x=\"" + coordinate(left) + "\" y=\"" + coordinate(top + area_height + 16) +
               "\" text-anchor=\"middle\">0</text>\n";
    for (double tick : y_map.ticks)
        svg += "<text x=\"" + coordinate(left - 6) + "\" y=\"" + coordinate(screen_y(tick) + 4) +
               "\" text-anchor=\"end\">" + escape_markup(tick_label(tick)) + "</text>\n";
    if (y_map.zero_lane)
        svg += "<text x=\"" + coordinate(left - 6) + "\" y=\"" + coordinate(top + area_height + 4) +
               "\" text-anchor=\"end\">0</text>\n";
    svg += "</g>\n";
    svg += "<text x=\"" + coordinate(left + area_width / 2) + "\" y=\"" + coordinate(plot.height - 18.0) +
           "\" text-anchor=\"middle\">" + escape_markup(plot.x.label + (plot.x.log_scale ? " (log scale)" : "")) +
           "</text>\n";
    svg += "<text transform=\"translate(20 " + coordinate(top + area_height / 2) +
           ") rotate(-90)\" text-anchor=\"middle\">" +
           escape_markup(plot.y.label + (plot.y.log_scale ? " (log scale)" : "")) + "</text>\n";

    // Lines under the points, so that every point stays visible and hoverable.
    svg += "<g class=\"lines\" fill=\"none\">\n";
    for (const auto& line : plot.lines) {
        std::string path;
        for (const auto& [x, y] : line.points)
            path += (path.empty() ? "" : " ") + coordinate(screen_x(x)) + "," + coordinate(screen_y(y));
        svg += "<polyline points=\"" + path + "\" stroke=\"" + plot_color(line.style) + "\" stroke-width=\"" +
               (line.thick ? "2.5" : "1.5") + "\"" + (line.dashed ? " stroke-dasharray=\"6 4\"" : "") + ">";
        if (!line.tooltip.empty()) svg += "<title>" + escape_markup(line.tooltip) + "</title>";
        svg += "</polyline>\n";
    }
    svg += "</g>\n";
    svg += "<g class=\"points\" stroke=\"white\" stroke-width=\"0.75\">\n";
    for (const auto& point : plot.points) {
        svg += "<circle cx=\"" + coordinate(screen_x(point.x)) + "\" cy=\"" + coordinate(screen_y(point.y)) +
               "\" r=\"4\" fill=\"" + plot_color(point.style) + "\">";
        if (!point.tooltip.empty()) svg += "<title>" + escape_markup(point.tooltip) + "</title>";
        svg += "</circle>\n";
    }
    svg += "</g>\n";

    // Legend, right of the plot area.
    svg += "<g class=\"legend\">\n";
    double legend_y = top + 8;
    const double legend_x = left + area_width + 16;
    for (const auto& entry : plot.legend) {
        const std::string color = plot_color(entry.style);
        if (entry.line)
            svg += "<line x1=\"" + coordinate(legend_x) + "\" y1=\"" + coordinate(legend_y) + "\" x2=\"" +
                   coordinate(legend_x + 22) + "\" y2=\"" + coordinate(legend_y) + "\" stroke=\"" + color +
                   "\" stroke-width=\"2\"" + (entry.dashed ? " stroke-dasharray=\"6 4\"" : "") + "/>\n";
        else
            svg += "<circle cx=\"" + coordinate(legend_x + 11) + "\" cy=\"" + coordinate(legend_y) +
                   "\" r=\"4\" fill=\"" + color + "\"/>\n";
        svg += "<text x=\"" + coordinate(legend_x + 28) + "\" y=\"" + coordinate(legend_y + 4) + "\">" +
               escape_markup(entry.label) + "</text>\n";
        legend_y += 18;
    }
    svg += "</g>\n</svg>\n";
    return svg;
}

} // namespace passplan
