#include "compiler/compile.hpp"

#include "compiler/assemble.hpp"
#include "compiler/bound.hpp"
#include "compiler/egraph.hpp"
#include "compiler/equality_rules.hpp"
#include "compiler/lower.hpp"
#include "compiler/lower_bound.hpp"
#include "compiler/print_ir.hpp"
#include "compiler/simplify.hpp"
#include "compiler/sync_order.hpp"
#include "grammar/parse.hpp"
#include "grammar/printer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <set>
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

// What plans are compared by: passes, then copies, then texture stages.
std::tuple<int, int, int> plan_cost(const plan::Plan& plan) {
    const auto summary = plan::summarize(plan);
    return std::tuple(summary.passes, summary.copies, summary.stages);
}

// The plan of a simplified graph: RGB and alpha scheduled, then assembled. InputError when
// the target cannot compute it.
Assembled plan_graph(ir::Graph& g, const Target& target, const CompileOptions& options) {
    const ir::Output output = g.output;
    // Classic modes pass alpha through a unit whose texture is RGB: the inputs whose alpha
    // is never read are bound so (GL_COMBINE gains nothing from it).
    g.rgb_inputs = target.has_combine() ? std::set<std::string>{} : ir::inputs_without_alpha_reads(g);

    Scheduler scheduler(g, target, options.schedule);
    auto schedule_group = [&](Scheduler& with, ir::NodeId node, ChannelGroup group, const char* name) {
        auto schedule = logged(options, name, [&] { return with.schedule(node, group); },
                               [&](const std::optional<Schedule>& result) {
                                   return describe_schedule(result) + ", " + std::to_string(with.search_steps()) +
                                          " search steps" +
                                          (with.search_was_cut() ? " (search budget spent: finished greedily, may not be minimal)" : "") +
                                          (result && with.search_gave_up() ? " (search limit reached: the best plan found by then)" : "");
                               });
        if (!schedule) {
            auto [culprit, why] = with.explain_failure(node, group);
            ir::fail_at(g, culprit, why);
        }
        return *schedule;
    };
    auto assembled = [&](const Schedule& rgb, const std::optional<Schedule>& alpha) {
        return logged(options, "assemble", [&] { return assemble(g, target, rgb, alpha ? &*alpha : nullptr); },
                      [](const Assembled& assembled) {
                          auto summary = plan::summarize(assembled.plan);
                          return std::to_string(summary.passes) + " passes, " + std::to_string(summary.copies) +
                                 " copies, " + std::to_string(summary.stages) + " stages";
                      });
    };
    Schedule rgb = schedule_group(scheduler, output.rgb, ChannelGroup::Rgb, "schedule rgb");
    std::optional<Schedule> alpha;
    if (has_alpha(target.framebuffer.format))
        alpha = schedule_group(scheduler, output.alpha, ChannelGroup::Alpha, "schedule alpha");
    Assembled chosen = assembled(rgb, alpha);

    // An RGB pass that blends by its own alpha shares no pass with an alpha pass that blends
    // otherwise: lerp(A, B, C.a) is 2 passes in RGB by (SRC_ALPHA, ONE_MINUS_SRC_ALPHA) and 2
    // in alpha by (ONE, ONE), but 3 merged. Where the merge lost passes, RGB is planned again
    // as the alpha group is — as sums of products — and the plan with fewer passes is kept.
    const int merged_passes = plan::summarize(chosen.plan).passes;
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
            Assembled replanned = assembled(*other, alpha);
            if (plan_cost(replanned.plan) < plan_cost(chosen.plan)) chosen = std::move(replanned);
        }
    }
    return chosen;
}

// Expressions with more operations than this are planned as written: an e-graph of a large
// expression, and a plan for each of its forms, would cost more than the forms save.
constexpr int max_equality_operations = 32;
// The forms planned: the output class's nodes, smallest first; more while the best plan
// found clamps on the way, as a larger form may be the one that clamps nothing.
constexpr std::size_t max_equal_forms = 6;
constexpr std::size_t max_equal_forms_while_clamping = 24;
// The exhaustive search of each form stops (and finishes greedily) after this many steps.
constexpr int equal_form_search_budget = 500;

