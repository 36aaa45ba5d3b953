#include "analysis/worst_case_search.hpp"

#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/metrics.hpp"
#include "runtime/prng.hpp"
#include "runtime/reference.hpp"

#include <algorithm>
#include <deque>
#include <set>

namespace passplan::analysis {

namespace {

using Sample = std::vector<std::uint8_t>; // one code per input channel (InputChannel index)

// Codes where rounding and clamping tend to be at their worst; random bytes favour them.
constexpr std::uint8_t edge_codes[] = {0, 1, 2, 127, 128, 129, 253, 254, 255};

struct Evaluated {
    double error_lsb = 0;
    int channel = 0;
};

// The inputs' channels, in a fixed order: the plan's textures, the graph's, then `color`.
class SearchSpace {
public:
    SearchSpace(const plan::Plan& plan, const ir::Graph& graph) {
        std::set<std::string> names(plan.textures.begin(), plan.textures.end());
        bool color = plan.uses_primary_color;
        for (ir::NodeId id : ir::live_nodes(graph)) {
            if (graph[id].op == ir::Op::Texture) names.insert(graph[id].name);
            if (graph[id].op == ir::Op::PrimaryColor) color = true;
        }
        inputs_.assign(names.begin(), names.end());
        if (color) inputs_.push_back("color");
        for (const auto& input : inputs_)
            for (int channel = 0; channel < 4; ++channel) channels_.push_back({input, channel});
    }

    const std::vector<std::string>& inputs() const { return inputs_; }
    std::size_t size() const { return channels_.size(); }
    std::size_t index_of(const InputChannel& channel) const {
        return std::size_t(std::find(channels_.begin(), channels_.end(), channel) - channels_.begin());
    }

    // Fills one texture per input, sample i at pixel i (the rest repeat the last sample).
    runtime::Bindings bindings_for(const std::vector<Sample>& samples, int width, int height) const {
        runtime::Bindings bindings;
        for (std::size_t input = 0; input < inputs_.size(); ++input) {
            runtime::Texture texture;
            texture.width = width;
            texture.height = height;
            texture.texels.resize(std::size_t(width) * std::size_t(height));
            for (std::size_t pixel = 0; pixel < texture.texels.size(); ++pixel) {
                const Sample& sample = samples[std::min(pixel, samples.size() - 1)];
                for (int channel = 0; channel < 4; ++channel)
                    texture.texels[pixel][std::size_t(channel)] = sample[input * 4 + std::size_t(channel)];
            }
            if (inputs_[input] == "color") bindings.primary_color = std::move(texture);
            else bindings.textures.emplace(inputs_[input], std::move(texture));
        }
        return bindings;
    }

    std::map<std::string, runtime::Rgba8> values_of(const Sample& sample) const {
        std::map<std::string, runtime::Rgba8> values;
        for (std::size_t input = 0; input < inputs_.size(); ++input)
            for (int channel = 0; channel < 4; ++channel)
                values[inputs_[input]][std::size_t(channel)] = sample[input * 4 + std::size_t(channel)];
        return values;
    }

private:
    std::vector<std::string> inputs_;
    std::vector<InputChannel> channels_;
};

class Evaluator {
public:
    Evaluator(const plan::Plan& plan, const ir::Graph& graph, const SearchSpace& space, const WorstCaseOptions& options)
        : plan_(plan), graph_(graph), space_(space) {
        execute_options_.rounding = options.rounding;
        execute_options_.dither_override = options.dither;
        execute_options_.tile_size = 64;
        const auto& bits = info(plan.framebuffer).bits;
        for (int channel = 0; channel < 4; ++channel) measured_[std::size_t(channel)] = bits[std::size_t(channel)] > 0;
    }

    const std::array<bool, 4>& measured() const { return measured_; }

    // The error of every sample, in a batch of width × height pixels (≥ samples.size()).
    std::vector<Evaluated> evaluate(const std::vector<Sample>& samples, int width, int height) {
        runtime::Bindings bindings = space_.bindings_for(samples, width, height);
        runtime::Framebuffer framebuffer = runtime::make_framebuffer(width, height, plan_.framebuffer, plan_.depth_bits, plan_.stencil_bits);
        execute(plan_, bindings, framebuffer, execute_options_);
        runtime::ImageF exact = runtime::reference_exact(graph_, bindings, width, height);
        runtime::ImageF error = error_image_lsb(framebuffer, exact);
        std::vector<Evaluated> results(samples.size());
        for (std::size_t i = 0; i < samples.size(); ++i)
            for (int channel = 0; channel < 4; ++channel) {
                const double value = error.rgba[i * 4 + std::size_t(channel)];
                if (measured_[std::size_t(channel)] && value > results[i].error_lsb) results[i] = {value, channel};
            }
        evaluated_ += samples.size();
        return results;
    }

