// tessera: one binary, several roles (render, plan, master, worker, submit, ...).
#include <spdlog/cfg/env.h>
#include <spdlog/spdlog.h>

#include <exception>

#include "node/cli/commands.h"

int main(int argc, char** argv) {
  // SPDLOG_LEVEL=debug (or info, warn, ...) sets the log level, e.g. for a timeline of a farm run.
  spdlog::cfg::load_env_levels();
  CLI::App app{"Tessera: a distributed ray tracing and radiosity render farm"};
  app.require_subcommand(1);
  int exitCode = 0;
  tessera::node::registerRenderCommand(app, exitCode);
  tessera::node::registerCompareCommand(app, exitCode);
  tessera::node::registerPlanCommand(app, exitCode);
  tessera::node::registerFarmCommands(app, exitCode);
  tessera::node::registerJobControlCommands(app, exitCode);
  tessera::node::registerTradeoffCommand(app, exitCode);
  tessera::node::registerHealthCommand(app, exitCode);
  tessera::node::registerSceneFilesCommand(app, exitCode);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return exitCode != 0 ? exitCode : 1;
  }
  return exitCode;
}
