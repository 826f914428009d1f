// The DDS layer every node shares: a participant from a named XML profile, typed
// RAII writers and readers with named QoS presets (DESIGN.md 4a), and a WaitSet
// main loop so each node's threading is explicit (one thread: the loop; no
// entity is created or deleted in a callback).
//
// Writer<TS> / Reader<TS> take the generated PubSubType (e.g.
// dynavoid::msg::RgbdFramePubSubType); the sample type is TS::type.
//
// Heavy: includes Fast DDS. Only node sources include it, never a core.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "dynavoid/runtime/clock.hpp"

namespace dynavoid::runtime {

/// Named QoS presets. See README "DDS" for the table.
enum class Qos {
  kSensor,       ///< camera/clouds: BEST_EFFORT, VOLATILE, KEEP_LAST 2
  kState,        ///< vehicle_state, ground truth: BEST_EFFORT, VOLATILE, KEEP_LAST 1
  kCommand,      ///< trajectory, obstacles: RELIABLE, VOLATILE, KEEP_LAST 4
  kLatched,      ///< goal: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 (late joiners get it)
  kReliable,     ///< every sample in order: RELIABLE, KEEP_ALL (tests, recorders)
  kDiagnostics,  ///< RELIABLE, VOLATILE, KEEP_LAST 8
  kClock,        ///< clock: BEST_EFFORT, VOLATILE, KEEP_LAST 1
  kPx4Out,       ///< PX4 fmu/out: writer BEST_EFFORT + TRANSIENT_LOCAL, reader BEST_EFFORT
  kPx4In,        ///< PX4 fmu/in: RELIABLE writer (matches PX4's BEST_EFFORT readers), VOLATILE
  kRecord,       ///< recorders (dynavoid-run, spy): BEST_EFFORT reader, KEEP_LAST 64: matches any writer
};

const char* qos_name(Qos q);
eprosima::fastdds::dds::DataWriterQos writer_qos(Qos q);
eprosima::fastdds::dds::DataReaderQos reader_qos(Qos q);

/// Where the participant's transport settings come from.
struct ParticipantOptions {
  int domain = 0;
  std::string name = "dynavoid";
  /// XML profiles file; "" = FASTRTPS_DEFAULT_PROFILES_FILE if set, else the
  /// installed/source config/dds/profiles.xml.
  std::string profiles_file;
  /// Participant profile in that file ("default", "loopback", "udp", ...).
  std::string profile = "default";
};

/// Owns a DomainParticipant with one publisher and one subscriber, and the topics.
/// Registers every dynavoid/px4 TypeObject before any writer exists.
class Participant {
 public:
  explicit Participant(const ParticipantOptions& opts);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  /// Topic of that name with that type (created once, then shared).
  eprosima::fastdds::dds::Topic* topic(const std::string& name,
                                       eprosima::fastdds::dds::TypeSupport type);
  int domain() const { return domain_; }
  /// The profiles file actually loaded ("" if none).
  const std::string& profiles_file() const { return profiles_file_; }

 private:
  int domain_;
  std::string profiles_file_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

/// Finds the XML profiles file (see ParticipantOptions::profiles_file).
std::string find_profiles_file(const std::string& explicit_file);

template <class TS>
class Writer {
 public:
  using T = typename TS::type;
  Writer(Participant& p, const std::string& topic, Qos qos) : p_(p), topic_name_(topic) {
    auto* t = p.topic(topic, eprosima::fastdds::dds::TypeSupport(new TS()));
    writer_ = p.publisher()->create_datawriter(t, writer_qos(qos));
    if (!writer_) throw std::runtime_error("cannot create writer on " + topic);
  }
  ~Writer() {
    if (writer_) p_.publisher()->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Publishes a sample; false when DDS refused it.
  bool write(T& sample) { return writer_->write(&sample); }
  /// Readers currently matched.
  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }
  const std::string& topic() const { return topic_name_; }
  eprosima::fastdds::dds::DataWriter* get() const { return writer_; }

