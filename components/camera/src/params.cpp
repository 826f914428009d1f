#include "dynavoid/camera/params.hpp"

#include <string>

namespace dynavoid::camera {

runtime::Validation CameraParams::validate() const {
  using namespace runtime;
  if (auto v = first_invalid({require_non_negative("min_distance", min_distance),
                              require_positive("max_distance", max_distance)}))
    return v;
  if (!(max_distance > min_distance))
    return Invalid{"max_distance", "must be > min_distance (" + std::to_string(min_distance) +
                                       "), got " + std::to_string(max_distance)};
  // The voxel / search grids pack 21 bits per axis: 1 mm cells reach +-1 km, far
  // beyond any depth a uint16 frame can carry.
  return first_invalid({
      require_range("voxel_size", voxel_size, 0.001, 10.0),
      require_range("outlier_radius", outlier_radius, 0.001, 10.0),
      require_range("outlier_min_neighbours", outlier_min_neighbours, 0, 100000),
      require_range("max_width", max_width, 1, 16384),
      require_range("max_height", max_height, 1, 16384),
  });
}

void read(runtime::ParamReader& r, CameraParams& p) {
  r.get("enable_distance_filter", p.enable_distance_filter);
  r.get("min_distance", p.min_distance);
  r.get("max_distance", p.max_distance);
  r.get("enable_voxel_filter", p.enable_voxel_filter);
  r.get("voxel_size", p.voxel_size);
  r.get("enable_outlier_filter", p.enable_outlier_filter);
  r.get("outlier_radius", p.outlier_radius);
  r.get("outlier_min_neighbours", p.outlier_min_neighbours);
  r.get("max_width", p.max_width);
  r.get("max_height", p.max_height);
}

}  // namespace dynavoid::camera
