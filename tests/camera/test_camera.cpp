// Unit tests of dynavoid_camera_core: params, deprojection, each filter, the chain,
// frame validation. GIVEN / WHEN / THEN; expected values computed by hand.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "dynavoid/camera/filters.hpp"
#include "dynavoid/camera/frame.hpp"
#include "dynavoid/camera/frame_processor.hpp"
#include "dynavoid/camera/params.hpp"

using namespace dynavoid;
using namespace dynavoid::camera;

namespace {

// A small frame: 4 x 3 px, fx = 2, fy = 4, cx = 1.5, cy = 1, all depth 0.
DepthFrame small_frame() {
  DepthFrame f;
  f.stamp = 12.5;
  f.intrinsics = Intrinsics{4, 3, 2.0, 4.0, 1.5, 1.0};
  f.depth.assign(12, 0);
  return f;
}

std::uint16_t& px(DepthFrame& f, int u, int v) { return f.depth[v * f.intrinsics.width + u]; }

CameraParams all_filters_off() {
  CameraParams p;
  p.enable_distance_filter = false;
  p.enable_voxel_filter = false;
  p.enable_outlier_filter = false;
  return p;
}

PointRGB pt(float x, float y, float z) { return PointRGB{x, y, z, 0, 0, 0}; }

}  // namespace

// ------------------------------------------------------------------ params

TEST(CameraParams, DefaultsAreValidAndMatchThePaper) {
  // GIVEN the defaults
  const CameraParams p;
  // THEN they validate and are the paper's section 5.1 values
  EXPECT_FALSE(p.validate().has_value());
  EXPECT_DOUBLE_EQ(p.max_distance, 8.0);
  EXPECT_DOUBLE_EQ(p.voxel_size, 0.1);
  EXPECT_DOUBLE_EQ(p.outlier_radius, 0.25);
  EXPECT_EQ(p.outlier_min_neighbours, 14);
}

TEST(CameraParams, InvalidValuesNameTheKey) {
  auto key_of = [](CameraParams p) { return p.validate() ? p.validate()->key : std::string(); };
  CameraParams p;
  p.voxel_size = 0;
  EXPECT_EQ(key_of(p), "voxel_size");
  p = {};
  p.outlier_radius = -1;
  EXPECT_EQ(key_of(p), "outlier_radius");
  p = {};
  p.outlier_min_neighbours = -1;
  EXPECT_EQ(key_of(p), "outlier_min_neighbours");
  p = {};
  p.max_distance = 0.1;  // below min_distance 0.2
  EXPECT_EQ(key_of(p), "max_distance");
  p = {};
  p.min_distance = -0.1;
  EXPECT_EQ(key_of(p), "min_distance");
  p = {};
  p.max_width = 0;
  EXPECT_EQ(key_of(p), "max_width");
  p = {};
  p.max_height = 100000;
  EXPECT_EQ(key_of(p), "max_height");
}

TEST(CameraParams, ReadsYamlAndRejectsWrongTypesAndUnknownKeys) {
  // GIVEN YAML overriding two keys
  auto r = runtime::ParamReader::from_string("voxel_size: 0.05\noutlier_min_neighbours: 10\n", "t");
  CameraParams p;
  read(r, p);
  r.finish();
  EXPECT_DOUBLE_EQ(p.voxel_size, 0.05);
  EXPECT_EQ(p.outlier_min_neighbours, 10);
  EXPECT_DOUBLE_EQ(p.max_distance, 8.0);  // untouched default

  // WHEN a value has the wrong type THEN ConfigError names the key
  auto bad = runtime::ParamReader::from_string("outlier_min_neighbours: 13.5\n", "t.yaml");
  try {
    read(bad, p);
    FAIL() << "expected ConfigError";
  } catch (const runtime::ConfigError& e) {
    EXPECT_EQ(e.key(), "outlier_min_neighbours");
  }
  auto bad2 = runtime::ParamReader::from_string("enable_voxel_filter: maybe\n", "t.yaml");
  EXPECT_THROW(read(bad2, p), runtime::ConfigError);

  // WHEN a key is unknown THEN finish() names it
  auto unk = runtime::ParamReader::from_string("outlier_drop_at_most: 13\n", "t.yaml");
  read(unk, p);
  try {
    unk.finish();
    FAIL() << "expected ConfigError";
  } catch (const runtime::ConfigError& e) {
    EXPECT_EQ(e.key(), "outlier_drop_at_most");
  }
}

