// passplan compile: an expression to a plan of passes for a target, as a listing, JSON, C or Java.

#include "cli/command_support.hpp"
#include "cli/commands.hpp"
#include "cli/gl_backend.hpp"
#include "compiler/compile.hpp"
#include "compiler/emit_c.hpp"
#include "compiler/emit_m3g.hpp"
#include "compiler/emit_text.hpp"
#include "compiler/plan_json.hpp"

#include <iostream>
#include <memory>

namespace passplan::cli {

namespace {

struct CompileCommandOptions {
    std::string expression;
    std::string file;
    std::string target = "gles11";
    std::string format = "text";
    std::string output;
    bool verbose = false;
};

void run_compile(const CompileCommandOptions& options) {
    ProgramSource source = read_program_source(options.expression, options.file);
    compiler::Target target = resolve_target_option(options.target);
    compiler::CompileOptions compile_options;
    if (verbose_requested(options.verbose)) compile_options.log = &std::cerr;
    compiler::Compiled compiled = compiler::compile(source.text, source.where, target, compile_options);
    std::string content;
    if (options.format == "json") content = plan::plan_to_json(compiled.plan);
    else if (options.format == "c") content = plan::emit_c(compiled.plan);
    else if (options.format == "java") content = plan::emit_m3g(compiled.plan, plan::m3g_class_name_for(options.output));
    else content = plan::emit_text(compiled.plan);
    write_output(options.output, content);
}

} // namespace

void add_compile_command(CLI::App& app) {
    auto options = std::make_shared<CompileCommandOptions>();
    CLI::App* command = app.add_subcommand("compile", "Compile an expression into the fewest passes a target allows");
    command->add_option("expression", options->expression, "The expression or program, e.g. 'AB + CD'");
    command->add_option("-f,--file", options->file, "Read the program from FILE instead");
    command->add_option("-t,--target", options->target, target_option_help())->capture_default_str();
    command->add_option("--format", options->format, "Output: text (a listing), json (the plan), c (GL ES 1.1 calls) or java (M3G 1.1 objects)")
        ->check(CLI::IsMember({"text", "json", "c", "java"}))
        ->capture_default_str();
    command->add_option("-o,--output", options->output, "Write to FILE (atomically) instead of standard output");
    command->add_flag("-v,--verbose", options->verbose, "Log each compiler pass with its result and time to stderr");
    command->final_callback([options] { run_compile(*options); });
}

} // namespace passplan::cli
