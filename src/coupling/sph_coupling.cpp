// SphCoupling: particles, compliant walls and buffers on the LBM's geometry (equations in sph_coupling.hpp).
#include "sph_coupling.hpp"

#include "sph_coupling_impl.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include <omp.h>

#include "hemo/io/json_section.hpp"
#include "hemo/sph/kernels.hpp"
#include "hemo/sph/particle_lattice.hpp"
#include "hemo/sph/weakly_compressible_sph.hpp"

namespace hemo::detail {


SphCoupling::SphCoupling(const Scene& sc, const DerivedParameters& d, const geometry::Geometry& geo,
                         const inflow::InletVelocity& inlet, double inlet_y0_m, double inlet_width_m,
                         double p_ref_Pa)
    : impl_(std::make_unique<Impl>(*sc.sph, inlet)) {
  Impl& m = *impl_;
  // Walls that move the lattice (compliant_wall.load sph_fluid) move the lumen the SPH fluid is held in.
  if (sc.compliant_wall && sc.compliant_wall->load == WallLoad::SphFluid) m.cfg.follow_wall_displacement = true;
  const auto& c = m.cfg;
  m.y0 = inlet_y0_m;
  m.width = inlet_width_m;
  m.p_wall_ref = c.wall_reference_pressure_Pa ? *c.wall_reference_pressure_Pa : p_ref_Pa;
  m.length = d.nx * d.dx_m;
  const double H = d.ny * d.dx_m, dx = d.dx_m;
  m.spacing = c.particle_spacing_m > 0 ? c.particle_spacing_m : 4 * dx;
  m.h = c.h_over_spacing * m.spacing;
  m.u_max = c.u_max_m_s > 0 ? c.u_max_m_s : d.peak_velocity_estimate_m_s;
  m.c0 = c.c0_m_s > 0 ? c.c0_m_s : 10 * m.u_max;
  m.p_background = c.background_pressure_Pa ? *c.background_pressure_Pa
                                            : std::max(0.0, m.p_wall_ref + sc.fluid.density_kg_m3 * m.u_max * m.u_max);
  m.depth = c.depth_m > 0 ? c.depth_m : std::numbers::pi * inlet_width_m / 4.0;
  const int layers = c.wall_layers;
  const double s = m.spacing, rho0 = sc.fluid.density_kg_m3;
  m.buffer = std::ceil(4 * m.h / s - 1e-9) * s;
  m.stiffness = c.stiffness_N_m2 > 0 ? c.stiffness_N_m2 : 2 * s / (layers * c.distensibility_1_Pa * inlet_width_m);
  const double m_w = rho0 * s * s;
  m.damping = 2 * c.damping_ratio * std::sqrt(m.stiffness * m_w);

  GridWalls walls{&geo.sdf, 0.5 * dx, m.length - 0.5 * dx, 0.5 * dx, H - 0.5 * dx};
  // Particles: fluid over the domain, buffers beyond it, wall layers along all of it.
  const std::array<double, 2> lo{-m.buffer, -layers * s}, hi{m.length + m.buffer, H + layers * s};
  const auto counts = sph::lattice_counts<2, double>(lo, hi, s);
  sph::ParticleSet<2, double> ps(std::size_t(counts[0] * counts[1]) + 64);
  auto lumen = [&](const auto& x) { return walls.distance(x[0], x[1]) > 0.0; };
  sph::fill_lattice<2, double>(ps, {0.0, 0.0}, {m.length, H}, s, rho0, sph::ParticleType::fluid, lumen);
  sph::fill_lattice<2, double>(ps, {-m.buffer, 0.0}, {0.0, H}, s, rho0, sph::ParticleType::inlet_buffer, lumen);
  sph::fill_lattice<2, double>(ps, {m.length, 0.0}, {m.length + m.buffer, H}, s, rho0,
                               sph::ParticleType::outlet_buffer, lumen);
  sph::fill_lattice<2, double>(ps, lo, hi, s, rho0, sph::ParticleType::wall, [&](const auto& x) {
    const double dist = walls.distance(x[0], x[1]);
    return dist < 0.0 && dist >= -layers * s;
  });
  if (ps.count(sph::ParticleType::fluid) < 16)
    throw io::CaseError(sc.case_file + ": /sph/particle_spacing_m: only " +
                        std::to_string(ps.count(sph::ParticleType::fluid)) +
                        " fluid particles fit in the lumen at this spacing; refine it");
  // The walls are compliant over [l_c, L - l_c]: the last kernel support at each open end is held (a tethered
  // vessel end). Mobile walls beside the buffers see a one-sided load and, with the summation density, the outlet
  // corner particle was thrown out of the domain at t = 0.099 s of the carotid cycle (without the clamp).
  m.clamped = c.clamped_end_m ? *c.clamped_end_m : 2 * m.h;
  if (!(2 * m.clamped < m.length))
    throw io::CaseError(sc.case_file + ": /sph/clamped_end_m: " + io::show_number(m.clamped) +
                        " m at each end leaves no compliant wall in a " + io::show_number(m.length) + " m vessel");
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.type[i] == sph::ParticleType::wall && ps.x[0][i] >= m.clamped && ps.x[0][i] <= m.length - m.clamped) {
      ps.mobile[i] = 1;
      ++m.mobile_walls;
    }
  // Room for injection beyond the initial count (parked particles are reused first).
  sph::ParticleSet<2, double> sized(ps.size() + ps.size() / 4 + 256);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const std::size_t k = sized.add(ps.position(i), ps.mass[i], ps.rho[i], ps.type[i]);
    sized.mobile[k] = ps.mobile[i];
  }

  sph::SphParameters<2, double> p;
  p.rho0_kg_m3 = rho0;
  p.nu_m2_s = sc.fluid.kinematic_viscosity();
  p.particle_spacing_m = s;
  p.h_m = m.h;
  p.u_ref_m_s = m.u_max;
  p.c0_m_s = m.c0;
  p.alpha = c.alpha;
  p.background_pressure_Pa = m.p_background;
  // A healthy run takes one or two substeps per LBM step; a hundred means the particles are diverging.
  p.min_dt_s = d.dt_s / 100;
  p.density_mode = c.density;
  p.wall_penalty_thickness_m = 0.5 * s;
  p.follow_wall_displacement = c.follow_wall_displacement;
  p.domain_lo_m = {lo[0] - s, lo[1] - s};
  p.domain_hi_m = {hi[0] + s, hi[1] + s};
  p.inlet_outlet = true;
  p.x_inlet_m = 0.0;
  p.x_outlet_m = m.length;
  p.buffer_length_m = m.buffer;
  p.wall_spring.law = c.wall_law;
  p.wall_spring.stiffness_N_m2 = m.stiffness;
  p.wall_spring.damping_N_s_m2 = m.damping;
  p.wall_spring.stiffening_length_m = c.stiffening_length_m;
  p.wall_spring.surface_length_m = s / layers;
  p.wall_spring.depth_m = m.depth;
  // A few thousand particles step in under a millisecond: on idle cores a team of two is faster, on a shared
  // machine every barrier waits for a descheduled thread (team_size_tuner.hpp). Results do not depend on it.
  p.threads = c.threads > 0 ? c.threads : 1;
  if (c.threads == 0) m.tuner.emplace(omp_get_max_threads());
  try {
    m.sph.emplace(p, walls, std::move(sized));
    m.sph->initialize();
    m.relaxation_move = m.sph->relax_initial_state(c.relaxation_steps);
    m.volume0 = m.sph->fluid_volume_m3();  // sum m / rho at t = 0 (a restart rebuilds the same start)
  } catch (const std::invalid_argument& e) {
    throw io::CaseError(sc.case_file + ": /sph: " + e.what());
  }
  m.sph->set_compliance_reference(0.0, 0.0, rho0);  // the unloaded wall: transmural P = 0, no displacement
  m.rho0 = rho0;
  index_wall_feet(lo, int(counts[0]), int(counts[1]));
}

