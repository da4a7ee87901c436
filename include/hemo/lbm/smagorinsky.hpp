#pragma once
// Smagorinsky subgrid viscosity (large-eddy simulation) as a relaxation-policy wrapper.
//
// Smagorinsky (1963, Mon. Weather Rev. 91:99): the unresolved scales act as an eddy viscosity
//   nu_t = (C Delta)^2 |S|,   |S| = sqrt(2 S_ab S_ab),   Delta = dx (the lattice is the filter).
// In lattice units (dx = dt = 1, c_s^2 = 1/3) the total viscosity sets the relaxation time,
//   tau = 1/2 + 3 (nu_0 + nu_t) = tau_0 + 3 C^2 |S|.
// The strain rate is local in the non-equilibrium flux, but through the very tau being sought:
//   S_ab = -Pi^neq_ab / (2 rho c_s^2 tau)   =>   |S| tau = sqrt(2) |Pi^neq| / (2 rho c_s^2) = (3 / sqrt 2) |Pi^neq| / rho =: K,
// |Pi| = sqrt(Pi:Pi) (the kernel's flux_norm, with the Guo correction). So tau = tau_0 + 3 C^2 K / tau, a quadratic
//   tau^2 - tau_0 tau - 3 C^2 K = 0   =>   tau = tau_0 / 2 + sqrt(tau_0^2 / 4 + 3 C^2 K)
//                                            = [tau_0 + sqrt(tau_0^2 + 18 sqrt(2) C^2 |Pi^neq| / rho)] / 2,
// explicit and local (Hou, Sterling, Chen & Doolen 1996, "A lattice Boltzmann subgrid model for high Reynolds
// number flows", Fields Inst. Commun. 6:151). Checks: C = 0 or a fluid at rest (Pi^neq = 0) give tau = tau_0;
// in plane shear of rate G (|S| = G) it gives nu_t = (tau - tau_0) / 3 = C^2 G.
//
// Composition. The wrapped policy gives tau_0: ConstantRelaxation (Newtonian) or a rheology policy whose tau_0
// depends on its own strain estimate. A rheology policy maps the flux it is given to tau_0 = T(K) by solving
// gamma tau_0(gamma) = K, i.e. as if it carried the whole stress. With the eddy viscosity present it carries only
// the share tau_0 / tau of it: the consistent tau_0 satisfies tau_0 = T(K tau_0 / tau(tau_0)) (then
// gamma = K / tau and tau_0 = tau_0(gamma)). That fixed point is iterated `Corrections` times from tau_0 = T(K),
// calling the wrapped policy with the flux scaled by tau_0 / tau. The iteration contracts by
//   |d ln T / d ln K| * 2 (tau - tau_0) / (2 tau - tau_0),
// the product of the model's sensitivity and about twice the eddy share of tau, both small where the other is
// large (high shear: tau_0 near 1/2, d ln T / d ln K ~ 3 nu_0 / tau_0 -> 0). A constant tau_0 needs none.
//
// The effective tau is recorded per cell (tau_out, float, one entry per cell the kernel collides) so that the
// outputs that convert Pi^neq to stress use the tau the cell relaxed with. The store is unconditional: a
// conditional one (a null check) keeps GCC from vectorising the kernel's bulk loop, which then runs about 3x slower
// (docs/performance.md). The two square roots (|Pi| in the kernel and the root here) vectorise only without errno
// handling, which is why hemo is built with -fno-math-errno.
#include <cmath>
#include <cstddef>

#include "hemo/lbm/descriptors.hpp"
#include "hemo/lbm/staged_relaxation.hpp"

namespace hemo::lbm {

// K = |S| tau = (3 / sqrt 2) |Pi^neq| / rho for D2Q9 / D3Q19 (c_s^2 = 1/3).
template <class Real>
HEMO_INLINE Real strain_times_tau(Real flux_norm, Real rho) {
  return Real(2.1213203435596424) * flux_norm / rho;
}

// The positive root of tau^2 - tau_0 tau - 3 C^2 K = 0; three_c2 = 3 C^2.
template <class Real>
HEMO_INLINE Real smagorinsky_tau(Real tau0, Real K, Real three_c2) {
  const Real h = Real(0.5) * tau0;
  return h + std::sqrt(h * h + three_c2 * K);
}

// Store: the record's type, float in the lattice's array, double in the kernel's stage (staged_relaxation.hpp),
// where cell n's record sits at n - base.
template <class Inner, class Real, int Corrections = 1, class Store = float>
struct SmagorinskyRelaxation {
  static constexpr bool needs_flux = true;
  static constexpr int stage_slots = 1 + stage_slots_of<Inner>;  // tau, then the wrapped policy's
  Inner inner;
  Real three_c2;          // 3 C^2 (lattice units; Delta = dx)
  Store* tau_out;         // the effective tau per cell (required)
  std::ptrdiff_t base = 0;

  HEMO_INLINE Real omega(Real flux_norm, Real rho, std::ptrdiff_t n) const {
    const Real K = strain_times_tau<Real>(flux_norm, rho);
    Real tau0 = Real(1) / inner.omega(flux_norm, rho, n);
    Real tau = smagorinsky_tau<Real>(tau0, K, three_c2);
    if constexpr (Inner::needs_flux) {
      // The wrapped policy re-evaluated at the flux its own share of the stress carries (see the header). At
      // C = 0 this returns tau_0 unchanged (tau_0 / 2 + sqrt(tau_0^2 / 4) is tau_0 exactly in IEEE arithmetic),
      // so it needs no branch; one here kept the bulk loop from vectorising.
      for (int k = 0; k < Corrections; ++k) {
        tau0 = Real(1) / inner.omega(flux_norm * (tau0 / tau), rho, n);
        tau = smagorinsky_tau<Real>(tau0, K, three_c2);
      }
    }
    tau_out[n - base] = Store(tau);
    return Real(1) / tau;
  }

  auto stage_view(double* stage, std::size_t stride, std::ptrdiff_t begin, std::ptrdiff_t end) const {
    auto inner_view = stage_view_of(inner, stage + stride, stride, begin, end);
    return SmagorinskyRelaxation<decltype(inner_view), Real, Corrections, double>{inner_view, three_c2, stage, begin};
  }
  void publish(const double* stage, std::size_t stride, std::ptrdiff_t begin, std::ptrdiff_t end) const {
    for (std::ptrdiff_t n = begin; n < end; ++n) tau_out[n - base] = Store(stage[n - begin]);
    publish_of(inner, stage + stride, stride, begin, end);
  }
};

}  // namespace hemo::lbm
