#include "dynavoid/sim/scenario.hpp"

#include <cmath>
#include <set>

namespace dynavoid::sim {

using runtime::Invalid;
using runtime::ParamReader;
using runtime::Validation;

const char* to_string(ShapeKind k) {
  switch (k) {
    case ShapeKind::kBox: return "box";
    case ShapeKind::kCylinder: return "cylinder";
    case ShapeKind::kSphere: return "sphere";
    case ShapeKind::kEllipsoid: return "ellipsoid";
    case ShapeKind::kHuman: return "human";
  }
  return "?";
}
const char* to_string(MotionKind k) {
  switch (k) {
    case MotionKind::kStatic: return "static";
    case MotionKind::kLine: return "line";
    case MotionKind::kReciprocate: return "reciprocate";
    case MotionKind::kWaypoints: return "waypoints";
  }
  return "?";
}

namespace {

// Keys that only some variants take: present-but-not-applicable is an error.
void reject_keys(ParamReader& r, std::initializer_list<const char*> keys, const std::string& what) {
  for (const char* k : keys)
    if (r.has(k)) r.fail(k, std::string("not used by ") + what);
}

void read_motion(ParamReader& r, MotionSpec& m) {
  std::string type = "static";
  r.get("type", type);
  if (type == "static") m.type = MotionKind::kStatic;
  else if (type == "line") m.type = MotionKind::kLine;
  else if (type == "reciprocate") m.type = MotionKind::kReciprocate;
  else if (type == "waypoints" || type == "waypoint" || type == "loop") m.type = MotionKind::kWaypoints;
  else r.fail("type", "expected static | line | reciprocate | waypoints, got '" + type + "'");
  const std::string what = "motion type '" + type + "'";
  switch (m.type) {
    case MotionKind::kStatic:
      reject_keys(r, {"velocity", "to", "speed", "points", "phase", "turn_accel"}, what);
      break;
    case MotionKind::kLine:
      reject_keys(r, {"to", "speed", "points", "phase", "turn_accel"}, what);
      r.require("velocity", m.velocity);
      break;
    case MotionKind::kReciprocate:
      reject_keys(r, {"velocity", "points"}, what);
      r.require("to", m.to);
      r.require("speed", m.speed);
      r.get("phase", m.phase);
      r.get("turn_accel", m.turn_accel);
      break;
    case MotionKind::kWaypoints:
      reject_keys(r, {"velocity", "to", "turn_accel"}, what);
      r.require("points", m.points);
      r.require("speed", m.speed);
      r.get("phase", m.phase);
      break;
  }
  r.finish();
}

// Reads the shape keys. With `placed` also center and motion (obstacles); without
// (crossers.shape) those are generated.
void read_shape(ParamReader& r, ObstacleSpec& o, bool placed) {
  std::string shape;
  r.require("shape", shape);
  if (shape == "box") o.shape = ShapeKind::kBox;
  else if (shape == "cylinder") o.shape = ShapeKind::kCylinder;
  else if (shape == "sphere") o.shape = ShapeKind::kSphere;
  else if (shape == "ellipsoid") o.shape = ShapeKind::kEllipsoid;
  else if (shape == "human") o.shape = ShapeKind::kHuman;
  else r.fail("shape", "expected box | cylinder | sphere | ellipsoid | human, got '" + shape + "'");
  const std::string what = "shape '" + shape + "'";
  switch (o.shape) {
    case ShapeKind::kBox:
    case ShapeKind::kEllipsoid:
      reject_keys(r, {"radius", "height", "width"}, what);
      r.require("size", o.size);
      r.get("yaw_deg", o.yaw_deg);
      break;
    case ShapeKind::kCylinder:
      reject_keys(r, {"size", "width", "yaw_deg"}, what);
      r.require("radius", o.radius);
      r.require("height", o.height);
      break;
    case ShapeKind::kSphere:
      reject_keys(r, {"size", "height", "width", "yaw_deg"}, what);
      r.require("radius", o.radius);
      break;
    case ShapeKind::kHuman:
      reject_keys(r, {"size", "radius"}, what);
      r.get("yaw_deg", o.yaw_deg);
      r.get("height", o.height);
      r.get("width", o.width);
      break;
  }
  if (r.has("color")) {
    std::vector<double> c;
    r.get("color", c);
    if (c.size() != 3) r.fail("color", "expected [r, g, b]");
    std::array<int, 3> rgb{};
    for (int i = 0; i < 3; ++i) {
      if (!(c[i] >= 0 && c[i] <= 255) || c[i] != std::floor(c[i]))
        r.fail("color", "each channel must be an integer in [0, 255]");
      rgb[i] = static_cast<int>(c[i]);
    }
    o.color = rgb;
  }
  if (placed) {
    r.require("center", o.center);
    ParamReader m = r.child("motion");
    read_motion(m, o.motion);
  }
  r.finish();
}

Validation validate_shape(const std::string& k, const ObstacleSpec& o) {
  auto pos = [&](const std::string& key, double v) -> Validation {
    if (!(v > 0)) return Invalid{k + "." + key, "must be > 0 (got " + std::to_string(v) + ")"};
    return std::nullopt;
  };
  switch (o.shape) {
    case ShapeKind::kBox:
    case ShapeKind::kEllipsoid:
      for (int i = 0; i < 3; ++i)
        if (auto v = pos("size[" + std::to_string(i) + "]", o.size[i])) return v;
      break;
    case ShapeKind::kCylinder:
      if (auto v = pos("radius", o.radius)) return v;
      if (auto v = pos("height", o.height)) return v;
      break;
    case ShapeKind::kSphere:
      if (auto v = pos("radius", o.radius)) return v;
      break;
    case ShapeKind::kHuman:
      if (auto v = pos("height", o.height)) return v;
      if (auto v = pos("width", o.width)) return v;
      if (o.width > o.height) return Invalid{k + ".width", "must not exceed height"};
      break;
  }
  return std::nullopt;
}

Validation validate_motion(const std::string& k, const ObstacleSpec& o) {
  const MotionSpec& m = o.motion;
  const std::string mk = k + ".motion";
  if (m.type == MotionKind::kReciprocate || m.type == MotionKind::kWaypoints) {
    if (!(m.speed > 0)) return Invalid{mk + ".speed", "must be > 0"};
    if (!(m.phase >= 0 && m.phase < 1)) return Invalid{mk + ".phase", "must be in [0, 1)"};
  }
  if (m.type == MotionKind::kReciprocate) {
    const double d = std::hypot(m.to[0] - o.center[0], m.to[1] - o.center[1], m.to[2] - o.center[2]);
    if (d < 1e-6) return Invalid{mk + ".to", "must differ from center"};
    if (!(m.turn_accel >= 0 && std::isfinite(m.turn_accel)))
      return Invalid{mk + ".turn_accel", "must be >= 0 and finite (0: instant reversal)"};
  }
  if (m.type == MotionKind::kWaypoints && m.points.empty())
    return Invalid{mk + ".points", "must hold at least one point"};
  return std::nullopt;
}

}  // namespace

Validation Scenario::validate() const {
  if (name.empty()) return Invalid{"name", "must not be empty"};
  if (auto v = runtime::first_invalid({runtime::require_positive("duration_s", duration_s),
                                       runtime::require_positive("real_time_factor", real_time_factor),
                                       runtime::require_positive("vehicle.radius", vehicle_radius)}))
    return v;
  if (perception != "pipeline" && perception != "oracle")
    return Invalid{"perception", "expected pipeline | oracle, got '" + perception + "'"};
  if (mission_repeat < 1) return Invalid{"mission.repeat", "must be >= 1"};
  if (auto v = runtime::first_invalid(
          {runtime::require_positive("mission.tolerance", mission_tolerance),
           runtime::require_range("camera.width", camera.width, 8, 4096),
           runtime::require_range("camera.height", camera.height, 8, 4096),
           runtime::require_range("camera.fps", camera.fps, 0.1, 1000),
           runtime::require_range("camera.hfov_deg", camera.hfov_deg, 1, 170),
           runtime::require_range("camera.vfov_deg", camera.vfov_deg, 1, 170),
           runtime::require_range("camera.max_range", camera.max_range, 0.2, 65.0),
           runtime::require_range("camera.depth_noise", camera.depth_noise, 0, 1)}))
    return v;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const std::string k = "obstacles[" + std::to_string(i) + "]";
    if (auto v = validate_shape(k, obstacles[i])) return v;
    if (auto v = validate_motion(k, obstacles[i])) return v;
  }
  if (crossers) {
    const CrossersSpec& c = *crossers;
    if (c.count < 0) return Invalid{"crossers.count", "must be >= 0"};
    if (!(c.speed[0] > 0 && c.speed[1] >= c.speed[0]))
      return Invalid{"crossers.speed", "expected [lo, hi] with 0 < lo <= hi"};
    if (auto v = validate_shape("crossers.shape", c.shape)) return v;
    for (int i = 0; i < 3; ++i)
      if (c.region_max[i] < c.region_min[i])
        return Invalid{"crossers.region.max", "must be >= region.min on every axis"};
    if (c.count > 0 && (c.region_max[0] - c.region_min[0] <= 0 || c.region_max[1] - c.region_min[1] <= 0))
      return Invalid{"crossers.region", "must have a positive x and y extent"};
  }
  return std::nullopt;
}

