#pragma once
// Collision operators: stateless policies, each applied to one cell's shifted populations g_i = f_i - w_i.
// All take the local relaxation rate omega = 1 / tau (per cell, so that rheology can set it) and the Guo source
// S_i; the kernel in stream_collide.hpp is templated on the operator, so there is no virtual call per cell.
//
// BGK (Bhatnagar, Gross, Krook 1954; Qian, d'Humieres, Lallemand 1992):
//   g_i* = g_i - omega (g_i - g_i^eq) + (1 - omega/2) S_i
// TRT (Ginzburg, Verhaeghe, d'Humieres 2008, Commun. Comput. Phys. 3:427): with x^+- = (x_i +- x_opp(i)) / 2,
//   g_i* = g_i - omega+ (g+ - g+^eq) - omega- (g- - g-^eq) + (1 - omega+/2) S+ + (1 - omega-/2) S-
//   tau- = 1/2 + Lambda / (tau+ - 1/2), the "magic" Lambda held fixed while tau+ varies per cell.
//   Lambda = 3/16 puts the halfway bounce-back wall exactly mid-link for Poiseuille flow at every tau+.
// Regularized (Latt & Chopard 2006, Math. Comput. Simul. 72:165): the non-equilibrium part is replaced by its
//   projection on the second-order Hermite polynomial before relaxation, which filters the ghost modes that make
//   BGK unstable near tau = 1/2:
//   g_i^neq,(1) = w_i [ c_i.j^neq / c_s^2 + (c_ia c_ib - c_s^2 delta_ab) Pi^neq_ab / (2 c_s^4) ],
//   j^neq = sum_i c_i (g_i - g_i^eq) (= -F/2 with Guo forcing), Pi^neq = sum_i c_i c_i (g_i - g_i^eq)
//   g_i* = g_i^eq + (1 - omega) g_i^neq,(1) + (1 - omega/2) S_i
//   Keeping the first-order term makes the post-collision momentum j + F, as for BGK and TRT.
#include <string_view>

#include "hemo/lbm/equilibrium.hpp"

