#pragma once
// A `tessera` child process for the chaos run: started with fork/exec (inside a network
// namespace when given one), its output appended to a log, and open to any signal. A restart
// runs the same command again.
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace tessera::chaos {

class ChaosProcess {
 public:
  ChaosProcess(std::vector<std::string> args, std::filesystem::path log, std::string netns = {})
      : args_(std::move(args)), log_(std::move(log)), netns_(std::move(netns)) {
    start();
  }
  ~ChaosProcess() { stop(); }
  ChaosProcess(const ChaosProcess&) = delete;
  ChaosProcess& operator=(const ChaosProcess&) = delete;

  // Starts the process unless it is running already.
  void start() {
    if (pid_ > 0) return;
    stopped_ = false;
    pid_ = fork();
    if (pid_ != 0) return;
    if (!netns_.empty()) {
      const int ns = ::open(("/run/netns/" + netns_).c_str(), O_RDONLY | O_CLOEXEC);
      if (ns < 0 || setns(ns, CLONE_NEWNET) != 0) _exit(126);
    }
    const int fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv;
    std::string binary = TESSERA_BINARY;
    argv.push_back(binary.data());
    for (auto& arg : args_) argv.push_back(arg.data());
    argv.push_back(nullptr);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }

  void signal(int number) {
    if (pid_ <= 0) return;
    ::kill(pid_, number);
    if (number == SIGSTOP) stopped_ = true;
    if (number == SIGCONT) stopped_ = false;
  }
  bool stopped() const { return stopped_; }
  bool alive() { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }

  // SIGKILL (a crash) and reap; start() brings it back.
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
    stopped_ = false;
  }
  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGCONT);
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 100 && waitpid(pid_, nullptr, WNOHANG) == 0; ++i) usleep(50000);
    kill();
  }

 private:
  std::vector<std::string> args_;
  std::filesystem::path log_;
  std::string netns_;
  pid_t pid_ = -1;
  bool stopped_ = false;
};

}  // namespace tessera::chaos