// The wall particles' feet on the rest wall, indexed by their anchor's cell of the particle lattice (anchors do
// not move, and the particles' order changes when they are sorted).
void SphCoupling::index_wall_feet(const std::array<double, 2>& lo, int nx, int ny) {
  Impl& m = *impl_;
  const auto& q = m.sph->particles();
  const auto& walls = m.sph->walls();
  m.anchor_lo = lo;
  m.anchor_nx = nx, m.anchor_ny = ny;
  m.foot_slot.assign(std::size_t(m.anchor_nx) * std::size_t(m.anchor_ny), -1);
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.type[i] != sph::ParticleType::wall) continue;
    const double ax = q.anchor[0][i], ay = q.anchor[1][i];
    const std::ptrdiff_t cell = m.anchor_cell(ax, ay);
    if (cell < 0) continue;
    const double d = walls.distance(ax, ay);
    const auto n = walls.normal(ax, ay);
    m.foot_slot[std::size_t(cell)] = std::int32_t(m.feet.size());
    m.feet.push_back({ax - d * n[0], ay - d * n[1]});
    m.foot_normal.push_back({n[0], n[1]});
  }
}

SphCoupling::~SphCoupling() = default;

void SphCoupling::advance(double t_end_s) {
  Impl& m = *impl_;
  if (!failure_.empty()) return;  // diverged: the guard reports it at its next check
  const std::size_t before = m.sph->steps();
  if (m.tuner) m.sph->set_threads(m.tuner->threads());
  const auto t0 = std::chrono::steady_clock::now();
  try {
    m.sph->advance_to(t_end_s, [&m](double y, double t) { return m.inlet_velocity(y, t); });
  } catch (const std::runtime_error& e) {
    failure_ = e.what();
  }
  substeps_last_ = long(m.sph->steps() - before);
  if (m.tuner)
    m.tuner->record(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                    double(std::max(1L, substeps_last_)));
  ++m.lbm_steps;
  m.substeps_total += substeps_last_;
  m.substeps_max = std::max(m.substeps_max, substeps_last_);
}

