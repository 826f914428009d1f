// DBSCAN against a brute-force O(n^2) reference with the same deterministic rules.
#include <algorithm>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "dynavoid/perception/dbscan.hpp"

using dynavoid::PointRGB;
using dynavoid::perception::Dbscan;
using dynavoid::perception::kNoise;

namespace {
// The textbook definition, written independently: core = at least min_pts points
// (itself included) with squared float distance <= eps^2; clusters = connected
// components of cores (BFS); border -> nearest core (ties: lower index); clusters
// numbered by their lowest-index core.
std::vector<int> brute_force(const std::vector<PointRGB>& p, float eps, int min_pts,
                             std::vector<char>& core) {
  const std::size_t n = p.size();
  const float e2 = eps * eps;
  auto d2 = [&](std::size_t i, std::size_t j) {
    const float dx = p[j].x - p[i].x, dy = p[j].y - p[i].y, dz = p[j].z - p[i].z;
    return dx * dx + dy * dy + dz * dz;
  };
  core.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    int c = 0;
    for (std::size_t j = 0; j < n; ++j) c += d2(i, j) <= e2;
    core[i] = c >= min_pts;
  }
  std::vector<int> label(n, kNoise);
  int next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!core[i] || label[i] != kNoise) continue;
    std::vector<std::size_t> queue{i};
    label[i] = next;
    while (!queue.empty()) {
      const std::size_t a = queue.back();
      queue.pop_back();
      for (std::size_t j = 0; j < n; ++j)
        if (core[j] && label[j] == kNoise && d2(a, j) <= e2) {
          label[j] = next;
          queue.push_back(j);
        }
    }
    ++next;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (core[i]) continue;
    float best = std::numeric_limits<float>::infinity();
    int lab = kNoise;
    for (std::size_t j = 0; j < n; ++j) {
      if (!core[j]) continue;
      const float d = d2(i, j);
      if (d <= e2 && d < best) {  // strict: the first (lowest index) of equals wins
        best = d;
        lab = label[j];
      }
    }
    label[i] = lab;
  }
  return label;
}

std::vector<PointRGB> random_scene(unsigned seed, int blobs, int per_blob, int noise) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-4.f, 4.f);
  std::normal_distribution<float> g(0.f, 0.25f);
  std::vector<PointRGB> pts;
  for (int b = 0; b < blobs; ++b) {
    const float cx = u(rng), cy = u(rng), cz = 0.5f * u(rng);
    for (int i = 0; i < per_blob; ++i) pts.push_back({cx + g(rng), cy + g(rng), cz + g(rng)});
  }
  for (int i = 0; i < noise; ++i) pts.push_back({u(rng), u(rng), 0.5f * u(rng)});
  std::shuffle(pts.begin(), pts.end(), rng);
  return pts;
}

// Labels equal up to a bijective renaming of cluster ids (noise must be noise).
::testing::AssertionResult same_partition(const std::vector<int>& a, const std::vector<int>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "size differs";
  std::map<int, int> ab, ba;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if ((a[i] == kNoise) != (b[i] == kNoise))
      return ::testing::AssertionFailure() << "noise differs at " << i;
    if (a[i] == kNoise) continue;
    auto [it1, new1] = ab.emplace(a[i], b[i]);
    auto [it2, new2] = ba.emplace(b[i], a[i]);
    if (it1->second != b[i] || it2->second != a[i])
      return ::testing::AssertionFailure() << "cluster differs at point " << i;
  }
  return ::testing::AssertionSuccess();
}
}  // namespace

