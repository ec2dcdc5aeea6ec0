// dem::collide: a binary collision of two equal spheres through the engine's own contact
// code (law->compute on a one-pair list) and velocity-Verlet step, compared with theory.
#include <cmath>

#include "dem/api.h"
#include "dem/contact/law.h"
#include "dem/scene.h"

namespace grainflow::dem {

CollisionResult collide(const ParticlesConfig& pc, const ContactConfig& cc, const CollisionSetup& setup) {
  auto law = contact::make_law(contact_values(cc));
  const double a = pc.radius, m = pc.mass, m_red = 0.5 * m;
  contact::LawSetup ls;
  ls.reference_reduced_mass = m_red;
  law->setup(ls);
  const double tc = law->contact_time(m_red);
  if (!std::isfinite(tc)) throw InputError("Contact/Restitution: the serial law with this restitution never separates the grains");
  ls.time_step = tc / setup.steps_per_contact;
  law->setup(ls);
  const double dt = ls.time_step;
  const double u0 = setup.normal_velocity, vt0 = setup.tangential_velocity;
  if (!(u0 > 0)) throw InputError("Collision/Normal velocity must be positive");

  Particles p;
  p.resize(2);
  p.set_sphere(0, a, m);
  p.set_sphere(1, a, m);
  LeesEdwardsBox box;
  box.L = Vec3(1e6, 1e6, 1e6);  // no periodic image within reach
  const double gap = 3 * u0 * dt;
  const Vec3 c(5e5, 5e5, 5e5);
  p.x[0] = c - Vec3(a + 0.5 * gap, 0, 0);
  p.x[1] = c + Vec3(a + 0.5 * gap, 0, 0);
  p.v[0] = Vec3(0.5 * u0, 0.5 * vt0, 0);
  p.v[1] = Vec3(-0.5 * u0, -0.5 * vt0, 0);
  NeighbourList nl;
  nl.first = {0};
  nl.second = {1};
  ContactStore store;
  store.resize(1);
  contact::ForceContext ctx;
  ctx.particles = &p;
  ctx.box = &box;
  ctx.visit = contact::whole_list(nl, store);
  ctx.dt = dt;
  const bool rot = law->tangential();
  auto overlap = [&] { return 2 * a - (p.x[0] - p.x[1]).norm(); };
  auto forces = [&](double t) {
    p.f[0].setZero();
    p.f[1].setZero();
    p.torque[0].setZero();
    p.torque[1].setZero();
    ctx.time = t;
    ctx.sums.clear();
    law->compute(ctx);
  };
  CollisionResult r;
  r.time_step = dt;
  r.tau_f = law->tau_f();
  r.theory_contact_time = tc;
  double t = 0, t_start = -1, t_end = -1, d_prev = overlap();
  double jn = 0, jt = 0;
  forces(t);
  const long max_steps = long(50 * setup.steps_per_contact) + 100;
  for (long k = 0; k < max_steps; ++k) {
    for (int i = 0; i < 2; ++i) {
      p.v[i] += 0.5 * dt * p.inv_mass[i] * p.f[i];
      if (rot) p.w[i] += 0.5 * dt * p.inv_inertia[i] * p.torque[i];
      p.x[i] += dt * p.v[i];
    }
    t += dt;
    forces(t);
    // Impulses from the force decomposed on the current line of centres (the normal turns
    // as the spheres slide past each other).
    {
      const Vec3 nc = (p.x[0] - p.x[1]).normalized();
      const double fn = p.f[0].dot(nc);
      jn += dt * fn;
      jt += dt * (p.f[0] - fn * nc).y();
    }
    for (int i = 0; i < 2; ++i) {
      p.v[i] += 0.5 * dt * p.inv_mass[i] * p.f[i];
      if (rot) p.w[i] += 0.5 * dt * p.inv_inertia[i] * p.torque[i];
    }
    const double d = overlap();
    r.max_overlap = std::max(r.max_overlap, d);
    // Overlap crossings, linearly interpolated within the step.
    if (t_start < 0 && d > 0) t_start = t - dt * d / (d - d_prev);
    if (t_start >= 0 && d <= 0 && d_prev > 0) {
      t_end = t - dt * d / (d - d_prev);
      break;
    }
    d_prev = d;
  }
  if (t_end < 0) throw InputError("collision did not end within 50 contact times");
  const Vec3 n = (p.x[0] - p.x[1]).normalized();
  const Vec3 vrel = p.v[0] - p.v[1];
  r.restitution = vrel.dot(n) / u0;
  r.contact_time = t_end - t_start;
  r.normal_impulse = jn;
  r.tangential_impulse = jt;
  const Vec3 vc = vrel - (a * p.w[0] + a * p.w[1]).cross(n);
  r.tangential_velocity_after = (vc - vc.dot(n) * n).y();
  return r;
}

}  // namespace grainflow::dem
