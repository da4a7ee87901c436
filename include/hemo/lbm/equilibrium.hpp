#pragma once
// Moments, the second-order equilibrium and the Guo forcing term, written once for any descriptor.
//
// Populations are stored SHIFTED, g_i = f_i - w_i (the rest state rho = 1, u = 0 subtracted), so that in single
// precision the O(1) part of f_i does not swamp the O(Ma) and O(Ma^2) parts that carry the flow. All moments are
// computed from g: delta_rho = sum g_i (so rho = 1 + delta_rho), j = sum g_i c_i (sum w_i c_i = 0).
//
// Equilibrium (Krueger et al. 2017, eq. 3.54), shifted:
//   g_i^eq = w_i [ delta_rho + rho ( c.u / c_s^2 + (c.u)^2 / (2 c_s^4) - u.u / (2 c_s^2) ) ]
// Guo forcing (Guo, Zheng, Shi 2002, Phys. Rev. E 65:046308, eq. 20), with the half-force velocity
//   u = (sum f_i c_i + F / 2) / rho, and the source
//   S_i = w_i [ (c_i - u) / c_s^2 + (c_i.u) c_i / c_s^4 ] . F,
// which enters the collision as (1 - omega/2) S_i (per symmetric/antisymmetric part for TRT).
#include <array>
#include <cmath>

#include "hemo/lbm/descriptors.hpp"

namespace hemo::lbm {

template <class L, class Real>
using Vec = std::array<Real, L::D>;

template <class L, class Real>
struct Moments {
  Real delta_rho;  // rho - 1
  Real rho;
  Vec<L, Real> u;  // velocity including the half-force correction
};

// Forced = false: the kernel of an unforced step, which leaves out the + F/2 of a zero force (the same value up to
// the sign of an exact zero, for D fewer operations per cell; GCC may not fold x + 0 away, x could be -0).
template <class L, class Real, bool Forced = true>
HEMO_INLINE Moments<L, Real> moments(const Real (&g)[L::Q], const Vec<L, Real>& force) {
  Moments<L, Real> m{};
  Vec<L, Real> j{};
  Real dr = 0;
  for (int i = 0; i < L::Q; ++i) {
    dr += g[i];
    for (int a = 0; a < L::D; ++a) j[a] += g[i] * Real(L::c[i][a]);
  }
  m.delta_rho = dr;
  m.rho = Real(1) + dr;
  const Real inv_rho = Real(1) / m.rho;
  for (int a = 0; a < L::D; ++a) m.u[a] = (Forced ? j[a] + Real(0.5) * force[a] : j[a]) * inv_rho;
  return m;
}

template <class L, class Real>
HEMO_INLINE Real c_dot(int i, const Vec<L, Real>& v) {
  Real s = 0;
  for (int a = 0; a < L::D; ++a) s += Real(L::c[i][a]) * v[a];
  return s;
}

// Shifted equilibrium g_i^eq for all i.
template <class L, class Real>
HEMO_INLINE void equilibrium(Real delta_rho, Real rho, const Vec<L, Real>& u, Real (&geq)[L::Q]) {
  using T = Traits<L, Real>;
  Real uu = 0;
  for (int a = 0; a < L::D; ++a) uu += u[a] * u[a];
  const Real usq_term = Real(0.5) * T::inv_cs2 * uu;
  for (int i = 0; i < L::Q; ++i) {
    const Real cu = c_dot<L, Real>(i, u) * T::inv_cs2;
    geq[i] = T::w[i] * (delta_rho + rho * (cu + Real(0.5) * cu * cu - usq_term));
  }
}

// Guo source S_i (without the (1 - omega/2) prefactor).
template <class L, class Real>
HEMO_INLINE void guo_source(const Vec<L, Real>& u, const Vec<L, Real>& force, Real (&S)[L::Q]) {
  using T = Traits<L, Real>;
  for (int i = 0; i < L::Q; ++i) {
    const Real cu = c_dot<L, Real>(i, u);
    Real s = 0;
    for (int a = 0; a < L::D; ++a)
      s += ((Real(L::c[i][a]) - u[a]) * T::inv_cs2 + cu * Real(L::c[i][a]) * T::inv_cs2 * T::inv_cs2) * force[a];
    S[i] = T::w[i] * s;
  }
}

// Non-equilibrium momentum flux Pi^neq_ab = sum_i c_ia c_ib (f_i - f_i^eq) + (F_a u_b + u_a F_b) / 2, the last term
// removing the forcing's contribution so that the viscous stress is sigma = -(1 - omega/2) Pi^neq (Krueger et al.
// 2017, sec. 6.3.3, with Guo forcing). Stored as the D(D+1)/2 independent components xx, xy, (xz), yy, ...
template <class L>
inline constexpr int stress_components = L::D * (L::D + 1) / 2;

template <class L, class Real>
HEMO_INLINE void nonequilibrium_flux(const Real (&g)[L::Q], const Real (&geq)[L::Q], const Vec<L, Real>& u,
                                const Vec<L, Real>& force, Real (&pi)[stress_components<L>]) {
  // Fully unrolled (the triangular nest is otherwise kept as loops, which stops the kernel's bulk loop from
  // vectorising when a rheology policy reads Pi^neq).
  int k = 0;
#pragma GCC unroll 3
  for (int a = 0; a < L::D; ++a)
#pragma GCC unroll 3
    for (int b = a; b < L::D; ++b) {
      Real s = 0;
#pragma GCC unroll 19
      for (int i = 0; i < L::Q; ++i) s += Real(L::c[i][a] * L::c[i][b]) * (g[i] - geq[i]);
      pi[k++] = s + Real(0.5) * (force[a] * u[b] + u[a] * force[b]);
    }
}

// sqrt(Pi:Pi) with the off-diagonal components counted twice.
template <class L, class Real>
HEMO_INLINE Real flux_norm(const Real (&pi)[stress_components<L>]) {
  Real s = 0;
  int k = 0;
#pragma GCC unroll 3
  for (int a = 0; a < L::D; ++a)
#pragma GCC unroll 3
    for (int b = a; b < L::D; ++b) {
      s += (a == b ? Real(1) : Real(2)) * pi[k] * pi[k];
      ++k;
    }
  return std::sqrt(s);
}

}  // namespace hemo::lbm
