#pragma once
// The web monitor's pages as HTML, from plain data: pure functions, no HTTP. Every value that
// came from a user (job names, errors, host names) is escaped. Pages that change refresh
// themselves every two seconds (a meta refresh: no script is needed).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "tessera/v1/farm.pb.h"

namespace tessera::node::monitor {

std::string escapeHtml(std::string_view text);

// One frame of a job as the job page shows it.
struct FrameRow {
  int frame = 0;
  uint64_t tilesDone = 0, tilesTotal = 0;
  bool assembled = false;
  std::string previewUrl;  // empty: no preview to show
};

// A task that failed at least once, newest error first.
struct TaskError {
  uint64_t taskId = 0;
  int frame = 0;
  std::string kind;
  std::string state;
  int attempts = 0;
  std::string error;
};

// The forms' hidden field that carries the session's CSRF token.
inline constexpr const char* kCsrfField = "csrf";

std::string loginPage(const std::string& message);
std::string jobsPage(const std::vector<v1::JobStatus>& jobs);
std::string jobPage(const v1::JobStatus& job, const std::vector<FrameRow>& frames,
                    const std::vector<TaskError>& errors, const std::string& csrfToken);
std::string workersPage(const std::vector<v1::WorkerStatus>& workers, int64_t nowMs);
// A refusal or an error, with a way back.
std::string messagePage(const std::string& title, const std::string& message);

// The stylesheet every page links (served as /static/monitor.css).
extern const char* const kStylesheet;

}  // namespace tessera::node::monitor
