// The shape every dynavoid process shares (after the Fast DDS examples): a node
// creates its participant, topics, writers and readers up front, fails loudly if
// any is missing, runs one Loop, and stops cleanly on SIGINT/SIGTERM.
//
//   int main(int argc, char** argv) {
//     CommonOptions o;  CLI::App app{"..."};  add_common_options(app, o);
//     if (int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;
//     return run_node("dynavoid-x", o, [&](NodeContext& ctx) { ...create entities...;
//                                                           return ctx.run(); });
//   }
//
// run_node sets up logging, turns ConfigError into exit 2 with the one-line
// reason, and other startup failures into exit 1.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "dynavoid/runtime/clock.hpp"
#include "dynavoid/runtime/config.hpp"
#include "dynavoid/runtime/dds.hpp"
#include "dynavoid/runtime/diagnostics.hpp"
#include "dynavoid/runtime/log.hpp"
#include "dynavoid/runtime/options.hpp"

namespace dynavoid::runtime {

enum class Health : std::uint8_t { kOk = 0, kWarn = 1, kError = 2 };

class NodeContext {
 public:
  NodeContext(std::string name, const CommonOptions& opts);
  ~NodeContext();

  const std::string& name() const { return name_; }
  const CommonOptions& options() const { return opts_; }
  Participant& participant() { return *participant_; }
  Clock& clock() { return clock_; }
  Loop& loop() { return *loop_; }
  DiagnosticsCollector& diag() { return diag_; }
  Throttle& throttle() { return throttle_; }

  void set_health(Health h, std::string message = "");

  /// Sends READY=1, runs the loop (with the 1 Hz diagnostics timer and the systemd
  /// watchdog), sends STOPPING=1. Returns the process exit code (0).
  int run();
  /// Ends run() from any thread.
  void stop() { loop_->stop(); }

 private:
  void publish_diagnostics();

  struct Impl;
  std::string name_;
  CommonOptions opts_;
  Clock clock_;
  std::unique_ptr<Participant> participant_;
  std::unique_ptr<Loop> loop_;
  std::unique_ptr<Impl> impl_;
  DiagnosticsCollector diag_;
  Throttle throttle_;
  Health health_ = Health::kOk;
  std::string health_message_;
};

/// Blocks SIGINT/SIGTERM in this thread and every thread created after it, and
/// starts a thread that waits for them and calls on_signal once. Call first in
/// main, before any DDS entity starts its threads.
void install_signal_handling(std::function<void()> on_signal);

/// Logging + signals + error handling around a node body (see file comment).
int run_node(const std::string& name, const CommonOptions& opts,
             const std::function<int(NodeContext&)>& body);

/// Tells systemd (when started by it): "READY=1", "WATCHDOG=1", "STOPPING=1".
void sd_notify_state(const char* state);

}  // namespace dynavoid::runtime
