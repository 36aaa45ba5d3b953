// passplan check: the plan on the GL device and on the emulator under the model that matches
// the device, value by value. It is how a user learns whether passplan's numbers hold on
// their own driver: exit 0 when every value agrees, 1 on any difference.

#include "analysis/analyze.hpp"
#include "cli/command_support.hpp"
#include "cli/commands.hpp"
#include "cli/gl_backend.hpp"
#include "cli/report.hpp"
#include "compiler/compile.hpp"
#include "compiler/plan_json.hpp"
#include "gl/device_target.hpp"
#include "runtime/executor.hpp"
#include "runtime/framebuffer.hpp"
#include "runtime/measured_run.hpp"
#include "support/memory_limit.hpp"
#include "support/output_files.hpp"

#include <iostream>
#include <memory>

namespace passplan::cli {

namespace {

struct CheckCommandOptions {
    std::string expression;
    std::string file;
    std::string plan_file;
    std::string target = "gles11";
    std::vector<std::string> bindings;
    std::string size = "64x64";
    std::string rounding;
    std::string report;
    bool quiet = false;
};

constexpr std::size_t max_differences_listed = 10;

int check(const CheckCommandOptions& options) {
    compiler::Target target = resolve_target_option(options.target);
    const runtime::ImageSize size = runtime::parse_size(options.size);
    const plan::Plan plan = plan_from_arguments(options.expression, options.file, options.plan_file, target).plan;
    if (!options.report.empty()) OutputFiles::check_destination(options.report);
    MemoryEstimate memory = runtime::estimate_measured_run(plan, size.width, size.height, false);
    memory.add("the device's framebuffer", std::uint64_t(size.width) * std::uint64_t(size.height) * 8);
    check_memory(memory, "check at " + options.size);
    const runtime::Bindings bindings = runtime::build_bindings(analysis::complete_bindings(options.bindings, plan), size);

    const DeviceRun device = run_on_gl(plan, bindings, size, std::nullopt);
    const std::string renderer = device.device["renderer"].get<std::string>();
    std::string model_note;
    RoundingModel model = plan.rounding;
    if (!options.rounding.empty()) {
        model = rounding_option(options.rounding);
    } else if (const auto matching = gl::rounding_model_of(renderer)) {
        model = *matching;
    } else {
        model_note = " (passplan has no model of this device: the plan's own)";
    }
    runtime::Framebuffer emulated =
        runtime::make_framebuffer(size.width, size.height, plan.framebuffer, plan.depth_bits, plan.stencil_bits);
    runtime::ExecuteOptions execute_options;
    execute_options.rounding = model;
    runtime::execute(plan, bindings, emulated, execute_options);

    // Value by value, in image order: the first differences with the inputs that made them.
    static constexpr const char* channel_names[] = {"r", "g", "b", "a"};
    const auto& bits = info(plan.framebuffer).bits;
    std::uint64_t values = 0, differing = 0;
    nlohmann::ordered_json first = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < emulated.color.size(); ++i) {
        if (bits[i % 4] == 0) continue;
        ++values;
        if (device.framebuffer.color[i] == emulated.color[i]) continue;
        if (differing++ >= max_differences_listed) continue;
        const int x = int(i / 4 % std::size_t(size.width)), y = int(i / 4 / std::size_t(size.width));
        nlohmann::ordered_json entry;
        entry["x"] = x;
        entry["y"] = y;
        entry["channel"] = channel_names[i % 4];
        entry["device"] = device.framebuffer.color[i];
        entry["emulator"] = emulated.color[i];
        nlohmann::ordered_json inputs;
        for (const auto& [name, texture] : bindings.textures) {
            const plan::Rgba8& texel = texture.at(x, y);
            inputs[name] = {texel[0], texel[1], texel[2], texel[3]};
        }
        for (const auto& [name, input] : {std::pair{runtime::primary_color_name, &bindings.primary_color},
                                          std::pair{runtime::fog_coordinate_name, &bindings.fog_coordinate}}) {
            if (!*input) continue;
            const runtime::Texture& image = **input;
            const plan::Rgba8& texel = image.width == 1 && image.height == 1 ? image.at(0, 0) : image.at(x, y);
            inputs[std::string(name)] = {texel[0], texel[1], texel[2], texel[3]};
        }
        entry["inputs"] = inputs;
        first.push_back(entry);
    }

    nlohmann::ordered_json report;
    report["command"] = "check";
    report["expression"] = plan.expression;
    report["target"] = plan.target;
    report["framebuffer"] = std::string(info(plan.framebuffer).name);
    report["width"] = size.width;
    report["height"] = size.height;
    report["model"] = std::string(name_of(model));
    report["device"] = device.device;
    report["values"] = values;
    report["differing_values"] = differing;
    report["first_differences"] = first;
    if (!options.report.empty()) {
        OutputFiles outputs;
        outputs.add(options.report, render_report(report, report_format_for(options.report), "passplan check"));
        outputs.commit();
    }
    if (!options.quiet) {
        std::cout << "passplan check: " << (plan.expression.empty() ? "(no expression)" : plan.expression)
                  << (plan.target.empty() ? "" : " on " + plan.target) << ", " << size.width << "x" << size.height
                  << ": the GL device " << renderer
                  << " against the emulator's " << name_of(model) << " model" << model_note << ": " << differing << " of "
                  << values << " values differ\n";
        for (const auto& entry : first) {
            std::cout << "  (" << entry["x"].get<int>() << ", " << entry["y"].get<int>() << ") "
                      << entry["channel"].get<std::string>() << ": device " << entry["device"].get<int>() << ", emulator "
                      << entry["emulator"].get<int>() << "; inputs";
            for (const auto& [name, texel] : entry["inputs"].items())
                std::cout << " " << name << "=(" << texel[0] << ", " << texel[1] << ", " << texel[2] << ", " << texel[3] << ")";
            std::cout << "\n";
        }
        if (differing > max_differences_listed)
            std::cout << "  … and " << differing - max_differences_listed << " more\n";
    }
    return differing == 0 ? 0 : 1;
}

} // namespace

void add_check_command(CLI::App& app) {
    auto options = std::make_shared<CheckCommandOptions>();
    CLI::App* command = app.add_subcommand(
        "check", "Run a plan on the GL device and on the emulator's model of it, and compare every value (exit 1 on a difference)");
    command->add_option("expression", options->expression, "The expression or program to compile and check");
    command->add_option("-f,--file", options->file, "Read the program from FILE");
    command->add_option("--plan", options->plan_file, "Check a plan FILE.json");
    command->add_option("-t,--target", options->target, target_option_help())->capture_default_str();
    command->add_option("-b,--bind", options->bindings, "NAME=SPEC for an input (others get gradient:x, gradient:y, noise:N)");
    command->add_option("-s,--size", options->size, "Framebuffer size WxH")->capture_default_str();
    command->add_option("--rounding", options->rounding, "The emulator's model (default: the device's: llvmpipe, softpipe)");
    command->add_option("--report", options->report, "Write a report: FILE.json, FILE.html, or text");
    add_threads_option(command);
    command->add_flag("-q,--quiet", options->quiet, "Print nothing; the exit status says it");
    command->final_callback([options] {
        if (check(*options) != 0) throw ExitStatus{1};
    });
}

} // namespace passplan::cli
