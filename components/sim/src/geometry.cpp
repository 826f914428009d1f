#include "dynavoid/sim/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace dynavoid::sim {

using Eigen::Vector3d;

Part Part::sphere(const Vector3d& c, double r) {
  Part p;
  p.kind = PartKind::kSphere;
  p.c = c;
  p.half = Vector3d::Constant(r);
  return p;
}
Part Part::box(const Vector3d& c, const Vector3d& half, const Eigen::Matrix3d& R) {
  Part p;
  p.kind = PartKind::kBox;
  p.c = c;
  p.half = half;
  p.R = R;
  return p;
}
Part Part::ellipsoid(const Vector3d& c, const Vector3d& semi_axes, const Eigen::Matrix3d& R) {
  Part p;
  p.kind = PartKind::kEllipsoid;
  p.c = c;
  p.half = semi_axes;
  p.R = R;
  return p;
}
Part Part::cylinder(const Vector3d& c, double r, double h, const Eigen::Matrix3d& R) {
  Part p;
  p.kind = PartKind::kCylinder;
  p.c = c;
  p.half = Vector3d(r, r, 0.5 * h);
  p.R = R;
  return p;
}
Part Part::capsule(const Vector3d& a, const Vector3d& b, double r) {
  Part p;
  p.kind = PartKind::kCapsule;
  p.c = a;
  p.b = b;
  p.half = Vector3d::Constant(r);
  return p;
}

namespace {

// Entry of a ray into a unit sphere at the origin (o, d in the sphere's frame).
double unit_sphere(const Vector3d& o, const Vector3d& d) {
  const double a = d.dot(d);
  const double b = o.dot(d);
  const double c = o.dot(o) - 1.0;
  const double disc = b * b - a * c;
  if (disc < 0 || a <= 0) return kNoHit;
  const double s = std::sqrt(disc);
  const double t0 = (-b - s) / a;
  if (t0 >= 0) return t0;
  return (-b + s) / a >= 0 ? 0.0 : kNoHit;
}

double slab_box(const Vector3d& o, const Vector3d& d, const Vector3d& h) {
  double tmin = -kNoHit, tmax = kNoHit;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) {
      if (o[i] < -h[i] || o[i] > h[i]) return kNoHit;
      continue;
    }
    const double inv = 1.0 / d[i];
    double t1 = (-h[i] - o[i]) * inv, t2 = (h[i] - o[i]) * inv;
    if (t1 > t2) std::swap(t1, t2);
    tmin = std::max(tmin, t1);
    tmax = std::min(tmax, t2);
    if (tmin > tmax) return kNoHit;
  }
  if (tmax < 0) return kNoHit;
  return tmin >= 0 ? tmin : 0.0;
}

double z_cylinder(const Vector3d& o, const Vector3d& d, double r, double h) {
  // Inside test first.
  if (o.x() * o.x() + o.y() * o.y() <= r * r && std::abs(o.z()) <= h) return 0.0;
  double best = kNoHit;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 0) {
    const double b = o.x() * d.x() + o.y() * d.y();
    const double c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / a;
      if (t >= 0 && std::abs(o.z() + t * d.z()) <= h) best = t;
    }
  }
  if (d.z() != 0) {
    for (double zc : {-h, h}) {
      const double t = (zc - o.z()) / d.z();
      if (t >= 0 && t < best) {
        const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
        if (x * x + y * y <= r * r) best = t;
      }
    }
  }
  return best;
}

// Capsule a..b radius r (Inigo Quilez's closed form).
double capsule_hit(const Vector3d& o, const Vector3d& d, const Vector3d& pa, const Vector3d& pb,
                   double r) {
  const Vector3d ba = pb - pa, oa = o - pa;
  {
    // Inside test.
    const double baba0 = ba.dot(ba);
    const double h = baba0 > 0 ? std::clamp(oa.dot(ba) / baba0, 0.0, 1.0) : 0.0;
    if ((oa - ba * h).squaredNorm() <= r * r) return 0.0;
  }
  const double baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa);
  const double rdoa = d.dot(oa), oaoa = oa.dot(oa), dd = d.dot(d);
  const double a = baba * dd - bard * bard;
  const double b = baba * rdoa - baoa * bard;
  const double c = baba * oaoa - baoa * baoa - r * r * baba;
  double h = b * b - a * c;
  if (a > 1e-300 && h >= 0) {
    const double t = (-b - std::sqrt(h)) / a;
    const double y = baoa + t * bard;
    if (y > 0 && y < baba && t >= 0) return t;
  }
  // Caps: spheres at the ends.
  double best = kNoHit;
  for (const Vector3d* e : {&pa, &pb}) {
    const Vector3d oc = o - *e;
    const double bb = d.dot(oc), cc = oc.dot(oc) - r * r;
    h = bb * bb - dd * cc;
    if (h >= 0) {
      const double t = (-bb - std::sqrt(h)) / dd;
      if (t >= 0 && t < best) best = t;
    }
  }
  return best;
}

Vector3d closest_on_segment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double h = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return a + h * ab;
}

}  // namespace

double intersect(const Part& part, const Vector3d& o, const Vector3d& d) {
  switch (part.kind) {
    case PartKind::kSphere: {
      const double r = part.half.x();
      return unit_sphere((o - part.c) / r, d / r);
    }
    case PartKind::kEllipsoid: {
      const Vector3d lo = (part.R.transpose() * (o - part.c)).cwiseQuotient(part.half);
      const Vector3d ld = (part.R.transpose() * d).cwiseQuotient(part.half);
      return unit_sphere(lo, ld);
    }
    case PartKind::kBox:
      return slab_box(part.R.transpose() * (o - part.c), part.R.transpose() * d, part.half);
    case PartKind::kCylinder:
      return z_cylinder(part.R.transpose() * (o - part.c), part.R.transpose() * d, part.half.x(),
                        part.half.z());
    case PartKind::kCapsule:
      return capsule_hit(o, d, part.c, part.b, part.half.x());
  }
  return kNoHit;
}

