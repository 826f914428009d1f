#include "dynavoid/runtime/process.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <signal.h>
#include <spawn.h>
#include <string.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

extern char** environ;

namespace dynavoid::runtime {

Process::Process(std::vector<std::string> argv, const std::string& log_path,
                 std::vector<std::string> extra_env) {
  if (argv.empty()) return;
  name_ = std::filesystem::path(argv[0]).filename().string();
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
  for (auto& e : extra_env) env_strings.push_back(e);
  std::vector<char*> envp;
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!log_path.empty()) {
    posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
  }
  // The child must not inherit a blocked SIGTERM/SIGINT mask from a runtime node.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  if (posix_spawn(&pid_, args[0], &fa, &attr, args.data(), envp.data()) != 0) pid_ = -1;
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&fa);
}

Process::~Process() { stop(); }

int Process::wait(std::chrono::milliseconds timeout) {
  if (pid_ <= 0) return code_;
  if (exited_) return code_;
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int status = 0;
    rusage ru{};
    const pid_t r = wait4(pid_, &status, WNOHANG, &ru);
    if (r == pid_) {
      exited_ = true;
      code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      cpu_s_ = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
               1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
      return code_;
    }
    if (std::chrono::steady_clock::now() >= end) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void Process::sample_peak_rss() {
  if (pid_ <= 0 || exited_) return;
  const std::string status = read_text_file("/proc/" + std::to_string(pid_) + "/status");
  const auto pos = status.find("VmHWM:");
  if (pos == std::string::npos) return;
  const double kib = std::strtod(status.c_str() + pos + 6, nullptr);
  if (kib / 1024.0 > max_rss_mb_) max_rss_mb_ = kib / 1024.0;
}

int Process::stop(std::chrono::milliseconds grace) {
  if (pid_ <= 0 || exited_) return code_;
  sample_peak_rss();
  kill(pid_, SIGTERM);
  int c = wait(grace);
  if (c == -1) {
    kill(pid_, SIGKILL);
    c = wait(std::chrono::milliseconds(5000));
  }
  return c;
}

bool Process::running() {
  if (pid_ <= 0 || exited_) return false;
  return wait(std::chrono::milliseconds(0)) == -1;
}

std::string Process::describe_exit() const {
  if (!exited_) return "running";
  if (code_ >= 128) return std::string("killed by signal ") + strsignal(code_ - 128);
  return "exit " + std::to_string(code_);
}

DomainLease::DomainLease(int lo, int hi) {
  for (int d = lo; d <= hi; ++d) {
    const std::string path = "/tmp/dynavoid-domain-" + std::to_string(d) + ".lock";
    const int fd = open(path.c_str(), O_CREAT | O_RDWR, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
      domain_ = d;
      fd_ = fd;
      return;
    }
    close(fd);
  }
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) close(fd_);
}

std::string read_text_file(const std::string& path) {
  std::string out;
  if (FILE* f = std::fopen(path.c_str(), "r")) {
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
    std::fclose(f);
  }
  return out;
}

}  // namespace dynavoid::runtime
