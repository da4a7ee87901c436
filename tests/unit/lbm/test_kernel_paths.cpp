// The kernel's fast paths against the general code they replace (docs/performance.md, "LBM kernel"):
//  - the pair form of BGK and TRT (pair_collision.hpp) against the per-population equilibrium, collision and
//    non-equilibrium flux (equilibrium.hpp, collision.hpp): the same algebra regrouped, so they agree to
//    round-off (asserted 1e-14 on populations of order 0.1);
//  - the Near cells' source table (Lattice::build_runs) against gather(): the same source for every population
//    of every tabulated cell (exact: both are indices);
//  - the solver's kernel against the plain reference kernel hemo-bench times it with (apps/bench/
//    reference_kernel.hpp; textbook BGK/TRT, Krueger et al. 2017): the same velocity field after 200 steps of a
//    periodic shear wave, to round-off (asserted 1e-12 relative; the two store f and f - w respectively).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "../../../apps/bench/reference_kernel.hpp"
#include "hemo/lbm/solver.hpp"

using namespace hemo::lbm;

namespace {

// Shifted populations of a random state near rest (|g_i| <~ 0.05).
void random_state(std::mt19937& rng, double (&g)[9]) {
  std::uniform_real_distribution<double> d(-0.05, 0.05);
  for (double& v : g) v = d(rng);
}

}  // namespace

TEST_CASE("Pair form: BGK and TRT by opposite pairs equal the per-population update", "[unit][lbm]") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    double g[9];
    random_state(rng, g);
    const bool forced = trial % 2 == 1;
    const Vec<D2Q9, double> F = forced ? Vec<D2Q9, double>{1e-4, -3e-5} : Vec<D2Q9, double>{0, 0};
    const auto m = moments<D2Q9, double>(g, F);
    double geq[9], S[9] = {};
    equilibrium<D2Q9, double>(m.delta_rho, m.rho, m.u, geq);
    if (forced) guo_source<D2Q9, double>(m.u, F, S);
    const auto e = pair_equilibrium<D2Q9, double>(m);
    const double wp = 1 / 0.73, wm = TRT::omega_minus(wp, 3.0 / 16.0);

    double trt[9], trt_pairs[9], bgk[9], bgk_pairs[9];
    TRT::apply_rates<D2Q9, double>(g, geq, S, wp, wm, trt);
    BGK::apply<D2Q9, double>(g, geq, S, wp, 0.0, bgk);
    if (forced) {
      pair_relax<D2Q9, double, true>(g, e, S, wp, wm, trt_pairs);
      pair_relax<D2Q9, double, true>(g, e, S, wp, wp, bgk_pairs);
    } else {
      pair_relax<D2Q9, double, false>(g, e, S, wp, wm, trt_pairs);
      pair_relax<D2Q9, double, false>(g, e, S, wp, wp, bgk_pairs);
    }
    for (int i = 0; i < 9; ++i) {
      INFO("trial " << trial << ", population " << i);
      CHECK(std::abs(trt_pairs[i] - trt[i]) < 1e-14);
      CHECK(std::abs(bgk_pairs[i] - bgk[i]) < 1e-14);
    }

    double pi[3], pi_pairs[3];
    nonequilibrium_flux<D2Q9, double>(g, geq, m.u, F, pi);
    pair_nonequilibrium_flux<D2Q9, double>(g, e, m.u, F, pi_pairs);
    for (int k = 0; k < 3; ++k) CHECK(std::abs(pi_pairs[k] - pi[k]) < 1e-14);
  }
}

