// Unit tests of the D2Q9 core: equilibrium moments, collision invariants, bounce-back symmetry, Zou-He and units.
// Reference for the moment identities: Krueger et al. (2017) The Lattice Boltzmann Method, eqs. 3.54-3.60.
#include <catch2/catch.hpp>

#include <random>

#include "hemo/lbm/solver.hpp"
#include "hemo/lbm/units.hpp"

using namespace hemo::lbm;
using T = Traits<D2Q9, double>;

namespace {
// Moments of un-shifted populations f = g + w.
void full_moments(const double (&g)[9], double& rho, double (&j)[2], double (&P)[2][2]) {
  rho = 0;
  j[0] = j[1] = 0;
  P[0][0] = P[0][1] = P[1][0] = P[1][1] = 0;
  for (int i = 0; i < 9; ++i) {
    const double f = g[i] + T::w[i];
    rho += f;
    for (int a = 0; a < 2; ++a) {
      j[a] += f * D2Q9::c[i][a];
      for (int b = 0; b < 2; ++b) P[a][b] += f * D2Q9::c[i][a] * D2Q9::c[i][b];
    }
  }
}
}  // namespace

TEST_CASE("D2Q9 equilibrium has the moments rho, rho u and rho c_s^2 I + rho u u", "[unit][lbm]") {
  const double rho = 1.03;
  const Vec<D2Q9, double> u{0.04, -0.025};
  double geq[9];
  equilibrium<D2Q9, double>(rho - 1, rho, u, geq);
  double r, j[2], P[2][2];
  full_moments(geq, r, j, P);
  CHECK(r == Approx(rho).epsilon(1e-14));
  CHECK(j[0] == Approx(rho * u[0]).epsilon(1e-13));
  CHECK(j[1] == Approx(rho * u[1]).epsilon(1e-13));
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      CHECK(P[a][b] == Approx(rho * (a == b ? 1.0 / 3.0 : 0.0) + rho * u[a] * u[b]).epsilon(1e-13));
}

TEST_CASE("Weights and opposites of D2Q9 and D3Q19 are exact", "[unit][lbm]") {
  double s = 0;
  for (double w : T::w) s += w;
  CHECK(s == Approx(1.0).epsilon(1e-15));
  CHECK(T::cs2 * T::inv_cs2 == Approx(1.0).epsilon(1e-15));
  using T3 = Traits<D3Q19, double>;
  double s3 = 0;
  for (double w : T3::w) s3 += w;
  CHECK(s3 == Approx(1.0).epsilon(1e-15));
  for (int i = 0; i < 9; ++i)
    for (int a = 0; a < 2; ++a) CHECK(D2Q9::c[D2Q9::opp[i]][a] == -D2Q9::c[i][a]);
}

TEST_CASE("Collisions conserve mass and momentum, and the Guo source adds exactly F", "[unit][lbm]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-0.01, 0.01);
  double g[9];
  for (double& v : g) v = d(rng);
  const Vec<D2Q9, double> F{1e-4, -2e-4};
  const auto m = moments<D2Q9, double>(g, F);
  double geq[9], S[9], out[9];
  equilibrium<D2Q9, double>(m.delta_rho, m.rho, m.u, geq);
  guo_source<D2Q9, double>(m.u, F, S);
  double r0, j0[2], P0[2][2];
  full_moments(g, r0, j0, P0);
  auto check = [&](auto op, const char* name) {
    INFO(name);
    decltype(op)::template apply<D2Q9, double>(g, geq, S, 1.0 / 0.73, 3.0 / 16.0, out);
    double r, j[2], P[2][2];
    full_moments(out, r, j, P);
    CHECK(r == Approx(r0).epsilon(1e-14));
    CHECK(j[0] == Approx(j0[0] + F[0]).margin(1e-15));
    CHECK(j[1] == Approx(j0[1] + F[1]).margin(1e-15));
  };
  check(BGK{}, "BGK");
  check(TRT{}, "TRT");
  check(Regularized{}, "Regularized");
}

