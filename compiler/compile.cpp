#include "compiler/compile.hpp"

#include "compiler/assemble.hpp"
#include "compiler/lower.hpp"
#include "compiler/print_ir.hpp"
#include "compiler/simplify.hpp"
#include "grammar/parse.hpp"
#include "grammar/printer.hpp"

#include <algorithm>
#include <chrono>
#include <tuple>

namespace passplan::compiler {

namespace {

// Runs one compiler pass, logging its name, time and (briefly) its result.
template <class Run, class Describe>
auto logged(const CompileOptions& options, const char* name, Run run, Describe describe) {
    auto start = std::chrono::steady_clock::now();
    auto result = run();
    if (options.log) {
        double elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        *options.log << "passplan: " << name << " (" << elapsed_ms << " ms): " << describe(result) << "\n";
    }
    return result;
}

std::string describe_schedule(const std::optional<Schedule>& schedule) {
    if (!schedule) return "cannot be scheduled";
    return std::to_string(schedule->cost.passes) + " passes, " + std::to_string(schedule->cost.copies) +
           " copies, " + std::to_string(schedule->cost.rounding_steps) + " rounding steps";
}

} // namespace

Compiled compile_graph(ir::Graph graph, const Target& target, const CompileOptions& options) {
    ir::Graph simplified = logged(options, "simplify", [&] { return simplify(graph); },
                                  [](const ir::Graph& g) { return ir::print_output(g); });
    Compiled compiled{std::move(simplified), {}};
    ir::Graph& g = compiled.graph;
    const ir::Output output = g.output;

    Scheduler scheduler(g, target, options.schedule);
    auto schedule_group = [&](Scheduler& with, ir::NodeId node, ChannelGroup group, const char* name) {
        auto schedule = logged(options, name, [&] { return with.schedule(node, group); },
                               [&](const std::optional<Schedule>& result) {
                                   return describe_schedule(result) +
                                          (with.search_was_cut() ? " (search budget spent: finished greedily, may not be minimal)" : "");
                               });
        if (!schedule) {
            auto [culprit, why] = with.explain_failure(node, group);
            ir::fail_at(g, culprit, why);
        }
        return *schedule;
    };
    auto assembled = [&](const Schedule& rgb, const std::optional<Schedule>& alpha) {
        return logged(options, "assemble", [&] { return assemble(g, target, rgb, alpha ? &*alpha : nullptr); },
                      [](const plan::Plan& plan) {
                          auto summary = plan::summarize(plan);
                          return std::to_string(summary.passes) + " passes, " + std::to_string(summary.copies) +
                                 " copies, " + std::to_string(summary.stages) + " stages";
                      });
    };
    Schedule rgb = schedule_group(scheduler, output.rgb, ChannelGroup::Rgb, "schedule rgb");
    std::optional<Schedule> alpha;
    if (has_alpha(target.framebuffer.format))
        alpha = schedule_group(scheduler, output.alpha, ChannelGroup::Alpha, "schedule alpha");
    compiled.plan = assembled(rgb, alpha);

    // An RGB pass that blends by its own alpha shares no pass with an alpha pass that blends
    // otherwise: lerp(A, B, C.a) is 2 passes in RGB by (SRC_ALPHA, ONE_MINUS_SRC_ALPHA) and 2
    // in alpha by (ONE, ONE), but 3 merged. Where the merge lost passes, RGB is planned again
    // as the alpha group is — as sums of products — and the plan with fewer passes is kept.
    auto cost = [](const plan::Plan& plan) {
        auto summary = plan::summarize(plan);
        return std::tuple(summary.passes, summary.copies, summary.stages);
    };
    const int merged_passes = plan::summarize(compiled.plan).passes;
    const bool merge_lost = alpha && merged_passes > std::max(rgb.cost.passes, alpha->cost.passes);
    const bool read_source_alpha = std::any_of(rgb.steps.begin(), rgb.steps.end(), [](const HalfStep& step) {
        const auto* pass = std::get_if<PassHalf>(&step);
        return pass && uses_source_alpha(pass->form);
    });
    if (merge_lost && read_source_alpha && options.schedule.objective == ScheduleObjective::Time) {
        ScheduleOptions without = options.schedule;
        without.source_alpha_forms = false;
        Scheduler plain(g, target, without);
        if (auto other = plain.schedule(output.rgb, ChannelGroup::Rgb)) {
            plan::Plan replanned = assembled(*other, alpha);
            if (cost(replanned) < cost(compiled.plan)) compiled.plan = std::move(replanned);
        }
    }
    if (compiled.plan.steps.size() > plan::max_plan_steps)
        throw InputError(Diagnostic{g.source_name, std::nullopt,
                                    "the plan would take " + std::to_string(compiled.plan.steps.size()) +
                                        " steps, more than the " + std::to_string(plan::max_plan_steps) + " a plan may have",
                                    ""});
    compiled.plan.expression = ir::print_output(g);
    return compiled;
}

ir::Graph lower_source(std::string_view source, std::string_view where) {
    return simplify(lower(grammar::parse_program(source, where), where, source));
}

Compiled compile(std::string_view source, std::string_view where, const Target& target, const CompileOptions& options) {
    auto program = logged(options, "parse", [&] { return grammar::parse_program(source, where); },
                          [](const ast::Program& p) {
                              std::string text = grammar::print_program(p);
                              while (!text.empty() && text.back() == '\n') text.pop_back();
                              return text;
                          });
    ir::Graph graph = logged(options, "lower", [&] { return lower(program, where, source); },
                             [](const ir::Graph& g) { return ir::print_output(g); });
    return compile_graph(std::move(graph), target, options);
}

} // namespace passplan::compiler
