#include "run/launcher.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace aquafel::tools {

std::string role_executable(const std::string& name) {
  namespace fs = std::filesystem;
  if (const char* dir = std::getenv("AQUAFEL_BIN_DIR")) return (fs::path(dir) / name).string();
  const fs::path self = fs::read_symlink("/proc/self/exe").parent_path();
  const std::string role = name.substr(std::string("aquafel-").size());
  for (const fs::path& p : {self / ".." / role / name, self / name})
    if (fs::exists(p)) return fs::weakly_canonical(p).string();
  throw std::runtime_error("cannot find " + name + " (set AQUAFEL_BIN_DIR)");
}

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
void on_signal(int) { g_interrupted = 1; }

pid_t spawn(const ProcessSpec& s, bool append = false) {
    std::vector<std::string> args = s.argv;
    if (!s.netns.empty()) args.insert(args.begin(), {"/usr/bin/ip", "netns", "exec", s.netns});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, s.log_path.c_str(), O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
    posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(rc));
    return pid;
}
}  // namespace

pid_t start_process(const ProcessSpec& spec) { return spawn(spec); }

void stop_process(pid_t pid) {
  kill(pid, SIGTERM);
  for (int i = 0; i < 100; ++i) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

namespace {
class Control : public ProcessControl {
 public:
  Control(const std::vector<ProcessSpec>& specs, std::vector<ProcessResult>& out, std::size_t& running)
      : specs_(&specs), out_(&out), running_(&running) {}
  void kill(int i) override {
    auto& r = out_->at(i);
    if (r.exit_code == -1 && r.pid > 0) ::kill(r.pid, SIGKILL);
  }
  void restart(int i) override {
    auto& r = out_->at(i);
    if (r.exit_code == -1 || !r.started) return;  // still running, or never started
    r.pid = spawn(spec(i), true);
    r.exit_code = -1;
    ++r.restarts;
    ++*running_;
  }
  bool running(int i) const override { return out_->at(i).exit_code == -1; }
  void start(int i, const std::vector<std::string>& extra_args, const std::string& netns) override {
    auto& r = out_->at(i);
    if (r.started) return;
    extra_[i] = extra_args;
    if (!netns.empty()) netns_[i] = netns;
    r.pid = spawn(spec(i));
    r.exit_code = -1;
    r.started = true;
    ++*running_;
  }
  bool started(int i) const override { return out_->at(i).started; }

 private:
  ProcessSpec spec(int i) const {
    ProcessSpec s = specs_->at(i);
    if (auto it = extra_.find(i); it != extra_.end()) s.argv.insert(s.argv.end(), it->second.begin(), it->second.end());
    if (auto it = netns_.find(i); it != netns_.end()) s.netns = it->second;
    return s;
  }
  std::map<int, std::vector<std::string>> extra_;
  std::map<int, std::string> netns_;
  const std::vector<ProcessSpec>* specs_;
  std::vector<ProcessResult>* out_;
  std::size_t* running_;
};
}  // namespace

std::vector<ProcessResult> run_processes(const std::vector<ProcessSpec>& specs, double timeout_s,
                                         const Supervisor& supervise) {
  // Ctrl-C / SIGTERM end the children and return normally, so the caller still cleans up
  // (network namespaces) and reports.
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::vector<ProcessResult> out;
  std::size_t running = 0;
  for (const auto& s : specs) {
    try {
      if (s.deferred) {
        ProcessResult r{s.role, s.id, -1, 0};
        r.started = false;
        out.push_back(r);
      } else {
        out.push_back({s.role, s.id, spawn(s), -1});
        ++running;
      }
    } catch (...) {
      for (auto& r : out)
        if (r.pid > 0) kill(r.pid, SIGKILL);
      throw;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + std::chrono::duration<double>(timeout_s);
  Control control(specs, out, running);
  while (running > 0) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      for (auto& r : out)
        if (r.pid == pid && r.exit_code == -1) {
          r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
          --running;
        }
      continue;
    }
    if (supervise) supervise(control, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (g_interrupted || std::chrono::steady_clock::now() > deadline) {
      for (auto& r : out)
        if (r.exit_code == -1 && r.pid > 0) {
          r.orphan = !g_interrupted;
          kill(r.pid, SIGKILL);
        }
      for (auto& r : out)
        if (r.exit_code == -1 && r.pid > 0) waitpid(r.pid, &status, 0);  // reap; exit_code stays -1 (timeout)
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return out;
}

}  // namespace aquafel::tools
