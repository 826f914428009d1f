#include "dynavoid/camera/frame.hpp"

namespace dynavoid::camera {

DepthEncoding parse_depth_encoding(std::string_view s) {
  if (s == "16UC1" || s == "mono16" || s == "z16" || s == "Z16") return DepthEncoding::kZ16;
  return DepthEncoding::kUnknown;
}

ColorEncoding parse_color_encoding(std::string_view s) {
  if (s == "rgb8") return ColorEncoding::kRgb8;
  if (s == "bgr8") return ColorEncoding::kBgr8;
  if (s.empty() || s == "none") return ColorEncoding::kNone;
  return ColorEncoding::kUnknown;
}

}  // namespace dynavoid::camera
