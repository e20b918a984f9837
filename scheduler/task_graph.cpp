#include "scheduler/task_graph.h"

#include <algorithm>
#include <cstdint>
#include <map>

#include "scheduler/radiosity_task.h"

namespace tessera::scheduler {

int tilesPerFrame(int width, int height, int tileSize) {
  const int columns = (width + tileSize - 1) / tileSize;
  const int rows = (height + tileSize - 1) / tileSize;
  return columns * rows;
}

std::vector<Task> buildTaskGraph(const JobRecord& job, TaskId& nextTaskId) {
  std::vector<Task> tasks;
  const int perFrame = tilesPerFrame(job.width, job.height, job.tileSize);
  tasks.reserve(static_cast<size_t>(job.frameCount()) * (perFrame + 1));
  std::map<int, TaskId> gateOfFrame;
  for (size_t solve = 0; solve < job.radiositySolves.size(); ++solve) {
    const auto& frames = job.radiositySolves[solve];
    if (frames.empty()) continue;
    Task gate = radiosityGate(job.id, static_cast<int>(solve), frames.front());
    gate.id = nextTaskId++;
    for (int frame : frames) gateOfFrame[frame] = gate.id;
    tasks.push_back(std::move(gate));
  }
  for (int frame : job.frameList()) {
    const auto gate = gateOfFrame.find(frame);
    Task assembly;
    assembly.kind = TaskKind::Assembly;
    for (int y = 0; y < job.height; y += job.tileSize) {
      for (int x = 0; x < job.width; x += job.tileSize) {
        Task tile;
        tile.id = nextTaskId++;
        tile.jobId = job.id;
        tile.kind = TaskKind::Tile;
        tile.frame = frame;
        tile.x0 = x;
        tile.y0 = y;
        tile.x1 = std::min(x + job.tileSize, job.width);
        tile.y1 = std::min(y + job.tileSize, job.height);
        // One pass holds all samples: the renderer renders a rect with every sample.
        tile.sampleStart = 0;
        tile.sampleEnd = job.samplesPerPixel;
        tile.state = TaskState::Ready;
        if (gate != gateOfFrame.end()) {
          tile.dependencies.push_back(gate->second);
          tile.state = TaskState::Waiting;
        }
        assembly.dependencies.push_back(tile.id);
        tasks.push_back(std::move(tile));
      }
    }
    assembly.id = nextTaskId++;
    assembly.jobId = job.id;
    assembly.frame = frame;
    assembly.x1 = job.width;
    assembly.y1 = job.height;
    assembly.state = TaskState::Waiting;
    tasks.push_back(std::move(assembly));
  }
  return tasks;
}

}  // namespace tessera::scheduler
