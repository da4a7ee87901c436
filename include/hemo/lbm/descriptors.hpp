#pragma once
// Lattice descriptors as compile-time traits: every LBM operator in hemo is templated on one of these.
//
// A descriptor gives the dimension D, the number of velocities Q, the integer velocities c_i, the weights w_i as
// exact rationals, the opposite table opp(i) with c_opp(i) = -c_i, and the squared lattice sound speed c_s^2 = 1/3.
// Its inverse is derived, never stored beside it. Ordering rule: direction 0 is the rest velocity; the opposite
// table is explicit, so operators never assume a particular pairing.
//
// The static_asserts check the identities the equilibrium relies on (isotropy up to second order):
//   sum_i w_i = 1,   sum_i w_i c_ia = 0,   sum_i w_i c_ia c_ib = c_s^2 delta_ab,   c_opp(i) = -c_i.
// Reference: Krueger T. et al. (2017) The Lattice Boltzmann Method, Springer, ch. 3.4 (D2Q9, D3Q19 tables).
#include <array>
#include <cstddef>

// The per-cell helpers of the kernel are forced inline: in a translation unit that instantiates many kernels
// (every operator x forcing x rheology model x precision) GCC's unit-growth limits otherwise stop inlining them,
// the `omp simd` bulk loop is no longer vectorised and the kernel runs ~4x slower (docs/performance.md).
#if defined(__GNUC__)
#define HEMO_INLINE inline __attribute__((always_inline))
#define HEMO_INLINE_LAMBDA __attribute__((always_inline))
#else
#define HEMO_INLINE inline
#define HEMO_INLINE_LAMBDA
#endif

namespace hemo::lbm {

// An exact rational p/q, so that weights are written as the fractions of the literature.
struct Ratio {
  long p, q;
  constexpr double value() const { return double(p) / double(q); }
};

struct D2Q9 {
  static constexpr int D = 2;
  static constexpr int Q = 9;
  // Rest, the four axis directions, then the four diagonals; opposite pairs are listed in opp.
  static constexpr std::array<std::array<int, D>, Q> c = {{
      {0, 0}, {1, 0}, {0, 1}, {-1, 0}, {0, -1}, {1, 1}, {-1, 1}, {-1, -1}, {1, -1}}};
  static constexpr std::array<Ratio, Q> w_ratio = {{
      {4, 9}, {1, 9}, {1, 9}, {1, 9}, {1, 9}, {1, 36}, {1, 36}, {1, 36}, {1, 36}}};
  static constexpr std::array<int, Q> opp = {0, 3, 4, 1, 2, 7, 8, 5, 6};
  static constexpr Ratio cs2_ratio = {1, 3};
  static constexpr const char* name = "D2Q9";
};

struct D3Q19 {
  static constexpr int D = 3;
  static constexpr int Q = 19;
  static constexpr std::array<std::array<int, D>, Q> c = {{
      {0, 0, 0},
      {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1},
      {1, 1, 0}, {-1, -1, 0}, {1, 0, 1}, {-1, 0, -1}, {0, 1, 1}, {0, -1, -1},
      {1, -1, 0}, {-1, 1, 0}, {1, 0, -1}, {-1, 0, 1}, {0, 1, -1}, {0, -1, 1}}};
  static constexpr std::array<Ratio, Q> w_ratio = {{
      {1, 3},
      {1, 18}, {1, 18}, {1, 18}, {1, 18}, {1, 18}, {1, 18},
      {1, 36}, {1, 36}, {1, 36}, {1, 36}, {1, 36}, {1, 36},
      {1, 36}, {1, 36}, {1, 36}, {1, 36}, {1, 36}, {1, 36}}};
  static constexpr std::array<int, Q> opp = {0, 2, 1, 4, 3, 6, 5, 8, 7, 10, 9, 12, 11, 14, 13, 16, 15, 18, 17};
  static constexpr Ratio cs2_ratio = {1, 3};
  static constexpr const char* name = "D3Q19";
};

// Derived quantities, typed in the solver's floating type.
template <class L, class Real = double>
struct Traits {
  static constexpr int D = L::D;
  static constexpr int Q = L::Q;
  static constexpr Real cs2 = Real(L::cs2_ratio.p) / Real(L::cs2_ratio.q);
  static constexpr Real inv_cs2 = Real(L::cs2_ratio.q) / Real(L::cs2_ratio.p);
  static constexpr std::array<Real, Q> w = [] {
    std::array<Real, Q> out{};
    for (int i = 0; i < Q; ++i) out[i] = Real(L::w_ratio[i].p) / Real(L::w_ratio[i].q);
    return out;
  }();
};

namespace detail {
// Exact checks in rational arithmetic (common denominator 36 * 36 suffices for D2Q9 and D3Q19).
template <class L>
constexpr bool weights_sum_to_one() {
  long num = 0;
  const long den = 1296;
  for (int i = 0; i < L::Q; ++i) num += L::w_ratio[i].p * (den / L::w_ratio[i].q);
  return num == den;
}
template <class L>
constexpr bool opposites_are_negatives() {
  for (int i = 0; i < L::Q; ++i) {
    if (L::opp[L::opp[i]] != i) return false;
    for (int a = 0; a < L::D; ++a)
      if (L::c[L::opp[i]][a] != -L::c[i][a]) return false;
  }
  return true;
}
template <class L>
constexpr bool second_moment_isotropic() {
  const long den = 1296;
  for (int a = 0; a < L::D; ++a) {
    long first = 0;
    for (int i = 0; i < L::Q; ++i) first += L::w_ratio[i].p * (den / L::w_ratio[i].q) * L::c[i][a];
    if (first != 0) return false;
    for (int b = 0; b < L::D; ++b) {
      long num = 0;
      for (int i = 0; i < L::Q; ++i) num += L::w_ratio[i].p * (den / L::w_ratio[i].q) * L::c[i][a] * L::c[i][b];
      const long expected = (a == b) ? den * L::cs2_ratio.p / L::cs2_ratio.q : 0;
      if (num != expected) return false;
    }
  }
  return true;
}
}  // namespace detail

static_assert(detail::weights_sum_to_one<D2Q9>() && detail::weights_sum_to_one<D3Q19>(), "sum w_i must be 1");
static_assert(detail::opposites_are_negatives<D2Q9>() && detail::opposites_are_negatives<D3Q19>(),
              "c_opp(i) must equal -c_i");
static_assert(detail::second_moment_isotropic<D2Q9>() && detail::second_moment_isotropic<D3Q19>(),
              "second moment of the weights must be c_s^2 delta_ab");

}  // namespace hemo::lbm
