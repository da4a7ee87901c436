// LatticeCoupler<L, Real>'s step in the order of coupling/coupler.hpp, and the LBM pressure and velocity at a point
// that the SPH relaxation reads.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "lattice_coupler.hpp"

namespace hemo::detail {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }
// The collide-stream's team when no tuner chooses it: lbm.threads if set, else the run's.
int fixed_team(int case_threads, int max_threads) { return case_threads > 0 ? case_threads : max_threads; }
}  // namespace

template <class L, class Real>
void LatticeCoupler<L, Real>::step() {
  auto& solver = lbm_.solver();
  const auto t0 = Clock::now();
  // The step produces the state at t_{n+1} = t_n + dt (the collision there uses these values), so the inlet
  // waveform and an oscillating body force are evaluated at t_{n+1}.
  const double t = time_s() + params_.dt_s;
  openings_.set_inlet_velocities(solver, t);                                        // 1. inlets at t_{n+1}
  if (scene_.body_force_frequency_Hz > 0)                                           //    g cos(omega t)
    lbm_.set_body_acceleration(scene_.body_acceleration_m_s2,
                               std::cos(2 * std::numbers::pi * scene_.body_force_frequency_Hz * t));
  openings_.solve_outlet_pressures(solver);                                         // 2. Windkessel densities
  collide_stream_on_team();                                                         // 3. collide-stream
  if (walls_) walls_->add_exchange(solver.exchanged()[0], solver.exchanged()[1]);   //    and what it exchanged
  openings_.measure_and_advance(solver, params_.dt_s);                              // 4. flows, Windkessels
  changed();
  const auto t1 = Clock::now();
  times_.lbm_s += seconds(t0, t1);
  if (sph_) {
    sph_->advance(t);                                                               // 5. SPH substeps
    const auto t2 = Clock::now();
    sph_->relax([this](double x, double y) { return pressure_at(x, y); }, time_s(), // 6. SPH toward the LBM
                [this](double x, double y, double* u) { return velocity_at(x, y, u); });
    times_.sph_s += seconds(t1, t2);
    times_.coupling_s += seconds(t2, Clock::now());
  }
  if (walls_) step_compliant_walls();                                               // 7. walls, lumen update
}

// A collide-stream of a small lattice takes a fraction of a millisecond: on idle cores a team of all threads is
// faster, but with another process on one core every row split waits for the descheduled thread (up to 3x slower
// than one thread). The kernel's result does not depend on the team (each cell is its own; no reduction).
template <class L, class Real>
void LatticeCoupler<L, Real>::collide_stream_on_team() {
  const int team = lbm_tuner_ ? lbm_tuner_->threads() : fixed_team(scene_.lbm.threads, max_threads_);
  if (team != max_threads_) omp_set_num_threads(team);
  const auto a = Clock::now();
  lbm_.collide_stream();
  if (lbm_tuner_) lbm_tuner_->record(seconds(a, Clock::now()), 1.0);
  if (team != max_threads_) omp_set_num_threads(max_threads_);
}

template <class L, class Real>
TeamRecord LatticeCoupler<L, Real>::lbm_team() const {
  if (!lbm_tuner_) {
    const int team = fixed_team(scene_.lbm.threads, max_threads_);
    return {false, team, max_threads_, 0, 0, team < max_threads_ ? 0.0 : 1.0};
  }
  return {true, lbm_tuner_->threads(), max_threads_, lbm_tuner_->trials(), lbm_tuner_->switches(),
          lbm_tuner_->share_on_max()};
}

// 7. The wall particles under the LBM pressure (or with the SPH walls, moved in 5.); when due, the lattice takes
// the displaced wall. While no band cell changes class the links move in place (new q and wall velocity,
// O(links)); when some do, the lumen is updated over those cells (reclassified, their links rebuilt, uncovered
// cells refilled, covered ones retired) and the links move in place; when the particles drifted beyond the
// reach of that (CompliantWalls::classify), the lumen is updated over the whole band.
template <class L, class Real>
void LatticeCoupler<L, Real>::step_compliant_walls() {
  const auto t0 = Clock::now();
  CompliantWalls& w = *walls_;
  const auto pressure = [this](double x, double y) { return pressure_at(x, y); };
  if (w.loaded_by_sph()) w.follow([this](auto& s, auto& v) { sph_->wall_motion(s, v); }, pressure);
  else w.advance(params_.dt_s, pressure);
  if (w.update_due(steps())) {
    w.refresh(false);
    using Update = CompliantWalls::Update;
    Update update = w.classify(lumen_.geometry().mask.cells);
    if (update == Update::Cells && scene_.compliant_wall->reclassify == LumenReclassify::Band) update = Update::Band;
    const LumenMotion motion{[&w](const std::array<double, 3>& x) { return w.velocity(x); }, w.refill()};
    const auto distance = [&w](const std::array<double, 3>& x) { return w.distance(x); };
    if (update == Update::Cells) w.updated(update_lumen(w.flipped(), distance, motion), false);
    if (update != Update::Band && move_links_in_place()) {
      if (update == Update::Move) w.moved_in_place();
      changed();
    } else {
      w.refresh(true);
      w.updated(update_lumen(w.band(), distance, motion), true);
    }
  }
  times_.walls_s += seconds(t0, Clock::now());
}

