#pragma once
// The fused stream-collide step: one pass over the cells, each cell in the algorithm's order
//   pull (stream) -> boundary rule -> moments -> equilibrium -> forcing -> local omega -> collide -> store.
// Each row is a list of runs of one path (Lattice::build_runs; solid and listed cells are not in them). Bulk cells
// take the plain offset pull, cells next to solid cells the same pull with halfway bounce-back from solid sources,
// cells at domain faces or periodic seams a pull through their source table (all three vectorised along a run),
// or gather() where a source lies beyond a moving wall face; cells on an opening or with interpolated wall links
// are done in a second, short pass over their list. Both passes read the
// current array and write the next one, so their order does not matter. No allocation, no virtual call.
//
// The relaxation policy gives omega per cell: ConstantRelaxation for a Newtonian fluid (no per-cell viscosity
// work at all), or a rheology policy (see rheology_relaxation.hpp) that computes the local shear rate from the
// non-equilibrium flux. Its interface:
//   static constexpr bool needs_flux;                       // true if it reads Pi^neq
//   Real omega(Real flux_norm, Real rho, std::ptrdiff_t n)  // the local relaxation rate 1 / tau
// and optionally Real tau(Real flux_norm, Real rho, std::ptrdiff_t n), the local tau itself: the kernel then
// skips the omega round trips (relaxation_time.hpp) and gives TRT both rates from tau.
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "hemo/lbm/boundaries.hpp"
#include "hemo/lbm/collision.hpp"
#include "hemo/lbm/equilibrium.hpp"
#include "hemo/lbm/lattice.hpp"
#include "hemo/lbm/pair_collision.hpp"
#include "hemo/lbm/relaxation_time.hpp"
#include "hemo/lbm/staged_relaxation.hpp"

