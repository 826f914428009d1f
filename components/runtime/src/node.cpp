#include "dynavoid/runtime/node.hpp"

#include <pthread.h>
#include <signal.h>
#include <systemd/sd-daemon.h>
#include <unistd.h>

#include <thread>

#include "Clock.h"
#include "ClockPubSubTypes.h"
#include "Diagnostics.h"
#include "DiagnosticsPubSubTypes.h"

namespace dynavoid::runtime {

struct NodeContext::Impl {
  std::unique_ptr<Writer<msg::DiagnosticsPubSubType>> diag_writer;
  std::unique_ptr<Reader<msg::ClockPubSubType>> clock_reader;
  msg::Diagnostics diag_msg;
  std::uint32_t seq = 0;
};

namespace {
std::function<void()> g_on_signal;
}

void install_signal_handling(std::function<void()> on_signal) {
  g_on_signal = std::move(on_signal);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set]() {
    int sig = 0;
    while (sigwait(&set, &sig) == 0) {
      spdlog::info("signal {}: stopping", sig == SIGINT ? "SIGINT" : "SIGTERM");
      if (g_on_signal) g_on_signal();
    }
  }).detach();
}

void sd_notify_state(const char* state) { sd_notify(0, state); }

NodeContext::NodeContext(std::string name, const CommonOptions& opts)
    : name_(std::move(name)), opts_(opts), clock_(opts.use_sim_time), impl_(new Impl) {
  ParticipantOptions po;
  po.domain = opts.domain;
  po.name = name_;
  po.profiles_file = opts.dds_profiles;
  po.profile = opts.dds_profile;
  participant_ = std::make_unique<Participant>(po);
  loop_ = std::make_unique<Loop>(clock_);
  impl_->diag_writer = std::make_unique<Writer<msg::DiagnosticsPubSubType>>(
      *participant_, "dynavoid/diagnostics", Qos::kDiagnostics);
  if (clock_.use_sim_time()) {
    impl_->clock_reader = std::make_unique<Reader<msg::ClockPubSubType>>(
        *participant_, "clock", Qos::kClock,
        [this](const msg::Clock& c, const eprosima::fastdds::dds::SampleInfo&) {
          if (!clock_.set_sim_time(from_msg(c.clock()))) diag_.count("clock_backwards");
        });
    loop_->add(*impl_->clock_reader);
  }
  spdlog::info("{}: domain {}, DDS profile '{}' from {}, {} clock", name_, opts.domain,
               opts.dds_profile,
               participant_->profiles_file().empty() ? "<built-in>" : participant_->profiles_file(),
               clock_.use_sim_time() ? "sim" : "system");
}

NodeContext::~NodeContext() {
  // Loop first (it references readers), then our entities, then the participant.
  loop_.reset();
  impl_.reset();
  participant_.reset();
}

void NodeContext::set_health(Health h, std::string message) {
  health_ = h;
  health_message_ = std::move(message);
}

void NodeContext::publish_diagnostics() {
  auto& m = impl_->diag_msg;
  to_msg(clock_.now(), m.header().stamp());
  m.header().frame_id("");
  m.header().seq(impl_->seq++);
  m.node(name_);
  m.pid(static_cast<std::uint32_t>(getpid()));
  m.health(static_cast<std::uint8_t>(health_));
  m.message(health_message_);
  m.stage_names().clear();
  m.stage_count().clear();
  m.stage_p50_ms().clear();
  m.stage_p99_ms().clear();
  m.stage_max_ms().clear();
  for (const auto& s : diag_.take_period()) {
    m.stage_names().push_back(s.name);
    m.stage_count().push_back(s.count);
    m.stage_p50_ms().push_back(s.p50_ms);
    m.stage_p99_ms().push_back(s.p99_ms);
    m.stage_max_ms().push_back(s.max_ms);
  }
  m.counter_names().clear();
  m.counter_values().clear();
  for (const auto& [k, v] : diag_.counters()) {
    m.counter_names().push_back(k);
    m.counter_values().push_back(v);
  }
  const ProcessUsage u = process_usage();
  m.cpu_s(u.cpu_s);
  m.max_rss_mb(u.max_rss_mb);
  impl_->diag_writer->write(m);
}

int NodeContext::run() {
  // Diagnostics at 1 Hz of wall time would be wrong under a slow sim: use the node
  // clock like every other timer.
  loop_->every(std::chrono::seconds(1), [this] { publish_diagnostics(); });
  std::uint64_t watchdog_usec = 0;
  if (sd_watchdog_enabled(0, &watchdog_usec) > 0 && watchdog_usec > 0) {
    auto last = std::make_shared<std::chrono::steady_clock::time_point>();
    const auto half = std::chrono::microseconds(watchdog_usec / 2);
    loop_->on_pass([last, half] {
      const auto now = std::chrono::steady_clock::now();
      if (now - *last >= half) {
        sd_notify_state("WATCHDOG=1");
        *last = now;
      }
    });
  }
  sd_notify_state("READY=1");
  spdlog::info("{}: running", name_);
  loop_->run();
  sd_notify_state("STOPPING=1");
  publish_diagnostics();  // final counters
  // The process usually exits right after: give reliable readers (dynavoid-run,
  // tests) the chance to acknowledge the final sample before the writer goes.
  impl_->diag_writer->get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 500'000'000));
  spdlog::info("{}: stopped", name_);
  return 0;
}

int run_node(const std::string& name, const CommonOptions& opts,
             const std::function<int(NodeContext&)>& body) {
  if (!setup_logging(name, opts.log_level)) {
    std::fprintf(stderr, "%s: unknown --log-level '%s'\n", name.c_str(), opts.log_level.c_str());
    return 2;
  }
  NodeContext* current = nullptr;
  std::atomic<bool> stop_requested{false};
  install_signal_handling([&] {
    stop_requested = true;
    if (current) current->stop();
  });
  try {
    NodeContext ctx(name, opts);
    current = &ctx;
    if (stop_requested) return 0;
    const int rc = body(ctx);
    current = nullptr;
    return rc;
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    std::fprintf(stderr, "%s: %s\n", name.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", name, e.what());
    return 1;
  }
}

}  // namespace dynavoid::runtime
