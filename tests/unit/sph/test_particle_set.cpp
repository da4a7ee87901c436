// ParticleSet: capacity and size kept apart (no reallocation within the capacity), reorder() is a permutation of
// every array, capacity overflow is a clear std::invalid_argument. Also the solver's time step equals the
// min of the three limits of Monaghan (1992) / Morris et al. (1997) for a known state.
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "hemo/sph/analytic_walls.hpp"
#include "hemo/sph/particle_lattice.hpp"
#include "hemo/sph/particle_set.hpp"
#include "hemo/sph/weakly_compressible_sph.hpp"
#include "sph_periodic_lattice.hpp"

using namespace hemo::sph;

TEST_CASE("ParticleSet: adds within capacity never reallocate, and reorder permutes all arrays", "[unit][sph]") {
    ParticleSet<2, double> ps(100);
    const double* x0 = ps.x[0].data();
    const double* rho0 = ps.rho.data();
    for (int i = 0; i < 100; ++i) ps.add({double(i), -double(i)}, 1.0 + i, 1000.0 + i, i % 2 ? ParticleType::wall : ParticleType::fluid);
    CHECK(ps.size() == 100);
    CHECK(ps.x[0].data() == x0);
    CHECK(ps.rho.data() == rho0);
    CHECK_THROWS_AS(ps.add({0.0, 0.0}, 1.0, 1.0, ParticleType::fluid), std::invalid_argument);
    CHECK_THROWS_AS(ps.resize(101), std::invalid_argument);
    std::vector<std::uint32_t> order(100);
    for (int k = 0; k < 100; ++k) order[k] = static_cast<std::uint32_t>(99 - k);
    ps.reorder(order.data());
    for (int k = 0; k < 100; ++k) {
        const int i = 99 - k;
        CHECK(ps.x[0][k] == double(i));
        CHECK(ps.x[1][k] == -double(i));
        CHECK(ps.mass[k] == 1.0 + i);
        CHECK(ps.rho[k] == 1000.0 + i);
        CHECK(ps.anchor[0][k] == double(i));
        CHECK(ps.type[k] == (i % 2 ? ParticleType::wall : ParticleType::fluid));
    }
    CHECK(ps.x[0].data() == x0);
}

namespace lat = sph_periodic_lattice;

TEST_CASE("Solver: time step is min(CFL, viscous, force) and a lattice at rest stays at rest", "[unit][sph]") {
    // Periodic lattice at rest, no body force: by symmetry every acceleration vanishes (to round-off, ~1e-12 of
    // the pressure scale), so dt = min(0.25 h / c0, 0.125 h^2 / nu).
    SphParameters<2, double> p = lat::parameters();
    p.nu_m2_s = 1e-3;
    WeaklyCompressibleSph<2, double, NoWalls<double>> sph(p, NoWalls<double>{}, lat::particles());
    sph.initialize();
    const double h = 1.3 * lat::dx;
    CHECK(sph.stable_dt() == Approx(std::min(0.25 * h / 1.0, 0.125 * h * h / 1e-3)).epsilon(1e-9));
    for (int s = 0; s < 10; ++s) sph.step();
    double vmax = 0;
    for (std::size_t i = 0; i < sph.particles().size(); ++i) vmax = std::max(vmax, std::abs(sph.particles().v[0][i]));
    CHECK(vmax < 1e-12);
    // Invalid parameters are rejected with a message naming the parameter.
    p.h_m = 0;
    using Solver = WeaklyCompressibleSph<2, double, NoWalls<double>>;
    CHECK_THROWS_WITH(Solver(p, NoWalls<double>{}, ParticleSet<2, double>(1)), Catch::Contains("h_m"));
}

TEST_CASE("Solver: a time step collapsing below min_dt_s stops the run with the limit named", "[unit][sph]") {
    // The same periodic lattice, inviscid; one particle is given 1000 m/s (a diverging particle), so the acoustic
    // limit 0.25 h / (c0 + |u|max) = 3.2e-7 s falls below min_dt_s = 1e-5 s: step() throws instead of stepping on.
    SphParameters<2, double> p = lat::parameters();
    p.min_dt_s = 1e-5;
    WeaklyCompressibleSph<2, double, NoWalls<double>> sph(p, NoWalls<double>{}, lat::particles());
    sph.initialize();
    CHECK_NOTHROW(sph.step());  // healthy: dt = 0.25 h / c0 = 3.25e-4 s
    sph.particles().v[0][7] = 1000.0;
    CHECK_THROWS_WITH(sph.step(), Catch::Contains("SPH time step collapsed") && Catch::Contains("acoustic") &&
                                      Catch::Contains("fluid particle at"));
}
