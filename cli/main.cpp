// oris: expressive visual speech on a geometric muscle face. One program, many subcommands.
// Exit codes: 0 success, 1 failure, 2 usage error.

#include <exception>
#include <iostream>

#include <algorithm>

#include "cli/common.h"
#include "cli/registry.h"
#include "rig/vocab/errors.h"
#include "rig/vocab/limits.h"

namespace {

void print_nested(const std::exception& e, int depth = 0) {
    std::cerr << (depth == 0 ? "oris: error: " : "  because: ") << e.what() << '\n';
    try {
        std::rethrow_if_nested(e);
    } catch (const std::exception& inner) {
        print_nested(inner, depth + 1);
    }
}

// The --json summary and error: a path or a message quoting the user's bytes may hold bytes that
// are not UTF-8 (a Latin-1 file name), which a JSON string cannot; each such byte is printed as
// U+FFFD rather than letting nlohmann-json throw (before: std::terminate after the command had
// written its outputs). The message on stderr keeps the bytes as they were.
std::string json_text(const nlohmann::ordered_json& j) {
    return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"oris: expressive visual speech on a geometric muscle face"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "oris 0.1.0");
    bool json = false;
    app.add_flag("--json", json, "print a machine-readable summary on stdout");
    std::string limits_help = "raise (or lower) a limit on what an input file may ask for, NAME=N:";
    for (const auto& l : oris::kLimitDefaults)
        limits_help += " " + std::string(l.name) + " (" + std::to_string(l.value) + ")";
    app.add_option_function<std::vector<std::string>>(
           "--limit",
           [](const std::vector<std::string>& specs) {
               try {
                   for (const auto& s : specs) oris::set_limit_from_option(s);
               } catch (const oris::InvalidInput& e) {
                   throw CLI::ValidationError(e.what());  // a usage error: exit 2
               }
           },
           limits_help)
        ->type_name("NAME=N")
        ->take_all();
    oris::cli::Report report;
    auto commands = oris::cli::command_registry();
    std::stable_sort(commands.begin(), commands.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
    for (const auto& c : commands) c.add(app, report);
    // --json works after any subcommand too.
    for (auto* sub : app.get_subcommands([](CLI::App*) { return true; })) {
        sub->add_flag("--json", json, "print a machine-readable summary on stdout");
        for (auto* subsub : sub->get_subcommands([](CLI::App*) { return true; }))
            subsub->add_flag("--json", json, "print a machine-readable summary on stdout");
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return 2;
    } catch (const oris::InvalidInput& e) {
        print_nested(e);
        if (json) std::cout << json_text(nlohmann::ordered_json{{"ok", false}, {"error", e.what()}}) << '\n';
        return 1;
    } catch (const std::exception& e) {
        print_nested(e);
        if (json) std::cout << json_text(nlohmann::ordered_json{{"ok", false}, {"error", e.what()}}) << '\n';
        return 1;
    }
    if (json) {
        report.summary["ok"] = report.exit_code == 0;
        std::cout << json_text(report.summary) << '\n';
    } else {
        for (const auto& l : report.lines) std::cout << l << '\n';
    }
    return report.exit_code;
}
