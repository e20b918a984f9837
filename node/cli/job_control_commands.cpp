// `tessera pause|resume|requeue|priority|workers`: job control as a farm's users expect it.
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include "node/cli/client_options.h"
#include "node/cli/commands.h"
#include "node/cli/json_output.h"
#include "node/cli/task_listing.h"

namespace tessera::node {
namespace {

struct JobArgs {
  ClientArgs client;
  std::string jobId;
  bool json = false;
};

void printStatus(const v1::JobStatus& status, bool json) {
  std::printf("%s\n", json ? toJson(status).c_str() : describeStatus(status).c_str());
  std::fflush(stdout);
}

CLI::App* addJobCommand(CLI::App& app, const std::string& name, const std::string& description,
                        JobArgs& args) {
  CLI::App* cmd = app.add_subcommand(name, description);
  addClientOptions(cmd, args.client);
  cmd->add_option("job", args.jobId, "Job id")->required();
  cmd->add_flag("--json", args.json, "Print the job's status as JSON (JobStatus)");
  return cmd;
}

// A verb that takes a job id and prints the job's status after acting on it.
void registerJobVerb(CLI::App& app, int& exitCode, const std::string& name,
                     const std::string& description,
                     v1::JobStatus (FarmClient::*action)(const std::string&)) {
  auto args = std::make_shared<JobArgs>();
  CLI::App* cmd = addJobCommand(app, name, description, *args);
  cmd->callback([args, action, &exitCode] {
    FarmClient client = makeClient(args->client);
    printStatus((client.*action)(args->jobId), args->json);
    exitCode = 0;
  });
}

void registerRequeue(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<JobArgs>();
  auto frame = std::make_shared<std::optional<int>>();
  auto tile = std::make_shared<std::optional<uint32_t>>();
  auto task = std::make_shared<std::optional<uint64_t>>();
  CLI::App* cmd = addJobCommand(
      app, "requeue", "Render a frame, or one tile of it, again; then assemble it again", *args);
  auto* frameOption = cmd->add_option("--frame", *frame, "Frame to render again");
  cmd->add_option("--tile", *tile, "Only this tile of --frame (0-based, row by row)")
      ->needs(frameOption);
  cmd->add_option("--task", *task, "Or one tile task by id (ids from status JOB --tasks)")
      ->excludes(frameOption);
  cmd->callback([args, frame, tile, task, &exitCode] {
    if (!*frame && !*task) throw CLI::ValidationError("requeue", "give --frame N or --task ID");
    FarmClient client = makeClient(args->client);
    const v1::RequeueResponse response = client.requeue(args->jobId, *frame, *tile, *task);
    if (args->json) {
      std::printf("%s\n", toJson(response).c_str());
    } else {
      std::printf("%u tile(s) requeued\n", response.tasks_requeued());
      printStatus(response.status(), false);
    }
    exitCode = 0;
  });
}

void registerPriority(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<JobArgs>();
  auto priority = std::make_shared<uint32_t>(1);
  CLI::App* cmd = addJobCommand(app, "priority", "Change a job's fair-share weight", *args);
  cmd->add_option("priority", *priority, "New weight, 1..100")->required();
  cmd->callback([args, priority, &exitCode] {
    FarmClient client = makeClient(args->client);
    printStatus(client.setPriority(args->jobId, *priority), args->json);
    exitCode = 0;
  });
}

void registerWorkers(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<ClientArgs>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "workers", "List the workers: state, current tasks, tiles done, last heartbeat");
  addClientOptions(cmd, *args);
  cmd->add_flag("--json", *json, "Print the ListWorkersResponse as JSON");
  cmd->callback([args, json, &exitCode] {
    FarmClient client = makeClient(*args);
    const v1::ListWorkersResponse workers = client.workers();
    const int64_t now = std::chrono::duration_cast<std::chrono::milliseconds>(
                            std::chrono::system_clock::now().time_since_epoch())
                            .count();
    const std::string text = *json ? toJson(workers) : describeWorkers(workers, now);
    if (!text.empty()) std::printf("%s\n", text.c_str());
    exitCode = 0;
  });
}

}  // namespace

void registerJobControlCommands(CLI::App& app, int& exitCode) {
  registerJobVerb(app, exitCode, "pause",
                  "Pause a job: leased tasks finish, no new ones start until resume",
                  &FarmClient::pause);
  registerJobVerb(app, exitCode, "resume", "Resume a paused job", &FarmClient::resume);
  registerRequeue(app, exitCode);
  registerPriority(app, exitCode);
  registerWorkers(app, exitCode);
}

}  // namespace tessera::node
