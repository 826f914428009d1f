// Child processes for dynavoid-run and the multi-process tests: start a real
// binary with its output in a log file, watch it, stop it (SIGTERM, then SIGKILL
// after a grace period), and read its CPU time and peak RSS when it has ended.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace dynavoid::runtime {

class Process {
 public:
  /// Starts argv[0] (a path) with argv; stdout and stderr go to log_path when given
  /// (else inherited); extra_env entries ("K=V") are added to the environment.
  Process(std::vector<std::string> argv, const std::string& log_path = "",
          std::vector<std::string> extra_env = {});
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  const std::string& name() const { return name_; }

  /// Waits up to timeout for the exit; returns the exit code, 128+signal when killed
  /// by a signal, or -1 when still running.
  int wait(std::chrono::milliseconds timeout);
  /// SIGTERM, waits up to grace, then SIGKILL. Returns the exit code.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000));
  bool running();
  bool exited() const { return exited_; }
  int exit_code() const { return code_; }
  /// After exit: CPU seconds (user + system) of the child.
  double cpu_s() const { return cpu_s_; }
  /// Peak RSS (MiB) of the running child's own program: VmHWM from /proc, read by
  /// sample_peak_rss() and before stop(). (wait4's ru_maxrss cannot be used: a
  /// posix_spawn child shares the parent's memory until exec, so it reports the
  /// parent's size.)
  double max_rss_mb() const { return max_rss_mb_; }
  void sample_peak_rss();
  /// Exit description: "exit 0", "killed by SIGKILL" ...
  std::string describe_exit() const;

 private:
  pid_t pid_ = -1;
  std::string name_;
  bool exited_ = false;
  int code_ = -1;
  double cpu_s_ = 0, max_rss_mb_ = 0;
};

/// A DDS domain id nobody else on this host is using: holds an flock on
/// /tmp/dynavoid-domain-N.lock for its lifetime, so parallel runs and tests
/// (dynavoid-run, ctest -j) never share a domain. domain() is -1 when all of
/// [lo, hi] are taken.
class DomainLease {
 public:
  explicit DomainLease(int lo = 100, int hi = 230);
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  int domain() const { return domain_; }

 private:
  int domain_ = -1;
  int fd_ = -1;
};

/// Reads a whole file ("" if missing).
std::string read_text_file(const std::string& path);

}  // namespace dynavoid::runtime
