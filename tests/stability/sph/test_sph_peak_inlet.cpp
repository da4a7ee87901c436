// Stress case 6: the standalone SPH solver at the carotid case's highest inlet speed (hemo issue 6): inlet mean
// 0.12 + pulse 0.35 = 0.47 m/s, parabolic peak 0.705 m/s, through a 75% Gaussian stenosis.
// Setup as tests/validation/sph/test_stenosis_pulsatile.cpp (2D channel of half-width R = 1 mm, x in [0, 8 mm),
// stenosis severity 0.75 at x = 4 mm, sigma = 1 mm, dx = 0.1 mm, h = 1.3 dx, three wall layers plus the
// signed-distance penalty (0.5 dx) and projection, inlet/outlet buffers of 6 dx, nu = 3.3e-6 m^2/s, density
// summation, alpha = 0.05), but the inlet is held at its systolic peak: u(y, t) = 0.705 (1 - (y/R)^2)
// (1 - exp(-t / 0.5 ms)) m/s. 2D continuity through the 0.5 mm throat gives a throat mean of 4 x 0.47 = 1.9 m/s and
// a peak near 2.8 m/s, so u_ref = 3 m/s and c0 = 10 u_ref = 30 m/s (Mach <= 0.1, density variation ~1%).
// Run: 3 ms (about 2900 steps at dt = 0.25 h / (c0 + u) ~ 1 us), long enough for the throat jet to form and for
// particles to be recycled at the outlet.
// Assertions: no particle leaked through a wall; every fluid particle finite (position, velocity, density) and
// never faster than c0 (checked every 0.25 ms); fluid-particle count drift < 1% (the particles carry equal masses,
// so this is the mass balance of the open channel); non-vacuity: the throat speed exceeds 2x the inlet peak and
// particles were recycled at the outlet.
// Density (the suite's criterion |rho / rho0 - 1| < 5%, over the whole run): the particles are first relaxed
// from the lattice fill (relax_initial_state, 200 overdamped steps at zero inflow). Without it the lattice start
// next to the stenosed walls (fluid particles inside the 0.5 dx penalty layer) throws particles at up to 10.6 m/s
// (Ma 0.35 against c0 = 30 m/s) in the first 0.5 ms and the density peaks at 14%; a slower inlet ramp did not
// change that, so it is the initial state, not the inflow. Measured with the relaxation: max deviation 3.8%,
// max speed 2.6 m/s (100 / 300 / 1000 steps: 3.6 / 3.3 / 2.6%). The lattice start is kept as a second run that
// must show the excursion the relaxation removes (at least 3x larger), so the need for it stays on record.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include <omp.h>

#include "hemo/sph/analytic_walls.hpp"
#include "hemo/sph/particle_lattice.hpp"
#include "hemo/sph/weakly_compressible_sph.hpp"
#include "sph_stenosis_channel.hpp"

using namespace hemo::sph;