TEST(CameraParams, ShippedConfigFileIsCompleteAndValid) {
  // The file also holds the node's own keys (topics, camera); they are the node's
  // to check. Every other key must be one of ours.
  YAML::Node root = YAML::LoadFile(DYNAVOID_SOURCE_DIR "/config/camera.yaml");
  for (const char* node_key : {"topics", "camera"}) root.remove(node_key);
  runtime::ParamReader r(root, "camera.yaml");
  CameraParams p;
  p.voxel_size = 123;  // must be overwritten by the file
  read(r, p);
  r.finish();
  EXPECT_FALSE(p.validate().has_value());
  EXPECT_DOUBLE_EQ(p.voxel_size, 0.1);
  EXPECT_DOUBLE_EQ(p.max_distance, 8.0);
  EXPECT_EQ(p.outlier_min_neighbours, 14);
}

TEST(CameraProcessor, ConstructorRejectsInvalidParams) {
  CameraParams p;
  p.voxel_size = -1;
  EXPECT_THROW(FrameProcessor{p}, std::invalid_argument);
}

// ------------------------------------------------------------ deprojection

TEST(CameraDeproject, HandComputedPixels) {
  // GIVEN pixel (3, 0) at 2.000 m and pixel (0, 2) at 1.000 m, others 0
  DepthFrame f = small_frame();
  px(f, 3, 0) = 2000;
  px(f, 0, 2) = 1000;
  std::vector<PointRGB> out;
  // WHEN deprojected without range limits
  ASSERT_EQ(deproject(f.view(), 0, INFINITY, out), 2u);
  // THEN x = (u - cx) z / fx, y = (v - cy) z / fy, optical frame; row-major order
  EXPECT_NEAR(out[0].x, (3 - 1.5) * 2 / 2.0, 1e-6);  // 1.5
  EXPECT_NEAR(out[0].y, (0 - 1.0) * 2 / 4.0, 1e-6);  // -0.5 (up is -y)
  EXPECT_NEAR(out[0].z, 2.0, 1e-6);
  EXPECT_NEAR(out[1].x, (0 - 1.5) * 1 / 2.0, 1e-6);  // -0.75 (left is -x)
  EXPECT_NEAR(out[1].y, (2 - 1.0) * 1 / 4.0, 1e-6);  // 0.25 (down is +y)
  EXPECT_NEAR(out[1].z, 1.0, 1e-6);
}

TEST(CameraDeproject, ColourRgbAndBgr) {
  DepthFrame f = small_frame();
  px(f, 1, 1) = 1500;
  f.color.assign(36, 0);
  const int i = 3 * (1 * 4 + 1);
  f.color[i] = 10;
  f.color[i + 1] = 20;
  f.color[i + 2] = 30;
  std::vector<PointRGB> out;
  f.color_encoding = ColorEncoding::kRgb8;
  ASSERT_EQ(deproject(f.view(), 0, INFINITY, out), 1u);
  EXPECT_EQ(out[0].r, 10);
  EXPECT_EQ(out[0].g, 20);
  EXPECT_EQ(out[0].b, 30);
  f.color_encoding = ColorEncoding::kBgr8;
  ASSERT_EQ(deproject(f.view(), 0, INFINITY, out), 1u);
  EXPECT_EQ(out[0].r, 30);
  EXPECT_EQ(out[0].b, 10);
}

