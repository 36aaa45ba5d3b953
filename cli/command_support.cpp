#include "cli/command_support.hpp"

#include "compiler/plan_json.hpp"
#include "support/diagnostic.hpp"
#include "support/input_file.hpp"
#include "support/output_files.hpp"
#include "support/thread_pool.hpp"

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <iostream>

namespace passplan::cli {

PixelFormat framebuffer_format_option(const std::string& name, std::string_view context) {
    const auto format = pixel_format_from_name(name);
    if (!format)
        throw InputError("unknown framebuffer format '" + name + "'" + std::string(context) + " (use " +
                         pixel_format_names_list() + ")");
    return *format;
}

RoundingModel rounding_option(const std::string& name) {
    const auto model = enum_from_name<RoundingModel>(name);
    if (!model) throw InputError("unknown rounding model '" + name + "' (use " + enum_names_list<RoundingModel>() + ")");
    return *model;
}

void apply_framebuffer_and_rounding(compiler::Target& target, const std::string& framebuffer,
                                    const std::string& rounding) {
    if (!framebuffer.empty()) compiler::use_framebuffer_format(target, framebuffer_format_option(framebuffer));
    if (!rounding.empty()) target.rounding = rounding_option(rounding);
}

ProgramSource read_program_source(const std::string& expression, const std::string& file) {
    if (!expression.empty() && !file.empty())
        throw InputError("give either an expression or -f FILE, not both");
    if (!file.empty()) return ProgramSource{read_file(file), file == "-" ? "<stdin>" : file};
    if (expression.empty()) throw InputError("no expression given (pass one, or -f FILE)");
    return ProgramSource{expression, "<expr>"};
}

compiler::Compiled plan_from_arguments(const std::string& expression, const std::string& file,
                                       const std::string& plan_file, const compiler::Target& target,
                                       const compiler::CompileOptions& options) {
    if (plan_file.empty()) {
        const ProgramSource source = read_program_source(expression, file);
        return compiler::compile(source.text, source.where, target, options);
    }
    if (!expression.empty() || !file.empty()) throw InputError("give an expression, -f FILE or --plan FILE, not several");
    compiler::Compiled loaded{{}, plan::load_plan_file(plan_file), {}}; // a loaded plan has no known meaning
    if (!loaded.plan.expression.empty())
        loaded.graph = compiler::lower_source(loaded.plan.expression, plan_file + " (expression)");
    return loaded;
}

void require_bindings(const runtime::Bindings& bindings, const plan::Plan& plan) {
    if (const auto name =
            runtime::first_unbound_input(bindings, plan.textures, plan.uses_primary_color, plan::uses_fog(plan)))
        throw InputError(runtime::unbound_input_message(*name) + " (use --bind " + *name + "=SPEC)");
}

void write_output(const std::string& path, std::string_view content) {
    if (path.empty() || path == "-") {
        std::cout << content;
        flush_standard_output();
        return;
    }
    write_file_atomically(path, content);
}

std::string target_option_help() {
    std::string names;
    for (const std::string& name : compiler::builtin_target_names()) names += (names.empty() ? "" : ", ") + name;
    return "Built-in target (" + names + "), gl (what the GL device offers) or a target FILE.json";
}

std::uint64_t whole_number_option(const std::string& text, std::string_view flag, std::uint64_t min, std::uint64_t max) {
    std::uint64_t value = 0;
    bool valid = !text.empty() && text.size() <= 20;
    for (char c : text) {
        if (!valid) break;
        const auto digit = std::uint64_t(c - '0');
        if (c < '0' || c > '9' || value > (UINT64_MAX - digit) / 10) valid = false;
        else value = value * 10 + digit;
    }
    if (!valid || value < min || value > max)
        throw InputError(std::string(flag) + " must be a whole number from " + std::to_string(min) + " to " +
                         std::to_string(max) + " (got '" + text + "')");
    return value;
}

void add_threads_option(CLI::App* command) {
    command->add_option_function<std::string>(
        "--threads",
        [](const std::string& text) {
            set_default_thread_count(int(whole_number_option(text, "--threads", 1, max_thread_count)));
        },
        "Threads that run tiles (default: one per core; every count gives the same bytes)");
}

bool verbose_requested(bool flag) {
    if (flag) return true;
    const char* debug = std::getenv("PASSPLAN_DEBUG");
    return debug && std::string_view(debug) == "1";
}

} // namespace passplan::cli
