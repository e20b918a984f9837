#pragma once
// Every verb of the `tessera` binary registers itself on the CLI here. A command's callback
// stores its exit status in `exitCode`; errors are thrown as exceptions and reported by main.
#include <CLI/CLI.hpp>

namespace tessera::node {

void registerRenderCommand(CLI::App& app, int& exitCode);   // render_command.cpp
void registerCompareCommand(CLI::App& app, int& exitCode);  // compare_command.cpp
void registerPlanCommand(CLI::App& app, int& exitCode);     // plan_command.cpp
void registerFarmCommands(CLI::App& app, int& exitCode);    // farm_commands.cpp
// job_control_commands.cpp: pause, resume, requeue, priority, workers
void registerJobControlCommands(CLI::App& app, int& exitCode);
// tradeoff_command.cpp
void registerTradeoffCommand(CLI::App& app, int& exitCode);
void registerHealthCommand(CLI::App& app, int& exitCode);  // health_command.cpp
// scene_files_command.cpp
void registerSceneFilesCommand(CLI::App& app, int& exitCode);

}  // namespace tessera::node
