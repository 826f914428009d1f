// dynavoid-spy: inspect a running dynavoid system from any host on the network.
//   list              participants, topics, types, writer and reader counts
//   echo TOPIC        samples printed field by field
//   hz TOPIC          sample rate
//   latency TOPIC     now - the sample's stamp (header.stamp, or PX4's µs timestamp)
// Samples are decoded as dynamic data built from the TypeObject the writer sent in
// discovery; writers that send none, such as PX4's uXRCE-DDS agent, are decoded with
// the TypeObjects compiled into dynavoid (every dynavoid and px4_msgs type, registered
// at start; they also resolve the member types a discovered TypeObject refers to).
// `--types discovery|builtin` forces one source.
// No Eigen here: this file includes Fast DDS's dynamic-type headers (DESIGN.md 4a).
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastrtps/types/DynamicData.h>
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/DynamicTypeMember.h>
#include <fastrtps/types/MemberDescriptor.h>
#include <fastrtps/types/TypeDescriptor.h>
#include <fastrtps/types/TypeObjectFactory.h>

#include "dynavoid/msgs/register.hpp"
#include "dynavoid/runtime/dds.hpp"
#include "dynavoid/runtime/node.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace types = eprosima::fastrtps::types;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

std::atomic<bool> g_stop{false};

struct EndpointInfo {
  std::string type;
  std::set<std::string> writers, readers;  // participant names
};

// A type as a writer described it in discovery (its TypeIdentifier and TypeObject).
struct DiscoveredType {
  types::TypeIdentifier id;
  types::TypeObject object;
};

class Discovery : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard<std::mutex> l(m_);
    const std::string guid = guid_prefix(info.info.m_guid.guidPrefix);
    if (info.status == eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT)
      names_[guid] = info.info.m_participantName.to_string();
  }
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    std::lock_guard<std::mutex> l(m_);
    auto& e = topics_[info.info.topicName().to_string()];
    e.type = info.info.typeName().to_string();
    e.writers.insert(guid_prefix(info.info.guid().guidPrefix));
    // Writers that send their TypeObject (dynavoid's nodes, Fast DDS defaults) describe
    // the type; PX4's agent sends none.
    if (info.info.has_type_id() && info.info.has_type() && info.info.type().m_type_object._d() != 0) {
      if (!types_.count(e.type))
        types_[e.type] = {info.info.type_id().m_type_identifier, info.info.type().m_type_object};
    } else {
      untyped_.insert(e.type);
    }
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
    std::lock_guard<std::mutex> l(m_);
    auto& e = topics_[info.info.topicName().to_string()];
    e.type = info.info.typeName().to_string();
    e.readers.insert(guid_prefix(info.info.guid().guidPrefix));
  }
  std::map<std::string, EndpointInfo> topics() {
    std::lock_guard<std::mutex> l(m_);
    return topics_;
  }
  std::string name_of(const std::string& guid) {
    std::lock_guard<std::mutex> l(m_);
    auto it = names_.find(guid);
    return it == names_.end() ? guid.substr(0, 8) : it->second;
  }
  std::map<std::string, std::string> participants() {
    std::lock_guard<std::mutex> l(m_);
    return names_;
  }
  /// A writer of this type was discovered without a TypeObject (e.g. PX4's agent).
  bool untyped_writer(const std::string& type_name) {
    std::lock_guard<std::mutex> l(m_);
    return untyped_.count(type_name) > 0;
  }
  std::optional<DiscoveredType> type_of(const std::string& type_name) {
    std::lock_guard<std::mutex> l(m_);
    auto it = types_.find(type_name);
    if (it == types_.end()) return std::nullopt;
    return it->second;
  }

 private:
  static std::string guid_prefix(const eprosima::fastrtps::rtps::GuidPrefix_t& p) {
    char buf[40];
    std::string s;
    for (auto b : p.value) {
      std::snprintf(buf, sizeof buf, "%02x", b);
      s += buf;
    }
    return s;
  }
  std::mutex m_;
  std::map<std::string, EndpointInfo> topics_;
  std::map<std::string, std::string> names_;
  std::map<std::string, DiscoveredType> types_;
  std::set<std::string> untyped_;
};