Vector3d normal_at(const Part& part, const Vector3d& p) {
  switch (part.kind) {
    case PartKind::kSphere:
      return (p - part.c).normalized();
    case PartKind::kEllipsoid: {
      const Vector3d l = part.R.transpose() * (p - part.c);
      return (part.R * l.cwiseQuotient(part.half.cwiseProduct(part.half))).normalized();
    }
    case PartKind::kBox: {
      const Vector3d l = part.R.transpose() * (p - part.c);
      int axis = 0;
      double best = -1;
      for (int i = 0; i < 3; ++i) {
        const double s = std::abs(l[i]) / part.half[i];
        if (s > best) best = s, axis = i;
      }
      Vector3d n = Vector3d::Zero();
      n[axis] = l[axis] >= 0 ? 1.0 : -1.0;
      return part.R * n;
    }
    case PartKind::kCylinder: {
      const Vector3d l = part.R.transpose() * (p - part.c);
      const double radial = std::hypot(l.x(), l.y());
      if (std::abs(l.z()) - part.half.z() > radial - part.half.x() || radial < 1e-12)
        return part.R.col(2) * (l.z() >= 0 ? 1.0 : -1.0);
      return part.R * Vector3d(l.x() / radial, l.y() / radial, 0);
    }
    case PartKind::kCapsule:
      return (p - closest_on_segment(p, part.c, part.b)).normalized();
  }
  return Vector3d::UnitZ();
}

double signed_distance(const Part& part, const Vector3d& p) {
  switch (part.kind) {
    case PartKind::kSphere:
      return (p - part.c).norm() - part.half.x();
    case PartKind::kEllipsoid: {
      const Vector3d l = part.R.transpose() * (p - part.c);
      const double k0 = l.cwiseQuotient(part.half).norm();
      const double k1 = l.cwiseQuotient(part.half.cwiseProduct(part.half)).norm();
      if (k1 <= 0) return -part.half.minCoeff();
      if (k0 <= 1.0) return k0 * (k0 - 1.0) / k1;  // inside: only the sign is used (contact)
      // Outside: the exact distance (the first-order value underestimates it away from
      // the surface, which made clearances negative with the bounding box a radius away).
      // The closest point is x_i = e_i^2 y_i / (t + e_i^2) with t >= 0 the root of
      // F(t) = sum (e_i y_i / (t + e_i^2))^2 - 1, decreasing, F(0) = k0^2 - 1 > 0 and
      // F(max(e) |y|) <= 0: bisection (Eberly, "Distance from a point to an ellipsoid").
      const Vector3d y = l.cwiseAbs(), e = part.half, e2 = e.cwiseProduct(e);
      double lo = 0.0, hi = e.maxCoeff() * y.norm();
      for (int it = 0; it < 80 && hi - lo > 1e-12 * (1.0 + hi); ++it) {
        const double t = 0.5 * (lo + hi);
        const double F = (e.cwiseProduct(y).array() / (t + e2.array())).square().sum() - 1.0;
        (F > 0 ? lo : hi) = t;
      }
      const double t = 0.5 * (lo + hi);
      const Vector3d x = (e2.array() * y.array() / (t + e2.array())).matrix();
      return (y - x).norm();
    }
    case PartKind::kBox: {
      const Vector3d q = (part.R.transpose() * (p - part.c)).cwiseAbs() - part.half;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case PartKind::kCylinder: {
      const Vector3d l = part.R.transpose() * (p - part.c);
      const double dx = std::hypot(l.x(), l.y()) - part.half.x();
      const double dz = std::abs(l.z()) - part.half.z();
      return std::min(std::max(dx, dz), 0.0) +
             std::hypot(std::max(dx, 0.0), std::max(dz, 0.0));
    }
    case PartKind::kCapsule:
      return (p - closest_on_segment(p, part.c, part.b)).norm() - part.half.x();
  }
  return kNoHit;
}

void part_aabb(const Part& part, Vector3d& lo, Vector3d& hi) {
  Vector3d e = Vector3d::Zero();
  switch (part.kind) {
    case PartKind::kSphere:
      e = part.half;
      break;
    case PartKind::kBox:
      e = part.R.cwiseAbs() * part.half;
      break;
    case PartKind::kEllipsoid: {
      // Extent along world axis i: sqrt(sum_j (R_ij a_j)^2).
      const Eigen::Matrix3d M = part.R * part.half.asDiagonal();
      e = M.rowwise().norm();
      break;
    }
    case PartKind::kCylinder: {
      // Disc of radius r with axis n extends r sqrt(1 - n_i^2) along axis i.
      const Vector3d n = part.R.col(2);
      const double r = part.half.x(), h = part.half.z();
      for (int i = 0; i < 3; ++i)
        e[i] = r * std::sqrt(std::max(0.0, 1.0 - n[i] * n[i])) + h * std::abs(n[i]);
      break;
    }
    case PartKind::kCapsule: {
      const double r = part.half.x();
      lo = part.c.cwiseMin(part.b) - Vector3d::Constant(r);
      hi = part.c.cwiseMax(part.b) + Vector3d::Constant(r);
      return;
    }
  }
  lo = part.c - e;
  hi = part.c + e;
}

Part transformed(const Part& part, const Eigen::Isometry3d& T) {
  Part out = part;
  out.c = T * part.c;
  out.b = T * part.b;
  out.R = T.linear() * part.R;
  return out;
}

}  // namespace dynavoid::sim
