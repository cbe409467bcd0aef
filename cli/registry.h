#pragma once
// Subcommands register themselves: each cli/cmd_*.cpp defines one static CommandRegistrar, so a
// module adds its commands without touching main.cpp. `order` sets the order in --help.

#include <functional>
#include <vector>

#include "cli/common.h"

namespace oris::cli {

using AddCommand = std::function<void(CLI::App&, Report&)>;

struct RegisteredCommand {
    int order;
    AddCommand add;
};

inline std::vector<RegisteredCommand>& command_registry() {
    static std::vector<RegisteredCommand> commands;
    return commands;
}

struct CommandRegistrar {
    CommandRegistrar(int order, AddCommand add) { command_registry().push_back({order, std::move(add)}); }
};

}  // namespace oris::cli
