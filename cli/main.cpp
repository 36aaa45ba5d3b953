// passplan: the command. It parses flags and hands the work to the libraries.
// Exit status: 0 success, 2 bad input or usage (with a message), 1 internal failure.

#include "cli/commands.hpp"
#include "support/diagnostic.hpp"
#include "support/output_files.hpp"
#include "support/wording.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

namespace {
constexpr const char* help_hint = "Run 'passplan --help' for the commands and their flags.\n";
}

int main(int argc, char** argv) {
    CLI::App app{"passplan: compile shading expressions into fixed-function rendering passes,\n"
                 "run them on an exact 8-bit fragment pipeline and report the precision they keep.",
                 "passplan"};
    app.require_subcommand(1);
    app.set_version_flag("--version", PASSPLAN_VERSION);
    app.footer("Run 'passplan <command> --help' for the flags of a command.");

    passplan::cli::add_parse_command(app);
    passplan::cli::add_compile_command(app);
    passplan::cli::add_run_command(app);
    passplan::cli::add_analyze_command(app);
    passplan::cli::add_bench_command(app);
    passplan::cli::add_stress_command(app);
    passplan::cli::add_render_command(app);
    passplan::cli::add_check_command(app);
    passplan::cli::add_target_command(app);

    // A first word that names no command is said so, with the commands, before CLI11 would
    // answer only that a subcommand is required.
    std::vector<std::string> commands;
    for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; }))
        commands.push_back(command->get_name());
    if (argc < 2 || (argv[1][0] != '-' && std::find(commands.begin(), commands.end(), argv[1]) == commands.end())) {
        std::string message = argc < 2 ? "no command given" : "unknown command '" + std::string(argv[1]) + "'";
        if (argc >= 2) {
            // The nearest command, if it is within two edits.
            const auto nearest = std::min_element(commands.begin(), commands.end(), [&](const auto& a, const auto& b) {
                return passplan::edit_distance(a, argv[1]) < passplan::edit_distance(b, argv[1]);
            });
            if (passplan::edit_distance(*nearest, argv[1]) <= 2) message += "; did you mean '" + *nearest + "'?";
        }
        std::cerr << "passplan: " << message << " (commands: " << passplan::or_list(commands) << ")\n" << help_hint;
        return 2;
    }

    try {
        app.parse(argc, argv);
        passplan::flush_standard_output();
    } catch (const CLI::CallForHelp&) {
        std::cout << app.help();
        return 0;
    } catch (const CLI::CallForAllHelp&) {
        std::cout << app.help("", CLI::AppFormatMode::All);
        return 0;
    } catch (const CLI::CallForVersion&) {
        std::cout << PASSPLAN_VERSION << '\n';
        return 0;
    } catch (const CLI::ParseError& error) {
        // Help requested on a subcommand arrives here as a success code.
        if (error.get_exit_code() == 0) return app.exit(error);
        std::cerr << "passplan: " << error.what() << "\n";
        std::cerr << help_hint;
        return 2;
    } catch (const passplan::cli::ExitStatus& exit) {
        std::cout.flush();
        return exit.status;
    } catch (const passplan::InputError& error) {
        std::cout.flush();
        std::cerr << error.diagnostic().render();
        return 2;
    } catch (const std::exception& error) {
        std::cout.flush();
        std::cerr << "passplan: internal error: " << error.what() << "\n";
        return 1;
    }
    return 0;
}
