#include "node/master/monitor_pages.h"

#include <fmt/format.h>

namespace tessera::node::monitor {
namespace {

std::string stateName(v1::JobState state) {
  const std::string name = v1::JobState_Name(state);
  return name.rfind("JOB_", 0) == 0 ? name.substr(4) : name;
}

std::string workerStateName(v1::WorkerState state) {
  const std::string name = v1::WorkerState_Name(state);
  return name.rfind("WORKER_", 0) == 0 ? name.substr(7) : name;
}

std::string layout(const std::string& title, const std::string& body, bool refresh) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">{}"
      "<title>{} - Tessera</title><link rel=\"stylesheet\" href=\"/static/monitor.css\"></head>"
      "<body><nav><a href=\"/jobs\">Jobs</a> <a href=\"/workers\">Workers</a></nav>"
      "<main><h1>{}</h1>\n{}</main></body></html>\n",
      refresh ? "<meta http-equiv=\"refresh\" content=\"2\">" : "", escapeHtml(title),
      escapeHtml(title), body);
}

std::string percent(uint64_t done, uint64_t total) {
  return total == 0 ? "0" : fmt::format("{}", done * 100 / total);
}

std::string progress(uint64_t done, uint64_t total) {
  return fmt::format(
      "<progress value=\"{}\" max=\"{}\"></progress> <span class=\"count\">{}/{} "
      "tiles ({}%)</span>",
      done, total == 0 ? 1 : total, done, total, percent(done, total));
}

std::string eta(const v1::JobStatus& job) {
  if (job.state() == v1::JOB_DONE) return "done";
  if (job.state() == v1::JOB_PAUSED) return "paused";
  if (job.eta_seconds() < 0) return "-";
  const auto seconds = static_cast<int64_t>(job.eta_seconds() + 0.5);
  if (seconds < 90) return fmt::format("{} s", seconds);
  if (seconds < 5400) return fmt::format("{} min", (seconds + 30) / 60);
  return fmt::format("{:.1f} h", static_cast<double>(seconds) / 3600);
}

std::string actionForm(const std::string& jobId, const std::string& action,
                       const std::string& label, const std::string& csrfToken,
                       const std::string& extraFields = "") {
  return fmt::format(
      "<form method=\"post\" action=\"/jobs/{}/{}\"><input type=\"hidden\" name=\"{}\" "
      "value=\"{}\">{}<button type=\"submit\" name=\"do\" value=\"{}\">{}</button></form>",
      escapeHtml(jobId), action, kCsrfField, escapeHtml(csrfToken), extraFields, action,
      escapeHtml(label));
}

}  // namespace

std::string escapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string loginPage(const std::string& message) {
  std::string body;
  if (!message.empty()) body += "<p class=\"error\">" + escapeHtml(message) + "</p>";
  body +=
      "<form method=\"post\" action=\"/login\"><label>Client token <input type=\"password\" "
      "name=\"token\" id=\"token\" autocomplete=\"current-password\" autofocus></label> "
      "<button type=\"submit\" id=\"sign-in\">Sign in</button></form>";
  return layout("Sign in", body, false);
}

std::string jobsPage(const std::vector<v1::JobStatus>& jobs) {
  std::string body;
  if (jobs.empty()) body += "<p id=\"no-jobs\">No jobs.</p>";
  body +=
      "<table id=\"jobs\"><thead><tr><th>Job</th><th>Name</th><th>State</th><th>Progress</th>"
      "<th>Frames</th><th>ETA</th><th>Priority</th></tr></thead><tbody>";
  for (const auto& job : jobs)
    body += fmt::format(
        "<tr data-job=\"{0}\"><td><a href=\"/jobs/{0}\">{0}</a></td><td>{1}</td>"
        "<td class=\"state\">{2}</td><td class=\"progress\">{3}</td><td>{4}/{5}</td>"
        "<td class=\"eta\">{6}</td><td>{7}</td></tr>",
        escapeHtml(job.job_id()), escapeHtml(job.name()), stateName(job.state()),
        progress(job.tiles_done(), job.tiles_total()), job.frames_done(), job.frame_count(),
        eta(job), job.priority());
  body += "</tbody></table>";
  return layout("Jobs", body, true);
}

