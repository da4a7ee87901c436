#pragma once
// SphCoupling (internal): the SPH module on the LBM's domain, built only when a case has an `sph` block.
//
// Geometry: the particles fill the lumen of the shared signed distance d(x, y) (the LBM mask's SDF) on a square
// lattice of spacing s; `wall_layers` layers of wall particles fill -n_l s <= d < 0, those over the LBM domain
// [0, L] mobile (compliant), those beside the buffers fixed; inlet / outlet buffers of length L_b = ceil(4h / s) s
// lie upstream of x = 0 and downstream of x = L, where d is continued by clamping x (open faces) and, beyond the
// bottom and top edges, by d(x, y) = d(x, y_edge) - |y - y_edge| (edge walls).
// Walls: each mobile particle carries a spring per unit depth, k = 2 s / (n_l D_s W) from the distensibility
// D_s = dA / (A dP) of a lumen of width W (the spring law sums to dA/dP = 2 L s / (n_l k) over both walls of a
// straight segment of length L, tests/validation/sph/test_compliant_channel.cpp), damped with c = 2 zeta sqrt(k m_w).
// Step (called by the engine in the documented order): advance(t_{n+1}) takes N_ss = max(1, ceil(dt_LBM /
// dt_SPH)) substeps, dt_SPH from the SPH CFL/viscous/force limits, the buffers moving with the LBM inlet profile
// u_in(y, t); relax() first applies the Shepard filter of the SPH pressure (WeaklyCompressibleSph::
// smooth_pressure) every pressure_smoothing_interval_steps LBM steps (0: never), then sets P_i <- (1 - omega)
// P_i + omega (p_LBM(x_i) - p_wall_ref) with p_LBM the LBM pressure interpolated bilinearly over the fluid cells
// around the particle, omega = omega_0 + (omega_1 - omega_0) min(1, t / T_ramp), and then rho_i from the Tait
// equation (continuity density, so the relaxation persists).
// With velocity_omega w > 0 the fluid velocity follows: v_i <- (1 - w) v_i + w u_LBM(x_i), u_LBM interpolated
// as p_LBM (particles with no fluid cell among the four around them keep their velocity).
// follow_wall_displacement (off by default, on when compliant_wall.load is sph_fluid, where the same wall
// displacement moves the lattice's walls): the fluid is held at the displaced compliant wall rather than the
// rigid lumen (WeaklyCompressibleSph, SphParameters::follow_wall_displacement); fluid beyond the rigid wall
// (d < 0) is relaxed toward the LBM pressure at its nearest rigid-lumen point x + |d| n.
// The SPH pressure is the transmural pressure: p_wall_ref is the pressure at which the springs are unloaded.
// Tension: P = p_LBM - p_wall_ref is negative wherever the LBM pressure falls below the wall reference (the study's
// RCR drains the outlet from 93 to 6 mmHg), and WCSPH under tension clumps and diverges (measured: t = 0.030 s in
// the carotid case). The momentum equation therefore carries a background pressure p_b (SphParameters), by
// default p_wall_ref + rho0 u_max^2: P + p_b = p_LBM + rho0 u_max^2 stays positive while the absolute LBM pressure
// stays above minus the jet's dynamic pressure. The walls carry P alone (p_b acts on both of their faces).
// Start: the lattice-filled particles are relaxed for `relaxation_steps` overdamped steps at zero inflow
// (WeaklyCompressibleSph::relax_initial_state) before t = 0.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hemo/coupling/derived.hpp"
#include "hemo/coupling/records.hpp"
#include "hemo/coupling/scene.hpp"
#include "hemo/geometry/geometry.hpp"
#include "hemo/inflow/inlet_velocity.hpp"

namespace hemo::io {
class StateTable;
}

namespace hemo::detail {

class SphCoupling {
 public:
  static constexpr int dimension = 2;  // the particles are planar

  // inlet: the velocity inlet on the left face with the lowest row of its opening y0_m; p_ref_Pa the LBM's
  // pressure reference (default unloaded-wall pressure).
  SphCoupling(const Scene& scene, const DerivedParameters& params, const geometry::Geometry& geo,
              const inflow::InletVelocity& inlet, double inlet_y0_m, double inlet_width_m, double p_ref_Pa);
  ~SphCoupling();

  void advance(double t_end_s);
  void relax(const std::function<double(double, double)>& lbm_pressure_Pa, double t_s,
             const std::function<bool(double, double, double*)>& lbm_velocity_m_s = {});

  // The wall particles as the compliant walls read them (compliant_wall.load sph_fluid), in an order fixed when
  // built: each one's foot on the rest wall f_w = a_w - d(a_w) n(a_w) [m] (a_w its anchor, n the normal into the
  // fluid), and at each call its outward displacement s_w = -(x_w - a_w - r_w) . n(a_w) [m] and outward velocity
  // -v_w . n(a_w) [m/s] (0 for the fixed ones).
  const std::vector<std::array<double, 2>>& wall_feet() const;
  void wall_motion(std::vector<double>& displacement_m, std::vector<double>& velocity_m_s) const;
  double wall_reference_pressure_Pa() const;  // the pressure at which the SPH walls are unloaded
  double particle_spacing_m() const;
  // The SPH wall's law as a distensibility D_s = dA / (A dp) of the lumen of width W (the spring law), its mass
  // per unit wall area and damping ratio.
  double distensibility_1_Pa() const;
  double areal_mass_kg_m2() const;

  nlohmann::json summary() const;
  SphParticles particle_fields() const;
  // Particles splatted to the LBM grid (Shepard-normalised cubic spline): velocity ny x nx x 2, pressure ny x nx
  // (the absolute pressure p_wall_ref + P), NaN where no particle reaches.
  void splat(int nx, int ny, double dx_m, std::vector<double>& velocity, std::vector<double>& pressure) const;
  std::size_t bytes() const;
  // Empty when healthy, else what went wrong (a fluid particle faster than c0, or non-finite values).
  std::string health() const;
  long substeps_last() const { return substeps_last_; }

  // Checkpoint (coupling/checkpoint.hpp): the table of everything the SPH's future depends on. The particle
  // arrays in the particles' current order (the order fixes the summation order of the next steps), the solver's
  // clock, counters and wall bookkeeping (WeaklyCompressibleSph::State), this coupler's statistics (substeps, the
  // compliance regression sums, the wall pressure range, the pressure smoothing) and failure, each a named entry.
  // Restoring expects an SphCoupling built from the same case (same particle capacity) and refuses
  // (io::CaseError, one line) another capacity; nothing changes until every entry has been read and checked.
  void state(io::StateTable& table);

  struct Staged;  // a restore in progress (sph_coupling_state.cpp)

 private:
  struct Impl;
  void index_wall_feet(const std::array<double, 2>& lo, int nx, int ny);  // wall_feet() when built
  std::unique_ptr<Impl> impl_;
  long substeps_last_ = 0;
  std::string failure_;  // set when an SPH step threw (non-finite coordinates, capacity exhausted)
};

}  // namespace hemo::detail