    std::uint64_t evaluated() const { return evaluated_; }

private:
    const plan::Plan& plan_;
    const ir::Graph& graph_;
    const SearchSpace& space_;
    runtime::ExecuteOptions execute_options_;
    std::array<bool, 4> measured_{};
    std::uint64_t evaluated_ = 0;
};

// The largest error so far, the first sample to reach it.
struct Best {
    Evaluated value;
    Sample sample;
    bool seen = false;

    void offer(const Evaluated& candidate, const Sample& candidate_sample) {
        if (!seen || candidate.error_lsb > value.error_lsb) {
            value = candidate;
            sample = candidate_sample;
            seen = true;
        }
    }
};

// Splits the input channels into two groups so that no measured output channel reads two
// channels of one group; nullopt when impossible (some output reads three, or an odd cycle).
// Returns the group of every input channel (channels no output reads: group 0) and how many
// groups are used (0, 1 or 2).
std::optional<std::pair<std::vector<int>, int>> exhaustive_groups(
    const SearchSpace& space, const std::array<std::vector<InputChannel>, 4>& dependencies,
    const std::array<bool, 4>& measured) {
    const std::size_t n = space.size();
    std::vector<std::vector<std::size_t>> conflicts(n);
    int groups = 0;
    for (int channel = 0; channel < 4; ++channel) {
        if (!measured[std::size_t(channel)]) continue;
        const auto& reads = dependencies[std::size_t(channel)];
        if (reads.size() > 2) return std::nullopt;
        groups = std::max(groups, int(reads.size()));
        if (reads.size() == 2) {
            const std::size_t a = space.index_of(reads[0]), b = space.index_of(reads[1]);
            conflicts[a].push_back(b);
            conflicts[b].push_back(a);
        }
    }
    std::vector<int> group(n, -1);
    for (std::size_t start = 0; start < n; ++start) {
        if (group[start] >= 0) continue;
        group[start] = 0;
        std::deque<std::size_t> queue{start};
        while (!queue.empty()) {
            const std::size_t at = queue.front();
            queue.pop_front();
            for (std::size_t next : conflicts[at]) {
                if (group[next] < 0) {
                    group[next] = 1 - group[at];
                    queue.push_back(next);
                } else if (group[next] == group[at]) {
                    return std::nullopt;
                }
            }
        }
    }
    return std::make_pair(group, groups);
}

WorstCase finish(const Best& best, const SearchSpace& space, std::uint64_t samples, SearchMethod method) {
    WorstCase result;
    result.max_lsb = best.value.error_lsb;
    result.channel = best.value.channel;
    result.worst_input = space.values_of(best.sample);
    result.samples = samples;
    result.method = method;
    return result;
}

std::uint8_t random_code(runtime::SplitMix64& random) {
    const std::uint64_t bits = random.next();
    if ((bits & 3) == 0) return edge_codes[(bits >> 8) % std::size(edge_codes)];
    return std::uint8_t(bits >> 16);
}

} // namespace

const char* name_of(SearchMethod method) {
    return method == SearchMethod::Exhaustive ? "exhaustive" : "random+climb";
}

std::array<std::vector<InputChannel>, 4> output_dependencies(const ir::Graph& graph) {
    // reads[node][c]: the input channels channel c of node reads, built in topological order.
    std::vector<std::array<std::set<InputChannel>, 4>> reads(graph.size());
    for (ir::NodeId id : ir::live_nodes(graph)) {
        const ir::Node& node = graph[id];
        auto& out = reads[id];
        for (int c = 0; c < 4; ++c) {
            const auto channel = std::size_t(c);
            switch (node.op) {
            case ir::Op::Texture: out[channel].insert({node.name, c}); break;
            case ir::Op::PrimaryColor: out[channel].insert({"color", c}); break;
            case ir::Op::Constant: break;
            case ir::Op::Swizzle: out[channel] = reads[node.operands[0]][node.pattern[channel]]; break;
            case ir::Op::Dot3:
                for (int k = 0; k < ir::arity(node.op); ++k)
                    for (std::size_t rgb = 0; rgb < 3; ++rgb)
                        out[channel].insert(reads[node.operands[std::size_t(k)]][rgb].begin(),
                                            reads[node.operands[std::size_t(k)]][rgb].end());
                break;
            default:
                for (int k = 0; k < ir::arity(node.op); ++k)
                    out[channel].insert(reads[node.operands[std::size_t(k)]][channel].begin(),
                                        reads[node.operands[std::size_t(k)]][channel].end());
            }
        }
    }
    std::array<std::vector<InputChannel>, 4> result;
    for (std::size_t c = 0; c < 4; ++c) {
        const auto& from = reads[c < 3 ? graph.output.rgb : graph.output.alpha][c];
        result[c].assign(from.begin(), from.end());
    }
    return result;
}

WorstCase search_worst_case(const plan::Plan& plan, const ir::Graph& graph, const WorstCaseOptions& options) {
    const SearchSpace space(plan, graph);
    Evaluator evaluator(plan, graph, space, options);
    const auto dependencies = output_dependencies(graph);
    Best best;

    if (auto groups = exhaustive_groups(space, dependencies, evaluator.measured())) {
        const auto& [group, used] = *groups;
        const int width = used >= 1 ? 256 : 1, height = used >= 2 ? 256 : 1;
        std::vector<Sample> samples;
        samples.reserve(std::size_t(width) * std::size_t(height));
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                Sample sample(space.size());
                for (std::size_t k = 0; k < sample.size(); ++k) sample[k] = std::uint8_t(group[k] == 0 ? x : y);
                samples.push_back(std::move(sample));
            }
        auto results = evaluator.evaluate(samples, width, height);
        for (std::size_t i = 0; i < samples.size(); ++i) best.offer(results[i], samples[i]);
        return finish(best, space, evaluator.evaluated(), SearchMethod::Exhaustive);
    }

