// A shear-thinning fluid under the Smagorinsky model (coupling/rheology_relaxation.hpp): the molecular tau_0 and
// the total tau solve
//   tau_0 = T(K tau_0 / tau),   tau = tau_0 / 2 + sqrt(tau_0^2 / 4 + 3 C^2 K)
// (Hou et al. 1996 for the subgrid root; Boyd, Buick & Green 2007 for T, the consistent local relaxation of the
// fluid). Checked: the fixed point is reached to rounding, the eddy viscosity is C^2 |S| with |S| = K / tau, the
// kernel's tabulated policy reproduces the exact pair to the table's 1e-5 (rheology/relaxation_table.hpp), and at
// C = 0 it is the plain table exactly. Lattice: the carotid case (0.1 mm, 4 us, blood density, C = 0.1).
#include <catch2/catch.hpp>

#include <cmath>

#include "hemo/coupling/rheology_relaxation.hpp"
#include "hemo/rheology/presets.hpp"

using namespace hemo;
using namespace hemo::rheology;

namespace {

const LatticeScales carotid{4e-6, 1e-4, blood_density_kg_m3};
const RelaxationBounds bounds{0.5, 10.0};
constexpr double three_c2 = 3 * 0.1 * 0.1;

// lnK over [1e-10, 1] at 24 samples per octave, never on a table node.
template <class F>
void for_each_K(F&& f) {
  for (double lnK = std::log(1e-10); lnK < 0.0; lnK += std::log(2.0) / 24.0 * 1.0137) f(std::exp(lnK));
}

}  // namespace

TEST_CASE("Smagorinsky + Carreau-Yasuda: the fixed point tau_0 = T(K tau_0 / tau) is reached, nu_t = C^2 |S|",
          "[unit][subgrid]") {
  const LocalRelaxationSolver<CarreauYasuda> solver(CarreauYasuda(presets::carreau_yasuda_boyd_2007), carotid, bounds);
  double worst_residual = 0, worst_eddy = 0;
  for_each_K([&](double K) {
    const double tau0 = smagorinsky_molecular_relaxation(solver, K, three_c2).tau;
    const double tau = lbm::smagorinsky_tau<double>(tau0, K, three_c2);
    worst_residual = std::max(worst_residual, std::abs(solver.solve(K * tau0 / tau, tau0).tau - tau0) / tau0);
    // 3 nu_t = tau - tau_0 against 3 C^2 |S| with |S| = K / tau (lattice units), to rounding of tau (the
    // difference of two O(1) numbers: relative to tau, not to the small nu_t at low shear).
    worst_eddy = std::max(worst_eddy, std::abs((tau - tau0) - three_c2 * K / tau) / tau);
    CHECK(tau > tau0);
  });
  INFO("worst fixed-point residual " << worst_residual << ", worst eddy-viscosity error " << worst_eddy);
  CHECK(worst_residual < 1e-12);
  CHECK(worst_eddy < 1e-14);
}

TEST_CASE("Smagorinsky + Carreau-Yasuda: the kernel's tabulated policy gives the exact pair to 1e-5",
          "[unit][subgrid]") {
  const LocalRelaxationSolver<CarreauYasuda> solver(CarreauYasuda(presets::carreau_yasuda_boyd_2007), carotid, bounds);
  const RelaxationTable<CarreauYasuda> table(
      solver, [&](double K) { return smagorinsky_molecular_relaxation(solver, K, three_c2); });
  float tau_cell[1], tau_total[1];
  ClampFlag clamped[1];
  const ShearThinningSmagorinskyRelaxation<double> policy{table.view(), three_c2, tau_cell, clamped, tau_total};
  const double rho = 1.01;
  double worst = 0;
  for_each_K([&](double K) {
    const double flux_norm = K * rho / 2.1213203435596424;  // K = (3 / sqrt 2) |Pi^neq| / rho
    const double tau = 1.0 / policy.omega(flux_norm, rho, 0);
    const double tau0_exact = smagorinsky_molecular_relaxation(solver, K, three_c2).tau;
    const double tau_exact = lbm::smagorinsky_tau<double>(tau0_exact, K, three_c2);
    worst = std::max({worst, std::abs(tau - tau_exact) / tau_exact, std::abs(tau_cell[0] - tau0_exact) / tau0_exact});
    CHECK(double(tau_total[0]) == Approx(tau).epsilon(1e-7));  // stored as float
  });
  INFO("worst relative error " << worst);
  CHECK(worst < 1e-5);
}

TEST_CASE("Smagorinsky + Carreau-Yasuda at C = 0 is the plain relaxation table exactly", "[unit][subgrid]") {
  const LocalRelaxationSolver<CarreauYasuda> solver(CarreauYasuda(presets::carreau_yasuda_boyd_2007), carotid, bounds);
  const RelaxationTable<CarreauYasuda> plain(solver);
  const RelaxationTable<CarreauYasuda> layered(
      solver, [&](double K) { return smagorinsky_molecular_relaxation(solver, K, 0.0); });
  for_each_K([&](double K) { CHECK(layered(K).tau == plain(K).tau); });
}