 private:
  Participant& p_;
  std::string topic_name_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

class Loop;

/// Untyped base so the loop can hold readers of any type. A reader added to a
/// loop detaches itself when it is destroyed first (readers usually live in a
/// node body, shorter than the loop).
class ReaderBase {
 public:
  virtual ~ReaderBase() = default;
  virtual eprosima::fastdds::dds::DataReader* get() const = 0;
  /// Takes every available sample and hands each valid one to the handler.
  virtual std::size_t dispatch() = 0;

 protected:
  void detach_from_loop();

 private:
  friend class Loop;
  Loop* loop_ = nullptr;
};

template <class TS>
class Reader : public ReaderBase {
 public:
  using T = typename TS::type;
  using Handler = std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)>;

  Reader(Participant& p, const std::string& topic, Qos qos, Handler handler = {})
      : p_(p), topic_name_(topic), handler_(std::move(handler)) {
    auto* t = p.topic(topic, eprosima::fastdds::dds::TypeSupport(new TS()));
    reader_ = p.subscriber()->create_datareader(t, reader_qos(qos));
    if (!reader_) throw std::runtime_error("cannot create reader on " + topic);
    reader_->get_statuscondition().set_enabled_statuses(
        eprosima::fastdds::dds::StatusMask::data_available());
  }
  ~Reader() override {
    detach_from_loop();
    if (reader_) p_.subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  void set_handler(Handler h) { handler_ = std::move(h); }
  eprosima::fastdds::dds::DataReader* get() const override { return reader_; }
  int matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.current_count;
  }
  const std::string& topic() const { return topic_name_; }

  /// Takes one sample into out; false when none is waiting.
  bool take(T& out, eprosima::fastdds::dds::SampleInfo* info_out = nullptr) {
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&out, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        if (info_out) *info_out = info;
        return true;
      }
    }
    return false;
  }

  std::size_t dispatch() override {
    std::size_t n = 0;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&buffer_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++n;
      if (handler_) handler_(buffer_, info);
    }
    return n;
  }

 private:
  Participant& p_;
  std::string topic_name_;
  Handler handler_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  T buffer_;  // reused sample storage: no allocation per sample in the steady state
};

/// The node's single-threaded main loop: waits on the readers' data-available
/// conditions and a guard condition (stop), and runs periodic timers on the node's
/// Clock (sim time when use_sim_time, so a slow sim slows the timers too).
class Loop {
 public:
  explicit Loop(Clock& clock) : clock_(clock) { waitset_.attach_condition(stop_); }
  ~Loop();

  /// Dispatches the reader's samples from the loop whenever data is available.
  void add(ReaderBase& reader);
  /// Stops dispatching reader (called by the reader's destructor).
  void remove(ReaderBase& reader);
  /// Runs fn every period of node time, first at the first loop pass after start.
  void every(std::chrono::nanoseconds period, std::function<void()> fn);
  /// Called on every loop pass (after dispatch and timers); keep it cheap.
  void on_pass(std::function<void()> fn) { on_pass_.push_back(std::move(fn)); }
  /// Runs until stop(). Returns the number of passes.
  std::uint64_t run();
  /// Thread-safe: wakes the loop and ends run().
  void stop();
  bool stopping() const { return stopping_.load(); }

 private:
  struct Timer {
    std::chrono::nanoseconds period;
    std::function<void()> fn;
    Nanos next{0};
    bool started = false;
  };
  Clock& clock_;
  eprosima::fastdds::dds::WaitSet waitset_;
  eprosima::fastdds::dds::GuardCondition stop_;
  std::vector<ReaderBase*> readers_;
  std::vector<Timer> timers_;
  std::vector<std::function<void()>> on_pass_;
  std::atomic<bool> stopping_{false};
};

}  // namespace dynavoid::runtime
