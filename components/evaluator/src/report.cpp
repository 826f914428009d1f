#include "dynavoid/evaluator/report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

namespace dynavoid::evaluator {

namespace {

using ojson = nlohmann::ordered_json;

ojson num(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return nullptr;
  return *v;
}

const char* kTimingKeys[] = {"camera_p50",  "egomotion_p50", "perception_p50",
                             "perception_p99", "planner_p50", "planner_p99",
                             "t_opt_p50",   "e2e_p50",       "e2e_p99"};

std::optional<double> timing(const Report& r, const std::string& key) {
  const auto it = r.timing_ms.find(key);
  return it == r.timing_ms.end() ? std::nullopt : it->second;
}

std::string fmt(const std::optional<double>& v, int decimals) {
  if (!v || !std::isfinite(*v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, *v);
  return buf;
}

}  // namespace

std::string to_json_string(const Report& r, int indent) {
  ojson j;
  j["scenario"] = r.scenario;
  j["completed"] = r.completed;
  j["sim_time_s"] = r.sim_time_s;
  j["collisions"] = r.collisions;
  j["min_clearance_m"] = num(r.min_clearance_m);
  j["waypoints_reached"] = r.waypoints_reached;
  j["a_mean"] = num(r.flight.a_mean);
  j["v_mean"] = num(r.flight.v_mean);
  j["l_traj_m"] = num(r.flight.l_traj_m);

  ojson p;
  const bool pa = r.perception_available;
  const auto& m = r.perception;
  p["mota"] = pa ? num(m.mota()) : nullptr;
  p["motp_m"] = pa ? num(m.motp_m()) : nullptr;
  p["vel_err_mps"] = pa ? num(m.vel_err_mps()) : nullptr;
  p["fn_rate"] = pa ? num(m.fn_rate()) : nullptr;
  p["fp_rate"] = pa ? num(m.fp_rate()) : nullptr;
  p["mismatch_rate"] = pa ? num(m.mismatch_rate()) : nullptr;
  if (pa) {
    p["counts"] = ojson{{"frames", m.frames},
                        {"targets", m.targets},
                        {"hypotheses", m.hypotheses},
                        {"matches", m.matches},
                        {"fn", m.fn},
                        {"fp", m.fp},
                        {"mismatches", m.mismatches},
                        {"fp_static_as_dynamic", m.fp_static},
                        {"fn_classified_not_dynamic", m.fn_misclassified},
                        {"dont_care", m.dont_care}};
  } else {
    p["counts"] = nullptr;
  }
  j["perception"] = p;

  ojson t;
  for (const char* k : kTimingKeys) t[k] = num(timing(r, k));
  for (const auto& [k, v] : r.timing_ms)
    if (!t.contains(k)) t[k] = num(v);
  j["timing_ms"] = t;

  ojson procs = ojson::object();
  for (const auto& [name, s] : r.processes)
    procs[name] = ojson{{"cpu_s", s.cpu_s}, {"max_rss_mb", s.max_rss_mb}, {"restarts", s.restarts}};
  j["processes"] = procs;

  // Added keys.
  j["min_clearance_aabb_m"] = num(r.min_clearance_aabb_m);
  j["flight"] = ojson{{"path_length_m", r.flight.path_length_m},
                      {"flight_time_s", r.flight.flight_time_s},
                      {"legs", r.flight.legs},
                      {"gaps", r.flight.gaps}};
  ojson tc = ojson::object();
  for (const auto& [k, v] : r.timing_counts) tc[k] = v;
  j["timing_counts"] = tc;
  ojson ie = ojson::object();
  for (const auto& [k, v] : r.input_errors) ie[k] = v;
  j["input_errors"] = ie;
  return j.dump(indent) + "\n";
}

std::string to_markdown(const Report& r) {
  using P = PaperFigures;
  std::ostringstream o;
  o << "# dynavoid run: " << r.scenario << "\n\n";
  o << "completed: " << (r.completed ? "yes" : "no") << ", sim time " << fmt(r.sim_time_s, 1)
    << " s\n\n";
  o << "| figure | this run | paper | unit |\n|---|---|---|---|\n";
  auto row = [&](const char* name, const std::string& value, const std::string& paper,
                 const char* unit) {
    o << "| " << name << " | " << value << " | " << paper << " | " << unit << " |\n";
  };
  row("collisions", std::to_string(r.collisions), "", "");
  row("min clearance", fmt(r.min_clearance_m, 3), "", "m");
  row("waypoints reached", std::to_string(r.waypoints_reached), "", "");
  row("a_mean", fmt(r.flight.a_mean, 2), fmt(P::a_mean, 2), "m/s^2");
  row("v_mean", fmt(r.flight.v_mean, 2), fmt(P::v_mean, 2), "m/s");
  row("l_traj (per one-way flight)", fmt(r.flight.l_traj_m, 2), fmt(P::l_traj_m, 2), "m");
  row("path length (total)", fmt(r.flight.path_length_m, 2), "", "m");
  const bool pa = r.perception_available;
  const auto& m = r.perception;
  auto pv = [&](std::optional<double> v) { return pa ? v : std::nullopt; };
  row("MOTA", fmt(pv(m.mota()), 3), fmt(P::mota, 3), "");
  row("MOTP", fmt(pv(m.motp_m()), 3), fmt(P::motp_m, 2), "m");
  row("error_vel", fmt(pv(m.vel_err_mps()), 3), fmt(P::vel_err_mps, 2), "m/s");
  row("f_n (FN rate)", fmt(pv(m.fn_rate()), 3), fmt(P::fn_rate, 3), "");
  row("f_p (FP rate)", fmt(pv(m.fp_rate()), 3), fmt(P::fp_rate, 3), "");
  row("f_m (mismatch rate)", fmt(pv(m.mismatch_rate()), 3), fmt(P::mismatch_rate, 3), "");
  for (const char* k : kTimingKeys) {
    const std::string key = k;
    const std::string paper = key == "t_opt_p50" ? fmt(P::t_opt_ms, 2) + " (mean, Atom x5)" : "";
    row(k, fmt(timing(r, key), 3), paper, "ms");
  }
  for (const auto& [k, v] : r.timing_ms) {
    bool std_key = false;
    for (const char* s : kTimingKeys) std_key = std_key || k == s;
    if (!std_key) row(k.c_str(), fmt(v, 3), "", "ms");
  }
  if (!r.processes.empty()) {
    o << "\n| process | cpu (s) | max RSS (MiB) | restarts |\n|---|---|---|---|\n";
    for (const auto& [name, s] : r.processes)
      o << "| " << name << " | " << fmt(s.cpu_s, 2) << " | " << fmt(s.max_rss_mb, 1) << " | "
        << s.restarts << " |\n";
  }
  if (!pa) o << "\nPerception figures are n/a: the run used the oracle (ground truth) perception.\n";
  return o.str();
}

}  // namespace dynavoid::evaluator
