// The spheres that one rank's fluid block sees, owned and ghost (periodic images included), as
// plain structure-of-arrays data in SI units: what the coupler's kernels need from LIGGGHTS.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace movbed::coupler {

using Vec3 = std::array<double, 3>;

struct Spheres {
  std::vector<double> x, y, z, r;  // centre (m) and radius (m)
  std::vector<double> vx, vy, vz;  // velocity of the centre, m/s
  std::vector<double> wx, wy, wz;  // angular velocity of the sphere's body, rad/s
  std::vector<std::int64_t> body;  // spheres with one key are one rigid clump

  std::size_t size() const { return r.size(); }
  void clear() {
    for (auto* v : {&x, &y, &z, &r, &vx, &vy, &vz, &wx, &wy, &wz}) v->clear();
    body.clear();
  }
  void add(const Vec3& centre, double radius, const Vec3& v, const Vec3& w, std::int64_t key) {
    x.push_back(centre[0]), y.push_back(centre[1]), z.push_back(centre[2]), r.push_back(radius);
    vx.push_back(v[0]), vy.push_back(v[1]), vz.push_back(v[2]);
    wx.push_back(w[0]), wy.push_back(w[1]), wz.push_back(w[2]);
    body.push_back(key);
  }
  Vec3 centre(std::size_t i) const { return {x[i], y[i], z[i]}; }
  // Rigid-body velocity of sphere i's body at point p: v_i + w_i x (p - x_i) (m/s). Since the
  // sphere moves with its body, v_i = v_cm + w x (x_i - x_cm) and this equals the body's.
  Vec3 rigid_velocity(std::size_t i, const Vec3& p) const {
    const double dx = p[0] - x[i], dy = p[1] - y[i], dz = p[2] - z[i];
    return {vx[i] + wy[i] * dz - wz[i] * dy, vy[i] + wz[i] * dx - wx[i] * dz,
            vz[i] + wx[i] * dy - wy[i] * dx};
  }
};

}  // namespace movbed::coupler
