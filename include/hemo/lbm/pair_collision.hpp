#pragma once
// BGK and TRT written over the descriptor's opposite pairs (i, o = opp(i)), the form the kernel's bulk loops use.
//
// With cu = c_i.u / c_s^2 (so c_o.u / c_s^2 = -cu), the shifted equilibrium (equilibrium.hpp) splits into
//   sym_i  = (g^eq_i + g^eq_o) / 2 = w_i [ delta_rho + rho ( cu^2 / 2 - u.u / (2 c_s^2) ) ]
//   anti_i = (g^eq_i - g^eq_o) / 2 = w_i rho cu,
// and TRT (Ginzburg 2008) relaxes the pair's symmetric and antisymmetric parts at omega+ and omega-:
//   d+ = omega+ ((g_i + g_o) / 2 - sym_i),   d- = omega- ((g_i - g_o) / 2 - anti_i)
//   g_i* = g_i - d+ - d- + (1 - omega+/2) S+_i + (1 - omega-/2) S-_i,   g_o* = g_o - d+ + d- + ... - ...
// with S+-_i = (S_i +- S_o) / 2 the parts of the Guo source; BGK is TRT with omega- = omega+. The rest population
// relaxes alone (sym_0 = w_0 [delta_rho - rho u.u / (2 c_s^2)]). Each pair's equilibrium is evaluated once
// instead of twice, which is what the pair form saves over the per-population loop (docs/performance.md).
// The non-equilibrium flux needs only the symmetric parts (c_o c_o = c_i c_i):
//   Pi^neq_ab = sum_pairs c_ia c_ib ((g_i + g_o) - 2 sym_i) + (F_a u_b + u_a F_b) / 2.
#include <array>

#include "hemo/lbm/equilibrium.hpp"

namespace hemo::lbm {

// The first velocity of each opposite pair, for a descriptor whose only self-opposite velocity is the rest one.
template <class L>
struct OppositePairs {
  static constexpr int count = (L::Q - 1) / 2;
  static constexpr std::array<int, count> first = [] {
    std::array<int, count> out{};
    int k = 0;
    for (int i = 1; i < L::Q; ++i)
      if (L::opp[i] > i) out[k++] = i;
    return out;
  }();
  static_assert(L::opp[0] == 0 && L::Q % 2 == 1, "the pair form needs a rest velocity and opposite pairs");
};

// The equilibrium's symmetric (sym[0] the rest population's, sym[1 + k] pair k's) and antisymmetric parts.
template <class L, class Real>
struct PairEquilibrium {
  Real sym[OppositePairs<L>::count + 1];
  Real anti[OppositePairs<L>::count];
};

template <class L, class Real>
HEMO_INLINE PairEquilibrium<L, Real> pair_equilibrium(const Moments<L, Real>& m) {
  using T = Traits<L, Real>;
  using P = OppositePairs<L>;
  PairEquilibrium<L, Real> e;
  Real uu = 0;
  for (int a = 0; a < L::D; ++a) uu += m.u[a] * m.u[a];
  const Real usq_term = Real(0.5) * T::inv_cs2 * uu;
  e.sym[0] = T::w[0] * (m.delta_rho - m.rho * usq_term);
#pragma GCC unroll 9
  for (int k = 0; k < P::count; ++k) {
    const int i = P::first[k];
    const Real cu = c_dot<L, Real>(i, m.u) * T::inv_cs2;
    e.sym[k + 1] = T::w[i] * (m.delta_rho + m.rho * (Real(0.5) * cu * cu - usq_term));
    e.anti[k] = T::w[i] * m.rho * cu;
  }
  return e;
}

template <class L, class Real>
HEMO_INLINE void pair_nonequilibrium_flux(const Real (&g)[L::Q], const PairEquilibrium<L, Real>& e,
                                          const Vec<L, Real>& u, const Vec<L, Real>& force,
                                          Real (&pi)[stress_components<L>]) {
  using P = OppositePairs<L>;
  int c = 0;
#pragma GCC unroll 3
  for (int a = 0; a < L::D; ++a)
#pragma GCC unroll 3
    for (int b = a; b < L::D; ++b) {
      Real s = 0;
#pragma GCC unroll 9
      for (int k = 0; k < P::count; ++k) {
        const int i = P::first[k], cc = L::c[i][a] * L::c[i][b];  // folded once the loop is unrolled
        if (cc != 0) s += Real(cc) * ((g[i] + g[L::opp[i]]) - Real(2) * e.sym[k + 1]);
      }
      pi[c++] = s + Real(0.5) * (force[a] * u[b] + u[a] * force[b]);
    }
}

// TRT at rates wp, wm (BGK: wm = wp); Source = false drops the zero Guo terms of an unforced step.
template <class L, class Real, bool Source>
HEMO_INLINE void pair_relax(const Real (&g)[L::Q], const PairEquilibrium<L, Real>& e, const Real (&S)[L::Q],
                            Real wp, Real wm, Real (&out)[L::Q]) {
  using P = OppositePairs<L>;
  const Real fp = Real(1) - Real(0.5) * wp, fm = Real(1) - Real(0.5) * wm;
  out[0] = g[0] - wp * (g[0] - e.sym[0]);
  if constexpr (Source) out[0] += fp * S[0];
#pragma GCC unroll 9
  for (int k = 0; k < P::count; ++k) {
    const int i = P::first[k], o = L::opp[i];
    const Real dp = wp * (Real(0.5) * (g[i] + g[o]) - e.sym[k + 1]);
    const Real dm = wm * (Real(0.5) * (g[i] - g[o]) - e.anti[k]);
    if constexpr (Source) {
      const Real sp = fp * Real(0.5) * (S[i] + S[o]), sm = fm * Real(0.5) * (S[i] - S[o]);
      out[i] = g[i] - dp - dm + sp + sm;
      out[o] = g[o] - dp + dm + sp - sm;
    } else {
      out[i] = g[i] - dp - dm;
      out[o] = g[o] - dp + dm;
    }
  }
}

}  // namespace hemo::lbm
