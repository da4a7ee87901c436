#pragma once
// The local relaxation time tau(K) of a generalised-Newtonian fluid, tabulated once per run.
//
// For fixed lattice scales (dt, dx, rho) and bounds, the consistent relaxation time of a cell depends on one
// number only, K = gamma_lb tau = P / (2 rho c_s^2) (local_relaxation.hpp, eq. 1), and tau(K) is monotone: the
// shear stress mu(gamma) gamma increases with gamma, so gamma(K) increases with K and T(gamma(K)) follows. The
// Newton solve per cell costs 2-7 model evaluations (two exp and two log each); this table replaces it by one
// table read and one multiply-add, with the Newton solver as the source of truth at the nodes.
//
// Nodes. The table is indexed by the bits of the double K: the exponent and the top m mantissa bits, i.e.
// 2^m nodes per octave, K_i = 2^e (1 + k / 2^m), from K_min = 2^-48 to K_max = 2^4. Between nodes tau is
// interpolated linearly in K. The interpolation error is h^2/8 |tau''| with h = K_{i+1} - K_i <= K_i / 2^m;
// since tau varies like a power of K (|d ln tau / d ln K| <= 1 and |d^2 ln tau / d ln K^2| = O(1) for the blood
// models; larger for the regularised Casson model's sharp yield transition), the relative error is about
// 2^(-2m) / 8: 3e-5 at m = 6, 5e-7 at m = 9 (the default; 8 kB per octave, 420 kB in all, of which a flow
// touches the few octaves its shear rates span). The unit test measures it for every blood preset. 
// Clamps. Where tau reaches tau_min or tau_max the exact solution has a kink (tau is constant on the clamped
// side). The kink K* is located by bisection when the table is built; the segment containing it holds the line of
// its free side through (K*, bound), and every value is clamped to [tau_min, tau_max] on evaluation, which is then
// exact on the clamped side and flagged, so the kink costs nothing in accuracy.
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "hemo/rheology/local_relaxation.hpp"

namespace hemo::rheology {

struct TabulatedRelaxation {
  double tau;
  bool clamped;
};

// Evaluation of a table (RelaxationTable::view()). Branch-free, so that the LBM kernel's bulk loop stays
// vectorised: the index from the bits of K (clamped into the table: K below K_min takes the rest value; K above
// K_max, reached only by a diverging cell, extrapolates the last segment), the segment's line, and the clamp to
// [tau_min, tau_max]. A NaN K gives a NaN tau (the comparisons are false), so instability is never hidden.
struct RelaxationTableView {
  static constexpr int mantissa_bits = 9;  // 2^9 nodes per octave
  const double* tau_;
  const double* slope_;
  std::uint64_t key_min_;
  std::int64_t last_;
  double tau_min_, tau_max_;

  static std::uint64_t key_of(double K) noexcept { return std::bit_cast<std::uint64_t>(K) >> (52 - mantissa_bits); }
  double node_K(std::size_t i) const noexcept {
    return std::bit_cast<double>((key_min_ + std::uint64_t(i)) << (52 - mantissa_bits));
  }
  [[gnu::always_inline]] inline TabulatedRelaxation operator()(double K) const noexcept {
    const double t = tau(K);
    return {t, is_bound(t)};
  }
  // tau alone, and whether a tau is a bound (clamped): the kernel keeps the two apart so that no struct is
  // stored in its loop.
  [[gnu::always_inline]] inline bool is_bound(double t) const noexcept {
    return bool((t == tau_min_) | (t == tau_max_));  // no short-circuit: no branch
  }
  [[gnu::always_inline]] inline double tau(double K) const noexcept {
    std::int64_t i = std::int64_t(key_of(K)) - std::int64_t(key_min_) + 1;
    i = i < 0 ? 0 : (i > last_ ? last_ : i);
    const double K0 = node_K(std::size_t(i) - (i > 0));  // entry 0 has slope 0, any K0 will do
    double tau = tau_[std::size_t(i)] + slope_[std::size_t(i)] * (K - K0);
    tau = tau < tau_min_ ? tau_min_ : tau;
    return tau > tau_max_ ? tau_max_ : tau;
  }
};

template <class Model>
class RelaxationTable {
 public:
  static constexpr int mantissa_bits = RelaxationTableView::mantissa_bits;
  static constexpr int min_exponent = -48, max_exponent = 4;

