#include "analysis/bench_fronts.hpp"

#include "support/svg_plot.hpp"

#include <algorithm>
#include <string>
#include <utility>

namespace passplan::analysis {

std::vector<std::vector<std::size_t>> bench_fronts(const std::vector<BenchPoint>& points) {
    std::vector<std::vector<std::size_t>> fronts;
    std::vector<std::pair<std::string, PixelFormat>> groups;
    std::vector<std::vector<std::size_t>> members;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const std::pair<std::string, PixelFormat> group{points[i].key.entry, points[i].key.format};
        auto found = std::find(groups.begin(), groups.end(), group);
        if (found == groups.end()) {
            groups.push_back(group);
            members.emplace_back();
            found = groups.end() - 1;
        }
        members[std::size_t(found - groups.begin())].push_back(i);
    }
    for (const auto& group : members) {
        std::vector<std::pair<double, double>> coordinates;
        for (std::size_t index : group) coordinates.emplace_back(points[index].median_ms, points[index].error.max_lsb);
        std::vector<std::size_t> front;
        for (std::size_t k : pareto_front(coordinates)) front.push_back(group[k]);
        fronts.push_back(std::move(front));
    }
    return fronts;
}


} // namespace passplan::analysis