TEST(CameraDeproject, DistanceFilterUsesRangeNotDepth) {
  // GIVEN cx = cy = 1 (pixel (1,1) on the axis), fx = fy = 2
  DepthFrame f = small_frame();
  f.intrinsics = Intrinsics{4, 3, 2.0, 2.0, 1.0, 1.0};
  px(f, 1, 1) = 7990;  // range 7.99: kept
  px(f, 0, 1) = 190;   // range sqrt(0.19^2 + 0.095^2) = 0.212: kept (depth alone < 0.2)
  px(f, 2, 1) = 150;   // range 0.168 < 0.2: dropped
  px(f, 1, 0) = 8010;  // range > 8: dropped
  px(f, 3, 2) = 7000;  // z = 7, x = 7, y = 3.5 -> range 10.5: dropped although z < 8
  std::vector<PointRGB> out;
  ASSERT_EQ(deproject(f.view(), 0.2, 8.0, out), 2u);
  EXPECT_NEAR(out[0].z, 0.19, 1e-6);
  EXPECT_NEAR(out[1].z, 7.99, 1e-5);
}

// ------------------------------------------------------------ voxel filter

TEST(CameraVoxel, CentroidAndMeanColourOfOneVoxel) {
  // GIVEN two points in voxel [0, 0.1)^3
  std::vector<PointRGB> in{{0.01f, 0.02f, 0.03f, 10, 20, 30}, {0.05f, 0.06f, 0.07f, 20, 40, 61}};
  std::vector<PointRGB> out;
  VoxelFilter vf(0.1);
  // WHEN filtered THEN one point: the centroid, colour mean rounded to nearest
  ASSERT_EQ(vf.apply(in, out), 1u);
  EXPECT_NEAR(out[0].x, 0.03, 1e-6);
  EXPECT_NEAR(out[0].y, 0.04, 1e-6);
  EXPECT_NEAR(out[0].z, 0.05, 1e-6);
  EXPECT_EQ(out[0].r, 15);
  EXPECT_EQ(out[0].g, 30);
  EXPECT_EQ(out[0].b, 46);  // 45.5 rounds up
}

TEST(CameraVoxel, VoxelsAreFlooredAcrossZero) {
  // -0.01 is in voxel -1, 0.01 in voxel 0; 0.19 and 0.11 share voxel 1
  std::vector<PointRGB> in{pt(-0.01f, 0.5f, 1.f), pt(0.01f, 0.5f, 1.f), pt(0.19f, 0.5f, 1.f),
                           pt(0.11f, 0.5f, 1.f)};
  std::vector<PointRGB> out;
  VoxelFilter vf(0.1);
  ASSERT_EQ(vf.apply(in, out), 3u);
  EXPECT_NEAR(out[0].x, -0.01, 1e-6);  // order of first appearance
  EXPECT_NEAR(out[1].x, 0.01, 1e-6);
  EXPECT_NEAR(out[2].x, 0.15, 1e-6);
}

TEST(CameraVoxel, ReductionCountOnAPlane) {
  // GIVEN a 1 m x 1 m plane sampled every 0.025 m (40 x 40 = 1600 points), no point
  // on a voxel boundary
  std::vector<PointRGB> in;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) in.push_back(pt(0.0125f + 0.025f * i, 0.0125f + 0.025f * j, 2.05f));
  std::vector<PointRGB> out;
  VoxelFilter vf(0.1);
  // THEN 10 x 10 voxels, each with 16 points
  EXPECT_EQ(vf.apply(in, out), 100u);
  vf.set_voxel_size(0.2);
  EXPECT_EQ(vf.apply(in, out), 25u);
}

TEST(CameraVoxel, NonFinitePointsAreSkippedAndCounted) {
  std::vector<PointRGB> in{pt(NAN, 0, 1), pt(0.05f, 0.05f, 1.05f), pt(0, INFINITY, 1)};
  std::vector<PointRGB> out;
  VoxelFilter vf(0.1);
  EXPECT_EQ(vf.apply(in, out), 1u);
  EXPECT_EQ(vf.skipped(), 2u);
}

// --------------------------------------------------------- outlier filter

TEST(CameraOutlier, LoneOutlierRemovedDenseClusterKept) {
  // GIVEN a 3x3x3 lattice of spacing 0.1 (27 points; even a corner has 19 neighbours
  // within 0.25: offsets with i^2+j^2+k^2 <= 6) and one point 1 m away
  std::vector<PointRGB> in;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) in.push_back(pt(0.1f * i, 0.1f * j, 2.f + 0.1f * k));
  in.push_back(pt(1.1f, 0.f, 2.f));
  std::vector<PointRGB> out;
  RadiusOutlierFilter rf(0.25, 14);
  // WHEN filtered THEN the 27 lattice points stay, the outlier goes
  ASSERT_EQ(rf.apply(in, out), 27u);
  for (const auto& p : out) EXPECT_LT(p.x, 0.25f);
  EXPECT_EQ(rf.count_neighbours(0, 1000), 19);   // corner (0,0,0)
  EXPECT_EQ(rf.count_neighbours(13, 1000), 26);  // centre
  EXPECT_EQ(rf.count_neighbours(27, 1000), 0);   // outlier
}