void read(ParamReader& r, Scenario& s) {
  r.get("name", s.name);
  r.get("seed", s.seed);
  r.get("duration_s", s.duration_s);
  r.get("real_time_factor", s.real_time_factor);
  r.get("perception", s.perception);
  {
    ParamReader v = r.child("vehicle");
    v.get("start", s.vehicle_start);
    v.get("yaw_deg", s.vehicle_yaw_deg);
    v.get("radius", s.vehicle_radius);
    v.finish();
  }
  {
    ParamReader m = r.child("mission");
    m.get("waypoints", s.mission_waypoints);
    m.get("repeat", s.mission_repeat);
    m.get("tolerance", s.mission_tolerance);
    m.finish();
  }
  {
    ParamReader c = r.child("camera");
    c.get("width", s.camera.width);
    c.get("height", s.camera.height);
    c.get("fps", s.camera.fps);
    c.get("hfov_deg", s.camera.hfov_deg);
    c.get("vfov_deg", s.camera.vfov_deg);
    c.get("max_range", s.camera.max_range);
    c.get("depth_noise", s.camera.depth_noise);
    ParamReader mount = c.child("mount");
    mount.get("xyz", s.camera.mount_xyz);
    mount.get("rpy_deg", s.camera.mount_rpy_deg);
    mount.finish();
    c.finish();
  }
  s.obstacles.clear();
  for (ParamReader& o : r.children("obstacles")) {
    ObstacleSpec spec;
    read_shape(o, spec, true);
    s.obstacles.push_back(spec);
  }
  if (r.has("crossers")) {
    CrossersSpec cs;
    ParamReader c = r.child("crossers");
    c.get("count", cs.count);
    std::vector<double> speed{cs.speed[0], cs.speed[1]};
    c.get("speed", speed);
    if (speed.size() != 2) c.fail("speed", "expected [lo, hi]");
    cs.speed = {speed[0], speed[1]};
    ParamReader sh = c.child("shape");
    read_shape(sh, cs.shape, false);
    ParamReader reg = c.child("region");
    reg.require("min", cs.region_min);
    reg.require("max", cs.region_max);
    reg.finish();
    c.finish();
    s.crossers = cs;
  }
  r.finish();
}

namespace {
Scenario load(ParamReader r) {
  Scenario s;
  read(r, s);
  runtime::throw_if_invalid(s.validate(), r.file());
  return s;
}
}  // namespace

Scenario load_scenario(const std::string& path) { return load(ParamReader::from_file(path)); }

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  ParamReader r = ParamReader::from_file(path);
  YAML::Node root = r.node();  // a handle: the overrides write through to r's node
  for (const auto& o : overrides) runtime::apply_override(root, o);
  return load(ParamReader(root, path));
}

Scenario load_scenario_from_string(const std::string& yaml, const std::string& origin) {
  return load(ParamReader::from_string(yaml, origin));
}

}  // namespace dynavoid::sim
