#include "scheduler/task_graph.h"

#include <algorithm>
#include <cstdint>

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
  for (int frame : job.frameList()) {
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