// Every wall link takes q and the wall velocity from the walls' refreshed nodes (CompliantWalls::move_link); false
// when a link reads a node beyond their reach (the lumen must then be updated over the band).
template <class L, class Real>
bool LatticeCoupler<L, Real>::move_links_in_place() {
  if constexpr (L::D == 2) {
    CompliantWalls& w = *walls_;
    const double to_lattice = params_.dt_s / params_.dx_m;
    auto& solver = lbm_.solver();
    w.index_links(solver.wall_links());
    return solver.move_links([&](std::size_t k, lbm::WallLink& link) {
      const auto& c = L::c[std::size_t(link.dir)];
      return w.move_link(k, link, {c[0], c[1]}, to_lattice);
    });
  }
  return false;
}

namespace {

// Bilinear interpolation over the fluid cells among the four cell centres around (x, y): calls add(n, w) for each
// with its weight and returns the weight sum (0: none is fluid). A tiny floor keeps a point on a cell centre line
// from dropping its neighbours' weights to exactly zero.
template <class Lumen, class Add>
double fluid_bilinear(const GridRecord& grid, const Lumen& lumen, double x, double y, const Add& add) {
  const double fx = x / grid.dx_m - 0.5, fy = y / grid.dx_m - 0.5;
  const int i0 = int(std::floor(fx)), j0 = int(std::floor(fy));
  const double wx = fx - i0, wy = fy - j0;
  const int nx = grid.extent[0], ny = grid.extent[1];
  double weight = 0;
  for (int b = 0; b < 2; ++b)
    for (int a = 0; a < 2; ++a) {
      const int i = i0 + a, j = j0 + b;
      if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
      const std::size_t n = std::size_t(j) * std::size_t(nx) + std::size_t(i);
      if (!lumen.fluid(n)) continue;
      const double w = (a ? wx : 1 - wx) * (b ? wy : 1 - wy) + 1e-12;
      add(n, w);
      weight += w;
    }
  return weight;
}

}  // namespace

template <class L, class Real>
double LatticeCoupler<L, Real>::pressure_at(double x, double y) const {
  const auto& solver = lbm_.solver();
  double sum = 0;
  const double weight = fluid_bilinear(grid_, lumen_, x, y, [&](std::size_t n, double w) {
    sum += w * units_.pressure_to_si(double(solver.density(std::ptrdiff_t(n))));
  });
  return p_ref_Pa_ + (weight > 0 ? sum / weight : 0.0);
}

template <class L, class Real>
bool LatticeCoupler<L, Real>::velocity_at(double x, double y, double* u) const {
  const auto& solver = lbm_.solver();
  double su = 0, sv = 0;
  const double weight = fluid_bilinear(grid_, lumen_, x, y, [&](std::size_t n, double w) {
    const auto v = solver.velocity(std::ptrdiff_t(n));
    su += w * double(v[0]);
    sv += w * double(v[1]);
  });
  if (!(weight > 0)) return false;
  u[0] = units_.velocity_to_si(su / weight);
  u[1] = units_.velocity_to_si(sv / weight);
  return true;
}

#define HEMO_COUPLER_STEP_MEMBERS(L, R)                                         \
  template void LatticeCoupler<L, R>::step();                                   \
  template void LatticeCoupler<L, R>::step_compliant_walls();                   \
  template bool LatticeCoupler<L, R>::move_links_in_place();                    \
  template void LatticeCoupler<L, R>::collide_stream_on_team();                 \
  template TeamRecord LatticeCoupler<L, R>::lbm_team() const;                   \
  template double LatticeCoupler<L, R>::pressure_at(double, double) const;      \
  template bool LatticeCoupler<L, R>::velocity_at(double, double, double*) const;
HEMO_COUPLER_STEP_MEMBERS(lbm::D2Q9, float)
HEMO_COUPLER_STEP_MEMBERS(lbm::D2Q9, double)
HEMO_COUPLER_STEP_MEMBERS(lbm::D3Q19, float)
HEMO_COUPLER_STEP_MEMBERS(lbm::D3Q19, double)
#undef HEMO_COUPLER_STEP_MEMBERS

}  // namespace hemo::detail
