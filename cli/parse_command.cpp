// passplan parse: reads a program and prints its canonical fully parenthesised form, or its
// AST as JSON. Errors in the program exit with status 2 and a located diagnostic.

#include "cli/command_support.hpp"
#include "cli/commands.hpp"
#include "grammar/ast_json.hpp"
#include "grammar/parse.hpp"
#include "grammar/printer.hpp"
#include "support/diagnostic.hpp"

#include <iostream>
#include <memory>
#include <string>

namespace passplan::cli {

namespace {

struct ParseOptions {
    std::string expression;
    std::string file;
    std::string format = "text";
};

void run_parse(const ParseOptions& options) {
    const ProgramSource source = read_program_source(options.expression, options.file);
    ast::Program program = grammar::parse_program(source.text, source.where);
    if (options.format == "json") {
        std::cout << grammar::program_to_json(program);
    } else {
        std::cout << grammar::print_program(program);
    }
}

} // namespace

void add_parse_command(CLI::App& app) {
    auto options = std::make_shared<ParseOptions>();
    CLI::App* command = app.add_subcommand(
        "parse", "Check a program and print it fully parenthesised (or its AST as JSON)");
    command->add_option("expression", options->expression,
                        "The program text, e.g. 'AB + CD' (diagnostics call it <expr>)");
    command->add_option("-f,--file", options->file, "Read the program from FILE instead");
    command
        ->add_option("--format", options->format, "Output: text (canonical form) or json (the AST)")
        ->check(CLI::IsMember({"text", "json"}))
        ->default_str("text");
    command->callback([options] { run_parse(*options); });
}

} // namespace passplan::cli
