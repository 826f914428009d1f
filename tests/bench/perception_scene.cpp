// bench_perception_scene: replays a scenario through the sim, camera, egomotion and
// perception cores and the evaluator's CLEAR MOT in one process (no DDS), in sim
// time, as fast as the machine goes. Deterministic: the same scenario and overrides
// give the same figures. For tuning and ablations of the perception core
// (issue 8); the published figures come from dynavoid-run (README).
//
//   bench_perception_scene SCENARIO.yaml [--set COMPONENT.key=value ...]
//                          [--config-dir DIR] [--matches FILE.csv] [--trace FILE.csv]
//                          [--velocity VX,VY,VZ [--yaw-scan DEG,PERIOD]]
//
// --velocity flies the vehicle at that constant velocity (E, m/s) instead of
// hovering: perception on a moving camera; its heading is held, or sweeps as the
// planner's yaw scan with --yaw-scan (amplitude deg, period s).
//
// COMPONENT is perception, camera, egomotion, evaluator or scenario (as dynavoid-run
// --set; e.g. scenario.seed=12 or scenario.duration_s=8).
// Prints one line of figures (MOTA, MOTP, velocity error, f_n, f_p, f_m, counts).
// --matches writes every CLEAR MOT pair; --trace writes every matched track per frame
// (its cluster's mean and track point, velocity observation, filter velocity, class,
// and the nearest true obstacle) to see why a track is classified as it is.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "../egomotion/sim_chain.hpp"
#include "dynavoid/evaluator/clear_mot.hpp"
#include "dynavoid/perception/perception.hpp"
#include "dynavoid/runtime/config.hpp"
#include "dynavoid/sim/scenario.hpp"

using namespace dynavoid;

