#include "compiler/assemble.hpp"

#include "compiler/pass_builder.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace passplan::compiler {

using ir::NodeId;

namespace {

// One step of the merged sequence: indices into the RGB and alpha schedules (−1: absent).
struct Pairing {
    int rgb = -1;
    int alpha = -1;
};

} // namespace

plan::Plan assemble(const ir::Graph& graph, const Target& target, const Schedule& rgb, const Schedule* alpha) {
    const bool stores_alpha = has_alpha(target.framebuffer.format);
    TextureNames rgb_names, alpha_names;
    const PassBuilder builder(graph, target, rgb_names, alpha_names, true);
    const PassBuilder checker(graph, target, rgb_names, alpha_names, false);
    const auto& r = rgb.steps;
    static const std::vector<HalfStep> no_steps;
    const auto& a = alpha ? alpha->steps : no_steps;

    auto compatible = [&](std::size_t i, std::size_t j) {
        const auto* rp = std::get_if<PassHalf>(&r[i]);
        const auto* ap = std::get_if<PassHalf>(&a[j]);
        if (rp && ap) return checker.build(rp, ap).has_value();
        return !rp && !ap; // two copies
    };

    // Longest common subsequence of compatible steps; a straight zip first, which is what
    // `out = expr` gives, and a greedy walk for schedules too long for the table.
    std::vector<Pairing> order;
    const std::size_t n = r.size(), m = a.size();
    bool zipped = n == m;
    for (std::size_t i = 0; zipped && i < n; ++i) zipped = compatible(i, i);
    if (zipped) {
        for (std::size_t i = 0; i < n; ++i) order.push_back({int(i), int(i)});
    } else if (n * m <= 250000) {
        std::vector<std::vector<int>> table(n + 1, std::vector<int>(m + 1, 0));
        for (std::size_t i = n; i-- > 0;)
            for (std::size_t j = m; j-- > 0;) {
                int skip = std::max(table[i + 1][j], table[i][j + 1]);
                table[i][j] = compatible(i, j) ? std::max(skip, table[i + 1][j + 1] + 1) : skip;
            }
        std::size_t i = 0, j = 0;
        while (i < n || j < m) {
            if (i < n && j < m && compatible(i, j) && table[i][j] == table[i + 1][j + 1] + 1) {
                order.push_back({int(i++), int(j++)});
            } else if (i < n && (j == m || table[i + 1][j] >= table[i][j + 1])) {
                order.push_back({int(i++), -1});
            } else {
                order.push_back({-1, int(j++)});
            }
        }
    } else {
        std::size_t i = 0, j = 0;
        while (i < n || j < m) {
            if (i < n && j < m && compatible(i, j)) order.push_back({int(i++), int(j++)});
            else if (i < n) order.push_back({int(i++), -1});
            else order.push_back({-1, int(j++)});
        }
    }

    // Last step that reads each temporary, so that its name can be reused afterwards.
    auto reads = [&](const HalfStep& step, const std::string& name) {
        const auto* pass = std::get_if<PassHalf>(&step);
        if (!pass) return false;
        for (const Chain* chain : {&pass->chain, pass->source_alpha ? &*pass->source_alpha : nullptr}) {
            if (!chain) continue;
            for (NodeId texture : chain->textures())
                if (graph[texture].name == name) return true;
        }
        return false;
    };
    auto last_use = [&](const std::vector<HalfStep>& steps, bool is_rgb, std::size_t copy_index, const std::string& name) {
        std::size_t last = 0;
        for (std::size_t k = 0; k < order.size(); ++k) {
            int index = is_rgb ? order[k].rgb : order[k].alpha;
            if (index > int(copy_index) && reads(steps[std::size_t(index)], name)) last = k;
        }
        return last;
    };

    plan::Plan plan;
    plan.version = plan::format_version;
    plan.target = target.name;
    plan.framebuffer = target.framebuffer.format;
    plan.rounding = target.rounding;
    std::vector<std::pair<std::string, std::size_t>> live; // temporary name, last step reading it
    int next_temporary = 0;
    std::vector<std::string> free_names;

    for (std::size_t k = 0; k < order.size(); ++k) {
        // Names whose last reader has run are free again.
        for (auto it = live.begin(); it != live.end();) {
            if (it->second < k) {
                free_names.push_back(it->first);
                it = live.erase(it);
            } else {
                ++it;
            }
        }
        const HalfStep* rs = order[k].rgb >= 0 ? &r[std::size_t(order[k].rgb)] : nullptr;
        const HalfStep* as = order[k].alpha >= 0 ? &a[std::size_t(order[k].alpha)] : nullptr;
        const auto* rp = rs ? std::get_if<PassHalf>(rs) : nullptr;
        const auto* ap = as ? std::get_if<PassHalf>(as) : nullptr;
        if (rp || ap) {
            auto alone = [&](const PassHalf* r_half, const PassHalf* a_half) {
                auto built = builder.build(r_half, a_half);
                // The scheduler only produces halves that fit a pass on their own.
                if (!built) throw std::logic_error("assemble: a scheduled pass does not fit the target");
                plan.steps.emplace_back(std::in_place_type<plan::Pass>, std::move(*built));
            };
            if (rp && ap && !checker.build(rp, ap)) {
                // Could not share after all (temporary names): run the halves one after the other.
                alone(rp, nullptr);
                alone(nullptr, ap);
            } else {
                alone(rp, ap);
            }
            continue;
        }
        // A copy (of one group, or both at once).
        std::string name;
        if (!free_names.empty()) {
            std::sort(free_names.begin(), free_names.end());
            name = free_names.front();
            free_names.erase(free_names.begin());
        } else {
            name = "t" + std::to_string(next_temporary++);
        }
        plan::Copy copy;
        copy.temporary = name;
        copy.format = stores_alpha ? TextureFormat::Rgba : TextureFormat::Rgb;
        std::size_t last = k;
        if (rs) {
            const auto& c = std::get<CopyHalf>(*rs);
            rgb_names[graph[c.temporary].name] = name;
            last = std::max(last, last_use(r, true, std::size_t(order[k].rgb), graph[c.temporary].name));
            copy.result = builder.describe_value(c.value, ChannelGroup::Rgb);
        }
        if (as) {
            const auto& c = std::get<CopyHalf>(*as);
            alpha_names[graph[c.temporary].name] = name;
            last = std::max(last, last_use(a, false, std::size_t(order[k].alpha), graph[c.temporary].name));
            std::string text = builder.describe_value(c.value, ChannelGroup::Alpha);
            if (!rs) copy.result = "alpha: " + text;
            else if (text != copy.result) copy.result = "rgb: " + copy.result + "; alpha: " + text;
        }
        live.emplace_back(name, last);
        plan.steps.emplace_back(std::move(copy));
    }

    // Inputs the caller binds.
    for (const auto& step : plan.steps) {
        const auto* pass = std::get_if<plan::Pass>(&step);
        if (!pass) continue;
        for (const auto& stage : pass->stages) {
            bool is_input = !stage.texture.empty();
            for (const auto& other : plan.steps)
                if (const auto* copy = std::get_if<plan::Copy>(&other); copy && copy->temporary == stage.texture) is_input = false;
            if (is_input && std::find(plan.textures.begin(), plan.textures.end(), stage.texture) == plan.textures.end())
                plan.textures.push_back(stage.texture);
            for (const plan::Combiner* combiner : {&stage.rgb, &stage.alpha})
                for (const auto& argument : combiner->arguments)
                    if (argument.source == CombineSource::PrimaryColor) plan.uses_primary_color = true;
        }
    }
    // Without texturing, and in classic modes other than REPLACE, unit 0 reads the primary
    // colour, which is the bound `color` unless the pass sets it.
    for (const auto& step : plan.steps)
        if (const auto* pass = std::get_if<plan::Pass>(&step); pass && !pass->primary_color) {
            if (pass->stages.empty()) plan.uses_primary_color = true;
            else if (!target.has_combine() && pass->stages[0].mode != TexEnvMode::Replace) plan.uses_primary_color = true;
        }
    std::sort(plan.textures.begin(), plan.textures.end());
    return plan;
}

} // namespace passplan::compiler