void SphCoupling::relax(const std::function<double(double, double)>& lbm_pressure_Pa, double t_s,
                        const std::function<bool(double, double, double*)>& lbm_velocity_m_s) {
  Impl& m = *impl_;
  const auto& c = m.cfg;
  const long every = c.pressure_smoothing_interval_steps;
  if (every > 0 && m.lbm_steps % every == 0) {
    m.smoothing_change_sum += m.sph->smooth_pressure(!c.coupled);  // the relaxation below sets rho from P
    m.smoothing_calls += 1;
  }
  if (c.coupled) {
    const double f = c.omega_ramp_s > 0 ? std::min(1.0, t_s / c.omega_ramp_s) : 1.0;
    const double omega = c.omega_start + (c.omega_end - c.omega_start) * f;
    const double ref = m.p_wall_ref;
    const bool follow = c.follow_wall_displacement;
    const auto& walls = m.sph->walls();
    m.sph->relax_pressure_toward(
        [&](double x, double y) {
          // Following the wall, fluid in the distended part of the lumen (d < 0, outside the LBM's fluid cells,
          // where the interpolation finds none) takes the LBM pressure at the nearest point of the rigid lumen.
          const double d = follow ? walls.distance(x, y) : 0.0;
          if (d < 0.0) {
            const auto n = walls.normal(x, y);
            x -= d * n[0];
            y -= d * n[1];
          }
          return lbm_pressure_Pa(x, y) - ref;
        },
        omega);
    // The velocity nudged toward the LBM's, so that the particles carry the LBM's flux through the throat.
    if (c.velocity_omega > 0 && lbm_velocity_m_s) m.sph->relax_velocity_toward(lbm_velocity_m_s, c.velocity_omega);
  }
  m.displacement_max = std::max(m.displacement_max, m.sph->max_displacement_m());  // over the run, per LBM step
  // The wall's response: mean wall pressure against the lumen area change, once the relaxation has settled.
  if (t_s >= c.omega_ramp_s) {
    const double pw = m.sph->mean_wall_pressure_Pa(), a = m.sph->lumen_area_change_m2();
    m.sp += pw, m.sa += a, m.spp += pw * pw, m.spa += pw * a, m.n_pairs += 1;
    m.wall_p_min = std::min(m.wall_p_min, pw);
    m.wall_p_max = std::max(m.wall_p_max, pw);
  }
}