namespace {

runtime::ParamReader reader(const std::string& file, const std::vector<std::string>& sets) {
  YAML::Node root = YAML::LoadFile(file);
  for (const auto& s : sets) runtime::apply_override(root, s);
  return runtime::ParamReader(root, file);
}

int usage() {
  std::fprintf(stderr,
               "usage: bench_perception_scene SCENARIO.yaml [--set COMPONENT.key=value ...] "
               "[--config-dir DIR] [--matches FILE.csv] [--trace FILE.csv] [--velocity VX,VY,VZ [--yaw-scan DEG,PERIOD]]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  std::string scenario_path = argv[1];
  std::string config_dir = std::string(DYNAVOID_SOURCE_DIR) + "/config";
  std::string matches_path, trace_path;
  std::optional<Eigen::Vector3d> velocity;
  double yaw_scan[2] = {0.0, 1.2};
  std::vector<std::string> set_perception, set_camera, set_ego, set_eval, set_scenario;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage();
    const std::string v = argv[++i];
    if (a == "--config-dir") {
      config_dir = v;
    } else if (a == "--matches") {
      matches_path = v;
    } else if (a == "--trace") {
      trace_path = v;
    } else if (a == "--velocity") {  // fly at this constant velocity (E, m/s) instead of hovering
      Eigen::Vector3d vel;
      if (std::sscanf(v.c_str(), "%lf,%lf,%lf", &vel.x(), &vel.y(), &vel.z()) != 3) return usage();
      velocity = vel;
    } else if (a == "--yaw-scan") {  // with --velocity: heading sweep AMPLITUDE_DEG,PERIOD_S
      if (std::sscanf(v.c_str(), "%lf,%lf", &yaw_scan[0], &yaw_scan[1]) != 2) return usage();
    } else if (a == "--set") {
      const auto dot = v.find('.');
      if (dot == std::string::npos) return usage();
      const std::string comp = v.substr(0, dot), rest = v.substr(dot + 1);
      if (comp == "perception") set_perception.push_back(rest);
      else if (comp == "camera") set_camera.push_back(rest);
      else if (comp == "egomotion") set_ego.push_back(rest);
      else if (comp == "evaluator") set_eval.push_back(rest);
      else if (comp == "scenario") set_scenario.push_back(rest);
      else {
        std::fprintf(stderr, "--set %s: unknown component '%s'\n", v.c_str(), comp.c_str());
        return 2;
      }
    } else {
      return usage();
    }
  }
  try {
    const sim::Scenario scenario = sim::load_scenario(scenario_path, set_scenario);
    sim::SimParams sp = sim::load_sim_params(config_dir + "/sim.yaml");
    camera::CameraParams cp;
    {
      auto r = reader(config_dir + "/camera.yaml", set_camera);
      camera::read(r, cp);
    }
    cp.max_distance = scenario.camera.max_range;  // as dynavoid-run passes it
    egomotion::EgomotionParams ep;
    {
      auto r = reader(config_dir + "/egomotion.yaml", set_ego);
      egomotion::read(r, ep);
    }
    ep.mount.xyz = {scenario.camera.mount_xyz[0], scenario.camera.mount_xyz[1],
                    scenario.camera.mount_xyz[2]};
    ep.mount.rpy_deg = {scenario.camera.mount_rpy_deg[0], scenario.camera.mount_rpy_deg[1],
                        scenario.camera.mount_rpy_deg[2]};
    perception::PerceptionParams pp;
    {
      auto r = reader(config_dir + "/perception.yaml", set_perception);
      perception::read(r, pp);
      runtime::throw_if_invalid(pp.validate(), config_dir + "/perception.yaml");
    }
    evaluator::EvaluatorParams evp;
    {
      YAML::Node root(YAML::NodeType::Map);
      for (const auto& s : set_eval) runtime::apply_override(root, s);
      runtime::ParamReader r(root, "--set evaluator");
      evaluator::read(r, evp);
      r.finish();
    }

    testing::SimChainOptions chain_opt;
    chain_opt.velocity_e = velocity;
    chain_opt.yaw_scan_deg = yaw_scan[0];
    chain_opt.yaw_scan_period_s = yaw_scan[1];
    testing::SimChain chain(scenario, sp, cp, ep, chain_opt);
    perception::Perception perc(pp);
    evaluator::ClearMot mot(evp);
    std::ofstream mcsv;
    if (!matches_path.empty()) {
      mcsv.open(matches_path);
      mcsv << "t,target,hyp,dist,vel_err,tx,ty,tz,ex,ey,ez,tvx,tvy,tvz,evx,evy,evz\n";
    }
    std::ofstream trace;
    if (!trace_path.empty()) {
      trace.open(trace_path);
      trace << "t,id,cls,points,mx,my,mz,tpx,tpy,tpz,has_vobs,vox,voy,voz,kvx,kvy,kvz,"
               "gt_id,gt_dynamic,gt_dist,gvx,gvy,gvz,ax,ay,az,h0,h1,e0x,e0y,e1x,e1y,zlo,zhi,o0,o1\n";
    }
    testing::ChainFrame f;
    evaluator::GroundTruthFrame gt;
    std::vector<double> perc_ms;
    long frames = 0;
    const auto w0 = std::chrono::steady_clock::now();
    while (chain.next(f)) {
      if (f.camera_status != camera::FrameStatus::kOk || f.ego_status != egomotion::EgoStatus::kOk)
        continue;
      const Intrinsics& k = chain.sim().frame().intrinsics;
      const ObstacleSet& set = perc.process(f.world.cloud, f.world.camera_pose, k);
      perc_ms.push_back(perc.timings().total_ms);
      if (trace) {
        for (const auto& tr : perc.tracker().tracks()) {
          // A coasting track (unmatched this frame) is written with 0 points and its
          // reported position as mean and track point.
          perception::ClusterObservation coast;
          coast.mean = coast.position = coast.track_point = tr.position;
          const auto& c =
              tr.cluster < 0 ? coast : perc.clusters()[static_cast<std::size_t>(tr.cluster)];
          const sim::ObstacleTruth* best = nullptr;
          double best_d = 1e9;
          for (const auto& o : f.truth.obstacles) {
            const Eigen::Vector3d q = c.mean.cwiseMax(o.aabb_min).cwiseMin(o.aabb_max);
            const double d = (q - c.mean).norm();
            if (d < best_d) best_d = d, best = &o;
          }
          trace << f.truth.stamp << ',' << tr.id << ',' << int(tr.cls) << ','
                << (tr.cluster < 0 ? 0u : c.point_count);
          for (const auto* v : {&c.mean, &c.track_point}) trace << ',' << v->x() << ',' << v->y() << ',' << v->z();
          trace << ',' << int(tr.has_velocity_obs);
          const Eigen::Vector3d kv = tr.kf.velocity();
          for (const auto* v : {&tr.velocity_obs, &kv}) trace << ',' << v->x() << ',' << v->y() << ',' << v->z();
          if (best)
            trace << ',' << best->id << ',' << int(best->dynamic) << ',' << best_d << ','
                  << best->velocity.x() << ',' << best->velocity.y() << ',' << best->velocity.z();
          else
            trace << ",0,0,,,,";
          trace << ',' << tr.accel.x() << ',' << tr.accel.y() << ',' << tr.accel.z() << ','
                << int(c.edge_hidden[0]) << ',' << int(c.edge_hidden[1]) << ',' << c.edge[0].x() << ','
                << c.edge[0].y() << ',' << c.edge[1].x() << ',' << c.edge[1].y() << ',' << c.aabb_min.z() << ','
                << c.aabb_max.z() << ',' << int(c.edge_occluded[0]) << ','
                << int(c.edge_occluded[1]) << '\n';
        }
      }
      gt.stamp = f.truth.stamp;
      gt.p = f.truth.vehicle.p;
      gt.obstacles.clear();
      for (const auto& o : f.truth.obstacles) {
        evaluator::GtObstacle g;
        g.id = o.id;
        g.is_dynamic = o.dynamic;
        g.in_fov_visible = o.visible;
        g.centroid = o.centroid;
        g.velocity = o.velocity;
        g.aabb_min = o.aabb_min;
        g.aabb_max = o.aabb_max;
        gt.obstacles.push_back(g);
      }
      const auto& r = mot.add_frame(gt, set);
      if (mcsv)
        for (const auto& m : r.pairs) {
          mcsv << r.stamp << ',' << m.target_id << ',' << m.hypothesis_id << ',' << m.distance_m
               << ',' << m.vel_err_mps;
          for (const auto* v : {&m.true_position, &m.reported_position, &m.true_velocity,
                                &m.reported_velocity})
            mcsv << ',' << v->x() << ',' << v->y() << ',' << v->z();
          mcsv << '\n';
        }
      ++frames;
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    const auto& t = mot.totals();
    auto num = [](const std::optional<double>& v) { return v ? *v : std::nan(""); };
    std::sort(perc_ms.begin(), perc_ms.end());
    std::printf(
        "%s: frames %ld, MOTA %.3f, MOTP %.3f m, vel_err %.3f m/s, f_n %.3f, f_p %.3f, f_m %.4f | "
        "targets %ld matches %ld fn %ld fp %ld (static %ld) mismatches %ld dont_care %ld | "
        "tracks created %lu | perception p50 %.2f ms | wall %.1f s\n",
        scenario.name.c_str(), frames, num(t.mota()), num(t.motp_m()), num(t.vel_err_mps()),
        num(t.fn_rate()), num(t.fp_rate()), num(t.mismatch_rate()), t.targets, t.matches, t.fn,
        t.fp, t.fp_static, t.mismatches, t.dont_care,
        static_cast<unsigned long>(perc.tracker().counters().created),
        perc_ms.empty() ? 0.0 : perc_ms[perc_ms.size() / 2], wall);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_perception_scene: %s\n", e.what());
    return 2;
  }
}
