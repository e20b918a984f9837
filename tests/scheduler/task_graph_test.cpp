#include "scheduler/task_graph.h"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "test_job.h"

namespace tessera::scheduler {
namespace {

TEST(TaskGraph, TilesCoverEveryPixelOfEveryFrameExactlyOnce) {
  JobRecord job = testing::smallJob(3);
  TaskId next = 10;
  const std::vector<Task> tasks = buildTaskGraph(job, next);
  ASSERT_EQ(tilesPerFrame(100, 70, 32), 12);
  ASSERT_EQ(tasks.size(), 3u * (12 + 1));
  EXPECT_EQ(next, 10u + tasks.size());
  for (int frame = 1; frame <= 3; ++frame) {
    std::vector<int> coverage(100 * 70, 0);
    for (const Task& task : tasks) {
      if (task.frame != frame || task.kind != TaskKind::Tile) continue;
      EXPECT_GT(task.width(), 0);
      EXPECT_LE(task.width(), 32);
      EXPECT_LE(task.height(), 32);
      EXPECT_EQ(task.sampleStart, 0u);
      EXPECT_EQ(task.sampleEnd, 4u);
      EXPECT_EQ(task.state, TaskState::Ready);
      for (int y = task.y0; y < task.y1; ++y)
        for (int x = task.x0; x < task.x1; ++x) coverage[y * 100 + x]++;
    }
    for (int count : coverage) ASSERT_EQ(count, 1);
  }
}

TEST(TaskGraph, AssemblyOfAFrameDependsOnExactlyItsTiles) {
  JobRecord job = testing::smallJob(2);
  TaskId next = 1;
  const std::vector<Task> tasks = buildTaskGraph(job, next);
  int assemblies = 0;
  for (const Task& assembly : tasks) {
    if (assembly.kind != TaskKind::Assembly) continue;
    ++assemblies;
    EXPECT_EQ(assembly.state, TaskState::Waiting);
    std::vector<TaskId> tilesOfFrame;
    for (const Task& tile : tasks)
      if (tile.kind == TaskKind::Tile && tile.frame == assembly.frame)
        tilesOfFrame.push_back(tile.id);
    EXPECT_EQ(assembly.dependencies, tilesOfFrame);
  }
  EXPECT_EQ(assemblies, 2);
}

TEST(TaskGraph, FramesEndingAtTheLargestFrameNumberStop) {
  JobRecord job = testing::smallJob(1);
  job.frameStart = std::numeric_limits<int>::max() - 1;
  job.frameEnd = std::numeric_limits<int>::max();
  TaskId next = 1;
  const std::vector<Task> tasks = buildTaskGraph(job, next);
  ASSERT_EQ(tasks.size(), 2u * (12 + 1));
  EXPECT_EQ(tasks.front().frame, std::numeric_limits<int>::max() - 1);
  EXPECT_EQ(tasks.back().frame, std::numeric_limits<int>::max());
}

TEST(TaskGraph, ImageSmallerThanATileIsOneClippedTile) {
  JobRecord job = testing::smallJob(1);
  job.width = 7;
  job.height = 5;
  TaskId next = 1;
  const std::vector<Task> tasks = buildTaskGraph(job, next);
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_EQ(tasks[0].x1, 7);
  EXPECT_EQ(tasks[0].y1, 5);
}

}  // namespace
}  // namespace tessera::scheduler
