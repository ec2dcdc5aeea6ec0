// A 3-vector of three plain doubles for the pair loop. Eigen's Vector3d is handled as a
// packet of two plus one, and writing one component of it (the Lees-Edwards shift of the
// relative velocity, the tangential projection) then reading the packet stalls on the
// store; three scalars stay in registers. Same accessors as Vec3, so the Lees-Edwards
// minimum image (a template) serves both.
#pragma once

#include "dem/vec.h"

namespace grainflow::dem::contact {

struct V3 {
  double a = 0, b = 0, c = 0;
  V3() = default;
  V3(double x, double y, double z) : a(x), b(y), c(z) {}
  explicit V3(const Vec3& v) : a(v.x()), b(v.y()), c(v.z()) {}
  double& x() { return a; }
  double& y() { return b; }
  double& z() { return c; }
  double x() const { return a; }
  double y() const { return b; }
  double z() const { return c; }
  double operator[](int k) const { return k == 0 ? a : (k == 1 ? b : c); }
  double dot(const V3& o) const { return a * o.a + b * o.b + c * o.c; }
  double squaredNorm() const { return a * a + b * b + c * c; }
  V3 cross(const V3& o) const { return {b * o.c - c * o.b, c * o.a - a * o.c, a * o.b - b * o.a}; }
  V3 operator+(const V3& o) const { return {a + o.a, b + o.b, c + o.c}; }
  V3 operator-(const V3& o) const { return {a - o.a, b - o.b, c - o.c}; }
  V3& operator+=(const V3& o) {
    a += o.a, b += o.b, c += o.c;
    return *this;
  }
  V3& operator-=(const V3& o) {
    a -= o.a, b -= o.b, c -= o.c;
    return *this;
  }
  V3& operator*=(double s) {
    a *= s, b *= s, c *= s;
    return *this;
  }
};
inline V3 operator*(double s, const V3& v) { return {s * v.a, s * v.b, s * v.c}; }
inline V3 operator*(const V3& v, double s) { return {v.a * s, v.b * s, v.c * s}; }

/// Loads and accumulates the particles' Vec3 arrays without Eigen's packets.
inline V3 load(const Vec3& v) { return V3(v.data()[0], v.data()[1], v.data()[2]); }
inline void add_to(Vec3& v, const V3& d) {
  double* p = v.data();
  p[0] += d.a, p[1] += d.b, p[2] += d.c;
}
inline void subtract_from(Vec3& v, const V3& d) {
  double* p = v.data();
  p[0] -= d.a, p[1] -= d.b, p[2] -= d.c;
}

}  // namespace grainflow::dem::contact
