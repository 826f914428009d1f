#include "dynavoid/runtime/dds.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <spdlog/spdlog.h>

#include "dynavoid/msgs/register.hpp"

namespace dynavoid::runtime {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

const char* qos_name(Qos q) {
  switch (q) {
    case Qos::kSensor: return "sensor";
    case Qos::kState: return "state";
    case Qos::kCommand: return "command";
    case Qos::kLatched: return "latched";
    case Qos::kReliable: return "reliable";
    case Qos::kDiagnostics: return "diagnostics";
    case Qos::kClock: return "clock";
    case Qos::kPx4Out: return "px4_out";
    case Qos::kPx4In: return "px4_in";
    case Qos::kRecord: return "record";
  }
  return "?";
}

namespace {
struct QosSpec {
  bool reliable;
  bool transient_local;
  bool keep_all;
  int depth;
};

QosSpec spec(Qos q, bool writer) {
  switch (q) {
    case Qos::kSensor: return {false, false, false, 2};
    case Qos::kState: return {false, false, false, 1};
    case Qos::kCommand: return {true, false, false, 4};
    case Qos::kLatched: return {true, true, false, 1};
    case Qos::kReliable: return {true, false, true, 0};
    case Qos::kDiagnostics: return {true, false, false, 8};
    case Qos::kClock: return {false, false, false, 1};
    // PX4's uXRCE-DDS agent: fmu/out writers BEST_EFFORT + TRANSIENT_LOCAL; a
    // BEST_EFFORT reader matches them (durability: VOLATILE reader matches too).
    case Qos::kPx4Out: return {false, writer, false, 1};
    // fmu/in: PX4's readers are BEST_EFFORT; our writer must be VOLATILE.
    case Qos::kPx4In: return {writer, false, false, 4};
    case Qos::kRecord: return {false, false, false, 64};
  }
  return {false, false, false, 1};
}

template <class QosT>
void apply(const QosSpec& s, QosT& qos) {
  qos.reliability().kind = s.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      s.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  if (s.keep_all) {
    qos.history().kind = dds::KEEP_ALL_HISTORY_QOS;
  } else {
    qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = s.depth;
  }
  // Reuse sample memory: preallocate, grow when a bigger sample arrives.
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}
}  // namespace

dds::DataWriterQos writer_qos(Qos q) {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  apply(spec(q, true), qos);
  if (q == Qos::kReliable) {
    qos.resource_limits().max_samples = 5000;
    qos.reliable_writer_qos().times.heartbeatPeriod = {0, 50'000'000};
  }
  return qos;
}

dds::DataReaderQos reader_qos(Qos q) {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  apply(spec(q, false), qos);
  if (q == Qos::kReliable) qos.resource_limits().max_samples = 5000;
  return qos;
}

std::string find_profiles_file(const std::string& explicit_file) {
  namespace fs = std::filesystem;
  if (!explicit_file.empty()) return explicit_file;
  if (const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"); env && *env) return env;
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path().parent_path() / "share/dynavoid/dds/profiles.xml");
  }
  candidates.emplace_back("/etc/dynavoid/dds/profiles.xml");
#ifdef DYNAVOID_SOURCE_CONFIG_DIR
  candidates.emplace_back(fs::path(DYNAVOID_SOURCE_CONFIG_DIR) / "dds/profiles.xml");
#endif
  for (const auto& c : candidates)
    if (fs::exists(c, ec)) return c.string();
  return "";
}

