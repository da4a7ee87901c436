#pragma once
// The LBM relaxation policy of a shear-thinning fluid: per cell, the shear rate from the non-equilibrium flux and
// the viscosity model give tau, solved consistently (rheology/local_relaxation.hpp: gamma_lb tau(gamma_lb) = K),
// read from the run's RelaxationTable (rheology/relaxation_table.hpp: the Newton solution tabulated in K).
//
// In lattice units (dx = dt = 1), with Pi^neq the non-equilibrium momentum flux including the Guo correction,
//   S_ab = -Pi^neq_ab / (2 rho c_s^2 tau),  gamma = sqrt(2 S:S)   =>   gamma tau = sqrt(2 Pi^neq:Pi^neq) / (2 rho c_s^2)
// (Boyd, Buick & Green 2007, Phys. Fluids 19:093103; Krueger et al. 2017, sec. 6.3). The policy stores tau per
// cell (float: 4 B/cell) for the viscosity output, and a clamp flag (1 B/cell) so that clamping is counted, never
// silent. The policy does not depend on the viscosity model: the model enters only through the table, so every
// model shares one kernel. The table is held by value (RelaxationTableView) for the same reason as ClampFlag. A
// Newtonian fluid never uses this policy (ConstantRelaxation does no per-cell work).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "hemo/lbm/descriptors.hpp"  // HEMO_INLINE
#include "hemo/lbm/smagorinsky.hpp"
#include "hemo/lbm/staged_relaxation.hpp"
#include "hemo/rheology/relaxation_table.hpp"

namespace hemo {

// The per-cell clamp flag. An enum, not std::uint8_t: a store through an unsigned char pointer may alias anything,
// so the compiler would reload every field the kernel reads after it and not vectorise the bulk loop.
enum class ClampFlag : std::uint8_t {};

// Store and Flag are the records' types: float and ClampFlag in the lattice's arrays; double and void (no flag:
// publish() derives it from the staged tau) in the kernel's stage (lbm/staged_relaxation.hpp), where cell n's
// records sit at n - base.
template <class Real, class Store = float, class Flag = ClampFlag>
struct ShearThinningRelaxation {
  static constexpr bool needs_flux = true;
  static constexpr int stage_slots = 1;  // tau
  rheology::RelaxationTableView table;
  Store* tau_cell;
  Flag* clamped;
  std::ptrdiff_t base = 0;

  HEMO_INLINE Real omega(Real flux_norm, Real rho, std::ptrdiff_t n) const {
    // K = sqrt(2) |Pi^neq| / (2 rho c_s^2) = (3 / sqrt(2)) |Pi^neq| / rho, with |Pi| = sqrt(Pi:Pi).
    const double K = 2.1213203435596424 * double(flux_norm) / double(rho);
    const double tau = table.tau(K);
    tau_cell[n - base] = Store(tau);
    if constexpr (!std::is_void_v<Flag>) clamped[n - base] = Flag(table.is_bound(tau));
    return Real(1.0 / tau);
  }