TEST(CameraOutlier, ThresholdIsAtLeastFourteenOtherPoints) {
  // GIVEN a centre with N satellites on a circle of radius 0.2 (inside 0.25)
  auto cloud = [](int n) {
    std::vector<PointRGB> in{pt(0, 0, 3)};
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      in.push_back(pt(static_cast<float>(0.2 * std::cos(a)), static_cast<float>(0.2 * std::sin(a)), 3));
    }
    return in;
  };
  RadiusOutlierFilter rf(0.25, 14);
  std::vector<PointRGB> out;
  // WHEN 14 satellites THEN the centre (14 neighbours) is kept, satellites (< 14) go
  const auto in14 = cloud(14);
  ASSERT_EQ(rf.apply(in14, out), 1u);
  EXPECT_FLOAT_EQ(out[0].x, 0.f);
  EXPECT_FLOAT_EQ(out[0].z, 3.f);
  // WHEN 13 satellites (paper: <= 13 neighbours is dropped) THEN nothing remains
  const auto in13 = cloud(13);
  EXPECT_EQ(rf.apply(in13, out), 0u);
}

TEST(CameraOutlier, RadiusIsInclusiveAndPointItselfNotCounted) {
  RadiusOutlierFilter rf(0.25, 1);
  std::vector<PointRGB> out;
  std::vector<PointRGB> near{pt(0.1f, 0, 1), pt(0.34f, 0, 1)};  // 0.24 apart
  EXPECT_EQ(rf.apply(near, out), 2u);
  std::vector<PointRGB> far{pt(0.1f, 0, 1), pt(0.36f, 0, 1)};  // 0.26 apart
  EXPECT_EQ(rf.apply(far, out), 0u);
  std::vector<PointRGB> alone{pt(0.1f, 0, 1)};  // itself is no neighbour
  EXPECT_EQ(rf.apply(alone, out), 0u);
  std::vector<PointRGB> dup{pt(0.1f, 0, 1), pt(0.1f, 0, 1)};  // a duplicate is one
  EXPECT_EQ(rf.apply(dup, out), 2u);
}

TEST(CameraOutlier, MatchesBruteForceOnRandomCloud) {
  // GIVEN 3000 random points in a 3 x 3 x 1.5 m box, ~14 neighbours on average
  // (cell boundaries everywhere, negative coordinates too)
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> ux(-1.5f, 1.5f), uz(2.f, 3.5f);
  std::vector<PointRGB> in(3000);
  for (auto& p : in) p = pt(ux(rng), ux(rng), uz(rng));
  RadiusOutlierFilter rf(0.25, 14);
  std::vector<PointRGB> out;
  rf.apply(in, out);
  // THEN the kept set equals an O(n^2) reference of the same definition
  std::vector<PointRGB> ref;
  for (std::size_t i = 0; i < in.size(); ++i) {
    int c = 0;
    for (std::size_t j = 0; j < in.size(); ++j) {
      const float dx = in[i].x - in[j].x, dy = in[i].y - in[j].y, dz = in[i].z - in[j].z;
      if (i != j && dx * dx + dy * dy + dz * dz <= 0.0625f) ++c;
    }
    if (c >= 14) ref.push_back(in[i]);
    EXPECT_EQ(rf.count_neighbours(i, 100000), c) << i;
  }
  ASSERT_EQ(out.size(), ref.size());
  ASSERT_GT(ref.size(), 100u);              // the test exercises both outcomes
  ASSERT_LT(ref.size(), in.size() - 100u);
  for (std::size_t i = 0; i < ref.size(); ++i) EXPECT_EQ(out[i].x, ref[i].x);
}

