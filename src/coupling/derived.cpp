// Lattice parameters derived from a scene: tau or dt, the reference scales, Re and the Mach estimate.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "hemo/coupling/derived.hpp"
#include "hemo/geometry/geometry.hpp"
#include "hemo/io/case_reader.hpp"
#include "hemo/lbm/units.hpp"

namespace hemo {

namespace {
// |v| of a vector of the scene's dimension.
double magnitude(const std::vector<double>& v) {
  return v.size() > 2 ? std::hypot(v[0], v[1], v[2]) : std::hypot(v[0], v[1]);
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}
// The steps of a run of `duration` seconds. Refused beyond 10^12 steps (hemo-solve's --steps limit: weeks of
// wall time on any machine), which a time step that is a unit slip gives (a viscosity of 1e300 Pa s: 7e-308 s).
long steps_of(const Scene& sc, double duration_s, double dt_s) {
  constexpr double max_steps = 1e12;
  const double steps = std::ceil(duration_s / dt_s - 1e-9);
  if (!(steps <= max_steps))
    throw io::CaseError(io::one_line(sc.case_file + ": " + (sc.run.duration_s ? "/run/duration_s" : "/run/cycles") +
                                     ": " + fmt(duration_s) + " s at dt = " + fmt(dt_s) + " s is " + fmt(steps) +
                                     " steps, more than 10^12: check dx_m, dt_s (or tau) and the fluid's viscosity"));
  return std::max(1L, long(steps));
}

}  // namespace

using Type = FaceSpec::Type;

// Through a narrowing the 2D continuity equation raises the mean velocity by the width ratio (inlet width /
// narrowest lumen).
FlowScales flow_scales(const Scene& sc, const geometry::Geometry& geo) {
  const double dx = sc.geometry.dx_m, nu = sc.fluid.kinematic_viscosity();
  const double W = geo.mask.ny * dx;
  double inlet_width = 0, narrowest = W;
  for (int side = 0; side < 2; ++side) {
    if (sc.faces[side].type != Type::VelocityInlet) continue;
    const int x = side == 0 ? 0 : geo.mask.nx - 1;
    int run = 0;
    for (int j = 0; j < geo.mask.ny; ++j) {
      run = geo.mask.fluid(x, j) ? run + 1 : 0;
      inlet_width = std::max(inlet_width, run * dx);
    }
  }
  if (inlet_width > 0) {
    for (int i = 0; i < geo.mask.nx; ++i) {
      int count = 0;
      for (int j = 0; j < geo.mask.ny; ++j) count += geo.mask.fluid(i, j);
      if (count > 0) narrowest = std::min(narrowest, count * dx);
    }
  }
  const double narrowing = inlet_width > 0 ? std::max(1.0, inlet_width / narrowest) : 1.0;
  double u_mean = 0, u_peak = 0, period = 0;
  for (const auto& f : sc.faces) {
    if (f.type == Type::VelocityInlet) {
      u_mean = std::max(u_mean, std::abs(f.mean_velocity_m_s));
      const double shape = f.profile == inflow::InletProfileShape::Uniform ? 1.0 : 1.5;
      u_peak = std::max(u_peak, f.peak_velocity_m_s * shape * narrowing);
      period = std::max(period, f.period_s);
    }
    if (f.type == Type::MovingWall) {
      const double s = magnitude(f.wall_velocity_m_s);
      u_mean = std::max(u_mean, s);
      u_peak = std::max(u_peak, s);
    }
  }
  const double g = magnitude(sc.body_acceleration_m_s2);
  if (g > 0) {  // plane Poiseuille between the y walls: mean g W^2 / (12 nu), centreline g W^2 / (8 nu)
    u_mean = std::max(u_mean, g * W * W / (12 * nu));
    u_peak = std::max(u_peak, g * W * W / (8 * nu));
  }
  const double reference = sc.reference.velocity_m_s > 0 ? sc.reference.velocity_m_s : u_mean;
  return {W, inlet_width, u_mean, period, reference, std::max(u_peak, reference)};
}

DerivedParameters derive(const Scene& sc, const geometry::Geometry& geo, std::optional<long> steps_override) {
  DerivedParameters d;
  const double dx = sc.geometry.dx_m, nu = sc.fluid.kinematic_viscosity();
  d.dimension = sc.dimension;
  d.nx = geo.mask.nx;
  d.ny = geo.mask.ny;
  d.nz = geo.mask.nz;
  d.dx_m = dx;
  const auto units = sc.lbm.tau ? lbm::UnitConverter::from_tau(dx, *sc.lbm.tau, sc.fluid.density_kg_m3, nu)
                                : lbm::UnitConverter::from_dt(dx, *sc.lbm.dt_s, sc.fluid.density_kg_m3, nu);
  d.dt_s = units.dt();
  d.tau = units.tau();
  d.nu_lattice = units.nu_lattice();

  const FlowScales flow = flow_scales(sc, geo);
  const double W = flow.width_m, inlet_width = flow.inlet_width_m, period = flow.period_s;
  const double g = magnitude(sc.body_acceleration_m_s2);
  d.reference_velocity_m_s = flow.reference_velocity_m_s;
  d.reference_length_m = sc.reference.length_m > 0 ? sc.reference.length_m : (inlet_width > 0 ? inlet_width : W);
  if (period > 0) d.womersley = 0.5 * d.reference_length_m * std::sqrt(2 * M_PI / period / nu);
  d.reynolds = d.reference_velocity_m_s * d.reference_length_m / nu;
  d.peak_velocity_estimate_m_s = flow.peak_velocity_m_s;
  d.mach_estimate = units.mach(d.peak_velocity_estimate_m_s);

  if (steps_override) d.steps = *steps_override;
  else if (sc.run.steps) d.steps = *sc.run.steps;
  else d.steps = steps_of(sc, sc.run.duration_s ? *sc.run.duration_s : *sc.run.cycles * period, d.dt_s);

  // The reader refuses boundary velocities above the guard's Mach limit; what a body force drives is known only
  // here: at most its plane-Poiseuille peak g W^2 / (8 nu), and at most g t after a time t from rest (an
  // acceleration of 1e6 m/s^2 stopped the run at step 1 with Mach 794).
  if (g > 0) {
    const double u_bound = std::min(g * W * W / (8 * nu), g * double(d.steps) * d.dt_s);
    if (units.mach(u_bound) > sc.run.mach_limit)
      throw io::CaseError(io::one_line(
          sc.case_file + ": /body_force/acceleration_m_s2: can drive the flow to " + fmt(u_bound) +
          " m/s in this run (the lesser of g W^2 / (8 nu) and g t), a lattice Mach number of " +
          fmt(units.mach(u_bound)) + ", above /run/mach_limit = " + fmt(sc.run.mach_limit) +
          " (the run would diverge): lower the acceleration or the time step"));
  }
  if (d.mach_estimate > 0.1) {
    d.warnings.push_back("lattice Mach number " + fmt(d.mach_estimate) +
                         " > 0.1: the compressibility error grows as Ma^2; " +
                         (sc.lbm.tau           ? "refine dx_m (at fixed tau, Ma scales with dx)"
                          : sc.lbm.mach_target ? "lower lbm.mach_target"
                                               : "lower dt_s (Ma = u dt / (dx c_s))"));
  }
  if (d.tau < 0.55 && sc.lbm.collision == lbm::CollisionKind::BGK)
    d.warnings.push_back("tau = " + fmt(d.tau) +
                         " is close to 1/2, where BGK is least stable: consider collision \"trt\" or \"regularized\"");
  // Near tau = 1/2 the regularized operator's results depend on dt and its velocity inlet grows spurious speeds
  // under reversing inflow; at tau = 0.528 it agrees with TRT (docs/carotid.md, "Why TRT and not the regularized
  // operator").
  if (d.tau < 0.51 && sc.lbm.collision == lbm::CollisionKind::Regularized)
    d.warnings.push_back("tau = " + fmt(d.tau) +
                         " with collision \"regularized\": near 1/2 this operator's results depended on dt_s and it "
                         "grew spurious velocities at a velocity inlet under reversing flow (measured, "
                         "docs/carotid.md); prefer \"trt\"");
  if (d.tau > 2.0 && sc.lbm.collision == lbm::CollisionKind::BGK)
    d.warnings.push_back("tau = " + fmt(d.tau) + " > 2: halfway walls slip noticeably with BGK; prefer \"trt\"");
  return d;
}

}  // namespace hemo