std::string jobPage(const v1::JobStatus& job, const std::vector<FrameRow>& frames,
                    const std::vector<TaskError>& errors, const std::string& csrfToken) {
  const std::string& id = job.job_id();
  std::string body = fmt::format(
      "<p id=\"summary\"><span class=\"state\" id=\"state\">{}</span> {} &middot; {}/{} frames "
      "&middot; ETA <span class=\"eta\">{}</span></p>",
      stateName(job.state()), progress(job.tiles_done(), job.tiles_total()), job.frames_done(),
      job.frame_count(), eta(job));
  if (!job.error().empty())
    body += "<p class=\"error\" id=\"job-error\">" + escapeHtml(job.error()) + "</p>";
  body += "<div class=\"actions\">";
  const v1::JobState state = job.state();
  const bool ended = state == v1::JOB_DONE || state == v1::JOB_FAILED || state == v1::JOB_CANCELLED;
  if (!ended && state != v1::JOB_PAUSED) body += actionForm(id, "pause", "Pause", csrfToken);
  if (state == v1::JOB_PAUSED) body += actionForm(id, "resume", "Resume", csrfToken);
  if (!ended) body += actionForm(id, "cancel", "Cancel", csrfToken);
  if (state == v1::JOB_FAILED || state == v1::JOB_CANCELLED)
    body += actionForm(id, "retry", "Retry", csrfToken);
  body += "</div>";
  body +=
      "<table id=\"frames\"><thead><tr><th>Frame</th><th>Progress</th><th>State</th>"
      "<th>Preview</th><th></th></tr></thead><tbody>";
  for (const auto& frame : frames) {
    const std::string preview =
        frame.previewUrl.empty()
            ? std::string("-")
            : fmt::format("<img class=\"preview\" src=\"{}\" alt=\"frame {} preview\">",
                          escapeHtml(frame.previewUrl), frame.frame);
    const bool canRequeue = !ended || state == v1::JOB_DONE;
    body += fmt::format(
        "<tr data-frame=\"{0}\"><td>{0}</td><td class=\"progress\">{1}</td>"
        "<td class=\"state\">{2}</td><td>{3}</td><td>{4}</td></tr>",
        frame.frame, progress(frame.tilesDone, frame.tilesTotal),
        frame.assembled                       ? "assembled"
        : frame.tilesDone == frame.tilesTotal ? "assembling"
        : frame.tilesDone > 0                 ? "rendering"
                                              : "waiting",
        preview,
        canRequeue && frame.tilesDone > 0
            ? actionForm(
                  id, "requeue", "Requeue", csrfToken,
                  fmt::format("<input type=\"hidden\" name=\"frame\" value=\"{}\">", frame.frame))
            : std::string());
  }
  body += "</tbody></table>";
  if (!errors.empty()) {
    body +=
        "<h2>Task errors</h2><table id=\"errors\"><thead><tr><th>Task</th><th>Frame</th>"
        "<th>Kind</th><th>State</th><th>Attempts</th><th>Last error</th></tr></thead><tbody>";
    for (const auto& error : errors)
      body +=
          fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                      error.taskId, error.frame, escapeHtml(error.kind), escapeHtml(error.state),
                      error.attempts, escapeHtml(error.error));
    body += "</tbody></table>";
  }
  return layout(fmt::format("Job {} {}", id, job.name()), body, true);
}

std::string workersPage(const std::vector<v1::WorkerStatus>& workers, int64_t nowMs) {
  std::string body;
  if (workers.empty()) body += "<p id=\"no-workers\">No workers.</p>";
  body +=
      "<table id=\"workers\"><thead><tr><th>Worker</th><th>Host</th><th>Threads</th>"
      "<th>State</th><th>Current tasks</th><th>Tiles done</th><th>Last heard</th></tr></thead>"
      "<tbody>";
  for (const auto& worker : workers) {
    std::string current;
    for (const auto& task : worker.current_tasks())
      current += fmt::format("{}{} frame {} tile {}", current.empty() ? "" : ", ",
                             escapeHtml(task.job_id()), task.frame(), task.tile());
    const int64_t agoMs = nowMs - worker.last_heartbeat_unix_ms();
    body += fmt::format(
        "<tr data-worker=\"{0}\"><td>{0}</td><td>{1}</td><td>{2}</td><td class=\"state\">{3}</td>"
        "<td>{4}</td><td class=\"tiles\">{5}</td><td>{6:.1f} s ago</td></tr>",
        escapeHtml(worker.worker_id()), escapeHtml(worker.hostname()), worker.threads(),
        workerStateName(worker.state()), current.empty() ? "-" : current, worker.tiles_done(),
        static_cast<double>(std::max<int64_t>(agoMs, 0)) / 1000.0);
  }
  body += "</tbody></table>";
  return layout("Workers", body, true);
}

std::string messagePage(const std::string& title, const std::string& message) {
  return layout(title,
                "<p class=\"error\" id=\"message\">" + escapeHtml(message) +
                    "</p><p><a href=\"/jobs\">Back to the jobs</a></p>",
                false);
}

const char* const kStylesheet = R"css(body { font: 14px/1.4 sans-serif; margin: 0; color: #222; }
nav { background: #223; padding: 8px 16px; }
nav a { color: #fff; margin-right: 16px; text-decoration: none; }
main { padding: 8px 16px; }
table { border-collapse: collapse; margin: 8px 0; }
th, td { border-bottom: 1px solid #ddd; padding: 4px 8px; text-align: left; vertical-align: middle; }
progress { width: 160px; }
.error { color: #a00; }
.actions form, td form { display: inline; margin-right: 8px; }
img.preview { max-width: 240px; max-height: 160px; background: #000; }
)css";

}  // namespace tessera::node::monitor
