// A two-role probe for the foundation's multi-process test: `writer` publishes N
// VehicleState samples (reliable, in order, each stamped with its send time);
// `reader` receives them, checks that all arrived in order and prints the
// latency percentiles. Uses the same runtime (participant, Writer/Reader, Loop)
// every node uses.
#include <algorithm>
#include <cstdio>
#include <thread>

#include "VehicleState.h"
#include "VehicleStatePubSubTypes.h"
#include "dynavoid/runtime/node.hpp"

using namespace dynavoid;
using namespace dynavoid::runtime;

int main(int argc, char** argv) {
  CommonOptions o;
  std::string role;
  int count = 1000;
  double timeout_s = 60;
  CLI::App app{"pubsub probe for the multi-process test"};
  add_common_options(app, o);
  app.add_option("role", role, "writer|reader")->required()->check(CLI::IsMember({"writer", "reader"}));
  app.add_option("--count", count, "samples");
  app.add_option("--timeout", timeout_s, "s");
  if (int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;
  return run_node("pubsub-" + role, o, [&](NodeContext& ctx) -> int {
    if (role == "writer") {
      Writer<msg::VehicleStatePubSubType> w(ctx.participant(), "test/pubsub", Qos::kReliable);
      const auto t_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
      while (w.matched() == 0 && std::chrono::steady_clock::now() < t_end && !ctx.loop().stopping())
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (w.matched() == 0) {
        spdlog::error("no reader matched");
        return 1;
      }
      msg::VehicleState s;
      for (int i = 0; i < count; ++i) {
        s.header().seq(static_cast<uint32_t>(i));
        s.position()[0] = i;
        to_msg(ctx.clock().now(), s.header().stamp());
        if (!w.write(s)) {
          spdlog::error("write {} failed", i);
          return 1;
        }
        std::this_thread::sleep_for(std::chrono::microseconds(500));
      }
      // Let the reliable protocol deliver the tail before the writer goes away.
      std::this_thread::sleep_for(std::chrono::seconds(2));
      return 0;
    }
    int received = 0;
    int out_of_order = 0;
    std::vector<double> latency_ms;
    latency_ms.reserve(count);
    Reader<msg::VehicleStatePubSubType> r(
        ctx.participant(), "test/pubsub", Qos::kReliable,
        [&](const msg::VehicleState& s, const eprosima::fastdds::dds::SampleInfo&) {
          if (s.header().seq() != static_cast<uint32_t>(received) ||
              s.position()[0] != static_cast<double>(received))
            ++out_of_order;
          ++received;
          latency_ms.push_back(1e3 * (ctx.clock().now_s() - seconds(s.header().stamp())));
          if (received >= count) ctx.stop();
        });
    ctx.loop().add(r);
    ctx.loop().every(std::chrono::duration_cast<std::chrono::nanoseconds>(
                         std::chrono::duration<double>(timeout_s)),
                     [&, first = true]() mutable {
                       if (first) {
                         first = false;
                         return;
                       }
                       spdlog::error("timeout");
                       ctx.stop();
                     });
    ctx.run();
    std::printf("received %d of %d, out_of_order %d, latency_ms p50 %.3f p99 %.3f max %.3f\n",
                received, count, out_of_order, percentile(latency_ms, 0.5),
                percentile(latency_ms, 0.99), percentile(latency_ms, 1.0));
    return (received == count && out_of_order == 0) ? 0 : 1;
  });
}