TEST(CameraOutlier, NonFiniteAndEmptyInput) {
  RadiusOutlierFilter rf(0.25, 0);
  std::vector<PointRGB> out{pt(1, 1, 1)};
  std::vector<PointRGB> empty;
  EXPECT_EQ(rf.apply(empty, out), 0u);
  std::vector<PointRGB> in{pt(NAN, 0, 1), pt(0, 0, 1)};
  EXPECT_EQ(rf.apply(in, out), 1u);  // min 0: every finite point kept
  EXPECT_EQ(rf.skipped(), 1u);
}

// ------------------------------------------------------- frame validation

TEST(CameraProcessor, RejectsBadFramesWithACodeAndCountsThem) {
  FrameProcessor fp(CameraParams{});
  Cloud out;
  out.points.push_back(pt(1, 2, 3));
  DepthFrame f = small_frame();

  f.depth.resize(11);
  EXPECT_EQ(fp.process(f.view(), out), FrameStatus::kDepthSizeMismatch);
  EXPECT_TRUE(out.points.empty());
  f = small_frame();
  f.intrinsics.fx = 0;
  EXPECT_EQ(fp.process(f.view(), out), FrameStatus::kBadIntrinsics);
  f = small_frame();
  f.intrinsics.cy = NAN;
  EXPECT_EQ(fp.process(f.view(), out), FrameStatus::kBadIntrinsics);
  f = small_frame();
  f.depth_scale = 0;
  EXPECT_EQ(fp.process(f.view(), out), FrameStatus::kBadIntrinsics);
  f = small_frame();
  f.depth_encoding = parse_depth_encoding("32FC1");
  EXPECT_EQ(fp.process(f.view(), out), FrameStatus::kUnknownEncoding);
  f = small_frame();
  f.color_encoding = parse_color_encoding("yuyv");
  EXPECT_EQ(fp.process(f.view(), out), FrameStatus::kUnknownEncoding);
  f = small_frame();
  f.color_encoding = ColorEncoding::kRgb8;
  f.color.assign(35, 0);
  EXPECT_EQ(fp.process(f.view(), out), FrameStatus::kColorSizeMismatch);
  f = small_frame();
  f.intrinsics.width = 2000;
  EXPECT_EQ(fp.process(f.view(), out), FrameStatus::kBadSize);
  f = small_frame();
  f.intrinsics.width = 0;
  f.intrinsics.height = 0;
  f.depth.clear();
  EXPECT_EQ(fp.process(f.view(), out), FrameStatus::kBadSize);

  f = small_frame();  // all depth 0: valid, empty output
  EXPECT_EQ(fp.process(f.view(), out), FrameStatus::kOk);
  EXPECT_TRUE(out.points.empty());
  EXPECT_DOUBLE_EQ(out.stamp, 12.5);

  const FrameCounters& c = fp.counters();
  EXPECT_EQ(c.frames, 10u);
  EXPECT_EQ(c.count(FrameStatus::kBadIntrinsics), 3u);
  EXPECT_EQ(c.count(FrameStatus::kUnknownEncoding), 2u);
  EXPECT_EQ(c.count(FrameStatus::kBadSize), 2u);
  EXPECT_EQ(c.count(FrameStatus::kDepthSizeMismatch), 1u);
  EXPECT_EQ(c.count(FrameStatus::kColorSizeMismatch), 1u);
  EXPECT_EQ(c.count(FrameStatus::kOk), 1u);
  EXPECT_EQ(c.empty_output, 1u);
}

TEST(CameraProcessor, EncodingNames) {
  EXPECT_EQ(parse_depth_encoding("16UC1"), DepthEncoding::kZ16);
  EXPECT_EQ(parse_depth_encoding("mono16"), DepthEncoding::kZ16);
  EXPECT_EQ(parse_depth_encoding("rgb8"), DepthEncoding::kUnknown);
  EXPECT_EQ(parse_color_encoding("rgb8"), ColorEncoding::kRgb8);
  EXPECT_EQ(parse_color_encoding("bgr8"), ColorEncoding::kBgr8);
  EXPECT_EQ(parse_color_encoding(""), ColorEncoding::kNone);
  EXPECT_STREQ(to_string(FrameStatus::kBadIntrinsics), "bad_intrinsics");
}

