// dynavoid-perception: DBSCAN, feature-vector matching, Kalman tracks, track
// points and static/dynamic classification (paper section 3) between
// dynavoid/cloud_world and dynavoid/obstacles. The method is
// components/perception (no DDS); this node adapts the flat WorldCloud to it and
// its ObstacleSet back to the flat ObstacleArray, stamped with the cloud's stamp.
#include <cmath>
#include <cstdint>

#include "ObstacleArray.h"
#include "ObstacleArrayPubSubTypes.h"
#include "WorldCloud.h"
#include "WorldCloudPubSubTypes.h"
#include "dynavoid/common/convert.hpp"
#include "dynavoid/perception/perception.hpp"
#include "dynavoid/runtime/node.hpp"

using namespace dynavoid;
using namespace dynavoid::runtime;

namespace {
// The core's counters published on dynavoid/diagnostics (monotonic, since start):
// what the tracker did with the clusters, for dynavoid-spy and the logs.
using TrackerCount = std::uint64_t perception::TrackerCounters::*;
struct NamedCount {
  const char* name;
  TrackerCount member;
};
constexpr NamedCount kTrackerCounts[] = {
    {"tracks_created", &perception::TrackerCounters::created},
    {"tracks_deleted", &perception::TrackerCounters::deleted_unmatched},
    {"tracks_seen_through", &perception::TrackerCounters::deleted_seen_through},
    {"tracks_to_static_map", &perception::TrackerCounters::dropped_static},
    {"tracks_overflow", &perception::TrackerCounters::overflow},
    {"tracks_reidentified", &perception::TrackerCounters::reidentified},
    {"tracks_reid_reversals", &perception::TrackerCounters::reid_reversals},
    {"duplicates_taken_over", &perception::TrackerCounters::duplicates_taken_over},
    {"count_change_rejected", &perception::TrackerCounters::count_change_rejected},
    {"maneuvers", &perception::TrackerCounters::maneuvers},
    {"velocity_speed_rejected", &perception::TrackerCounters::speed_rejected},
};
}  // namespace

int main(int argc, char** argv) {
  CommonOptions o;
  CLI::App app{"dynavoid-perception: clusters world clouds into tracked static and dynamic "
               "obstacles"};
  add_common_options(app, o);
  if (int rc = parse_command_line(app, argc, argv); rc >= 0) return rc;
  return run_node("dynavoid-perception", o, [&](NodeContext& ctx) -> int {
    const auto params = load_params<perception::PerceptionParams>(
        o, [](ParamReader& r, perception::PerceptionParams& p) { perception::read(r, p); },
        [](const perception::PerceptionParams& p) { return p.validate(); });
    perception::Perception core(params);
    Writer<msg::ObstacleArrayPubSubType> out_w(ctx.participant(), "dynavoid/obstacles", Qos::kCommand);
    msg::ObstacleArray out;
    Cloud cloud;
    perception::PerceptionCounters last{};
    perception::TrackerCounters last_tracker{};
    for (const char* c : {"clouds_in", "invalid_clouds", "out_of_order", "empty_clouds", "nan_points",
                          "clusters", "merges_split"})
      ctx.diag().declare(c);
    for (const auto& n : kTrackerCounts) ctx.diag().declare(n.name);
    Reader<msg::WorldCloudPubSubType> in_r(
        ctx.participant(), "dynavoid/cloud_world", Qos::kSensor,
        [&](const msg::WorldCloud& m, const auto&) {
          ctx.diag().count("clouds_in");
          if (!convert::points_from_msg(m.xyz(), m.rgb(), cloud.points)) {
            ctx.diag().count("invalid_clouds");
            DYNAVOID_WARN_THROTTLED(ctx.throttle(), "badcloud",
                                    "world cloud with {} floats and {} colours skipped",
                                    m.xyz().size(), m.rgb().size());
            return;
          }
          cloud.stamp = convert::from_msg(m.header().stamp());
          const Pose pose = convert::pose_from_arrays(m.camera_position(), m.camera_orientation());
          Intrinsics intr;
          intr.width = static_cast<int>(m.width());
          intr.height = static_cast<int>(m.height());
          intr.fx = m.fx();
          intr.fy = m.fy();
          intr.cx = m.cx();
          intr.cy = m.cy();
          const double range = m.max_range() > 0 ? m.max_range() : params.max_range;
          const ObstacleSet& set = core.process(cloud, pose, intr, range);
          const auto& t = core.timings();
          const auto& c = core.counters();
          ctx.diag().record_ms("fov", t.fov_ms);
          ctx.diag().record_ms("dbscan", t.dbscan_ms);
          ctx.diag().record_ms("features", t.features_ms);
          ctx.diag().record_ms("matching", t.matching_ms);
          ctx.diag().record_ms("kf", t.kf_ms);
          ctx.diag().record_ms("map", t.map_ms);
          ctx.diag().record_ms("total", t.total_ms);
          if (c.invalid_frames > last.invalid_frames || c.out_of_order_frames > last.out_of_order_frames) {
            ctx.diag().count("invalid_clouds", c.invalid_frames - last.invalid_frames);
            ctx.diag().count("out_of_order", c.out_of_order_frames - last.out_of_order_frames);
            DYNAVOID_WARN_THROTTLED(ctx.throttle(), "skipped", "cloud at {:.3f} s skipped (invalid or out of order)",
                                    cloud.stamp);
            last = c;
            return;  // nothing new to say: the previous set already went out
          }
          ctx.diag().count("empty_clouds", c.empty_clouds - last.empty_clouds);
          ctx.diag().count("nan_points", c.nan_points - last.nan_points);
          ctx.diag().count("clusters", c.clusters - last.clusters);
          ctx.diag().count("merges_split", c.merges_split - last.merges_split);
          last = c;
          const auto& tc = core.tracker().counters();
          for (const auto& n : kTrackerCounts) ctx.diag().count(n.name, tc.*n.member - last_tracker.*n.member);
          last_tracker = tc;
          convert::to_msg(set, out);
          // Stamp = the cloud's stamp (DESIGN.md 1), whatever the core set.
          convert::to_msg(cloud.stamp, out.header().stamp());
          out.compute_ms(t.total_ms);
          out.t_gap(m.t_gap());
          out_w.write(out);
        });
    ctx.loop().add(in_r);
    return ctx.run();
  });
}