TEST_CASE("Source table: every tabulated Near cell pulls what gather() pulls", "[unit][lbm]") {
  // 12 x 9 lattice, periodic along x, a resting wall at the bottom, an open face at the top, a solid block inside
  // touching the bottom wall and a solid cell on the periodic seam.
  LbmSolver<D2Q9, double> s({12, 9});
  auto& lat = s.lattice();
  lat.face(0, 0).kind = lat.face(0, 1).kind = FaceKind::Periodic;
  lat.face(1, 1).kind = FaceKind::Open;
  for (int x = 4; x < 7; ++x)
    for (int y = 0; y < 3; ++y) lat.solid()[lat.index(x, y)] = 1;
  lat.solid()[lat.index(11, 5)] = 1;
  s.finalize();
  // Distinct values in every slot, so that the value pulled names the slot it came from.
  std::vector<double> src(lat.cells() * 9);
  for (std::size_t k = 0; k < src.size(); ++k) src[k] = double(k);
  long tabulated = 0;
  for (int y = 0; y < lat.ny(); ++y)
    for (const PathRun& run : lat.row_runs(y, 0)) {
      if (run.kind != CellPath::Near) continue;
      REQUIRE(run.table >= 0);  // no face moves
      const std::ptrdiff_t m = run.end - run.begin;
      for (std::ptrdiff_t n = run.begin; n < run.end; ++n) {
        double g[9];
        gather<D2Q9, double>(lat, src.data(), int(n % lat.nx()), y, 0, g);
        for (int i = 0; i < 9; ++i) {
          INFO("cell " << n << ", population " << i);
          CHECK(src[std::size_t(lat.near_sources()[run.table + i * m + (n - run.begin)])] == g[i]);
        }
        ++tabulated;
      }
    }
  CHECK(tabulated > 2 * lat.nx());  // the bottom row, the seam columns, the cells beside the solid seam cell
}

TEST_CASE("Source table: a moving wall face sends its cells through gather()", "[unit][lbm]") {
  LbmSolver<D2Q9, double> s({8, 6});
  auto& lat = s.lattice();
  lat.face(1, 1).wall_velocity = {0.05, 0, 0};  // a lid
  s.finalize();
  for (const PathRun& run : lat.row_runs(lat.ny() - 1, 0)) CHECK(run.table == -1);
  for (const PathRun& run : lat.row_runs(0, 0))
    if (run.kind == CellPath::Near) CHECK(run.table >= 0);
}

TEST_CASE("Reference kernel: hemo-bench's plain BGK and TRT give the solver's velocities", "[unit][lbm]") {
  const int nx = 64, ny = 48, steps = 200;
  const double tau = 0.8;
  for (const CollisionKind kind : {CollisionKind::BGK, CollisionKind::TRT}) {
    LbmSolver<D2Q9, double> s({nx, ny});
    auto& lat = s.lattice();
    lat.face(0, 0).kind = lat.face(0, 1).kind = FaceKind::Periodic;
    lat.face(1, 0).kind = lat.face(1, 1).kind = FaceKind::Periodic;
    s.set_collision(kind);
    s.set_tau(tau);
    s.finalize();
    const auto ux0 = [&](std::ptrdiff_t n) { return 0.05 * std::sin(2 * M_PI * double(n / nx) / ny); };
    s.initialize([&](std::ptrdiff_t n) { return std::pair{1.0, Vec<D2Q9, double>{ux0(n), 0.02}}; });
    hemo::bench::ReferenceKernel<double> ref(nx, ny, tau, kind == CollisionKind::TRT);
    for (std::size_t n = 0; n < ref.cells(); ++n) ref.set(n, 1.0, ux0(std::ptrdiff_t(n)), 0.02);
    for (int t = 0; t < steps; ++t) s.step(), ref.step();
    const double* f = ref.populations();
    const std::size_t N = ref.cells();
    double diff = 0;
    for (std::size_t n = 0; n < N; ++n) {
      double rho = 0;
      for (int i = 0; i < 9; ++i) rho += f[i * N + n];
      const double ux = (f[N + n] - f[3 * N + n] + f[5 * N + n] - f[6 * N + n] - f[7 * N + n] + f[8 * N + n]) / rho;
      diff = std::max(diff, std::abs(ux - s.velocity(std::ptrdiff_t(n))[0]));
    }
    INFO("collision " << (kind == CollisionKind::TRT ? "TRT" : "BGK") << ": max |du_x| " << diff);
    CHECK(diff < 1e-12 * 0.05);
  }
}