// --- printing dynamic data -------------------------------------------------------
std::string scalar_or_throw(types::DynamicData* d, types::MemberId id, types::TypeKind k) {
  char buf[64];
  switch (k) {
    case types::TK_BOOLEAN: return d->get_bool_value(id) ? "true" : "false";
    case types::TK_BYTE: return std::to_string(static_cast<int>(d->get_byte_value(id)));
    case types::TK_CHAR8: return std::string(1, d->get_char8_value(id));
    case types::TK_INT16: return std::to_string(d->get_int16_value(id));
    case types::TK_UINT16: return std::to_string(d->get_uint16_value(id));
    case types::TK_INT32: return std::to_string(d->get_int32_value(id));
    case types::TK_UINT32: return std::to_string(d->get_uint32_value(id));
    case types::TK_INT64: return std::to_string(d->get_int64_value(id));
    case types::TK_UINT64: return std::to_string(d->get_uint64_value(id));
    case types::TK_FLOAT32: std::snprintf(buf, sizeof buf, "%.6g", d->get_float32_value(id)); return buf;
    case types::TK_FLOAT64: std::snprintf(buf, sizeof buf, "%.9g", d->get_float64_value(id)); return buf;
    case types::TK_STRING8: return "\"" + d->get_string_value(id) + "\"";
    default: return "?";
  }
}

// Fast DDS 2.9's value-returning getters throw a ReturnCode_t on a kind mismatch.
std::string scalar(types::DynamicData* d, types::MemberId id, types::TypeKind k) {
  try {
    return scalar_or_throw(d, id, k);
  } catch (...) {
    return "<kind " + std::to_string(static_cast<int>(k)) + "?>";
  }
}

void print_data(types::DynamicData* d, const types::DynamicType_ptr& type, const std::string& indent,
                std::size_t max_items);

void print_collection(types::DynamicData* c, const types::DynamicType_ptr& type, const std::string& indent,
                      std::size_t max_items) {
  const auto elem = type->get_descriptor()->get_element_type();
  const std::uint32_t n = c->get_item_count();
  if (elem->get_kind() == types::TK_STRUCTURE) {
    std::printf("[%u items]\n", n);
    for (std::uint32_t i = 0; i < n && i < max_items; ++i) {
      types::DynamicData* e = c->loan_value(static_cast<types::MemberId>(i));
      if (!e) continue;
      std::printf("%s- \n", indent.c_str());
      print_data(e, elem, indent + "  ", max_items);
      c->return_loaned_value(e);
    }
    return;
  }
  std::printf("[");
  for (std::uint32_t i = 0; i < n && i < max_items; ++i)
    std::printf("%s%s", i ? ", " : "", scalar(c, static_cast<types::MemberId>(i), elem->get_kind()).c_str());
  if (n > max_items) std::printf(", ... (%u items)", n);
  std::printf("]\n");
}

void print_data(types::DynamicData* d, const types::DynamicType_ptr& type, const std::string& indent,
                std::size_t max_items) {
  std::map<types::MemberId, types::DynamicTypeMember*> members;
  type->get_all_members(members);
  for (const auto& [id, m] : members) {
    types::MemberDescriptor md;
    m->get_descriptor(&md);
    const auto mt = md.get_type();
    const auto k = mt->get_kind();
    std::printf("%s%s: ", indent.c_str(), md.get_name().c_str());
    if (k == types::TK_STRUCTURE || k == types::TK_SEQUENCE || k == types::TK_ARRAY) {
      types::DynamicData* child = d->loan_value(id);
      if (!child) {
        std::printf("?\n");
        continue;
      }
      if (k == types::TK_STRUCTURE) {
        std::printf("\n");
        print_data(child, mt, indent + "  ", max_items);
      } else {
        print_collection(child, mt, indent + "  ", max_items);
      }
      d->return_loaned_value(child);
    } else {
      std::printf("%s\n", scalar(d, id, k).c_str());
    }
  }
}

