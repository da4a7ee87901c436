// The Shepard pressure filter of the Coupler step (WeaklyCompressibleSph::smooth_pressure):
//   P~_i = sum_j P_j V_j W_ij / sum_j V_j W_ij over the flowing particles, then rho_i = rho(P~_i) (Tait).
// Reference: on a uniform periodic lattice with equal volumes the filter is a discrete convolution, so a Fourier
// mode P = A cos(k . x) is an eigenfunction with eigenvalue G(k) = sum_m W(|m| dx) cos(k . m dx) / sum_m W(|m| dx)
// over the lattice offsets m within the support (the convolution theorem on the lattice: the normalised discrete
// transform of the kernel).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "hemo/sph/analytic_walls.hpp"
#include "hemo/sph/kernels.hpp"
#include "hemo/sph/weakly_compressible_sph.hpp"
#include "sph_periodic_lattice.hpp"

using namespace hemo::sph;
namespace lat = sph_periodic_lattice;
using Solver = WeaklyCompressibleSph<2, double, NoWalls<double>>;

namespace {

// G(k) of the cubic spline on the square lattice of spacing dx, h = 1.3 dx.
double lattice_transfer(double kx, double ky) {
  const CubicSplineKernel<2, double> w(1.3 * lat::dx);
  double num = 0, den = 0;
  for (int a = -3; a <= 3; ++a)
    for (int b = -3; b <= 3; ++b) {
      const double wm = w.value(lat::dx * std::hypot(double(a), double(b)));
      num += wm * std::cos(kx * a * lat::dx + ky * b * lat::dx);
      den += wm;
    }
  return num / den;
}

// Sets P_i = p0 + A cos(kx x + ky y) with the density left uniform (equal volumes, so the filter is exactly the
// convolution of the reference), applies the filter and returns the largest |P~_i - p0 - G A cos(...)| / A.
double worst_mode_error(Solver& sph, double p0, double A, double kx, double ky, double G) {
  auto& ps = sph.particles();
  for (std::size_t i = 0; i < ps.size(); ++i) ps.p[i] = p0 + A * std::cos(kx * ps.x[0][i] + ky * ps.x[1][i]);
  sph.smooth_pressure();
  double worst = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double expected = p0 + G * A * std::cos(kx * ps.x[0][i] + ky * ps.x[1][i]);
    worst = std::max(worst, std::abs(ps.p[i] - expected) / A);
  }
  return worst;
}

}  // namespace

TEST_CASE("Pressure smoothing: a uniform pressure is kept and a Fourier mode is scaled by the kernel transform",
          "[unit][sph]") {
  Solver sph(lat::parameters(), NoWalls<double>{}, lat::particles());
  sph.initialize();
  auto& ps = sph.particles();
  const double rho0 = ps.rho[0];

  // Uniform: kept to round-off, and the density follows the Tait EOS of the filtered pressure.
  for (std::size_t i = 0; i < ps.size(); ++i) ps.p[i] = 40.0;
  CHECK(sph.smooth_pressure() < 1e-12);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    REQUIRE(ps.p[i] == Approx(40.0).epsilon(1e-13));
    REQUIRE(ps.rho[i] == Approx(sph.eos().density(40.0)).epsilon(1e-14));
  }

  const double k1 = 2 * std::numbers::pi / lat::L, kn = std::numbers::pi / lat::dx;
  const double G_long = lattice_transfer(k1, 0), G_diagonal = lattice_transfer(2 * k1, 3 * k1);
  const double G_checker = lattice_transfer(kn, kn), G_stripe = lattice_transfer(kn, 0);
  // The long wave (20 particles) passes nearly unchanged, the particle-scale noise is damped.
  CHECK(G_long > 0.95);
  CHECK(std::abs(G_checker) < 0.2);
  CHECK(std::abs(G_stripe) < 0.35);
  const struct { double kx, ky, G; } modes[] = {{k1, 0, G_long}, {2 * k1, 3 * k1, G_diagonal},
                                                 {kn, kn, G_checker}, {kn, 0, G_stripe}};
  for (const auto& m : modes) {
    INFO("mode k = (" << m.kx << ", " << m.ky << ") 1/m, G = " << m.G);
    for (std::size_t i = 0; i < ps.size(); ++i) ps.rho[i] = rho0;
    CHECK(worst_mode_error(sph, 40.0, 5.0, m.kx, m.ky, m.G) < 1e-12);
  }
}

TEST_CASE("Pressure smoothing: wall particles take no part and a uniform fluid pressure beside them is kept",
          "[unit][sph]") {
  // Two rows of the periodic lattice become wall particles with a pressure far from the fluid's: the filter of
  // the fluid is normalised over fluid neighbours only (the wall pressure is the fluid's extrapolation), so the
  // fluid keeps its uniform pressure next to them, and the walls keep theirs.
  Solver sph(lat::parameters(), NoWalls<double>{}, lat::particles());
  auto& ps = sph.particles();
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.x[1][i] < 2 * lat::dx) ps.type[i] = ParticleType::wall;
  sph.initialize();
  std::size_t walls = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const bool wall = ps.type[i] == ParticleType::wall;
    ps.p[i] = wall ? 1e5 : 40.0;
    walls += wall;
  }
  REQUIRE(walls == 40);
  CHECK(sph.smooth_pressure() < 1e-12);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    INFO("particle " << i << " at y = " << ps.x[1][i]);
    REQUIRE(ps.p[i] == Approx(ps.type[i] == ParticleType::wall ? 1e5 : 40.0).epsilon(1e-13));
  }
}