  explicit RelaxationTable(const LocalRelaxationSolver<Model>& solver)
      : RelaxationTable(solver, [&solver](double K) { return solver.solve(K); }) {}

  // The table of another relaxation time that is a monotone function of K alone and is clamped like the
  // solver's (e.g. the molecular tau of a shear-thinning fluid under a subgrid model, coupling/
  // rheology_relaxation.hpp): source(K) returns the LocalRelaxation at K (tau and clamped are read).
  template <class Source>
  RelaxationTable(const LocalRelaxationSolver<Model>& solver, Source source)
      : solver_(solver), tau_min_(solver.bounds().tau_min), tau_max_(solver.bounds().tau_max) {
    key_min_ = key_of(std::ldexp(1.0, min_exponent));
    const std::uint64_t key_max = key_of(std::ldexp(1.0, max_exponent));
    const std::size_t nodes = std::size_t(key_max - key_min_) + 1;
    std::vector<LocalRelaxation> at(nodes);
    for (std::size_t i = 0; i < nodes; ++i) at[i] = source(node_K(i));
    // Entry 0 holds K in [0, K_min): the fluid at rest, tau = T(0) (constant: the models approach it like a
    // power of gamma, e.g. gamma^a for Carreau-Yasuda, which no line through K_min would follow).
    // Entry i >= 1 holds the segment [K_{i-1}, K_i] of the nodes.
    tau_.assign(nodes, source(0.0).tau);
    slope_.assign(nodes, 0.0);
    last_ = std::int64_t(nodes) - 1;
    for (std::size_t i = 0; i + 1 < nodes; ++i) {
      const double K0 = node_K(i), K1 = node_K(i + 1);
      double& tau = tau_[i + 1];
      double& slope = slope_[i + 1];
      tau = at[i].tau;
      slope = (at[i + 1].tau - at[i].tau) / (K1 - K0);  // exactly 0 on a clamped segment
      if (at[i].clamped == at[i + 1].clamped) continue;
      // A kink: bisect the clamped flag for K*; the line of the free side through (K*, bound), clamped at
      // evaluation, is then exact on both sides of the kink.
      double lo = K0, hi = K1;
      for (int it = 0; it < 80 && hi - lo > 1e-15 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (source(mid).clamped == at[i].clamped ? lo : hi) = mid;
      }
      const double K_star = 0.5 * (lo + hi);
      if (at[i].clamped) {  // free on [K*, K1]
        slope = (at[i + 1].tau - at[i].tau) / (K1 - K_star);
        tau = at[i].tau - slope * (K_star - K0);  // the free line extended back to K0
      } else {              // free on [K0, K*)
        slope = (at[i + 1].tau - at[i].tau) / (K_star - K0);
      }
    }
  }

  [[gnu::always_inline]] inline TabulatedRelaxation operator()(double K) const noexcept { return view()(K); }

  // The table as plain values and pointers, for the kernel to hold by value: loads of its fields are then not
  // clobbered by the kernel's stores, and the bulk loop vectorises (a gather per lookup).
  RelaxationTableView view() const noexcept {
    return {tau_.data(), slope_.data(), key_min_, last_, tau_min_, tau_max_};
  }

  std::size_t bytes() const noexcept { return (tau_.capacity() + slope_.capacity()) * sizeof(double); }
  const LocalRelaxationSolver<Model>& solver() const noexcept { return solver_; }

 private:
  static std::uint64_t key_of(double K) noexcept { return RelaxationTableView::key_of(K); }
  double node_K(std::size_t i) const noexcept { return RelaxationTableView{nullptr, nullptr, key_min_, 0, 0, 0}.node_K(i); }

  LocalRelaxationSolver<Model> solver_;
  double tau_min_, tau_max_;
  std::vector<double> tau_, slope_;  // per entry: the value at its first node and dtau/dK (structure of arrays)
  std::uint64_t key_min_ = 0;
  std::int64_t last_ = 0;
};

}  // namespace hemo::rheology