namespace {

struct PeakInletRun {
  bool finite = true;
  double max_speed = 0, throat_speed = 0, c0 = 0, U_peak = 0, drift = 0;
  double max_density_deviation = 0, settled_density_deviation = 0;  // whole run; from t = 1.25 ms on
  std::size_t leaked = 0, recycled = 0;
};

PeakInletRun run_peak_inlet(int relaxation_steps) {
    omp_set_num_threads(1);  // ~2000 particles: one thread; two were far slower on the busy 2-core machine
    using C = SphStenosisChannel;
    const double R = C::R, Lx = C::Lx, dx = C::dx, rho0 = C::rho0, Lb = C::Lb;
    const int layers = C::layers;
    const double U_peak = 0.705, t_ramp = 5e-4;
    SphParameters<2, double> p = C::parameters(3.0);
    const double c0 = p.sound_speed();
    PeakInletRun out;
    out.c0 = c0;
    out.U_peak = U_peak;

    const GaussianStenosisWalls<double> walls(0.0, R, 0.75, Lx / 2, R);
    auto u_in = [&](double y, double t) {
        const double s = y / R;
        return U_peak * std::max(0.0, 1 - s * s) * (1 - std::exp(-t / t_ramp));
    };
    ParticleSet<2, double> ps(6000);
    const std::array<double, 2> lo{-Lb, -R - layers * dx}, hi{Lx + Lb, R + layers * dx};
    fill_lattice<2, double>(ps, {0.0, -R}, {Lx, R}, dx, rho0, ParticleType::fluid,
                            [&](const auto& x) { return walls.distance(x[0], x[1]) > 0.0; });
    fill_lattice<2, double>(ps, {-Lb, -R}, {0.0, R}, dx, rho0, ParticleType::inlet_buffer, [](auto&) { return true; });
    fill_lattice<2, double>(ps, {Lx, -R}, {Lx + Lb, R}, dx, rho0, ParticleType::outlet_buffer, [](auto&) { return true; });
    fill_lattice<2, double>(ps, lo, hi, dx, rho0, ParticleType::wall, [&](const auto& x) {
        const double d = walls.distance(x[0], x[1]);
        return d < 0.0 && d >= -layers * dx;
    });

    WeaklyCompressibleSph<2, double, GaussianStenosisWalls<double>> sph(p, walls, std::move(ps));
    sph.initialize();
    sph.relax_initial_state(relaxation_steps);
    const std::size_t n0 = sph.summary().particles_initial;
    double throat_speed = 0, max_speed = 0, max_density_deviation = 0, settled = 0;
    bool finite = true;
    for (int k = 1; k <= 12; ++k) {
        sph.advance_to(2.5e-4 * k, u_in);
        const auto& q = sph.particles();
        for (std::size_t i = 0; i < q.size(); ++i) {
            if (q.type[i] != ParticleType::fluid) continue;
            const double v = std::hypot(q.v[0][i], q.v[1][i]);
            // std::max would skip a NaN (its comparison is false): test finiteness explicitly.
            finite = finite && std::isfinite(v) && std::isfinite(q.x[0][i]) && std::isfinite(q.x[1][i]) &&
                     std::isfinite(q.rho[i]);
            max_speed = std::max(max_speed, v);
            const double dev = std::abs(q.rho[i] / rho0 - 1.0);
            max_density_deviation = std::max(max_density_deviation, dev);
            if (k >= 5) settled = std::max(settled, dev);  // t >= 1.25 ms
            if (std::abs(q.x[0][i] - Lx / 2) < dx) throat_speed = std::max(throat_speed, q.v[0][i]);
        }
    }
    const auto s = sph.summary();
    const double drift = std::abs(double(s.particles_final) - double(n0)) / double(n0);
    std::printf("[stress sph peak inlet, %d relaxation steps] fluid %zu -> %zu (drift %.4f), leaked %zu, leak candidates %zu, recycled "
                "%zu, injected %zu, created %zu, throat peak %.3f m/s, max speed %.3f m/s (c0 %.1f), %zu steps, "
                "last dt %.3g s, %zu particles, max |rho/rho0 - 1| %.4f (from 1.25 ms on: %.4f), finite %d\n",
                relaxation_steps, n0, s.particles_final, drift, s.particles_leaked, s.leak_candidates, s.particles_recycled,
                s.particles_injected, s.particles_created, throat_speed, max_speed, c0, s.steps, sph.last_dt_s(),
                sph.particles().size(), max_density_deviation, settled, int(finite));
    out.finite = finite;
    out.max_speed = max_speed;
    out.throat_speed = throat_speed;
    out.drift = drift;
    out.max_density_deviation = max_density_deviation;
    out.settled_density_deviation = settled;
    out.leaked = s.particles_leaked;
    out.recycled = s.particles_recycled;
    return out;
}

// The relaxed run, shared by both test cases.
const PeakInletRun& relaxed_run() {
    static const PeakInletRun r = run_peak_inlet(200);
    return r;
}

}  // namespace

TEST_CASE("SPH at the carotid peak inlet speed through a 75% stenosis: no leak, no particle above c0, drift < 1%, "
          "density within 5%",
          "[stability][sph]") {
    const PeakInletRun& r = relaxed_run();
    CHECK(r.finite);
    CHECK(r.leaked == 0);
    CHECK(r.max_speed < r.c0);
    CHECK(r.drift < 0.01);
    CHECK(r.max_density_deviation < 0.05);  // the whole run, start-up included
    CHECK(r.throat_speed > 2 * r.U_peak);
    CHECK(r.recycled > 50);
}

TEST_CASE("SPH at the carotid peak inlet speed from the unrelaxed lattice: the start-up excursion the relaxation "
          "removes",
          "[stability][sph]") {
    const PeakInletRun &relaxed = relaxed_run(), lattice = run_peak_inlet(0);
    CHECK(lattice.max_density_deviation > 3 * relaxed.max_density_deviation);
    CHECK(lattice.max_speed > 3 * relaxed.max_speed);
    CHECK(lattice.settled_density_deviation < 0.05);  // from t = 1.25 ms on it settles either way
}
