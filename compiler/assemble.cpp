#include "compiler/assemble.hpp"

#include "compiler/pass_builder.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace passplan::compiler {

using ir::NodeId;

namespace {

// One step of the merged sequence: indices into the RGB and alpha schedules (−1: absent).
struct Pairing {
    int rgb = -1;
    int alpha = -1;
};

// The merged order of the two schedules: a longest common subsequence of compatible steps
// (a pass pair that one pass can carry, or two copies). A straight zip is tried first, which
// is what `out = expr` gives, and a greedy walk serves schedules too long for the table.
std::vector<Pairing> pair_schedules(const std::vector<HalfStep>& r, const std::vector<HalfStep>& a,
                                    const PassBuilder& checker) {
    auto compatible = [&](std::size_t i, std::size_t j) {
        const auto* rp = std::get_if<PassHalf>(&r[i]);
        const auto* ap = std::get_if<PassHalf>(&a[j]);
        if (rp && ap) return checker.build(rp, ap).has_value();
        return !rp && !ap; // two copies
    };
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
    return order;
}

// Names temporaries t0, t1, … in the merged order. A name is free again once the last step
// reading its temporary has run, and the smallest free name is reused first, so a plan needs
// as many temporary textures as are alive at once.
class TemporaryNamer {
public:
    TemporaryNamer(const ir::Graph& graph, const std::vector<HalfStep>& rgb, const std::vector<HalfStep>& alpha)
        : graph_(graph), rgb_(rgb), alpha_(alpha) {}

    const TextureNames& rgb_names() const { return rgb_names_; }
    const TextureNames& alpha_names() const { return alpha_names_; }

    // Frees the names whose last reader comes before step k.
    void release_before(std::size_t k) {
        for (auto it = live_.begin(); it != live_.end();) {
            if (it->second < k) {
                free_names_.push_back(it->first);
                it = live_.erase(it);
            } else {
                ++it;
            }
        }
    }

    // Names the temporary (or the two halves' temporaries, which share a texture) that step
    // k of `order`, a copy, fills.
    std::string name_copy(const std::vector<Pairing>& order, std::size_t k) {
        std::string name;
        if (!free_names_.empty()) {
            std::sort(free_names_.begin(), free_names_.end());
            name = free_names_.front();
            free_names_.erase(free_names_.begin());
        } else {
            name = "t" + std::to_string(next_temporary_++);
        }
        std::size_t last = k;
        if (order[k].rgb >= 0) {
            const std::string& temporary = temporary_of(rgb_[std::size_t(order[k].rgb)]);
            rgb_names_[temporary] = name;
            last = std::max(last, last_reader(order, rgb_, true, std::size_t(order[k].rgb), temporary));
        }
        if (order[k].alpha >= 0) {
            const std::string& temporary = temporary_of(alpha_[std::size_t(order[k].alpha)]);
            alpha_names_[temporary] = name;
            last = std::max(last, last_reader(order, alpha_, false, std::size_t(order[k].alpha), temporary));
        }
        live_.emplace_back(name, last);
        return name;
    }

private:
    const ir::Graph& graph_;
    const std::vector<HalfStep>& rgb_;
    const std::vector<HalfStep>& alpha_;
    TextureNames rgb_names_, alpha_names_;
    std::vector<std::pair<std::string, std::size_t>> live_; // name, last step reading it
    std::vector<std::string> free_names_;
    int next_temporary_ = 0;

    const std::string& temporary_of(const HalfStep& step) const {
        return graph_[std::get<CopyHalf>(step).temporary].name;
    }

    bool reads(const HalfStep& step, const std::string& name) const {
        const auto* pass = std::get_if<PassHalf>(&step);
        if (!pass) return false;
        for (const Chain* chain : {&pass->chain, pass->source_alpha ? &*pass->source_alpha : nullptr}) {
            if (!chain) continue;
            for (NodeId texture : chain->textures())
                if (graph_[texture].name == name) return true;
        }
        return false;
    }