// ------------------------------------------------------------ whole chain

namespace {
// 424 x 240 frame, fx = fy = 212 (90 deg hfov), a fronto-parallel wall at z, one
// flying pixel at 2 m in the middle of it.
DepthFrame wall_frame(double z_m) {
  DepthFrame f;
  f.stamp = 3.0;
  f.intrinsics = Intrinsics{424, 240, 212.0, 212.0, 211.5, 119.5};
  f.depth.assign(424 * 240, static_cast<std::uint16_t>(z_m * 1000));
  f.depth[120 * 424 + 212] = 2000;
  return f;
}
}  // namespace

TEST(CameraProcessor, FiltersOffEqualsDeprojection) {
  FrameProcessor fp(all_filters_off());
  DepthFrame f = small_frame();
  px(f, 3, 0) = 2000;
  px(f, 0, 2) = 60000;  // 60 m: kept when the distance filter is off
  Cloud out;
  ASSERT_EQ(fp.process(f.view(), out), FrameStatus::kOk);
  ASSERT_EQ(out.points.size(), 2u);
  EXPECT_NEAR(out.points[0].x, 1.5, 1e-6);
  EXPECT_NEAR(out.points[1].z, 60.0, 1e-3);
}

TEST(CameraProcessor, WallThroughTheWholeChain) {
  // GIVEN a wall at 3 m filling the view: x in [-3, 3), y in [-1.69, 1.69]
  FrameProcessor fp(CameraParams{});
  Cloud out;
  const DepthFrame f = wall_frame(3.0);
  // WHEN processed
  ASSERT_EQ(fp.process(f.view(), out), FrameStatus::kOk);
  const FrameStats& s = fp.last_stats();
  // THEN every stage reduces as expected: all pixels valid and within 8 m (corner
  // range sqrt(3^2 + 3^2 + 1.7^2) = 4.6 m); the voxel grid (0.1 m) over the 6 m x 3.4 m
  // wall opens about 60 x 35 voxels; the radius filter removes the flying pixel and
  // the wall's outer rim (a lattice edge point has only 12 neighbours within 0.25 m)
  EXPECT_EQ(s.pixels, 424u * 240u);
  EXPECT_EQ(s.depth_valid, 424u * 240u);
  EXPECT_EQ(s.after_distance, 424u * 240u);
  EXPECT_GE(s.after_voxel, 60u * 34u);
  EXPECT_LE(s.after_voxel, 61u * 36u + 1u);
  EXPECT_LT(s.after_outlier, s.after_voxel);
  EXPECT_GE(s.after_outlier, 56u * 30u);
  EXPECT_DOUBLE_EQ(out.stamp, 3.0);
  for (const auto& p : out.points) ASSERT_NEAR(p.z, 3.0, 1e-3);  // the 2 m pixel is gone

  // WHEN the wall is beyond max_distance THEN nothing comes out, no error
  const DepthFrame far = wall_frame(8.5);
  ASSERT_EQ(fp.process(far.view(), out), FrameStatus::kOk);
  EXPECT_EQ(fp.last_stats().after_distance, 1u);  // only the flying pixel at 2 m
  EXPECT_TRUE(out.points.empty());
}

TEST(CameraProcessor, MemoryFrameSourceYieldsFramesInOrder) {
  std::vector<DepthFrame> frames(2, small_frame());
  frames[1].stamp = 13.0;
  MemoryFrameSource src(std::move(frames));
  FrameSource& s = src;
  DepthFrameView v;
  ASSERT_TRUE(s.next(v, std::chrono::milliseconds(0)));
  EXPECT_DOUBLE_EQ(v.stamp, 12.5);
  EXPECT_FALSE(s.closed());
  ASSERT_TRUE(s.next(v, std::chrono::milliseconds(0)));
  EXPECT_DOUBLE_EQ(v.stamp, 13.0);
  EXPECT_EQ(v.depth.size(), 12u);
  EXPECT_TRUE(s.closed());
  EXPECT_FALSE(s.next(v, std::chrono::milliseconds(0)));
}