namespace hemo::lbm {

enum class CollisionKind { BGK, TRT, Regularized, MRT };

// The TRT magic parameter that puts the halfway bounce-back wall exactly mid-link for Poiseuille flow at every
// tau+ (Ginzburg, Verhaeghe, d'Humieres 2008): the default wherever Lambda is not given.
inline constexpr double Lambda_midlink = 3.0 / 16.0;

inline constexpr std::string_view collision_name(CollisionKind k) {
  switch (k) {
    case CollisionKind::BGK: return "bgk";
    case CollisionKind::TRT: return "trt";
    case CollisionKind::Regularized: return "regularized";
    case CollisionKind::MRT: return "mrt";
  }
  return "?";
}

struct CollisionParameters {
  double Lambda = Lambda_midlink;  // TRT magic parameter (tau+ - 1/2)(tau- - 1/2)
};

struct BGK {
  static constexpr CollisionKind kind = CollisionKind::BGK;
  // Source = false drops the (1 - omega/2) S term of an unforced step (as TRT::apply_rates).
  template <class L, class Real, bool Source = true>
  static HEMO_INLINE void apply(const Real (&g)[L::Q], const Real (&geq)[L::Q], const Real (&S)[L::Q], Real omega,
                           Real /*Lambda*/, Real (&out)[L::Q]) {
    const Real force_factor = Real(1) - Real(0.5) * omega;
    for (int i = 0; i < L::Q; ++i)
      out[i] = Source ? g[i] - omega * (g[i] - geq[i]) + force_factor * S[i] : g[i] - omega * (g[i] - geq[i]);
  }
};

struct TRT {
  static constexpr CollisionKind kind = CollisionKind::TRT;
  // omega- from tau+ at fixed Lambda: tau- = 1/2 + Lambda / (tau+ - 1/2), i.e. with e = tau+ - 1/2
  //   omega- = 1 / tau- = e / (e / 2 + Lambda)    (one division instead of two; e = 0 gives omega- = 0 either way).
  template <class Real>
  static HEMO_INLINE Real omega_minus_of_tau(Real tau_plus, Real Lambda) {
    const Real e = tau_plus - Real(0.5);
    return e / (Real(0.5) * e + Lambda);
  }
  // The same from omega+, in the original two-division form: the Newtonian kernel hoists it out of the cell loop,
  // and keeping its operations keeps Newtonian runs bit for bit.
  template <class Real>
  static HEMO_INLINE Real omega_minus(Real omega_plus, Real Lambda) {
    const Real tau_plus = Real(1) / omega_plus;
    return Real(1) / (Real(0.5) + Lambda / (tau_plus - Real(0.5)));
  }
  // The update with both rates given. Source = false drops the (1 - omega+-/2) S+- terms of an unforced step,
  // which would add (+0) to every population: the same value (up to the sign of an exact zero) for 36 fewer
  // operations per cell (GCC may not fold x + 0 * y away: y could be infinite, x could be -0).
  template <class L, class Real, bool Source = true>
  static HEMO_INLINE void apply_rates(const Real (&g)[L::Q], const Real (&geq)[L::Q], const Real (&S)[L::Q], Real wp,
                                      Real wm, Real (&out)[L::Q]) {
    const Real fp = Real(1) - Real(0.5) * wp, fm = Real(1) - Real(0.5) * wm;
    for (int i = 0; i < L::Q; ++i) {
      const int o = L::opp[i];
      const Real gp = Real(0.5) * (g[i] + g[o]), gm = Real(0.5) * (g[i] - g[o]);
      const Real ep = Real(0.5) * (geq[i] + geq[o]), em = Real(0.5) * (geq[i] - geq[o]);
      if constexpr (Source) {
        const Real sp = Real(0.5) * (S[i] + S[o]), sm = Real(0.5) * (S[i] - S[o]);
        out[i] = g[i] - wp * (gp - ep) - wm * (gm - em) + fp * sp + fm * sm;
      } else {
        out[i] = g[i] - wp * (gp - ep) - wm * (gm - em);
      }
    }
  }
  template <class L, class Real>
  static HEMO_INLINE void apply(const Real (&g)[L::Q], const Real (&geq)[L::Q], const Real (&S)[L::Q], Real omega,
                           Real Lambda, Real (&out)[L::Q]) {
    apply_rates<L, Real>(g, geq, S, omega, omega_minus(omega, Lambda), out);
  }
};

struct Regularized {
  static constexpr CollisionKind kind = CollisionKind::Regularized;
  template <class L, class Real>
  static HEMO_INLINE void apply(const Real (&g)[L::Q], const Real (&geq)[L::Q], const Real (&S)[L::Q], Real omega,
                           Real /*Lambda*/, Real (&out)[L::Q]) {
    using T = Traits<L, Real>;
    Real pi[L::D][L::D] = {}, j[L::D] = {};
#pragma GCC unroll 32
    for (int i = 0; i < L::Q; ++i) {
      const Real neq = g[i] - geq[i];
      for (int a = 0; a < L::D; ++a) {
        j[a] += Real(L::c[i][a]) * neq;
        for (int b = 0; b < L::D; ++b) pi[a][b] += Real(L::c[i][a] * L::c[i][b]) * neq;
      }
    }
    const Real keep = Real(1) - omega, force_factor = Real(1) - Real(0.5) * omega;
    const Real pref = Real(0.5) * T::inv_cs2 * T::inv_cs2;
#pragma GCC unroll 32
    for (int i = 0; i < L::Q; ++i) {
      Real qpi = 0, cj = 0;
      for (int a = 0; a < L::D; ++a) {
        cj += Real(L::c[i][a]) * j[a];
        for (int b = 0; b < L::D; ++b)
          qpi += (Real(L::c[i][a] * L::c[i][b]) - (a == b ? T::cs2 : Real(0))) * pi[a][b];
      }
      out[i] = geq[i] + keep * T::w[i] * (pref * qpi + T::inv_cs2 * cj) + force_factor * S[i];
    }
  }
};

}  // namespace hemo::lbm