namespace hemo::lbm {

// Below this many cells a step takes microseconds and a parallel region costs more than it saves (and, when the
// machine is oversubscribed, far more): small lattices run on one thread.
inline constexpr std::size_t parallel_threshold_cells = 16384;

template <class Real>
struct ConstantRelaxation {
  static constexpr bool needs_flux = false;
  Real omega_value;
  HEMO_INLINE Real omega(Real, Real, std::ptrdiff_t) const { return omega_value; }
};

template <class L, class Real>
struct StepInputs {
  Vec<L, Real> force{};  // body force density, lattice units (uniform)
  Real Lambda = Real(3) / Real(16);
  const std::vector<ListedNode>* listed = nullptr;
  const std::vector<OpenNode<L, Real>>* open = nullptr;
  const std::vector<WallLink>* links = nullptr;
  bool moving_links = false;  // some link's wall moves: add_wall_momentum after each Bouzidi rule
  // When set, the list pass adds what this step's openings and wall links exchange [lattice units] to exchange[0]
  // and exchange[1], as LbmSolver::open_node_mass and wall_link_mass count it (the moving walls' mass ledger).
  double* exchange = nullptr;
};

// a if bit is 1, else b (bit is 0 or 1), by a bit mask: GCC 12 turns a ternary into a branch around the loads and
// then does not vectorise the loop; the mask keeps both loads unconditional.
template <class Real>
HEMO_INLINE Real select_bit(std::uint64_t bit, Real a, Real b) {
  using Bits = std::conditional_t<sizeof(Real) == 8, std::uint64_t, std::uint32_t>;
  const Bits mask = Bits(0) - Bits(bit);
  return std::bit_cast<Real>(Bits((std::bit_cast<Bits>(a) & mask) | (std::bit_cast<Bits>(b) & ~mask)));
}

// The local relaxation time and rate of a cell: tau(|Pi^neq|) for a policy that gives tau, else 1 / omega.
template <class Relax, class Real>
struct LocalRates {
  Real tau, omega;
};
template <class Real, class Relax>
HEMO_INLINE LocalRates<Relax, Real> local_rates(Relax& relax, Real fn, Real rho, std::ptrdiff_t n) {
  if constexpr (tau_native<Relax, Real>) {                           // relaxation_time.hpp
    const Real tau = relaxation_time<Real>(relax, fn, rho, n);
    return {tau, Real(1) / tau};
  } else {
    return {Real(0), relax.omega(fn, rho, n)};
  }
}

// TRT's omega- at the local rates: from tau where the policy gives it, else from omega+ (the hoisted constant).
template <class Relax, class Real>
HEMO_INLINE Real trt_omega_minus(const LocalRates<Relax, Real>& r, Real Lambda) {
  if constexpr (tau_native<Relax, Real>) return TRT::omega_minus_of_tau(r.tau, Lambda);
  else return TRT::omega_minus(r.omega, Lambda);
}

template <class Collision, bool Forced, class L, class Real, class Relax>
HEMO_INLINE void collide_store(Real (&g)[L::Q], const StepInputs<L, Real>& in, Relax& relax, std::ptrdiff_t n,
                          Real* dst, std::size_t N) {
  const Vec<L, Real> F = Forced ? in.force : Vec<L, Real>{};
  const Moments<L, Real> m = moments<L, Real, Forced>(g, F);          // rho, u = (j + F/2) / rho
  Real S[L::Q] = {};
  if constexpr (Forced) guo_source<L, Real>(m.u, F, S);              // Guo source S_i
  Real out[L::Q];
  if constexpr (std::is_same_v<Collision, TRT> || std::is_same_v<Collision, BGK>) {
    const PairEquilibrium<L, Real> e = pair_equilibrium<L, Real>(m);  // g^eq(rho, u) by opposite pairs
    Real fn = 0;
    if constexpr (Relax::needs_flux) {
      Real pi[stress_components<L>];
      pair_nonequilibrium_flux<L, Real>(g, e, m.u, F, pi);           // Pi^neq with the force correction
      fn = flux_norm<L, Real>(pi);
    }
    const LocalRates<Relax, Real> r = local_rates<Real>(relax, fn, m.rho, n);
    const Real wm = std::is_same_v<Collision, TRT> ? trt_omega_minus(r, in.Lambda) : r.omega;
    pair_relax<L, Real, Forced>(g, e, S, r.omega, wm, out);
  } else {
    Real geq[L::Q];
    equilibrium<L, Real>(m.delta_rho, m.rho, m.u, geq);               // g^eq(rho, u)
    Real fn = 0;
    if constexpr (Relax::needs_flux) {
      Real pi[stress_components<L>];
      nonequilibrium_flux<L, Real>(g, geq, m.u, F, pi);
      fn = flux_norm<L, Real>(pi);
    }
    const LocalRates<Relax, Real> r = local_rates<Real>(relax, fn, m.rho, n);
    Collision::template apply<L, Real>(g, geq, S, r.omega, in.Lambda, out);  // relax toward g^eq
  }
  for (int i = 0; i < L::Q; ++i) dst[i * N + n] = out[i];               // store post-collision
}

// What the vectorised paths read and write: the arrays, their length and the pull offsets, by value.
template <class L, class Real>
struct PullArrays {
  const Real* src;
  Real* dst;
  std::size_t N;
  std::ptrdiff_t off[L::Q];
};

// cell(n) for every n in [b, e), vectorised: whole vectors of vector_cells cells, then the last vector_cells cells
// of the range once more as one vector instead of a scalar remainder (a cell computed twice writes the same values:
// it reads only the current array). A range shorter than one vector runs scalar. vector_cells is eight doubles of a
// 64-byte vector; with narrower vectors the tail is two vectors, still correct.
inline constexpr std::ptrdiff_t vector_cells = 8;

template <class Cell>
HEMO_INLINE void vector_sweep(std::ptrdiff_t b, std::ptrdiff_t e, Cell&& cell) {
  const std::ptrdiff_t len = e - b;
  const std::ptrdiff_t stop = len < vector_cells ? e : e - len % vector_cells;
#pragma omp simd
  for (std::ptrdiff_t n = b; n < stop; ++n) cell(n);
  if (stop < e && len >= vector_cells) {
    const std::ptrdiff_t tail = e - vector_cells;
#pragma omp simd
    for (std::ptrdiff_t k = 0; k < vector_cells; ++k) cell(tail + k);
  }
}

// Bulk cells: the plain pull g_i(x) = g*_i(x - c_i), vectorised across [b, e).
template <class Collision, bool Forced, class L, class Real, class Relax>
HEMO_INLINE void collide_bulk(const PullArrays<L, Real> p, const StepInputs<L, Real>& in, Relax& relax,
                              std::ptrdiff_t b, std::ptrdiff_t e) {
  vector_sweep(b, e, [&](std::ptrdiff_t n) HEMO_INLINE_LAMBDA {
    Real g[L::Q];
    for (int i = 0; i < L::Q; ++i) g[i] = p.src[i * p.N + n - p.off[i]];
    collide_store<Collision, Forced, L, Real>(g, in, relax, n, p.dst, p.N);
  });
}

// Cells next to solid cells: the same pull, or the halfway bounce-back g_i(x) = g*_opp(i)(x) where x - c_i is solid.
// Which sources are solid is gathered first into one 64-bit word per cell (bit i: x - c_i is solid), in blocks of
// stage_cells: byte loads in the collision loop would set its vector length to 64 cells (staged_relaxation.hpp).
template <class Collision, bool Forced, class L, class Real, class Relax>
HEMO_INLINE void collide_near_solid(const PullArrays<L, Real> p, const std::uint8_t* solid,
                                    const StepInputs<L, Real>& in, Relax& relax, std::ptrdiff_t b, std::ptrdiff_t e) {
  alignas(64) std::uint64_t solid_sources[stage_cells];
  for (std::ptrdiff_t c = b; c < e; c += stage_cells) {
    const std::ptrdiff_t ce = std::min(c + stage_cells, e);
    for (std::ptrdiff_t n = c; n < ce; ++n) {
      std::uint64_t bits = 0;
      for (int i = 0; i < L::Q; ++i) bits |= std::uint64_t(solid[n - p.off[i]] != 0) << i;
      solid_sources[n - c] = bits;
    }
    vector_sweep(c, ce, [&](std::ptrdiff_t n) HEMO_INLINE_LAMBDA {
      Real g[L::Q];
      for (int i = 0; i < L::Q; ++i) {  // both loads are in the domain: a select, not a branch
        const Real pulled = p.src[i * p.N + n - p.off[i]], bounced = p.src[L::opp[i] * p.N + n];
        g[i] = select_bit((solid_sources[n - c] >> i) & 1, bounced, pulled);
      }
      collide_store<Collision, Forced, L, Real>(g, in, relax, n, p.dst, p.N);
    });
  }
}

// Cells at domain faces: each source from the run's table (m entries a population; wrapped, or the opposite
// population where reflected).
template <class Collision, bool Forced, class L, class Real, class Relax>
HEMO_INLINE void collide_tabled(const PullArrays<L, Real> p, const std::ptrdiff_t* sources, std::ptrdiff_t m,
                                const StepInputs<L, Real>& in, Relax& relax, std::ptrdiff_t b, std::ptrdiff_t e) {
  vector_sweep(b, e, [&](std::ptrdiff_t n) HEMO_INLINE_LAMBDA {
    Real g[L::Q];
    for (int i = 0; i < L::Q; ++i) g[i] = p.src[sources[i * m + n]];
    collide_store<Collision, Forced, L, Real>(g, in, relax, n, p.dst, p.N);
  });
}

template <class Collision, bool Forced, class L, class Real, class Relax>
void stream_collide(Lattice<L, Real>& lat, const StepInputs<L, Real>& in, Relax& relax) {
  const Real* src = lat.current();
  Real* dst = lat.next();
  const std::size_t N = lat.cells();
  const std::uint8_t* solid = lat.solid().data();
  const std::ptrdiff_t* near = lat.near_sources();
  using Index = std::ptrdiff_t;
  PullArrays<L, Real> pull{src, dst, N, {}};
  for (int i = 0; i < L::Q; ++i) pull.off[i] = lat.offset(i);
  const int nx = lat.nx(), ny = lat.ny(), nz = lat.nz();

  const std::vector<ListedNode>* listed = in.listed;
  const std::size_t listed_count = listed ? listed->size() : 0;
  const bool ledger = in.exchange != nullptr;
  double opened = 0, linked = 0;
  // One team for both passes: the rows' runs and the listed cells write disjoint cells of dst, so the threads go
  // on to the list pass without waiting for each other (nowait), and the step pays one fork and one join.
#pragma omp parallel if (N >= parallel_threshold_cells)
  {
#pragma omp for collapse(2) schedule(static) nowait
    for (int z = 0; z < nz; ++z)
      for (int y = 0; y < ny; ++y) {
        Relax r = relax;  // private copies: their fields stay in registers (no store in the loop can alias them)
        const StepInputs<L, Real> inr = in;
        for (const PathRun& run : lat.row_runs(y, z)) {  // the row's fluid cells in runs of one path (no listed ones)
          // each vectorised run in blocks through the policy's stage (staged_relaxation.hpp)
          if (run.kind == CellPath::Bulk) {
            over_stage_blocks(r, run.begin, run.end, [&](auto& rb, Index b, Index e) HEMO_INLINE_LAMBDA {
              collide_bulk<Collision, Forced>(pull, inr, rb, b, e);
            });
          } else if (run.kind == CellPath::NearSolid) {
            over_stage_blocks(r, run.begin, run.end, [&](auto& rb, Index b, Index e) HEMO_INLINE_LAMBDA {
              collide_near_solid<Collision, Forced>(pull, solid, inr, rb, b, e);
            });
          } else if (run.table >= 0) {
            // domain faces: each source from the run's table (wrapped, or the opposite population where reflected)
            const std::ptrdiff_t m = run.end - run.begin;
            const std::ptrdiff_t* sources = near + run.table - run.begin;
            over_stage_blocks(r, run.begin, run.end, [&](auto& rb, Index b, Index e) HEMO_INLINE_LAMBDA {
              collide_tabled<Collision, Forced>(pull, sources, m, inr, rb, b, e);
            });
          } else {
            for (std::ptrdiff_t n = run.begin; n < run.end; ++n) {  // a source beyond a moving wall face
              Real g[L::Q];
              gather<L, Real>(lat, src, int(n % nx), int((n / nx) % ny), int(n / (std::ptrdiff_t(nx) * ny)), g);
              collide_store<Collision, Forced, L, Real>(g, in, relax, n, dst, N);
            }
          }
        }
      }

#pragma omp for schedule(static) reduction(+ : opened, linked)
    for (std::size_t k = 0; k < listed_count; ++k) {
      const ListedNode& node = (*listed)[k];
      const std::ptrdiff_t n = node.cell;
      const int x = int(n % nx), y = int((n / nx) % ny), z = int(n / (std::ptrdiff_t(nx) * ny));
      Real g[L::Q];
      gather<L, Real>(lat, src, x, y, z, g);
      for (int l = node.link_begin; l < node.link_end; ++l) {
        const WallLink& link = (*in.links)[l];
        apply_bouzidi<L, Real>(lat, src, n, link, g);
        if (in.moving_links) add_wall_momentum<L, Real>(link, g);
        if (ledger) linked += double(g[L::opp[link.dir]]) - double(src[std::size_t(link.dir) * N + std::size_t(n)]);
      }
      if (node.open >= 0) {
        const OpenNode<L, Real>& open = (*in.open)[node.open];
        apply_zou_he<L, Real>(open, g);
        if (ledger)
          for (int i = 0; i < L::Q; ++i)
            if (L::c[i][open.axis] * open.sign > 0)
              opened += double(g[i]) - double(src[std::size_t(L::opp[i]) * N + std::size_t(n)]);
      }
      collide_store<Collision, Forced, L, Real>(g, in, relax, n, dst, N);
    }
  }
  if (ledger) in.exchange[0] += opened, in.exchange[1] += linked;
  lat.swap();
}

}  // namespace hemo::lbm