Participant::Participant(const ParticipantOptions& opts) : domain_(opts.domain) {
  // DESIGN.md 4a: type objects first, so discovery carries type information.
  msgs::register_all_types();
  auto* factory = dds::DomainParticipantFactory::get_instance();
  profiles_file_ = find_profiles_file(opts.profiles_file);
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  if (!profiles_file_.empty()) {
    if (factory->load_XML_profiles_file(profiles_file_) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot load DDS profiles file " + profiles_file_);
    if (factory->get_participant_qos_from_profile(opts.profile, qos) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("no participant profile '" + opts.profile + "' in " +
                               profiles_file_);
  } else if (opts.profile != "default") {
    throw std::runtime_error("no DDS profiles file found for profile '" + opts.profile + "'");
  } else {
    spdlog::warn("no DDS profiles file found: using Fast DDS defaults (large frames may drop)");
  }
  qos.name(opts.name);
  participant_ = factory->create_participant(opts.domain, qos);
  if (!participant_)
    throw std::runtime_error("cannot create DDS participant on domain " +
                             std::to_string(opts.domain));
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create publisher/subscriber");
}

Participant::~Participant() {
  if (participant_) {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

dds::Topic* Participant::topic(const std::string& name, dds::TypeSupport type) {
  auto it = topics_.find(name);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name())
      throw std::runtime_error("topic " + name + " already has type " +
                               it->second->get_type_name());
    return it->second;
  }
  const std::string type_name = type.get_type_name();
  if (!participant_->find_type(type_name)) {
    // Discovery carries the TypeObject inline (Fast DDS peers and Fast DDS Spy build
    // the dynamic type from it) but not Fast DDS 2.9's TYPE_INFORMATION (PID 0x75):
    // its pre-standard encoding makes Cyclone DDS drop every endpoint that sends it.
    type->auto_fill_type_information(false);
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot register type " + type_name);
  }
  dds::Topic* t = participant_->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("cannot create topic " + name);
  topics_[name] = t;
  return t;
}

void ReaderBase::detach_from_loop() {
  if (loop_) loop_->remove(*this);
}

Loop::~Loop() {
  for (auto* r : readers_) {
    waitset_.detach_condition(r->get()->get_statuscondition());
    r->loop_ = nullptr;
  }
  waitset_.detach_condition(stop_);
}

void Loop::add(ReaderBase& reader) {
  if (reader.loop_) return;
  reader.loop_ = this;
  readers_.push_back(&reader);
  waitset_.attach_condition(reader.get()->get_statuscondition());
}

void Loop::remove(ReaderBase& reader) {
  auto it = std::find(readers_.begin(), readers_.end(), &reader);
  if (it == readers_.end()) return;
  waitset_.detach_condition(reader.get()->get_statuscondition());
  readers_.erase(it);
  reader.loop_ = nullptr;
}

void Loop::every(std::chrono::nanoseconds period, std::function<void()> fn) {
  timers_.push_back(Timer{period, std::move(fn)});
}

std::uint64_t Loop::run() {
  std::uint64_t passes = 0;
  dds::ConditionSeq active;
  while (!stopping_.load()) {
    // Wake at the next timer deadline. With sim time the clock reader is attached
    // to the waitset too: between its samples the clock advances at the measured
    // rate (Clock::now), so timers fire on time without a fast clock topic.
    std::chrono::nanoseconds wait = std::chrono::milliseconds(100);
    if (clock_.valid()) {
      for (const auto& t : timers_) {
        if (!t.started) {
          wait = std::chrono::nanoseconds(0);
          break;
        }
        wait = std::min<std::chrono::nanoseconds>(wait, clock_.until(t.next));
      }
    }
    if (wait.count() > 0) {
      active.clear();
      const auto s = std::chrono::duration_cast<std::chrono::seconds>(wait);
      waitset_.wait(active, eprosima::fastrtps::Duration_t(
                                static_cast<int32_t>(s.count()),
                                static_cast<uint32_t>((wait - s).count())));
    }
    if (stopping_.load()) break;
    for (auto* r : readers_) r->dispatch();
    if (clock_.valid()) {
      const Nanos now = clock_.now();
      for (auto& t : timers_) {
        if (!t.started) {
          t.started = true;
          t.next = now;
        }
        if (now >= t.next) {
          t.fn();
          t.next += t.period;
          if (t.next <= now) t.next = now + t.period;  // fell behind: skip, don't burst
        }
      }
    }
    for (auto& f : on_pass_) f();
    ++passes;
  }
  return passes;
}

void Loop::stop() {
  stopping_.store(true);
  stop_.set_trigger_value(true);
}

}  // namespace dynavoid::runtime