TEST(PerceptionDbscan, MatchesBruteForceOnRandomClouds) {
  struct Params {
    float eps;
    int min_pts;
  };
  const Params params[] = {{0.3f, 18}, {0.2f, 5}, {0.5f, 40}, {0.3f, 1}};
  Dbscan db;  // one instance: buffers reused across runs of different sizes
  for (unsigned seed = 1; seed <= 8; ++seed) {
    for (const auto& pr : params) {
      // GIVEN a random cloud of blobs and uniform noise
      const auto pts = random_scene(seed, 2 + seed % 5, 150 + 40 * seed, 300);
      // WHEN clustered by both
      std::vector<char> core_ref;
      const auto ref = brute_force(pts, pr.eps, pr.min_pts, core_ref);
      const int n = db.run(pts, pr.eps, pr.min_pts);
      // THEN the partition, the core flags and the cluster count are identical
      EXPECT_TRUE(same_partition(db.labels(), ref)) << "seed " << seed << " eps " << pr.eps;
      EXPECT_EQ(db.labels(), ref) << "numbering by lowest-index core differs";
      for (std::size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(db.is_core()[i] != 0, core_ref[i] != 0);
      EXPECT_EQ(n, 1 + *std::max_element(ref.begin(), ref.end()));
    }
  }
}

TEST(PerceptionDbscan, MatchesBruteForceOnSurfacesAndOnAWideBox) {
  // A camera's cloud: surfaces sampled every 0.05 m with depth noise, denser than
  // min_pts per cell (the dense grid over the cloud's box, whole cells reached in one
  // search). The same surfaces with a copy 3 km away: the box is too large for the
  // dense grid and the hash table serves (DBSCAN's two grids must agree).
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.f, 0.01f);
  std::vector<PointRGB> pts;
  const auto plane = [&](float x0, float y0, float z0, int ny, int nz, float tilt) {
    for (int i = 0; i < ny; ++i)
      for (int j = 0; j < nz; ++j)
        pts.push_back({x0 + tilt * float(i) * 0.05f + noise(rng), y0 + 0.05f * float(i),
                       z0 + 0.05f * float(j)});
  };
  plane(3.f, -1.f, 0.f, 20, 36, 0.f);    // a person-sized face
  plane(3.2f, 0.25f, 0.3f, 14, 14, 0.5f);  // a slanted box face, about eps beside it
  plane(6.f, -2.f, 0.f, 40, 30, 0.f);    // a wall patch
  std::uniform_real_distribution<float> u(-4.f, 4.f);
  for (int i = 0; i < 200; ++i) pts.push_back({u(rng) + 4.f, u(rng), 0.3f * u(rng) + 1.f});
  std::shuffle(pts.begin(), pts.end(), rng);
  std::vector<PointRGB> wide = pts;
  for (std::size_t i = 0; i < pts.size(); i += 2)
    wide.push_back({pts[i].x + 3000.f, pts[i].y, pts[i].z});
  Dbscan db;
  for (const auto* cloud : {&pts, &wide})
    for (const int min_pts : {18, 60}) {
      // WHEN clustered by both
      std::vector<char> core_ref;
      const auto ref = brute_force(*cloud, 0.3f, min_pts, core_ref);
      const int n = db.run(*cloud, 0.3f, min_pts);
      // THEN the labels and the core flags are identical
      ASSERT_GE(n, 2);
      EXPECT_EQ(db.labels(), ref) << cloud->size() << " points, min_pts " << min_pts;
      for (std::size_t i = 0; i < cloud->size(); ++i) ASSERT_EQ(db.is_core()[i] != 0, core_ref[i] != 0);
    }
}

TEST(PerceptionDbscan, TwoHandBuiltPlanesAreTwoClusters) {
  // GIVEN two 0.5 x 0.5 m planes sampled every 0.05 m, 1 m apart, and one far point
  std::vector<PointRGB> pts;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) {
      pts.push_back({0.05f * i, 0.05f * j, 0.f});
      pts.push_back({0.05f * i + 1.5f, 0.05f * j, 0.f});
    }
  pts.push_back({10.f, 10.f, 10.f});
  Dbscan db;
  // WHEN clustered with the paper's density (18 points within 0.3 m)
  const int n = db.run(pts, 0.3f, 18);
  // THEN two clusters of 121 points each and one noise point
  ASSERT_EQ(n, 2);
  EXPECT_EQ(std::count(db.labels().begin(), db.labels().end(), 0), 121);
  EXPECT_EQ(std::count(db.labels().begin(), db.labels().end(), 1), 121);
  EXPECT_EQ(db.labels().back(), kNoise);
  EXPECT_EQ(db.labels()[0], 0);  // the first point's cluster is numbered first
  EXPECT_EQ(db.labels()[1], 1);
}

TEST(PerceptionDbscan, EmptySingleAndDegenerateClouds) {
  Dbscan db;
  EXPECT_EQ(db.run({}, 0.3f, 18), 0);
  EXPECT_TRUE(db.labels().empty());
  EXPECT_EQ(db.run({{1.f, 2.f, 3.f}}, 0.3f, 18), 0);
  EXPECT_EQ(db.labels()[0], kNoise);
  EXPECT_EQ(db.run({{1.f, 2.f, 3.f}}, 0.3f, 1), 1);
  EXPECT_EQ(db.labels()[0], 0);
  // 50 identical points: one cluster
  std::vector<PointRGB> same(50, PointRGB{0.1f, 0.1f, 0.1f});
  EXPECT_EQ(db.run(same, 0.3f, 18), 1);
  // far from the origin (E coordinates of a long flight) still clusters
  std::vector<PointRGB> far;
  for (int i = 0; i < 30; ++i) far.push_back({100000.f + 0.01f * i, -50000.f, 3.f});
  EXPECT_EQ(db.run(far, 0.3f, 18), 1);
}