  ShearThinningRelaxation<Real, double, void> stage_view(double* stage, std::size_t, std::ptrdiff_t begin,
                                                         std::ptrdiff_t) const {
    return {table, stage, nullptr, begin};
  }
  void publish(const double* stage, std::size_t, std::ptrdiff_t begin, std::ptrdiff_t end) const {
    for (std::ptrdiff_t n = begin; n < end; ++n) {
      const double tau = stage[n - begin];
      tau_cell[n - base] = Store(tau);
      clamped[n - base] = Flag(table.is_bound(tau));
    }
  }
};

// A shear-thinning fluid under the Smagorinsky subgrid model (lbm/smagorinsky.hpp), with the molecular relaxation
// time tabulated at its fixed point. The molecular tau_0 carries the share tau_0 / tau of the stress, so the
// consistent pair solves
//   tau_0 = T(K tau_0 / tau),   tau = tau_0 / 2 + sqrt(tau_0^2 / 4 + 3 C^2 K),
// T the fluid's consistent local relaxation (rheology/local_relaxation.hpp). Both are functions of K alone, so the
// fixed point is iterated to convergence once per run, at the table's nodes (smagorinsky_molecular_relaxation),
// and the kernel does one table lookup and one square root per cell. SmagorinskyRelaxation<ShearThinning...>
// computes the same pair from two lookups and one correction step; the table is both exact at the fixed point and
// cheaper (docs/performance.md).
// At C = 0 the fixed point is T(K) itself and the policy is the plain one plus the tau_total store.
// The policy gives tau itself (lbm/relaxation_time.hpp): the kernel, and the sponge around it, then need no
// 1 / omega round trips (three divisions per cell fewer).
template <class Model>
rheology::LocalRelaxation smagorinsky_molecular_relaxation(const rheology::LocalRelaxationSolver<Model>& solver,
                                                           double K, double three_c2) {
  rheology::LocalRelaxation r = solver.solve(K);
  if (!(K > 0) || !(three_c2 > 0)) return r;
  // Contracts by |d ln T / d ln K| times about twice the eddy share of tau (lbm/smagorinsky.hpp): a few
  // iterations at most shear rates; the cap is never reached for the blood presets (unit test).
  for (int it = 0; it < 200; ++it) {
    const double tau = lbm::smagorinsky_tau<double>(r.tau, K, three_c2);
    const rheology::LocalRelaxation next = solver.solve(K * r.tau / tau, r.tau);
    const bool converged = std::abs(next.tau - r.tau) <= 1e-14 * r.tau;
    r = next;
    if (converged) break;
  }
  return r;
}

template <class Real, class Store = float, class Flag = ClampFlag>
struct ShearThinningSmagorinskyRelaxation {
  static constexpr bool needs_flux = true;
  static constexpr int stage_slots = 2;  // tau_0, tau
  rheology::RelaxationTableView table;  // tau_0(K) at the fixed point
  double three_c2;                      // 3 C^2
  Store* tau_cell;                      // tau_0 per cell (the viscosity output)
  Flag* clamped;
  Store* tau_total;                     // tau_0 + tau_eddy, the tau the cell relaxed with
  std::ptrdiff_t base = 0;              // cell n's records are at n - base (as ShearThinningRelaxation's)

  HEMO_INLINE Real tau(Real flux_norm, Real rho, std::ptrdiff_t n) const {
    const double K = 2.1213203435596424 * double(flux_norm) / double(rho);
    const double tau0 = table.tau(K);
    const double tau = lbm::smagorinsky_tau<double>(tau0, K, three_c2);
    tau_cell[n - base] = Store(tau0);
    if constexpr (!std::is_void_v<Flag>) clamped[n - base] = Flag(table.is_bound(tau0));
    tau_total[n - base] = Store(tau);
    return Real(tau);
  }
  ShearThinningSmagorinskyRelaxation<Real, double, void> stage_view(double* stage, std::size_t stride,
                                                                    std::ptrdiff_t begin, std::ptrdiff_t) const {
    return {table, three_c2, stage, nullptr, stage + stride, begin};
  }
  void publish(const double* stage, std::size_t stride, std::ptrdiff_t begin, std::ptrdiff_t end) const {
    for (std::ptrdiff_t n = begin; n < end; ++n) {
      const std::size_t k = std::size_t(n - begin);
      tau_cell[n - base] = Store(stage[k]);
      clamped[n - base] = Flag(table.is_bound(stage[k]));
      tau_total[n - base] = Store(stage[stride + k]);
    }
  }
  HEMO_INLINE Real omega(Real flux_norm, Real rho, std::ptrdiff_t n) const {
    return Real(1.0 / double(tau(flux_norm, rho, n)));
  }
};

}  // namespace hemo
