#include "node/master/web_monitor.h"

#include <CivetServer.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>
#include <map>
#include <optional>
#include <stdexcept>
#include <vector>

#include "node/common/same_secret.h"
#include "node/master/live_preview.h"
#include "node/master/master_core.h"
#include "node/master/monitor_pages.h"
#include "scheduler/output_pattern.h"

namespace tessera::node {
namespace {

constexpr const char* kSessionCookie = "tessera_session";
constexpr size_t kMaxFormBytes = 16 * 1024;
constexpr int kPreviewMaxSide = 480;

// Sent with every reply: nothing from elsewhere, no framing, no guessing of types.
constexpr const char* kSecurityHeaders =
    "Content-Security-Policy: default-src 'none'; style-src 'self'; img-src 'self'; "
    "form-action 'self'; frame-ancestors 'none'; base-uri 'none'\r\n"
    "X-Content-Type-Options: nosniff\r\nX-Frame-Options: DENY\r\n"
    "Referrer-Policy: same-origin\r\nCache-Control: no-store\r\n";

void send(mg_connection* connection, int status, const std::string& reason,
          const std::string& contentType, const std::string& body,
          const std::string& extraHeaders = "") {
  const std::string head = fmt::format(
      "HTTP/1.1 {} {}\r\nContent-Type: {}\r\nContent-Length: {}\r\n{}{}Connection: close\r\n\r\n",
      status, reason, contentType, body.size(), kSecurityHeaders, extraHeaders);
  mg_write(connection, head.data(), head.size());
  mg_write(connection, body.data(), body.size());
}

void sendHtml(mg_connection* connection, int status, const std::string& reason,
              const std::string& html, const std::string& extraHeaders = "") {
  send(connection, status, reason, "text/html; charset=utf-8", html, extraHeaders);
}

void redirect(mg_connection* connection, const std::string& to,
              const std::string& extraHeaders = "") {
  send(connection, 303, "See Other", "text/plain", "", "Location: " + to + "\r\n" + extraHeaders);
}

void refuse(mg_connection* connection, int status, const std::string& reason,
            const std::string& message) {
  sendHtml(connection, status, reason, monitor::messagePage(reason, message));
}

std::string header(mg_connection* connection, const char* name) {
  const char* value = mg_get_header(connection, name);
  return value ? value : "";
}

std::vector<std::string> split(const std::string& path) {
  std::vector<std::string> parts;
  size_t start = 1;
  while (start <= path.size()) {
    const size_t end = std::min(path.find('/', start), path.size());
    if (end > start) parts.push_back(path.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

std::optional<int> parseInt(const std::string& text) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// The urlencoded form body of a POST, at most kMaxFormBytes.
std::optional<std::string> readForm(mg_connection* connection) {
  const mg_request_info* request = mg_get_request_info(connection);
  if (request->content_length > static_cast<long long>(kMaxFormBytes)) return std::nullopt;
  std::string body;
  char buffer[4096];
  for (int n; body.size() <= kMaxFormBytes && (n = mg_read(connection, buffer, sizeof buffer)) > 0;)
    body.append(buffer, static_cast<size_t>(n));
  if (body.size() > kMaxFormBytes) return std::nullopt;
  return body;
}

std::string formField(const std::string& form, const char* name) {
  std::vector<char> value(form.size() + 1);
  const int n = mg_get_var(form.data(), form.size(), name, value.data(), value.size());
  return n < 0 ? std::string() : std::string(value.data(), static_cast<size_t>(n));
}

}  // namespace

class WebMonitor::Handler : public CivetHandler {
 public:
  Handler(MasterCore& core, std::string clientToken)
      : core_(core), bearer_("Bearer " + clientToken), token_(std::move(clientToken)) {}

  bool handleGet(CivetServer*, mg_connection* connection) override {
    try {
      get(connection);
    } catch (const std::exception& error) {
      spdlog::error("web monitor: {}", error.what());
      refuse(connection, 500, "Internal Server Error", error.what());
    }
    return true;
  }

  bool handlePost(CivetServer*, mg_connection* connection) override {
    try {
      post(connection);
    } catch (const std::exception& error) {
      spdlog::error("web monitor: {}", error.what());
      refuse(connection, 500, "Internal Server Error", error.what());
    }
    return true;
  }

 private:
  // Who is asking: a valid bearer header, or a browser session (with its CSRF token).
  struct Caller {
    bool bearer = false;
    std::optional<MonitorSessions::Session> session;
    bool known() const { return bearer || session.has_value(); }
  };

  Caller caller(mg_connection* connection) const {
    Caller who;
    const std::string authorization = header(connection, "Authorization");
    if (!authorization.empty()) {
      who.bearer = sameSecret(authorization, bearer_);
      return who;  // a wrong header is not rescued by a cookie
    }
    const std::string cookies = header(connection, "Cookie");
    char id[128];
    if (!cookies.empty() && mg_get_cookie(cookies.c_str(), kSessionCookie, id, sizeof id) > 0)
      who.session = sessions_.find(id, core_.nowMs());
    return who;
  }

  // A browser's POST must come from this site: its Origin (or, without one, its Referer) must
  // be this server as the browser addressed it.
  static bool sameOrigin(mg_connection* connection) {
    const std::string host = header(connection, "Host");
    if (host.empty()) return false;
    const std::string self = "http://" + host;
    const std::string origin = header(connection, "Origin");
    if (!origin.empty()) return origin == self;
    const std::string referer = header(connection, "Referer");
    return referer == self || referer.rfind(self + "/", 0) == 0;
  }

  void get(mg_connection* connection) {
    const std::string path = mg_get_request_info(connection)->local_uri;
    if (path == "/static/monitor.css") {
      send(connection, 200, "OK", "text/css; charset=utf-8", monitor::kStylesheet);
      return;
    }
    if (path == "/login") {
      sendHtml(connection, 200, "OK", monitor::loginPage(""));
      return;
    }
    const Caller who = caller(connection);
    const auto parts = split(path);
    if (!who.known()) {
      if (parts.size() >= 4)  // an image or other non-page: no redirect
        send(connection, 401, "Unauthorized", "text/plain", "sign in first\n");
      else
        redirect(connection, "/login");
      return;
    }
    const std::string csrf = who.session ? who.session->csrfToken : "";
    if (parts.empty()) return redirect(connection, "/jobs");
    if (parts.size() == 1 && parts[0] == "jobs")
      return sendHtml(connection, 200, "OK", monitor::jobsPage(core_.scheduler().list(true)));
    if (parts.size() == 1 && parts[0] == "workers")
      return sendHtml(
          connection, 200, "OK",
          monitor::workersPage(core_.workers().list(core_.scheduler(), core_.nowMs(),
                                                    core_.options().scheduling.leaseDurationMs),
                               core_.nowMs()));
    if (parts.size() == 2 && parts[0] == "jobs") return jobPage(connection, parts[1], csrf);
    if (parts.size() == 5 && parts[0] == "jobs" && parts[2] == "frames" &&
        parts[4] == "preview.png")
      return preview(connection, parts[1], parts[3]);
    if (parts.size() == 3 && parts[0] == "jobs") {
      send(connection, 405, "Method Not Allowed", "text/plain", "actions are POST only\n",
           "Allow: POST\r\n");
      return;
    }
    refuse(connection, 404, "Not Found", "no page " + path);
  }

  void jobPage(mg_connection* connection, const std::string& jobId, const std::string& csrf) {
    v1::JobStatus status;
    std::vector<scheduler::TaskView> tasks;
    try {
      status = core_.scheduler().status(jobId);
      tasks = core_.scheduler().tasksOf(jobId, std::nullopt);
    } catch (const scheduler::JobNotFound&) {
      return refuse(connection, 404, "Not Found", "no job " + jobId);
    }
    std::map<int, monitor::FrameRow> frames;
    std::vector<monitor::TaskError> errors;
    for (const auto& view : tasks) {
      const scheduler::Task& task = view.task;
      // Frames are made of tiles and their assembly; a radiosity solve's tasks serve them all.
      if (task.kind == scheduler::TaskKind::Tile || task.kind == scheduler::TaskKind::Assembly) {
        monitor::FrameRow& frame = frames[task.frame];
        frame.frame = task.frame;
        if (task.kind == scheduler::TaskKind::Tile) {
          ++frame.tilesTotal;
          if (task.state == scheduler::TaskState::Done) ++frame.tilesDone;
        } else {
          frame.assembled = task.state == scheduler::TaskState::Done;
        }
      }
      if (!task.lastError.empty())
        errors.push_back({task.id, task.frame, scheduler::toString(task.kind),
                          scheduler::toString(task.state), task.attempts, task.lastError});
    }
    std::vector<monitor::FrameRow> rows;
    for (auto& [number, frame] : frames) {
      // The query changes as tiles arrive, so the browser fetches the picture again.
      if (frame.assembled || frame.tilesDone > 0)
        frame.previewUrl = fmt::format("/jobs/{}/frames/{}/preview.png?v={}{}", jobId, number,
                                       frame.tilesDone, frame.assembled ? "a" : "");
      rows.push_back(std::move(frame));
    }
    std::sort(errors.begin(), errors.end(),
              [](const auto& a, const auto& b) { return a.taskId > b.taskId; });
    if (errors.size() > 50) errors.resize(50);
    sendHtml(connection, 200, "OK", monitor::jobPage(status, rows, errors, csrf));
  }

  void preview(mg_connection* connection, const std::string& jobId, const std::string& frameText) {
    const auto frame = parseInt(frameText);
    scheduler::JobRecord job;
    v1::JobStatus status;
    try {
      job = core_.scheduler().job(jobId);
      status = core_.scheduler().status(jobId);
    } catch (const scheduler::JobNotFound&) {
      return refuse(connection, 404, "Not Found", "no job " + jobId);
    }
    const auto frames = job.frameList();
    if (!frame || std::find(frames.begin(), frames.end(), *frame) == frames.end())
      return refuse(connection, 404, "Not Found", "job " + jobId + " has no frame " + frameText);
    const std::string output =
        scheduler::framePath(job.spec.output_pattern(), *frame, job.frameCount() > 1);
    const std::vector<std::string> outputs(status.outputs().begin(), status.outputs().end());
    if (std::find(outputs.begin(), outputs.end(), output) != outputs.end()) {
      // Assembled: the preview the assembler wrote beside the frame, if the job asked for one.
      std::string png;
      try {
        core_.outputs().stream(job, outputs, scheduler::previewPath(output), 0, 1 << 20,
                               [&](std::string_view piece, uint64_t) {
                                 png.append(piece);
                                 return true;
                               });
      } catch (const std::exception&) {
        return refuse(connection, 404, "Not Found", "frame " + frameText + " has no preview");
      }
      return send(connection, 200, "OK", "image/png", png);
    }
    std::vector<scheduler::Task> done;
    for (auto& tile : core_.scheduler().tilesOfFrame(jobId, *frame))
      if (tile.state == scheduler::TaskState::Done) done.push_back(std::move(tile));
    send(connection, 200, "OK", "image/png",
         livePreviewPng(core_.spool(), job, done, kPreviewMaxSide));
  }

  void post(mg_connection* connection) {
    const std::string path = mg_get_request_info(connection)->local_uri;
    const auto form = readForm(connection);
    if (!form) return refuse(connection, 413, "Payload Too Large", "the form is too large");
    if (path == "/login") return login(connection, *form);
    const Caller who = caller(connection);
    if (!who.known())
      return refuse(connection, 401, "Unauthorized", "sign in with the client token first");
    if (!who.bearer) {
      if (!sameOrigin(connection))
        return refuse(connection, 403, "Forbidden",
                      "the request did not come from this monitor's own pages");
      if (!sameSecret(formField(*form, monitor::kCsrfField), who.session->csrfToken))
        return refuse(connection, 403, "Forbidden",
                      "the form's CSRF token is missing or stale: reload the page");
    }
    if (path == "/logout") {
      if (who.session) sessions_.end(who.session->id);
      return redirect(connection, "/login",
                      fmt::format("Set-Cookie: {}=; Path=/; Max-Age=0; HttpOnly; "
                                  "SameSite=Strict\r\n",
                                  kSessionCookie));
    }
    const auto parts = split(path);
    if (parts.size() != 3 || parts[0] != "jobs")
      return refuse(connection, 404, "Not Found", "no action " + path);
    action(connection, parts[1], parts[2], *form);
  }

  void login(mg_connection* connection, const std::string& form) {
    if (!sameOrigin(connection))
      return refuse(connection, 403, "Forbidden", "sign in from this monitor's own page");
    if (!sameSecret(formField(form, "token"), token_)) {
      spdlog::warn("web monitor: a sign-in with a wrong token");
      return sendHtml(connection, 401, "Unauthorized",
                      monitor::loginPage("That is not the client token."));
    }
    const auto session = sessions_.create(core_.nowMs());
    redirect(connection, "/jobs",
             fmt::format("Set-Cookie: {}={}; Path=/; HttpOnly; SameSite=Strict\r\n", kSessionCookie,
                         session.id));
  }

  void action(mg_connection* connection, const std::string& jobId, const std::string& verb,
              const std::string& form) {
    auto& scheduler = core_.scheduler();
    try {
      if (verb == "pause") {
        scheduler.pause(jobId);
      } else if (verb == "resume") {
        scheduler.resume(jobId);
      } else if (verb == "cancel") {
        scheduler.cancel(jobId);
        core_.releaseEndedJobs();
      } else if (verb == "retry") {
        core_.retry(jobId);
      } else if (verb == "requeue") {
        const auto frame = parseInt(formField(form, "frame"));
        if (!frame) return refuse(connection, 400, "Bad Request", "frame: expected a number");
        scheduler::RequeueTarget target;
        target.frame = *frame;
        core_.requeue(jobId, target);
      } else {
        return refuse(connection, 404, "Not Found", "no action " + verb);
      }
    } catch (const scheduler::JobNotFound& missing) {
      return refuse(connection, 404, "Not Found", missing.what());
    } catch (const scheduler::InvalidControl& invalid) {
      return refuse(connection, 400, "Bad Request", invalid.what());
    } catch (const scheduler::ControlRefused& refused) {
      return refuse(connection, 409, "Conflict", refused.what());
    } catch (const scheduler::JobNotRetryable& refused) {
      return refuse(connection, 409, "Conflict", refused.what());
    } catch (const scheduler::StoreError& error) {
      return refuse(connection, 503, "Service Unavailable", error.what());
    }
    spdlog::info("job {}: {} from the web monitor", jobId, verb);
    redirect(connection, "/jobs/" + jobId);
  }

  MasterCore& core_;
  const std::string bearer_;
  const std::string token_;
  MonitorSessions sessions_;
};

WebMonitor::WebMonitor(MasterCore& core, const std::string& address, std::string clientToken)
    : handler_(std::make_unique<Handler>(core, std::move(clientToken))) {
  try {
    server_ = std::make_unique<CivetServer>(
        std::vector<std::string>{"listening_ports", address, "num_threads", "4"});
  } catch (const CivetException& error) {
    throw std::runtime_error("master: cannot serve the web monitor on " + address + ": " +
                             error.what());
  }
  server_->addHandler("/", handler_.get());
  const auto ports = server_->getListeningPorts();
  if (ports.empty()) throw std::runtime_error("master: cannot serve the web monitor on " + address);
  port_ = ports.front();
}

WebMonitor::~WebMonitor() {
  if (server_) server_->close();
}

}  // namespace tessera::node