nlohmann::json SphCoupling::summary() const {
  const Impl& m = *impl_;
  const auto s = m.sph->summary();
  const double n0 = double(s.particles_initial), n1 = double(s.particles_final);
  // Pulse compliance: the least-squares slope dA/dP of the wall over the run, times the depth.
  const double var = m.n_pairs * m.spp - m.sp * m.sp;
  const double pulse = m.n_pairs > 2 && var > 0 ? m.depth * (m.n_pairs * m.spa - m.sp * m.sa) / var : 0.0;
  const double L = m.length;
  const double spring_law = m.depth * 2 * (L - 2 * m.clamped) * m.spacing / (m.cfg.wall_layers * m.stiffness);
  nlohmann::json j = {
      {"particles_initial", s.particles_initial},
      {"particles_final", s.particles_final},
      {"particles_leaked", s.particles_leaked},
      {"leak_candidates_returned", s.leak_candidates - s.particles_leaked},
      {"particles_recycled", s.particles_recycled},
      {"particles_injected", s.particles_injected},
      {"particles_left_inlet", s.particles_left_inlet},
      {"particles_entered_outlet", s.particles_entered_outlet},
      {"count_drift", n0 > 0 ? (n1 - n0) / n0 : 0.0},
      // The volume the particles claim, sum m / rho, against the start's: with the fluid held in the rigid lumen of
      // the shared geometry this is 0 while the density follows the particles' packing; with
      // follow_wall_displacement the fluid fills the distended lumen and the volume can follow the wall.
      {"fluid_volume_drift", m.volume0 > 0 ? m.sph->fluid_volume_m3() / m.volume0 - 1.0 : 0.0},
      {"wall_particles_mobile", m.mobile_walls},
      {"clamped_end_m", m.clamped},
      {"density", std::string(name(m.cfg.density))},
      {"velocity_omega", m.cfg.coupled ? m.cfg.velocity_omega : 0.0},
      {"compliance_m3_Pa", s.compliance_m3_Pa},
      {"compliance_pulse_m3_Pa", pulse},
      {"compliance_spring_law_m3_Pa", spring_law},
      {"compliance_strain_m3_Pa", s.compliance_strain_m3_Pa},
      {"wall_pressure_Pa", s.wall_pressure_Pa},
      {"wall_pressure_min_Pa", std::isfinite(m.wall_p_min) ? m.wall_p_min : 0.0},
      {"wall_pressure_max_Pa", std::isfinite(m.wall_p_max) ? m.wall_p_max : 0.0},
      {"wall_reference_pressure_Pa", m.p_wall_ref},
      {"background_pressure_Pa", m.p_background},
      {"relaxation_steps", m.cfg.relaxation_steps},
      {"relaxation_last_move_m", m.relaxation_move},
      {"max_wall_displacement_m", std::max(m.displacement_max, s.max_wall_displacement_m)},
      {"wall_displacement_final_m", s.max_wall_displacement_m},
      {"particle_spacing_m", m.spacing},
      {"h_m", m.h},
      {"c0_m_s", m.c0},
      {"u_max_m_s", m.u_max},
      {"wall_stiffness_N_m2", m.stiffness},
      {"wall_damping_N_s_m2", m.damping},
      {"depth_m", m.depth},
      {"steps", s.steps},
      {"substeps_mean", m.lbm_steps > 0 ? double(m.substeps_total) / double(m.lbm_steps) : 0.0},
      {"substeps_max", m.substeps_max},
      {"pressure_smoothing_interval_steps", m.cfg.pressure_smoothing_interval_steps},
      {"follow_wall_displacement", m.cfg.follow_wall_displacement},
      {"pressure_smoothing_mean_change_Pa",
       m.smoothing_calls > 0 ? m.smoothing_change_sum / m.smoothing_calls : 0.0},
      {"dt_last_s", m.sph->last_dt_s()},
      {"threads", m.tuner ? nlohmann::json{{"chosen_by", "measurement"},
                                           {"max", m.tuner->max_threads()},
                                           {"measurements", m.tuner->trials()},
                                           {"switches", m.tuner->switches()},
                                           {"share_of_steps_on_max", m.tuner->share_on_max()}}
                          : nlohmann::json{{"chosen_by", "sph.threads"}, {"threads", m.cfg.threads}}},
      {"particles_total", m.sph->particles().size()}};
  return j;
}

const std::vector<std::array<double, 2>>& SphCoupling::wall_feet() const { return impl_->feet; }

void SphCoupling::wall_motion(std::vector<double>& displacement_m, std::vector<double>& velocity_m_s) const {
  const Impl& m = *impl_;
  const auto& q = m.sph->particles();
  displacement_m.assign(m.feet.size(), 0.0);
  velocity_m_s.assign(m.feet.size(), 0.0);
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.type[i] != sph::ParticleType::wall || !q.mobile[i]) continue;
    const std::ptrdiff_t cell = m.anchor_cell(q.anchor[0][i], q.anchor[1][i]);
    const std::int32_t slot = cell < 0 ? -1 : m.foot_slot[std::size_t(cell)];
    if (slot < 0) continue;
    const auto& n = m.foot_normal[std::size_t(slot)];
    const double ex = q.x[0][i] - q.anchor[0][i] - q.rest_offset[0][i];
    const double ey = q.x[1][i] - q.anchor[1][i] - q.rest_offset[1][i];
    displacement_m[std::size_t(slot)] = -(ex * n[0] + ey * n[1]);
    velocity_m_s[std::size_t(slot)] = -(q.v[0][i] * n[0] + q.v[1][i] * n[1]);
  }
}

double SphCoupling::wall_reference_pressure_Pa() const { return impl_->p_wall_ref; }
double SphCoupling::particle_spacing_m() const { return impl_->spacing; }
// The spring law k = 2 s / (n_l D_s W) solved for D_s, and the n_l layers of mass rho s^2 per length s of wall.
double SphCoupling::distensibility_1_Pa() const {
  const Impl& m = *impl_;
  return 2 * m.spacing / (m.cfg.wall_layers * m.stiffness * m.width);
}
double SphCoupling::areal_mass_kg_m2() const {
  const Impl& m = *impl_;
  return m.rho0 * m.spacing * m.cfg.wall_layers;
}

