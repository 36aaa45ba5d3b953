#include "analysis/bench_suite.hpp"

#include "compiler/bound.hpp"
#include "compiler/compile.hpp"
#include "compiler/target.hpp"
#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/measured_run.hpp"
#include "runtime/reference.hpp"
#include "support/json_document.hpp"
#include "support/json_object_reader.hpp"
#include "support/memory_limit.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <set>

namespace passplan::analysis {

namespace {

const JsonWording bench_wording{};

const std::string& string_field(const JsonObjectReader& entry, const std::string& field) {
    const nlohmann::json* value = entry.find(field);
    if (!value) entry.fail("a suite entry needs a \"" + field + "\" string");
    if (!value->is_string() || value->get_ref<const std::string&>().empty())
        entry.fail(field, "\"" + field + "\" must be a non-empty string");
    return value->get_ref<const std::string&>();
}

// An error in an expression, moved from the expression's own text into the suite file: the
// caret lands inside the JSON string when the string holds the expression unescaped.
[[noreturn]] void fail_in_expression(const JsonDocument& document, const std::string& pointer,
                                     const std::string& expression, const InputError& error) {
    const Diagnostic& diagnostic = error.diagnostic();
    const SourceLocation string_start = document.location_of(pointer);
    const std::size_t body = string_start.offset + 1; // after the opening quote
    if (diagnostic.location && document.text().compare(body, expression.size(), expression) == 0) {
        const std::size_t offset = body + std::min(diagnostic.location->offset, expression.size());
        throw InputError(make_diagnostic(document.where(), document.text(),
                                         locate(document.text(), offset, diagnostic.location->length),
                                         "in the expression: " + diagnostic.message));
    }
    document.fail(pointer, "in the expression: " + diagnostic.message);
}

// The textures (and whether the vertex colour) an expression reads.
std::pair<std::set<std::string>, bool> inputs_of(const ir::Graph& graph) {
    std::set<std::string> textures;
    bool primary = false;
    for (ir::NodeId id : ir::live_nodes(graph)) {
        if (graph[id].op == ir::Op::Texture) textures.insert(graph[id].name);
        if (graph[id].op == ir::Op::PrimaryColor) primary = true;
    }
    return {textures, primary};
}

BenchEntry parse_entry(const JsonDocument& document, const nlohmann::json& value, const std::string& pointer) {
    if (!value.is_object()) document.fail(pointer, "a suite entry is an object with name, expression and bindings");
    const JsonObjectReader fields(document, bench_wording, value, pointer, "a suite entry",
                                  {"name", "expression", "bindings", "description"});
    BenchEntry entry;
    entry.name = string_field(fields, "name");
    entry.expression = string_field(fields, "expression");
    const std::string bindings_pointer = json_pointer_child(pointer, "bindings");
    if (value.contains("bindings")) {
        const nlohmann::json& bindings = value.at("bindings");
        if (!bindings.is_object())
            document.fail(bindings_pointer, "\"bindings\" must be an object of NAME: SPEC strings");
        for (const auto& [name, spec] : bindings.items()) {
            const std::string spec_pointer = json_pointer_child(bindings_pointer, name);
            if (!spec.is_string()) document.fail(spec_pointer, "binding '" + name + "' must be a spec string");
            try {
                runtime::BindingArgument binding = runtime::parse_binding_argument(name + "=" + spec.get<std::string>());
                runtime::parse_texture_source(binding.name, binding.spec);
                entry.bindings.push_back(std::move(binding));
            } catch (const InputError& error) {
                document.fail(spec_pointer, error.diagnostic().message);
            }
        }
    }
    ir::Graph graph;
    try {
        graph = compiler::lower_source(entry.expression, "<expr>");
    } catch (const InputError& error) {
        fail_in_expression(document, json_pointer_child(pointer, "expression"), entry.expression, error);
    }
    const auto [textures, primary] = inputs_of(graph);
    std::set<std::string> bound;
    for (const auto& binding : entry.bindings) bound.insert(binding.name);
    const std::string where = value.contains("bindings") ? bindings_pointer : pointer;
    for (const std::string& texture : textures)
        if (!bound.contains(texture))
            document.fail(where, "entry '" + entry.name + "' reads texture '" + texture + "' but does not bind it");
    if (primary && !bound.contains(std::string(runtime::primary_color_name)))
        document.fail(where, "entry '" + entry.name + "' reads the vertex colour but does not bind \"color\"");
    return entry;
}

double mpix_per_s(const runtime::ImageSize& size, double ms) {
    return ms > 0 ? double(size.width) * double(size.height) / (ms * 1000.0) : 0.0;
}

// One compiled plan, waiting to be measured with and without dithering.
struct Compiled {
    std::size_t entry = 0;
    std::string target;
    RoundingModel rounding = RoundingModel::Exact;
    PixelFormat format = PixelFormat::Rgba8888;
    compiler::Compiled compiled;
};

} // namespace

double median_of(std::vector<double> values) {
    if (values.empty()) return 0;
    std::sort(values.begin(), values.end());
    const std::size_t middle = values.size() / 2;
    return values.size() % 2 ? values[middle] : (values[middle - 1] + values[middle]) / 2;
}

BenchSuite parse_bench_suite(std::string text, std::string where) {
    const JsonDocument document(std::move(text), where);
    const nlohmann::json& root = document.root();
    if (!root.is_object()) document.fail("", "a bench suite is an object with an \"entries\" array");
    const JsonObjectReader fields(document, bench_wording, root, "", "a bench suite", {"description", "entries"});
    BenchSuite suite;
    suite.where = where;
    if (const nlohmann::json* description = fields.find("description")) {
        if (!description->is_string()) fields.fail("description", "\"description\" must be a string");
        suite.description = description->get<std::string>();
    }
    const nlohmann::json* entries = fields.find("entries");
    if (!entries) fields.fail("a bench suite needs an \"entries\" array");
    if (!entries->is_array() || entries->empty()) fields.fail("entries", "\"entries\" must be a non-empty array");
    std::set<std::string> names;
    for (std::size_t i = 0; i < entries->size(); ++i) {
        const std::string pointer = json_pointer_child(fields.child("entries"), i);
        BenchEntry entry = parse_entry(document, (*entries)[i], pointer);
        if (!names.insert(entry.name).second)
            document.fail(json_pointer_child(pointer, "name"), "duplicate entry name '" + entry.name + "'");
        suite.entries.push_back(std::move(entry));
    }
    return suite;
}

namespace {

// One untimed run (the driver compiles its shaders), then config.repeat timed ones.
void time_on_device(const BenchConfig& config, const plan::Plan& plan, const runtime::Bindings& inputs, bool dither,
                    BenchPoint& point) {
    try {
        config.device_run_ms(plan, inputs, config.size, dither);
        std::vector<double> runs;
        for (int run = 0; run < config.repeat; ++run) runs.push_back(config.device_run_ms(plan, inputs, config.size, dither));
        point.device_median_ms = median_of(runs);
    } catch (const InputError& error) {
        point.device_refusal = error.diagnostic().message;
    }
}

} // namespace

BenchResult run_bench(const BenchSuite& suite, const BenchConfig& config, const BenchProgress& progress) {
    if (config.repeat < 1) throw InputError("--repeat must be at least 1");
    const auto started = std::chrono::steady_clock::now();
    BenchResult result;

    // Everything is compiled first: unknown targets and unreadable inputs stop the run here.
    std::map<std::string, compiler::Target> targets;
    for (const std::string& name : config.targets) targets.emplace(name, compiler::resolve_target(name));
    std::vector<Compiled> plans;
    for (std::size_t e = 0; e < suite.entries.size(); ++e) {
        const BenchEntry& entry = suite.entries[e];
        for (const std::string& target_name : config.targets) {
            for (PixelFormat format : config.formats) {
                for (RoundingModel rounding : config.roundings) {
                    compiler::Target target = targets.at(target_name);
                    target.framebuffer.format = format;
                    target.rounding = rounding;
                    try {
                        plans.push_back({e, target_name, rounding, format,
                                         compiler::compile(entry.expression, "<expr>", target)});
                    } catch (const InputError& error) {
                        result.skipped.push_back({entry.name, target_name, format, error.diagnostic().message});
                        break; // the other models fail alike
                    }
                }
            }
        }
    }

    // Memory, before any of it is allocated: every entry's inputs, and the largest run with
    // its references and the framebuffer it times on.
    const std::uint64_t pixels = std::uint64_t(config.size.width) * std::uint64_t(config.size.height);
    std::uint64_t input_count = 0;
    for (const BenchEntry& entry : suite.entries) input_count += entry.bindings.size();
    MemoryEstimate memory;
    memory.add(std::to_string(input_count) + " input textures", pixels * input_count * sizeof(plan::Rgba8));
    std::uint64_t largest_run = 0;
    for (const Compiled& item : plans) {
        // Two framebuffers (the measured run and the timed one), the temporaries, the references.
        const plan::Plan& plan = item.compiled.plan;
        largest_run = std::max(largest_run, pixels * (2 * runtime::framebuffer_bytes_per_pixel(plan) +
                                                      runtime::temporary_count(plan) * sizeof(plan::Rgba8) +
                                                      runtime::reference_bytes_per_pixel(plan)));
    }
    memory.add("the largest run with its references", largest_run);
    check_memory(memory, "bench at " + std::to_string(config.size.width) + "x" + std::to_string(config.size.height));

    std::vector<runtime::Bindings> bindings;
    for (const BenchEntry& entry : suite.entries) bindings.push_back(runtime::build_bindings(entry.bindings, config.size));

    const std::size_t count = plans.size() * config.dither.size();
    std::size_t index = 0;
    std::optional<std::size_t> reference_entry;
    runtime::ImageF exact;
    runtime::ImageF clamped;
    const plan::Plan* clamped_plan = nullptr;
    std::size_t clamped_entry = 0;
    const int width = config.size.width, height = config.size.height;
    for (const Compiled& item : plans) {
        const BenchEntry& entry = suite.entries[item.entry];
        const runtime::Bindings& inputs = bindings[item.entry];
        const plan::Plan& plan = item.compiled.plan;
        if (reference_entry != item.entry) {
            // The expression's meaning, the same for every target and model.
            exact = runtime::reference_exact(compiler::lower_source(entry.expression, "<expr>"), inputs, width, height);
            reference_entry = item.entry;
        }
        runtime::check_bindings_cover(inputs, plan.textures, plan.uses_primary_color);
        // The clamped reference ignores the rounding model, so plans that differ only in it
        // (most do) share one.
        if (!clamped_plan || clamped_plan->steps != plan.steps ||
            has_alpha(clamped_plan->framebuffer) != has_alpha(plan.framebuffer) || clamped_entry != item.entry) {
            clamped = runtime::reference_clamped(plan, inputs, width, height);
            clamped_plan = &plan;
            clamped_entry = item.entry;
        }
        compiler::BoundFacts facts = compiler::bound_facts_for(item.compiled.graph, item.compiled.meaning);
        for (const auto& [name, texture] : inputs.textures) facts.texture_formats[name] = texture.base_format;
        const auto summary = plan::summarize(plan);

        for (bool dither : config.dither) {
            BenchPoint point;
            point.key = {entry.name, item.target, item.rounding, item.format, dither};
            if (progress) progress(index, count, point.key);
            ++index;
            point.expression = plan.expression;
            point.passes = summary.passes;
            point.copies = summary.copies;
            point.stages = summary.stages;

            runtime::ExecuteOptions options;
            options.rounding = item.rounding;
            options.dither_override = dither;
            options.tile_size = config.tile_size;
            // One untimed run warms the caches and gives the image that is measured.
            runtime::Framebuffer framebuffer =
                runtime::make_framebuffer(width, height, plan.framebuffer, plan.depth_bits, plan.stencil_bits);
            runtime::execute(plan, inputs, framebuffer, options);
            for (int run = 0; run < config.repeat; ++run) {
                runtime::Framebuffer scratch =
                    runtime::make_framebuffer(width, height, plan.framebuffer, plan.depth_bits, plan.stencil_bits);
                const auto start = std::chrono::steady_clock::now();
                runtime::execute(plan, inputs, scratch, options);
                point.run_ms.push_back(
                    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
            }
            point.median_ms = median_of(point.run_ms);
            point.min_ms = *std::min_element(point.run_ms.begin(), point.run_ms.end());
            point.max_ms = *std::max_element(point.run_ms.begin(), point.run_ms.end());
            if (config.device_run_ms) time_on_device(config, plan, inputs, dither, point);
            point.median_mpix_per_s = mpix_per_s(config.size, point.median_ms);
            point.min_mpix_per_s = mpix_per_s(config.size, point.max_ms);
            point.max_mpix_per_s = mpix_per_s(config.size, point.min_ms);

            runtime::MetricsOptions metrics;
            metrics.clamped_reference = &clamped;
            point.error = runtime::measure_error(framebuffer, exact, metrics);
            facts.dither = dither;
            point.bound_lsb = compiler::bound_plan(plan, item.rounding, item.format, facts).max_lsb;
            point.within_bound = point.error.max_lsb <= point.bound_lsb * (1 + 1e-9) + 1e-6;
            result.points.push_back(std::move(point));
        }
    }
    result.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    return result;
}

} // namespace passplan::analysis
