#pragma once
// A test fixture with a scratch directory of its own for a SQLite job store (removed after the
// test) and a manual clock: the scheduler tests that restart a master on the same database.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "scheduler/manual_clock.h"

namespace tessera::scheduler {

class ScratchStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    directory = std::filesystem::temp_directory_path() /
                ("tessera-store-" + std::to_string(getpid()) + "-" + test->test_suite_name() + "-" +
                 test->name());
    std::filesystem::remove_all(directory);
    std::filesystem::create_directories(directory);
  }
  void TearDown() override { std::filesystem::remove_all(directory); }
  std::filesystem::path database() const { return directory / "jobs.db"; }

  std::filesystem::path directory;
  ManualClock clock;
};

}  // namespace tessera::scheduler