    // --- random phase: keep the worst `climb_starts` points (first found first on ties)
    const std::size_t batch = std::size_t(options.batch_width) * std::size_t(options.batch_height);
    const std::size_t starts = std::max<std::size_t>(1, std::min<std::size_t>(std::size_t(options.climb_starts), batch));
    runtime::SplitMix64 random(options.seed);
    std::vector<std::pair<Evaluated, Sample>> worst;
    auto keep_worst = [&](std::vector<std::pair<Evaluated, Sample>>& points) {
        std::stable_sort(points.begin(), points.end(),
                         [](const auto& a, const auto& b) { return a.first.error_lsb > b.first.error_lsb; });
        if (points.size() > starts) points.resize(starts);
    };
    const std::uint64_t batches = std::max<std::uint64_t>(1, (options.random_samples + batch - 1) / batch);
    for (std::uint64_t round = 0; round < batches; ++round) {
        std::vector<Sample> samples(batch, Sample(space.size()));
        for (auto& sample : samples)
            for (auto& code : sample) code = random_code(random);
        auto results = evaluator.evaluate(samples, options.batch_width, options.batch_height);
        for (std::size_t i = 0; i < batch; ++i) {
            best.offer(results[i], samples[i]);
            worst.emplace_back(results[i], std::move(samples[i]));
        }
        keep_worst(worst);
    }

    // --- hill climbing: neighbours of each of the worst points, one batch per round
    std::vector<std::size_t> all_channels(space.size());
    for (std::size_t k = 0; k < all_channels.size(); ++k) all_channels[k] = k;
    const std::size_t neighbours = batch / worst.size();
    for (int round = 0; round < options.climb_rounds && !space.inputs().empty(); ++round) {
        std::vector<Sample> samples;
        samples.reserve(batch);
        for (const auto& [value, sample] : worst) {
            // Move what the worst channel reads; an output that reads nothing moves anything.
            std::vector<std::size_t> movable;
            for (const auto& channel : dependencies[std::size_t(value.channel)]) movable.push_back(space.index_of(channel));
            if (movable.empty()) movable = all_channels;
            for (std::size_t j = 0; j < neighbours; ++j) {
                Sample next = sample;
                const int moves = (random.next() & 3) == 0 ? 2 : 1;
                for (int m = 0; m < moves; ++m) {
                    const std::uint64_t bits = random.next();
                    std::uint8_t& code = next[movable[bits % movable.size()]];
                    if (((bits >> 32) & 7) == 0) {
                        code = edge_codes[(bits >> 40) % std::size(edge_codes)];
                    } else {
                        const int step = 1 << ((bits >> 35) & 7);
                        code = std::uint8_t(std::clamp(int(code) + (((bits >> 38) & 1) ? step : -step), 0, 255));
                    }
                }
                samples.push_back(std::move(next));
            }
        }
        auto results = evaluator.evaluate(samples, options.batch_width, options.batch_height);
        for (std::size_t k = 0; k < worst.size(); ++k)
            for (std::size_t j = 0; j < neighbours; ++j) {
                const std::size_t i = k * neighbours + j;
                best.offer(results[i], samples[i]);
                if (results[i].error_lsb > worst[k].first.error_lsb) worst[k] = {results[i], samples[i]};
            }
    }
    return finish(best, space, evaluator.evaluated(), SearchMethod::Sampled);
}

} // namespace passplan::analysis
