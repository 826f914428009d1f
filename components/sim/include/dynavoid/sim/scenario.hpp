// Scenario files (DESIGN.md 6): the world, the vehicle's start, the mission and the
// camera of one simulated run. Loaded with runtime::ParamReader, so a wrong type or
// an unknown key is an error naming "file:path.key"; validate() names the key too.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dynavoid/runtime/config.hpp"

namespace dynavoid::sim {

using Vec3 = std::array<double, 3>;

enum class ShapeKind : std::uint8_t { kBox, kCylinder, kSphere, kEllipsoid, kHuman };
enum class MotionKind : std::uint8_t { kStatic, kLine, kReciprocate, kWaypoints };

const char* to_string(ShapeKind k);
const char* to_string(MotionKind k);

/// How an obstacle moves. Only the keys of its type may be given.
struct MotionSpec {
  MotionKind type = MotionKind::kStatic;  ///< static | line | reciprocate | waypoints
  Vec3 velocity{0, 0, 0};                 ///< line: m/s, E
  Vec3 to{0, 0, 0};                       ///< reciprocate: the other end, m
  double speed = 0;                       ///< reciprocate / waypoints: m/s
  std::vector<Vec3> points;               ///< waypoints: loop center -> points... -> center
  double phase = 0;                       ///< reciprocate / waypoints: start fraction of the cycle [0, 1)
  /// reciprocate: m/s^2, bounded acceleration at the ends (the mover slows to a stop
  /// and speeds up again, a trapezoidal speed profile per leg); 0: instant reversal
  /// (triangle wave)
  double turn_accel = 0;
};

/// One obstacle. Which size keys apply depends on the shape:
/// box: size [x y z] (full lengths, m), yaw_deg; cylinder: radius, height (vertical);
/// sphere: radius; ellipsoid: size (full axis lengths), yaw_deg; human: height, width.
struct ObstacleSpec {
  ShapeKind shape = ShapeKind::kBox;
  Vec3 size{1, 1, 1};
  double radius = 0.5;
  double height = 1.75;
  double width = 0.5;
  double yaw_deg = 0;                     ///< heading of a static box/ellipsoid, ENU
  Vec3 center{0, 0, 0};                   ///< centre of the shape (human: its mid-height)
  std::optional<std::array<int, 3>> color;  ///< rgb 0-255; default derived from the seed
  MotionSpec motion;
};

/// Random traffic across the mission path.
struct CrossersSpec {
  int count = 0;
  std::array<double, 2> speed{1, 3};      ///< m/s, uniform in [lo, hi]
  ObstacleSpec shape;                     ///< shape keys only (center/motion are generated)
  Vec3 region_min{0, 0, 0};
  Vec3 region_max{0, 0, 0};
};

struct CameraSpec {
  int width = 424;
  int height = 240;
  double fps = 30;
  double hfov_deg = 85.2;
  double vfov_deg = 58;
  double max_range = 8.0;                 ///< m, z-depth beyond which depth is 0
  double depth_noise = 0.001;             ///< sigma = depth_noise * depth^2 (m); 0 disables
  Vec3 mount_xyz{0.1, 0, 0};              ///< camera position on the body, FLU, m
  Vec3 mount_rpy_deg{0, 0, 0};            ///< camera rotation on the body (roll, pitch, yaw)
};

struct Scenario {
  std::string name = "unnamed";
  std::uint64_t seed = 1;
  double duration_s = 60;
  double real_time_factor = 1.0;
  std::string perception = "pipeline";    ///< pipeline | oracle
  Vec3 vehicle_start{0, 0, 1.2};
  double vehicle_yaw_deg = 0;
  double vehicle_radius = 0.25;           ///< r_uav, m
  std::vector<Vec3> mission_waypoints;
  int mission_repeat = 1;
  double mission_tolerance = 0.3;
  CameraSpec camera;
  std::vector<ObstacleSpec> obstacles;
  std::optional<CrossersSpec> crossers;

  /// First problem with its key path ("camera.fps", "obstacles[2].radius"), or nullopt.
  runtime::Validation validate() const;
};

/// Reads every key of DESIGN.md 6 (and calls finish() on every mapping).
void read(runtime::ParamReader& r, Scenario& s);

/// Loads and validates a scenario file. Throws runtime::ConfigError "file:key: reason".
Scenario load_scenario(const std::string& path);
/// Same with `--set` overrides ("seed=12", "camera.fps=15", as runtime::apply_override)
/// applied to the file's YAML before it is read.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides);
/// Same from YAML text; `origin` names it in errors.
Scenario load_scenario_from_string(const std::string& yaml, const std::string& origin = "<string>");

}  // namespace dynavoid::sim
