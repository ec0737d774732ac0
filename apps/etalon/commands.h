// The subcommands of the `etalon` program. Each adds itself to the root CLI11 app and, when chosen,
// sets `action` to the function that runs it (returning the process exit code).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace etalon::app {

using Action = std::function<int()>;

void AddRenderCommand(CLI::App& root, Action& action);
void AddSunCommand(CLI::App& root, Action& action);
void AddRecognizeCommand(CLI::App& root, Action& action);
void AddPsfCommand(CLI::App& root, Action& action);
void AddEvaluateCommand(CLI::App& root, Action& action);
void AddSynthCommand(CLI::App& root, Action& action);
void AddDemoCommand(CLI::App& root, Action& action);
void AddBenchCommand(CLI::App& root, Action& action);

}  // namespace etalon::app