    // The last step of `order` after the copy `copy_index` whose half reads `name`.
    std::size_t last_reader(const std::vector<Pairing>& order, const std::vector<HalfStep>& steps, bool is_rgb,
                            std::size_t copy_index, const std::string& name) const {
        std::size_t last = 0;
        for (std::size_t k = 0; k < order.size(); ++k) {
            int index = is_rgb ? order[k].rgb : order[k].alpha;
            if (index > int(copy_index) && reads(steps[std::size_t(index)], name)) last = k;
        }
        return last;
    }
};

// The pass carrying both halves, or one pass per half when they cannot share after all
// (their temporaries' names differ).
void emit_passes(Assembled& assembled, const PassBuilder& builder, const PassBuilder& checker, const PassHalf* rgb,
                 const PassHalf* alpha) {
    auto alone = [&](const PassHalf* rgb_half, const PassHalf* alpha_half) {
        auto built = builder.build(rgb_half, alpha_half);
        // The scheduler only produces halves that fit a pass on their own.
        if (!built) throw std::logic_error("assemble: a scheduled pass does not fit the target");
        assembled.plan.steps.emplace_back(std::in_place_type<plan::Pass>, std::move(*built));
        StepMeaning meaning;
        if (rgb_half) meaning.rgb = rgb_half->result;
        if (alpha_half) meaning.alpha = alpha_half->result;
        assembled.meaning.steps.push_back(meaning);
    };
    if (rgb && alpha && !checker.build(rgb, alpha)) {
        alone(rgb, nullptr);
        alone(nullptr, alpha);
    } else {
        alone(rgb, alpha);
    }
}

// A copy of one group, or of both at once, into the temporary `name`.
plan::Copy copy_step(const CopyHalf* rgb, const CopyHalf* alpha, const std::string& name, bool stores_alpha,
                     const PassBuilder& builder) {
    plan::Copy copy;
    copy.temporary = name;
    copy.format = stores_alpha ? TextureFormat::Rgba : TextureFormat::Rgb;
    if (rgb) copy.result = builder.describe_value(rgb->value, ChannelGroup::Rgb);
    if (alpha) {
        std::string text = builder.describe_value(alpha->value, ChannelGroup::Alpha);
        if (!rgb) copy.result = "alpha: " + text;
        else if (text != copy.result) copy.result = "rgb: " + copy.result + "; alpha: " + text;
    }
    return copy;
}

// The inputs the caller binds: every texture a stage reads that no copy makes, and whether
// any pass reads the bound `color`.
void record_inputs(plan::Plan& plan, const Target& target) {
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
}

} // namespace

Assembled assemble(const ir::Graph& graph, const Target& target, const Schedule& rgb, const Schedule* alpha) {
    static const std::vector<HalfStep> no_steps;
    const std::vector<HalfStep>& r = rgb.steps;
    const std::vector<HalfStep>& a = alpha ? alpha->steps : no_steps;
    TemporaryNamer namer(graph, r, a);
    const PassBuilder builder(graph, target, namer.rgb_names(), namer.alpha_names(), true);
    const PassBuilder checker(graph, target, namer.rgb_names(), namer.alpha_names(), false);
    const std::vector<Pairing> order = pair_schedules(r, a, checker);

    Assembled assembled;
    plan::Plan& plan = assembled.plan;
    plan.version = plan::format_version;
    plan.target = target.name;
    plan.framebuffer = target.framebuffer.format;
    plan.rounding = target.rounding;
    for (std::size_t k = 0; k < order.size(); ++k) {
        namer.release_before(k);
        const HalfStep* rs = order[k].rgb >= 0 ? &r[std::size_t(order[k].rgb)] : nullptr;
        const HalfStep* as = order[k].alpha >= 0 ? &a[std::size_t(order[k].alpha)] : nullptr;
        const auto* rp = rs ? std::get_if<PassHalf>(rs) : nullptr;
        const auto* ap = as ? std::get_if<PassHalf>(as) : nullptr;
        if (rp || ap) {
            emit_passes(assembled, builder, checker, rp, ap);
            continue;
        }
        const std::string name = namer.name_copy(order, k);
        const auto* rc = rs ? &std::get<CopyHalf>(*rs) : nullptr;
        const auto* ac = as ? &std::get<CopyHalf>(*as) : nullptr;
        plan.steps.emplace_back(copy_step(rc, ac, name, has_alpha(target.framebuffer.format), builder));
        assembled.meaning.steps.emplace_back();
        for (const CopyHalf* copy : {rc, ac})
            if (copy) assembled.meaning.temporaries.emplace_back(copy->temporary, copy->value);
    }
    record_inputs(plan, target);
    for (const auto& name : plan.textures)
        if (graph.rgb_inputs.count(name)) plan.texture_formats[name] = TextureFormat::Rgb;
    return assembled;
}

} // namespace passplan::compiler