/// Seconds of the sample's stamp: header.stamp for dynavoid types, timestamp (µs)
/// for px4 types; NaN when it has neither.
double stamp_of(types::DynamicData* d, const types::DynamicType_ptr& type) {
  std::map<std::string, types::DynamicTypeMember*> by_name;
  type->get_all_members_by_name(by_name);
  if (auto it = by_name.find("header"); it != by_name.end()) {
    types::DynamicData* h = d->loan_value(it->second->get_id());
    if (!h) return NAN;
    double s = NAN;
    if (types::DynamicData* st = h->loan_value(h->get_member_id_by_name("stamp"))) {
      s = st->get_int32_value(st->get_member_id_by_name("sec")) +
          1e-9 * st->get_uint32_value(st->get_member_id_by_name("nanosec"));
      h->return_loaned_value(st);
    }
    d->return_loaned_value(h);
    return s;
  }
  if (by_name.count("timestamp")) return 1e-6 * static_cast<double>(d->get_uint64_value(d->get_member_id_by_name("timestamp")));
  return NAN;
}

}  // namespace

int main(int argc, char** argv) {
  std::string command, topic;
  int domain = 0;
  double wait_s = 2.0, duration_s = 0;
  std::string profiles, profile = "default";
  int count = 0;
  std::size_t max_items = 12;
  bool sim_time = false;
  std::string types_from = "auto";
  if (const char* d = std::getenv("DYNAVOID_DOMAIN")) domain = std::atoi(d);
  if (const char* p = std::getenv("DYNAVOID_DDS_PROFILE")) profile = p;
  CLI::App app{"dynavoid-spy: inspect dynavoid topics (list | echo TOPIC | hz TOPIC | latency TOPIC)"};
  app.add_option("command", command, "list | echo | hz | latency")
      ->required()
      ->check(CLI::IsMember({"list", "echo", "hz", "latency"}));
  app.add_option("topic", topic, "topic name (echo, hz, latency)");
  app.add_option("--domain", domain, "DDS domain id (default $DYNAVOID_DOMAIN or 0)")->check(CLI::Range(0, 232));
  app.add_option("--config", profiles, "unused; accepted like every dynavoid binary");
  app.add_option("--dds-profiles", profiles, "Fast DDS XML profiles file");
  app.add_option("--dds-profile", profile, "participant profile (default|loopback|udp|discovery_client)");
  app.add_option("--wait", wait_s, "s of discovery before list prints / before giving up on a topic");
  app.add_option("--duration", duration_s, "s to run echo/hz/latency (0 = until Ctrl-C)");
  app.add_option("--count", count, "echo: stop after this many samples (0 = no limit)");
  app.add_option("--max-items", max_items, "echo: elements of a sequence printed");
  app.add_flag("--use-sim-time", sim_time, "latency: against the clock topic's time");
  app.add_option("--types", types_from,
                 "where the sample type comes from: auto (discovery, else compiled-in) | discovery | builtin")
      ->check(CLI::IsMember({"auto", "discovery", "builtin"}));
  if (int rc = dynavoid::runtime::parse_command_line(app, argc, argv); rc >= 0) return rc;
  if (command != "list" && topic.empty()) {
    std::fprintf(stderr, "dynavoid-spy: %s needs a TOPIC\n", command.c_str());
    return 2;
  }
  dynavoid::runtime::install_signal_handling([] { g_stop = true; });
  dynavoid::msgs::register_all_types();
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  const std::string file = dynavoid::runtime::find_profiles_file(profiles);
  if (!file.empty() && factory->load_XML_profiles_file(file) == ReturnCode_t::RETCODE_OK)
    factory->get_participant_qos_from_profile(profile, qos);
  qos.name("dynavoid-spy");
  Discovery listener;
  fdds::DomainParticipant* p = factory->create_participant(domain, qos, &listener, fdds::StatusMask::none());
  if (!p) {
    std::fprintf(stderr, "dynavoid-spy: cannot create a participant on domain %d\n", domain);
    return 1;
  }
  auto cleanup = [&] {
    p->delete_contained_entities();
    factory->delete_participant(p);
  };
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

  if (command == "list") {
    while (elapsed() < wait_s && !g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::printf("participants on domain %d:\n", domain);
    for (const auto& [g, n] : listener.participants()) std::printf("  %s\n", n.c_str());
    std::printf("%-40s %-50s %7s %7s\n", "topic", "type", "writers", "readers");
    for (const auto& [t, e] : listener.topics()) {
      std::string w;
      for (const auto& g : e.writers) w += (w.empty() ? "" : ",") + listener.name_of(g);
      std::printf("%-40s %-50s %7zu %7zu  %s\n", t.c_str(), e.type.c_str(), e.writers.size(),
                  e.readers.size(), w.c_str());
    }
    cleanup();
    return 0;
  }

  // The topic's type: from discovery, then the compiled-in TypeObject of that name.
  std::string type_name;
  while (type_name.empty() && elapsed() < std::max(wait_s, 5.0) && !g_stop) {
    auto t = listener.topics();
    if (auto it = t.find(topic); it != t.end()) type_name = it->second.type;
    else std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (type_name.empty()) {
    std::fprintf(stderr, "dynavoid-spy: no writer or reader of %s found on domain %d\n", topic.c_str(), domain);
    cleanup();
    return 1;
  }
  // Decode with the type the writer described in discovery; fall back to the
  // compiled-in TypeObject of that name for writers that send none (PX4's agent).
  // Member types a TypeObject refers to are resolved from the same factory.
  auto* tof = types::TypeObjectFactory::get_instance();
  types::DynamicType_ptr dyn;
  const char* source = "";
  if (types_from != "builtin") {
    // The TypeObject travels with the writer's discovery data, which may come a little
    // after the topic name (another writer of the topic first).
    std::optional<DiscoveredType> d;
    // A writer without one means no type is coming from it: use the fallback at once.
    while (!(d = listener.type_of(type_name)) && !listener.untyped_writer(type_name) &&
           elapsed() < std::max(wait_s, 5.0) && !g_stop)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (d) {
      dyn = tof->build_dynamic_type(type_name, &d->id, &d->object);
      source = "discovery";
    }
  }
  if (!dyn && types_from != "discovery") {
    const types::TypeIdentifier* id = tof->get_type_identifier_trying_complete(type_name);
    const types::TypeObject* obj = id ? tof->get_type_object(id) : nullptr;
    if (id) dyn = tof->build_dynamic_type(type_name, id, obj);
    source = "compiled-in";
  }
  if (!dyn) {
    std::fprintf(stderr, "dynavoid-spy: no usable type %s for %s (%s)\n", type_name.c_str(), topic.c_str(),
                 types_from == "discovery" ? "none in discovery" : "not in discovery, not one of dynavoid's");
    cleanup();
    return 1;
  }
  std::fprintf(stderr, "dynavoid-spy: %s as %s, type from %s\n", topic.c_str(), type_name.c_str(), source);
  fdds::TypeSupport ts(new types::DynamicPubSubType(dyn));
  ts->auto_fill_type_information(false);  // as dynavoid's nodes (runtime dds.cpp): Cyclone-safe
  ts.register_type(p);
  fdds::Topic* t = p->create_topic(topic, type_name, fdds::TOPIC_QOS_DEFAULT);
  fdds::Subscriber* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReader* r = t && sub ? sub->create_datareader(t, dynavoid::runtime::reader_qos(dynavoid::runtime::Qos::kRecord)) : nullptr;
  if (!r) {
    std::fprintf(stderr, "dynavoid-spy: cannot read %s\n", topic.c_str());
    cleanup();
    return 1;
  }
  // Sim time for latency: follow `clock` when asked.
  std::atomic<double> sim_now{NAN};
  fdds::DataReader* clock_r = nullptr;
  types::DynamicType_ptr clock_type;
  if (sim_time) {
    const types::TypeIdentifier* cid = tof->get_type_identifier_trying_complete("dynavoid::msg::Clock");
    clock_type = tof->build_dynamic_type("dynavoid::msg::Clock", cid, tof->get_type_object(cid));
    fdds::TypeSupport cts(new types::DynamicPubSubType(clock_type));
    cts->auto_fill_type_information(false);
    cts.register_type(p);
    fdds::Topic* ct = p->create_topic("clock", "dynavoid::msg::Clock", fdds::TOPIC_QOS_DEFAULT);
    clock_r = sub->create_datareader(ct, dynavoid::runtime::reader_qos(dynavoid::runtime::Qos::kClock));
  }
  types::DynamicData* data = types::DynamicDataFactory::get_instance()->create_data(dyn);
  types::DynamicData* cdata = nullptr;
  if (clock_type) cdata = types::DynamicDataFactory::get_instance()->create_data(clock_type);
  fdds::SampleInfo info;
  int n = 0, window = 0;
  std::vector<double> lat;
  double window_start = elapsed();
  while (!g_stop && (duration_s <= 0 || elapsed() < duration_s)) {
    bool any = false;
    if (clock_r) {
      while (clock_r->take_next_sample(cdata, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        types::DynamicData* c = cdata->loan_value(cdata->get_member_id_by_name("clock"));
        if (c) {
          sim_now = c->get_int32_value(c->get_member_id_by_name("sec")) +
                    1e-9 * c->get_uint32_value(c->get_member_id_by_name("nanosec"));
          cdata->return_loaned_value(c);
        }
      }
    }
    // !g_stop first: echo --count N stops at N even when more samples are queued.
    while (!g_stop && r->take_next_sample(data, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      any = true;
      ++n;
      ++window;
      if (command == "echo") {
        std::printf("--- %s #%d (%s)\n", topic.c_str(), n, type_name.c_str());
        print_data(data, dyn, "", max_items);
        std::fflush(stdout);
        if (count > 0 && n >= count) g_stop = true;
      } else if (command == "latency") {
        const double now = sim_time ? sim_now.load()
                                    : std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
        const double s = stamp_of(data, dyn);
        if (std::isfinite(s) && std::isfinite(now)) lat.push_back(1e3 * (now - s));
      }
    }
    const double e = elapsed();
    if (command == "hz" && n == 0) window_start = e;  // windows start at the first sample
    if (command != "echo" && e - window_start >= 1.0) {
      if (command == "hz") {
        std::printf("%s: %.1f Hz (%d samples)\n", topic.c_str(), window / (e - window_start), n);
      } else if (!lat.empty()) {
        const double p50 = dynavoid::runtime::percentile(lat, 0.5);
        const double p99 = dynavoid::runtime::percentile(lat, 0.99);
        std::printf("%s: latency p50 %.3f ms p99 %.3f ms over %zu samples\n", topic.c_str(), p50, p99, lat.size());
        lat.clear();
      } else {
        std::printf("%s: no stamped samples\n", topic.c_str());
      }
      std::fflush(stdout);
      window = 0;
      window_start = e;
    }
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  types::DynamicDataFactory::get_instance()->delete_data(data);
  if (cdata) types::DynamicDataFactory::get_instance()->delete_data(cdata);
  cleanup();
  return 0;
}