TEST_CASE("TRT with Lambda = (tau - 1/2)^2 is BGK", "[unit][lbm]") {
  // Ginzburg et al. (2008): omega- = omega+ when Lambda = (tau - 1/2)^2.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-0.01, 0.01);
  double g[9];
  for (double& v : g) v = d(rng);
  const Vec<D2Q9, double> F{2e-5, 1e-5};
  const auto m = moments<D2Q9, double>(g, F);
  double geq[9], S[9], a[9], b[9];
  equilibrium<D2Q9, double>(m.delta_rho, m.rho, m.u, geq);
  guo_source<D2Q9, double>(m.u, F, S);
  const double tau = 0.9;
  BGK::apply<D2Q9, double>(g, geq, S, 1 / tau, 0, a);
  TRT::apply<D2Q9, double>(g, geq, S, 1 / tau, (tau - 0.5) * (tau - 0.5), b);
  for (int i = 0; i < 9; ++i) CHECK(b[i] == Approx(a[i]).margin(1e-15));
}

TEST_CASE("Halfway bounce-back keeps a fluid at rest in a closed box at rest", "[unit][lbm]") {
  // Bounce-back symmetry: with every face a wall and u = 0, the equilibrium at rest is a fixed point.
  LbmSolver<D2Q9, double> s({6, 5});
  s.lattice().solid()[s.lattice().index(2, 2)] = 1;  // an interior solid cell too
  s.set_tau(0.7);
  s.finalize();
  for (int t = 0; t < 50; ++t) s.step();
  for (std::ptrdiff_t n = 0; n < 30; ++n) {
    if (s.lattice().is_solid(n)) continue;
    CHECK(s.density(n) == Approx(1.0).epsilon(1e-14));
    CHECK(std::abs(s.velocity(n)[0]) < 1e-15);
    CHECK(std::abs(s.velocity(n)[1]) < 1e-15);
  }
}

TEST_CASE("Zou-He recovers the imposed velocity and density", "[unit][lbm]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-0.005, 0.005);
  for (int sign : {+1, -1}) {
    double g[9];
    for (double& v : g) v = d(rng);
    OpenNode<D2Q9, double> in{0, 0, sign, OpenKind::Velocity, {0.03 * sign, 0.004}, 1};
    apply_zou_he<D2Q9, double>(in, g);
    double rho, j[2], P[2][2];
    full_moments(g, rho, j, P);
    CHECK(j[0] / rho == Approx(in.u[0]).epsilon(1e-12));
    CHECK(j[1] / rho == Approx(in.u[1]).epsilon(1e-12));

    for (double& v : g) v = d(rng);
    OpenNode<D2Q9, double> out{0, 0, sign, OpenKind::Pressure, {}, 1.002};
    apply_zou_he<D2Q9, double>(out, g);
    full_moments(g, rho, j, P);
    CHECK(rho == Approx(1.002).epsilon(1e-13));
    CHECK(std::abs(j[1]) < 1e-15);  // zero tangential velocity at a pressure outlet
  }
}

TEST_CASE("Unit conversion round trips and derived tau", "[unit][lbm]") {
  const double dx = 1e-4, rho = 1060, nu = 3.5e-3 / 1060;
  const auto c = UnitConverter::from_tau(dx, 0.8, rho, nu);
  CHECK(c.tau() == Approx(0.8).epsilon(1e-14));
  CHECK(c.dt() == Approx(0.3 / 3.0 * dx * dx / nu).epsilon(1e-14));
  CHECK(c.velocity_to_si(c.velocity_to_lattice(0.37)) == Approx(0.37).epsilon(1e-14));
  CHECK(c.pressure_to_si(c.pressure_to_lattice_density(1234.5)) == Approx(1234.5).epsilon(1e-10));
  CHECK(c.mach(c.velocity_to_si(0.1 * std::sqrt(1.0 / 3.0))) == Approx(0.1).epsilon(1e-13));
  CHECK_THROWS_AS(UnitConverter::from_tau(dx, 0.5, rho, nu), std::invalid_argument);
  CHECK_THROWS_AS(UnitConverter::from_dt(-1, 1e-5, rho, nu), std::invalid_argument);
}