SphParticles SphCoupling::particle_fields() const {
  const auto& q = impl_->sph->particles();
  SphParticles f;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.type[i] == sph::ParticleType::parked) continue;
    const bool wall = q.type[i] == sph::ParticleType::wall;
    f.positions.insert(f.positions.end(), {q.x[0][i], q.x[1][i]});
    f.velocity.insert(f.velocity.end(), {q.v[0][i], q.v[1][i]});
    f.pressure.push_back(q.p[i] + impl_->p_wall_ref);
    f.displacement.insert(f.displacement.end(),
                          {wall ? q.x[0][i] - q.anchor[0][i] - q.rest_offset[0][i] : 0.0,
                           wall ? q.x[1][i] - q.anchor[1][i] - q.rest_offset[1][i] : 0.0});
    f.type.push_back(std::uint8_t(q.type[i]));
    ++f.count;
  }
  return f;
}

void SphCoupling::splat(int nx, int ny, double dx, std::vector<double>& velocity, std::vector<double>& pressure) const {
  const auto& q = impl_->sph->particles();
  const sph::CubicSplineKernel<2, double> W(impl_->h);
  const std::size_t cells = std::size_t(nx) * std::size_t(ny);
  std::vector<double> wsum(cells, 0.0);
  velocity.assign(2 * cells, 0.0);
  pressure.assign(cells, 0.0);
  const int reach = int(std::ceil(W.support() / dx));
  for (std::size_t k = 0; k < q.size(); ++k) {
    if (q.type[k] != sph::ParticleType::fluid) continue;
    const double x = q.x[0][k], y = q.x[1][k], vol = q.mass[k] / q.rho[k];
    const int ic = int(std::floor(x / dx)), jc = int(std::floor(y / dx));
    for (int j = std::max(0, jc - reach); j <= std::min(ny - 1, jc + reach); ++j)
      for (int i = std::max(0, ic - reach); i <= std::min(nx - 1, ic + reach); ++i) {
        const double r = std::hypot((i + 0.5) * dx - x, (j + 0.5) * dx - y);
        if (r >= W.support()) continue;
        const double w = vol * W.value(r);
        const std::size_t n = std::size_t(j) * nx + i;
        wsum[n] += w;
        velocity[2 * n] += w * q.v[0][k];
        velocity[2 * n + 1] += w * q.v[1][k];
        pressure[n] += w * q.p[k];
      }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t n = 0; n < cells; ++n) {
    if (wsum[n] > 0) {
      velocity[2 * n] /= wsum[n];
      velocity[2 * n + 1] /= wsum[n];
      pressure[n] = pressure[n] / wsum[n] + impl_->p_wall_ref;
    } else {
      velocity[2 * n] = velocity[2 * n + 1] = pressure[n] = nan;
    }
  }
}

std::string SphCoupling::health() const {
  if (!failure_.empty()) return failure_;
  const auto& q = impl_->sph->particles();
  double v2max = 0;
  std::size_t worst = 0;
  bool finite = true;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.type[i] != sph::ParticleType::fluid) continue;
    const double v2 = q.v[0][i] * q.v[0][i] + q.v[1][i] * q.v[1][i];
    if (!std::isfinite(v2) || !std::isfinite(q.p[i])) {
      finite = false;
      worst = i;
      break;
    }
    if (v2 > v2max) v2max = v2, worst = i;
  }
  const double c0 = impl_->c0;
  if (finite && std::sqrt(v2max) <= c0) return {};
  std::string what = finite ? "SPH particle speed " + io::show_number(std::sqrt(v2max)) + " m/s above c0 = " +
                                  io::show_number(c0) + " m/s"
                            : std::string("non-finite SPH particle velocity or pressure");
  return what + " at particle " + std::to_string(worst) + " (x = " + io::show_number(q.x[0][worst]) +
         " m, y = " + io::show_number(q.x[1][worst]) + " m). Advice: raise sph.c0_m_s or sph.u_max_m_s (c0 >= 10 u_max "
         "keeps the density error near 1%), or refine sph.particle_spacing_m";
}

std::size_t SphCoupling::bytes() const {
  const auto& q = impl_->sph->particles();
  // 6 vectors of D doubles, 5 scalars, type and mobile flags per particle of the capacity.
  return q.capacity() * (6 * 2 * sizeof(double) + 5 * sizeof(double) + 2);
}

}  // namespace hemo::detail