// Grows the e-graph of the compiled graph's outputs by the equality rules, extracts its
// forms — each node of the output's class, its operands in their smallest forms — plans
// each, and keeps the cheapest plan (the one given wins ties). `compiled.plan` is absent
// when the graph as written could not be planned: then any form planned wins. True when a
// form replaced the graph.
bool try_equal_forms(Compiled& compiled, bool planned, const Target& target, const CompileOptions& options) {
    const ir::Graph& g = compiled.graph;
    const ir::Output output = g.output;
    const int operations =
        operation_count(g, output.rgb) + (output.alpha != output.rgb ? operation_count(g, output.alpha) : 0);
    if (operations > max_equality_operations) {
        if (options.log)
            *options.log << "passplan: equality saturation: skipped (" << operations << " operations, more than "
                         << max_equality_operations << ")\n";
        return false;
    }
    const bool for_error = options.schedule.objective == ScheduleObjective::Error;
    auto bound_of = [](const plan::Plan& plan, const ir::Graph& graph, const PlanMeaning& meaning) {
        return bound_plan(plan, bound_facts_for(graph, meaning));
    };
    const std::optional<ErrorBound> written =
        planned ? std::optional(bound_of(compiled.plan, g, compiled.meaning)) : std::nullopt;
    // A plan at the lower bound that clamps nothing on the way has nothing left to gain in
    // time: another form could only round less. One that clamps may have an equal form that
    // does not in as many passes (A − B + ½ as ADD_SIGNED).
    if (!for_error && written && written->saturation_lsb == 0 && meets(compiled.plan, pass_lower_bound(g, target))) {
        if (options.log) *options.log << "passplan: equality saturation: skipped (the plan meets the lower bound)\n";
        return false;
    }
    const auto start = std::chrono::steady_clock::now();
    EGraph egraph;
    std::map<ir::NodeId, ClassId> done;
    const ClassId rgb_class = egraph.add_graph(g, output.rgb, done);
    const ClassId alpha_class = egraph.add_graph(g, output.alpha, done);
    const SaturationLog saturation = saturate(egraph);
    const ClassId rgb = egraph.find(rgb_class), alpha = egraph.find(alpha_class);
    const SmallestTerms terms(egraph);
    std::vector<ir::Node> tops = egraph.nodes(rgb);
    std::stable_sort(tops.begin(), tops.end(),
                     [&](const ir::Node& a, const ir::Node& b) { return terms.size_of(a) < terms.size_of(b); });
    if (tops.size() > max_equal_forms_while_clamping)
        tops.erase(tops.begin() + std::ptrdiff_t(max_equal_forms_while_clamping), tops.end());

    // Forms compare by passes, copies, then bound. A form whose bound is more than one LSB
    // above the written form's is not taken however few its passes: an equal real value is
    // not an equal 8-bit one where a form leaves [0, 1] on the way ((1 − B·C) − (1 − A)
    // equals A − B·C, but its pass computes A − 1 < 0, which the combiner clamps). Where the
    // written form has no plan, a form is taken only if nothing it computes is clamped.
    // Time: passes, copies, bound, stages. Error (--optimize error): the bound first.
    auto key = [for_error](const plan::Plan& plan, double bound) {
        const auto [passes, copies, stages] = plan_cost(plan);
        const long long lsb = std::llround(bound * 1e6);
        using Key = std::tuple<long long, long long, long long, long long>;
        return for_error ? Key(lsb, passes, copies, stages) : Key(passes, copies, lsb, stages);
    };
    std::optional<decltype(key(compiled.plan, 0.0))> best_key;
    if (written) best_key = key(compiled.plan, written->max_lsb);
    constexpr double bound_slack_lsb = 1.0;

    std::set<std::string> seen{ir::print_output(g)};
    std::size_t tried = 0;
    bool best_clamps = !written || written->saturation_lsb > 0;
    std::optional<std::string> kept;
    CompileOptions quiet = options;
    quiet.log = nullptr;
    quiet.schedule.search_budget = std::min(quiet.schedule.search_budget, equal_form_search_budget);
    for (const ir::Node& top : tops) {
        ir::Graph form;
        form.source_name = g.source_name;
        form.source_text = g.source_text;
        const std::vector<std::pair<ClassId, ir::Node>> roots{{rgb, top}, {alpha, alpha == rgb ? top : terms.node(alpha)}};
        const std::vector<ir::NodeId> ids = extract(egraph, terms, roots, form);
        form.output = {ids[0], ids[1]};
        const std::string text = ir::print_output(form);
        if (!seen.insert(text).second) continue; // the written form, or one already planned
        if (tried == max_equal_forms && !best_clamps) break;
        ++tried;
        Assembled planned_form;
        try {
            planned_form = plan_graph(form, target, quiet);
        } catch (const InputError&) {
            continue; // a form the target cannot compute
        }
        const plan::Plan& plan = planned_form.plan;
        // In time, a plan with more passes or copies than the best loses whatever its bound.
        if (!for_error && best_key) {
            const auto [passes, copies, stages] = plan_cost(plan);
            if (std::pair<long long, long long>(passes, copies) > std::pair(std::get<0>(*best_key), std::get<1>(*best_key)))
                continue;
        }
        const ErrorBound form_bound = bound_of(plan, form, planned_form.meaning);
        const double bound = form_bound.max_lsb;
        if (written ? bound > written->max_lsb + bound_slack_lsb : form_bound.saturation_lsb > 0) continue;
        if (best_key && key(plan, bound) >= *best_key) continue;
        best_key = key(plan, bound);
        compiled = Compiled{std::move(form), std::move(planned_form.plan), std::move(planned_form.meaning)};
        kept = text;
        best_clamps = form_bound.saturation_lsb > 0;
        // In time, a plan at the lower bound that clamps nothing is beaten by none: the rest
        // could only round less.
        if (!for_error && form_bound.saturation_lsb == 0 && meets(compiled.plan, pass_lower_bound(compiled.graph, target)))
            break;
    }
    if (options.log) {
        const double elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        *options.log << "passplan: equality saturation (" << elapsed_ms << " ms): " << saturation.nodes << " e-nodes in "
                     << saturation.classes << " classes after " << saturation.rounds << " rounds"
                     << (saturation.saturated ? " (saturated)" : " (limit reached)") << "; " << tried
                     << " other forms planned; " << (kept ? "kept " + *kept : std::string("kept the form as written"))
                     << "\n";
    }
    return kept.has_value();
}

} // namespace

Compiled compile_graph(ir::Graph graph, const Target& target, const CompileOptions& options) {
    ir::Graph simplified = logged(options, "simplify", [&] { return simplify(graph); },
                                  [](const ir::Graph& g) { return ir::print_output(g); });
    Compiled compiled{std::move(simplified), {}, {}};
    // The expression as written is planned first; its failure is the one reported when no
    // equal form can be planned either, as it points at what the user wrote.
    std::exception_ptr failure;
    try {
        Assembled assembled = plan_graph(compiled.graph, target, options);
        compiled.plan = std::move(assembled.plan);
        compiled.meaning = std::move(assembled.meaning);
    } catch (const InputError&) {
        failure = std::current_exception();
    }
    bool replaced = false;
    replaced = try_equal_forms(compiled, !failure, target, options);
    if (failure && !replaced) std::rethrow_exception(failure);
    order_for_sync(compiled.plan, compiled.meaning);
    ir::Graph& g = compiled.graph;
    if (options.log) *options.log << "passplan: " << describe_against(compiled.plan, pass_lower_bound(g, target)) << "\n";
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
