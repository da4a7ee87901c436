// EngineT<Real>'s fields in SI units (velocity, density, viscosity, viscous stress, the force on the walls), its
// memory, and its checkpoint state (engine_t.hpp, coupling/checkpoint.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <variant>

#include "engine_t.hpp"
#include "checkpoint.hpp"

namespace hemo::detail {

template <class Real>
std::size_t EngineT<Real>::bytes() const {
  const std::size_t table = std::visit(
      [](const auto& t) -> std::size_t {
        if constexpr (std::is_same_v<std::decay_t<decltype(t)>, std::monostate>) return 0;
        else return t.bytes();
      },
      tables);
  return solver.bytes() + (tau_cell.capacity() + tau_total.capacity()) * sizeof(float) + clamped.capacity() + table;
}

template <class Real>
std::vector<double> EngineT<Real>::velocity() const {
  const std::size_t N = solver.lattice().cells();
  std::vector<double> v(2 * N, 0.0);
  for (std::size_t n = 0; n < N; ++n) {
    if (solver.lattice().is_solid(std::ptrdiff_t(n))) continue;
    const auto u = solver.velocity(std::ptrdiff_t(n));
    v[2 * n] = conv.velocity_to_si(double(u[0]));
    v[2 * n + 1] = conv.velocity_to_si(double(u[1]));
  }
  return v;
}

template <class Real>
std::vector<double> EngineT<Real>::density_lattice() const {
  const std::size_t N = solver.lattice().cells();
  std::vector<double> r(N, 1.0);
  for (std::size_t n = 0; n < N; ++n)
    if (!solver.lattice().is_solid(std::ptrdiff_t(n))) r[n] = double(solver.density(std::ptrdiff_t(n)));
  return r;
}

template <class Real>
std::vector<double> EngineT<Real>::viscosity() const {
  const std::size_t N = solver.lattice().cells();
  std::vector<double> mu(N, 0.0);
  const double scale = scene.fluid.density_kg_m3 * params.dx_m * params.dx_m / params.dt_s / 3.0;
  for (std::size_t n = 0; n < N; ++n)
    if (!solver.lattice().is_solid(std::ptrdiff_t(n))) mu[n] = (tau_at(n) - 0.5) * scale;
  return mu;
}

// sigma = -(1 - 1/(2 tau)) Pi^neq (Pi^neq with the Guo correction), from the pre-collision populations.
// With the Smagorinsky model the cell relaxed with tau_total = tau + tau_eddy: the strain rate is
// S = -Pi^neq / (2 rho c_s^2 tau_total), and the stress reported (and the WSS) is the molecular one,
// 2 mu S = -((tau - 1/2) / tau_total) Pi^neq: at a wall the resolved viscous stress, not the model's.
template <class Real>
std::array<double, 3> EngineT<Real>::stress_at(std::ptrdiff_t n) const {
  Real g[9], geq[9], pi[3];
  const auto F = solver.force();
  solver.pre_collision(n, g);
  const auto m = lbm::moments<D2Q9, Real>(g, F);
  lbm::equilibrium<D2Q9, Real>(m.delta_rho, m.rho, m.u, geq);
  lbm::nonequilibrium_flux<D2Q9, Real>(g, geq, m.u, F, pi);
  const double tau = tau_at(std::size_t(n));
  const double total = tau_total.empty() ? tau : double(tau_total[std::size_t(n)]);
  const double factor = -(tau - 0.5) / total;
  return {conv.stress_to_si(factor * double(pi[0])), conv.stress_to_si(factor * double(pi[1])),
          conv.stress_to_si(factor * double(pi[2]))};
}

template <class Real>
std::vector<double> EngineT<Real>::stress() const {
  const std::size_t N = solver.lattice().cells();
  std::vector<double> s(3 * N, 0.0);
#pragma omp parallel for schedule(static) if (N >= lbm::parallel_threshold_cells)
  for (std::ptrdiff_t n = 0; n < std::ptrdiff_t(N); ++n) {
    if (solver.lattice().is_solid(n)) continue;
    const auto c = stress_at(n);
    std::copy(c.begin(), c.end(), s.begin() + 3 * n);
  }
  return s;
}

template <class Real>
std::array<double, 2> EngineT<Real>::force_N_per_m() const {
  const auto F = solver.momentum_exchange(links);
  // Per unit depth: a lattice momentum unit is rho dx^2 (dx / dt), so a force unit is rho dx^3 / dt^2.
  const double scale = scene.fluid.density_kg_m3 * std::pow(params.dx_m, 3) / (params.dt_s * params.dt_s);
  return {F[0] * scale, F[1] * scale};
}

// Checkpoint (coupling/checkpoint.hpp): the current population array bit for bit in the lattice's precision,
// the step counter, what the last step imposed (open nodes' rho and u, the body force: the outputs read them
// before the next step sets them again), the per-cell rheology arrays, then the openings and bookkeeping.
template <class Real>
void EngineT<Real>::save_state(io::CheckpointWriter& out) const {
  const auto& lat = solver.lattice();
  out.write("/engine/populations", lat.current(), lat.cells() * D2Q9::Q);
  out.write_integer("/engine/steps", solver.steps());
  std::vector<Real> rho, u;
  for (const auto& node : solver.open_nodes()) rho.push_back(node.rho), u.push_back(node.u[0]), u.push_back(node.u[1]);
  out.write("/engine/open_node_rho", rho);
  out.write("/engine/open_node_u", u);
  out.write("/engine/force", solver.force().data(), 2);
  out.write("/engine/tau_cell", tau_cell);
  std::vector<std::uint8_t> flags(clamped.size());
  std::transform(clamped.begin(), clamped.end(), flags.begin(), [](ClampFlag f) { return std::uint8_t(f); });
  out.write("/engine/clamped", flags);
  save_engine_bookkeeping(*this, out);
  // SPH state: saved by SphCoupling (lead)
  if (sph) sph->save(out);
}

template <class Real>
void EngineT<Real>::load_state(const io::CheckpointReader& in) {
  auto& lat = solver.lattice();
  const auto g = in.read<Real>("/engine/populations", lat.cells() * D2Q9::Q);
  const long s = in.integer("/engine/steps");
  // The arrays swap every step: restore into the array of the writer's parity, so that for a fresh engine even
  // the other array's solid-cell entries (never read) match.
  if (solver.steps() % 2 != s % 2) lat.swap();
  std::copy(g.begin(), g.end(), lat.current());
  solver.set_steps(s);
  auto& nodes = solver.open_nodes();
  const auto rho = in.read<Real>("/engine/open_node_rho", nodes.size());
  const auto u = in.read<Real>("/engine/open_node_u", 2 * nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) nodes[k].rho = rho[k], nodes[k].u = {u[2 * k], u[2 * k + 1]};
  const auto F = in.read<Real>("/engine/force", 2);
  solver.set_force({F[0], F[1]});
  tau_cell = in.read<float>("/engine/tau_cell", tau_cell.size());
  const auto flags = in.read<std::uint8_t>("/engine/clamped", clamped.size());
  std::transform(flags.begin(), flags.end(), clamped.begin(), [](std::uint8_t f) { return ClampFlag(f); });
  load_engine_bookkeeping(*this, in);
  // SPH state: restored by SphCoupling (lead)
  if (sph) sph->load(in);
}

// The members defined here, for both precisions (the class itself is explicitly instantiated once, in engine.cpp;
// a class may be explicitly instantiated only once in a program).
#define HEMO_ENGINE_STATE_MEMBERS(R)                                              \
  template std::size_t EngineT<R>::bytes() const;                                 \
  template std::vector<double> EngineT<R>::velocity() const;                      \
  template std::vector<double> EngineT<R>::density_lattice() const;               \
  template std::vector<double> EngineT<R>::viscosity() const;                     \
  template std::vector<double> EngineT<R>::stress() const;                        \
  template std::array<double, 3> EngineT<R>::stress_at(std::ptrdiff_t) const;     \
  template std::array<double, 2> EngineT<R>::force_N_per_m() const;               \
  template void EngineT<R>::save_state(io::CheckpointWriter&) const;              \
  template void EngineT<R>::load_state(const io::CheckpointReader&);
HEMO_ENGINE_STATE_MEMBERS(float)
HEMO_ENGINE_STATE_MEMBERS(double)
#undef HEMO_ENGINE_STATE_MEMBERS

}  // namespace hemo::detail
