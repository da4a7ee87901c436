// LatticeCoupler<L, Real>'s state as records (records.hpp): the SI fields, viscosity and stress, the wall shear
// stress, the force on the walls, the guard's health pass; and an initial state set by a program.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "lattice_coupler.hpp"

namespace hemo::detail {

template <class L, class Real>
FieldViews LatticeCoupler<L, Real>::fields() const {
  if (cache_.version != version_) {
    const auto& solver = lbm_.solver();
    const std::size_t N = grid_.cells();
    cache_.velocity.assign(std::size_t(L::D) * N, 0.0);
    cache_.pressure.assign(N, 0.0);
    cache_.density.assign(N, 0.0);
    for (std::size_t n = 0; n < N; ++n) {
      const bool solid = !lumen_.fluid(n);
      const double rho_lb = solid ? 1.0 : double(solver.density(std::ptrdiff_t(n)));
      cache_.pressure[n] = units_.pressure_to_si(rho_lb) + p_ref_Pa_;
      cache_.density[n] = rho_lb * scene_.fluid.density_kg_m3;
      if (solid) continue;
      const auto u = solver.velocity(std::ptrdiff_t(n));
      for (int a = 0; a < L::D; ++a)
        cache_.velocity[std::size_t(L::D) * n + std::size_t(a)] = units_.velocity_to_si(double(u[std::size_t(a)]));
    }
    cache_.version = version_;
  }
  return FieldViews{cache_.velocity, cache_.pressure, cache_.density, steps(), time_s()};
}

template <class L, class Real>
std::vector<double> LatticeCoupler<L, Real>::viscosity() const {
  const std::size_t N = grid_.cells();
  std::vector<double> mu(N, 0.0);
  const double scale = scene_.fluid.density_kg_m3 * params_.dx_m * params_.dx_m / params_.dt_s / 3.0;
  for (std::size_t n = 0; n < N; ++n)
    if (lumen_.fluid(n)) mu[n] = (lbm_.tau_at(n) - 0.5) * scale;
  return mu;
}

template <class L, class Real>
std::vector<double> LatticeCoupler<L, Real>::stress() const {
  constexpr std::size_t C = std::size_t(LbmBlock<L, Real>::stress_size);
  const std::size_t N = grid_.cells();
  std::vector<double> s(C * N, 0.0);
#pragma omp parallel for schedule(static) if (N >= lbm::parallel_threshold_cells)
  for (std::ptrdiff_t n = 0; n < std::ptrdiff_t(N); ++n) {
    if (!lumen_.fluid(std::size_t(n))) continue;
    const auto c = lbm_.stress_at(n);
    std::copy(c.begin(), c.end(), s.begin() + std::ptrdiff_t(C) * n);
  }
  return s;
}

namespace {

// The wall shear stress of the stress sigma at a wall of unit normal n (into the fluid): the traction t = sigma n
// without its normal part, |t - (t.n) n|, and the same signed along the wall's tangent that points downstream
// (+x). In a plane that tangent is the normal turned by -90 degrees, flipped to x >= 0 (upward where the wall is
// vertical); in space it is the projection of e_x onto the wall (of e_y where e_x is normal to the wall).
// sigma is stored as xx, xy, yy (plane) or xx, xy, xz, yy, yz, zz.
struct Traction {
  double magnitude, along_downstream;
};

Traction wall_traction(const std::array<double, 3>& s, const std::array<double, 2>& n) {
  const double tx = s[0] * n[0] + s[1] * n[1], ty = s[1] * n[0] + s[2] * n[1];
  const double tn = tx * n[0] + ty * n[1];
  const double ux = tx - tn * n[0], uy = ty - tn * n[1];
  const double mag = std::hypot(ux, uy);
  double ex = n[1], ey = -n[0];  // tangent, oriented downstream
  if (ex < 0 || (ex == 0 && ey < 0)) ex = -ex, ey = -ey;
  return {mag, (ux * ex + uy * ey) >= 0 ? mag : -mag};
}

Traction wall_traction(const std::array<double, 6>& s, const std::array<double, 3>& n) {
  const double t[3] = {s[0] * n[0] + s[1] * n[1] + s[2] * n[2], s[1] * n[0] + s[3] * n[1] + s[4] * n[2],
                       s[2] * n[0] + s[4] * n[1] + s[5] * n[2]};
  const double tn = t[0] * n[0] + t[1] * n[1] + t[2] * n[2];
  const double u[3] = {t[0] - tn * n[0], t[1] - tn * n[1], t[2] - tn * n[2]};
  const double mag = std::hypot(u[0], u[1], u[2]);
  std::array<double, 3> e{1 - n[0] * n[0], -n[0] * n[1], -n[0] * n[2]};  // e_x projected onto the wall
  if (std::hypot(e[0], e[1], e[2]) < 1e-12) e = {-n[1] * n[0], 1 - n[1] * n[1], -n[1] * n[2]};
  return {mag, (u[0] * e[0] + u[1] * e[1] + u[2] * e[2]) >= 0 ? mag : -mag};
}

}  // namespace

// sigma at the wall: linear extrapolation along the normal from the wall cell and the one behind it (only those
// cells' stress is computed). t = sigma n; the wall shear stress is its tangential part.
template <class L, class Real>
WallShear LatticeCoupler<L, Real>::wall_shear() const {
  const int nx = grid_.extent[0], ny = grid_.extent[1], k_mid = grid_.extent[2] / 2;
  WallShear w;
  w.magnitude_Pa.assign(grid_.cells(), 0.0);
  w.signed_Pa.assign(grid_.cells(), 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  w.bottom_Pa.assign(std::size_t(nx), nan);
  w.top_Pa.assign(std::size_t(nx), nan);
  std::vector<int> bottom_row(std::size_t(nx), ny), top_row(std::size_t(nx), -1);
  double sum = 0;
  for (const auto& c : lumen_.wall_cells()) {
    auto s = lbm_.stress_at(c.cell);
    if (c.behind >= 0 && c.behind_m > 0) {
      const auto b = lbm_.stress_at(c.behind);
      for (std::size_t k = 0; k < s.size(); ++k) s[k] += (s[k] - b[k]) * c.d_m / c.behind_m;
    }
    const auto [mag, sgn] = wall_traction(s, c.n);
    const std::size_t n = std::size_t(c.cell);
    w.magnitude_Pa[n] = mag;
    w.signed_Pa[n] = sgn;
    w.max_Pa = std::max(w.max_Pa, mag);
    sum += mag;
    ++w.cells;
    const auto p = grid_.coordinates(n);
    if (p[2] != k_mid) continue;
    const std::size_t i = std::size_t(p[0]);
    const int j = p[1];
    if (c.n[1] > 0 && j < bottom_row[i]) bottom_row[i] = j, w.bottom_Pa[i] = sgn;  // a lower wall faces up
    if (c.n[1] < 0 && j > top_row[i]) top_row[i] = j, w.top_Pa[i] = sgn;
  }
  w.mean_Pa = w.cells ? sum / double(w.cells) : 0.0;
  return w;
}

template <class L, class Real>
std::vector<double> LatticeCoupler<L, Real>::wall_force() const {
  // Bouzidi walls: the lattice's own links, which carry a moving wall's velocity (the lumen's are the rest ones).
  const bool bouzidi = scene_.lbm.walls == WallRule::Bouzidi;
  const auto F = lbm_.solver().momentum_exchange(bouzidi ? lbm_.solver().wall_links() : lumen_.links());
  // A lattice momentum unit is rho dx^D (dx / dt), so a force unit is rho dx^(D+1) / dt^2 (per unit depth in 2D).
  const double scale =
      scene_.fluid.density_kg_m3 * std::pow(params_.dx_m, L::D + 1) / (params_.dt_s * params_.dt_s);
  std::vector<double> out(std::size_t(L::D));
  for (int a = 0; a < L::D; ++a) out[std::size_t(a)] = F[std::size_t(a)] * scale;
  return out;
}

template <class L, class Real>
HealthRecord LatticeCoupler<L, Real>::health() const {
  const lbm::Health h = lbm_.solver().health();
  return HealthRecord{h.finite, h.rho_min, h.rho_max, h.u_max, h.mass, h.worst_cell};
}

// The solver's own moments (LbmSolver::density, velocity) over the fluid cells of each sampled row's span; a row's
// sum tells whether it holds a non-finite value.
template <class L, class Real>
HealthRecord LatticeCoupler<L, Real>::sampled_health(long phase) const {
  const auto& solver = lbm_.solver();
  const auto& lat = solver.lattice();
  const int rows = lat.ny() * lat.nz();
  HealthRecord h{true, 1.0, 1.0, 0.0, 0.0, -1};
  double u2_max = -1;
  for (int r = int(phase % sampled_rows); r < rows; r += sampled_rows) {
    const int y = r % lat.ny(), z = r / lat.ny();
    const auto [first, last] = lat.row_span(y, z);
    double row_sum = 0;
    for (int x = first; x < last; ++x) {
      const std::ptrdiff_t n = lat.index(x, y, z);
      if (lat.is_solid(n)) continue;
      const double rho = double(solver.density(n));
      const auto u = solver.velocity(n);
      double u2 = 0;
      for (int a = 0; a < L::D; ++a) u2 += double(u[std::size_t(a)]) * double(u[std::size_t(a)]);
      row_sum += rho + u2;
      h.rho_min = std::min(h.rho_min, rho), h.rho_max = std::max(h.rho_max, rho);
      if (u2 > u2_max) u2_max = u2, h.worst_cell = n;
    }
    if (!std::isfinite(row_sum))
      for (int x = first; x < last; ++x) {
        const std::ptrdiff_t n = lat.index(x, y, z);
        if (!lat.is_solid(n) && !std::isfinite(double(solver.density(n))))
          return HealthRecord{false, h.rho_min, h.rho_max, 0.0, 0.0, n};
      }
  }
  h.u_max = std::sqrt(std::max(u2_max, 0.0));
  return h;
}

template <class L, class Real>
void LatticeCoupler<L, Real>::set_equilibrium(std::span<const double> density, std::span<const double> velocity) {
  const std::size_t N = grid_.cells();
  if (density.size() != N || velocity.size() != std::size_t(L::D) * N)
    throw std::invalid_argument("set_equilibrium: " + std::to_string(density.size()) + " densities and " +
                                std::to_string(velocity.size()) + " velocity components for " + std::to_string(N) +
                                " cells of a " + std::string(L::name) + " lattice");
  auto& solver = lbm_.solver();
  auto& lat = solver.lattice();
  Real* g = lat.current();
  for (std::size_t n = 0; n < N; ++n) {
    if (!lumen_.fluid(n)) continue;
    const double rho = density[n] / scene_.fluid.density_kg_m3;
    lbm::Vec<L, Real> u{};
    for (int a = 0; a < L::D; ++a)
      u[std::size_t(a)] = Real(units_.velocity_to_lattice(velocity[std::size_t(L::D) * n + std::size_t(a)]));
    Real geq[L::Q];
    lbm::equilibrium<L, Real>(Real(rho - 1.0), Real(rho), u, geq);
    for (int i = 0; i < L::Q; ++i) g[std::size_t(i) * N + n] = geq[i];
  }
  changed();
}

#define HEMO_COUPLER_FIELD_MEMBERS(L, R)                                                                        \
  template FieldViews LatticeCoupler<L, R>::fields() const;                                                     \
  template std::vector<double> LatticeCoupler<L, R>::viscosity() const;                                         \
  template std::vector<double> LatticeCoupler<L, R>::stress() const;                                            \
  template WallShear LatticeCoupler<L, R>::wall_shear() const;                                                  \
  template std::vector<double> LatticeCoupler<L, R>::wall_force() const;                                        \
  template HealthRecord LatticeCoupler<L, R>::health() const;                                                   \
  template HealthRecord LatticeCoupler<L, R>::sampled_health(long) const;                                                   \
  template void LatticeCoupler<L, R>::set_equilibrium(std::span<const double>, std::span<const double>);
HEMO_COUPLER_FIELD_MEMBERS(lbm::D2Q9, float)
HEMO_COUPLER_FIELD_MEMBERS(lbm::D2Q9, double)
HEMO_COUPLER_FIELD_MEMBERS(lbm::D3Q19, float)
HEMO_COUPLER_FIELD_MEMBERS(lbm::D3Q19, double)
#undef HEMO_COUPLER_FIELD_MEMBERS

}  // namespace hemo::detail
