// The background pressure and the initial particle relaxation of WeaklyCompressibleSph (hemo issues 6 and 8).
// Background pressure p_b (SphParameters::background_pressure_Pa): the momentum equation uses P + p_b, which
//   (i) exerts no force on a particle of a full, even neighbourhood: on a periodic square lattice every pair term
//       has its mirror image, so the accelerations vanish to round-off whatever p_b;
//   (ii) pushes a particle displaced toward a neighbour back (the anti-clumping that cures the tensile
//       instability, Swegle, Hicks & Attaway 1995);
//   (iii) leaves the load of compliant walls unchanged: they carry the transmural P alone (p_b acts on both faces).
// Relaxation (relax_initial_state): the lattice fill next to a curved wall leaves fluid particles inside the
//   penalty layer; the overdamped steps move them out, keep every particle (mass) and reset the clock.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "hemo/sph/analytic_walls.hpp"
#include "hemo/sph/particle_lattice.hpp"
#include "hemo/sph/weakly_compressible_sph.hpp"
#include "sph_stenosis_channel.hpp"

using namespace hemo::sph;

namespace {

constexpr double dx = SphStenosisChannel::dx, rho0 = SphStenosisChannel::rho0;

// The test channel's fluid (blood-like, dx = 0.1 mm, h = 1.3 dx, alpha = 0.05) in a periodic 20 x 20 dx box, no
// walls or buffers, c0 = 10 m/s.
SphParameters<2, double> box_parameters(double p_b) {
    SphParameters<2, double> p = SphStenosisChannel::parameters(1.0);
    p.inlet_outlet = false;
    p.wall_penalty_thickness_m = 0;
    p.background_pressure_Pa = p_b;
    p.domain_lo_m = {0.0, 0.0};
    p.domain_hi_m = {20 * dx, 20 * dx};
    p.periodic = {true, true};
    return p;
}

// A periodic 20 x 20 lattice of fluid particles, particle `moved` shifted by `shift` along x.
WeaklyCompressibleSph<2, double, NoWalls<double>> periodic_box(double p_b, std::size_t moved, double shift) {
    ParticleSet<2, double> ps(400);
    fill_lattice<2, double>(ps, {0.0, 0.0}, {20 * dx, 20 * dx}, dx, rho0, ParticleType::fluid, [](auto&) { return true; });
    ps.x[0][moved] += shift;
    WeaklyCompressibleSph<2, double, NoWalls<double>> sph(box_parameters(p_b), NoWalls<double>{}, std::move(ps));
    sph.initialize();
    return sph;
}

double max_acceleration(const ParticleSet<2, double>& q) {
    double a = 0;
    for (std::size_t i = 0; i < q.size(); ++i) a = std::max(a, std::hypot(q.a[0][i], q.a[1][i]));
    return a;
}

}  // namespace

TEST_CASE("Background pressure: no force on a uniform lattice, a restoring force on a displaced particle",
          "[unit][sph]") {
    const double p_b = 5e4;  // 0.37 B at c0 = 10 m/s
    // (i) The pressure scale of the pair terms is p_b / (rho0 dx) ~ 5e5 m/s^2; the lattice sums cancel to round-off.
    const auto uniform = periodic_box(p_b, 0, 0.0);
    CHECK(max_acceleration(uniform.particles()) < 1e-9 * p_b / (rho0 * dx));
    // (ii) A particle moved 0.2 dx toward its right neighbour is pushed back (a_x < 0), more strongly with p_b.
    const std::size_t centre = 10 * 20 + 10;
    const auto plain = periodic_box(0.0, centre, 0.2 * dx), backed = periodic_box(p_b, centre, 0.2 * dx);
    const double a0 = plain.particles().a[0][centre], a1 = backed.particles().a[0][centre];
    CHECK(a1 < 0.0);
    CHECK(a1 < a0);
}

TEST_CASE("Background pressure: compliant walls carry the transmural pressure alone", "[unit][sph]") {
    // A straight channel of half-width 1 mm with three layers of compliant wall particles; the fluid pressure is set
    // to 1 kPa (continuity density, so it persists through initialize()). The fluid load on each wall particle must
    // not depend on p_b.
    auto wall_forces = [](double p_b) {
        const double R = 1e-3;
        SphParameters<2, double> p = box_parameters(p_b);
        p.density_mode = DensityMode::continuity;
        p.domain_lo_m = {0.0, -R - 4 * dx};
        p.domain_hi_m = {20 * dx, R + 4 * dx};
        p.periodic = {true, false};
        p.wall_spring.stiffness_N_m2 = 3333;
        p.wall_spring.damping_N_s_m2 = 1.5;
        p.wall_spring.surface_length_m = dx / 3;
        p.wall_spring.depth_m = 3e-3;
        const StraightChannelWalls<double> walls{0.0, R};
        ParticleSet<2, double> ps(1200);
        fill_lattice<2, double>(ps, {0.0, -R}, {20 * dx, R}, dx, rho0, ParticleType::fluid, [](auto&) { return true; });
        fill_lattice<2, double>(ps, {0.0, -R - 3 * dx}, {20 * dx, R + 3 * dx}, dx, rho0, ParticleType::wall,
                                [&](const auto& x) { return walls.distance(x[0], x[1]) < 0.0; });
        for (std::size_t i = 0; i < ps.size(); ++i) ps.mobile[i] = ps.type[i] == ParticleType::wall;
        WeaklyCompressibleSph<2, double, StraightChannelWalls<double>> sph(p, walls, std::move(ps));
        sph.initialize();
        sph.relax_pressure_toward([](double, double) { return 1000.0; }, 1.0);
        sph.initialize();
        return sph.particles();
    };
    const auto q0 = wall_forces(0.0), q1 = wall_forces(2e4);
    double load = 0, diff = 0;
    for (std::size_t i = 0; i < q0.size(); ++i) {
        if (q0.type[i] != ParticleType::wall) continue;
        load = std::max(load, std::abs(q0.wall_force[1][i]));
        diff = std::max(diff, std::hypot(q1.wall_force[0][i] - q0.wall_force[0][i],
                                         q1.wall_force[1][i] - q0.wall_force[1][i]));
    }
    // The first layer carries about P dx / 3 per unit depth ~ 0.03 N/m; p_b = 20 P changes it only by round-off.
    CHECK(load > 1e-3);
    CHECK(diff < 1e-9 * load);
}

TEST_CASE("Initial relaxation moves fluid out of the penalty layer, keeps every particle and resets the clock",
          "[unit][sph]") {
    // The 75% Gaussian stenosis of the SPH stress test (half-width 1 mm, sigma 1 mm, 8 mm long), fluid and three
    // fixed wall layers on one 0.1 mm lattice, penalty layer r0 = 0.5 dx.
    const double R = 1e-3, Lx = 8e-3;
    SphParameters<2, double> p = box_parameters(0.0);
    p.u_ref_m_s = 3.0;
    p.wall_penalty_thickness_m = 0.5 * dx;
    p.domain_lo_m = {-dx, -R - 4 * dx};
    p.domain_hi_m = {Lx + dx, R + 4 * dx};
    p.periodic = {false, false};
    const GaussianStenosisWalls<double> walls(0.0, R, 0.75, Lx / 2, R);
    ParticleSet<2, double> ps(3000);
    fill_lattice<2, double>(ps, {0.0, -R}, {Lx, R}, dx, rho0, ParticleType::fluid,
                            [&](const auto& x) { return walls.distance(x[0], x[1]) > 0.0; });
    fill_lattice<2, double>(ps, {0.0, -R - 3 * dx}, {Lx, R + 3 * dx}, dx, rho0, ParticleType::wall, [&](const auto& x) {
        const double d = walls.distance(x[0], x[1]);
        return d < 0.0 && d >= -3 * dx;
    });
    WeaklyCompressibleSph<2, double, GaussianStenosisWalls<double>> sph(p, walls, std::move(ps));
    sph.initialize();
    auto in_penalty_layer = [&] {
        std::size_t n = 0;
        const auto& q = sph.particles();
        for (std::size_t i = 0; i < q.size(); ++i)
            n += q.type[i] == ParticleType::fluid && q.wall_distance[i] < 0.25 * dx;
        return n;
    };
    const std::size_t fluid = sph.particles().count(ParticleType::fluid), walls_n = sph.particles().count(ParticleType::wall);
    const std::size_t close_before = in_penalty_layer();
    const double a_before = max_acceleration(sph.particles());
    sph.relax_initial_state(200);
    const std::size_t close_after = in_penalty_layer();
    const double a_after = max_acceleration(sph.particles());
    INFO("fluid within 0.25 dx of the wall: " << close_before << " -> " << close_after << "; max |a| " << a_before
                                              << " -> " << a_after << " m/s^2");
    CHECK(close_before > 0);
    CHECK(close_after < close_before / 4);
    CHECK(a_after < a_before / 10);
    CHECK(sph.particles().count(ParticleType::fluid) == fluid);
    CHECK(sph.particles().count(ParticleType::wall) == walls_n);
    CHECK(sph.summary().particles_leaked == 0);
    CHECK(sph.time_s() == 0.0);
    CHECK(sph.steps() == 0);
    CHECK(sph.summary().particles_initial == fluid);
}

TEST_CASE("Velocity relaxation moves fluid velocities toward the given field, only where it is known",
          "[unit][sph]") {
    // v_i <- (1 - w) v_i + w u(x_i) (the Coupler's sph.velocity_omega): on a periodic box at rest, a shear field
    // u = (U y / L, -U x / L) known on the left half only; wall particles are never touched.
    ParticleSet<2, double> ps(410);
    fill_lattice<2, double>(ps, {0.0, 0.0}, {20 * dx, 20 * dx}, dx, rho0, ParticleType::fluid, [](auto&) { return true; });
    fill_lattice<2, double>(ps, {0.5 * dx, 0.5 * dx}, {2.5 * dx, 5.5 * dx}, dx, rho0, ParticleType::wall,
                            [](auto&) { return true; });
    WeaklyCompressibleSph<2, double, NoWalls<double>> sph(box_parameters(0.0), NoWalls<double>{}, std::move(ps));
    sph.initialize();
    const double U = 0.4, L = 20 * dx, w = 0.25;
    const auto field = [&](double x, double y, double* u) {
        if (x >= 0.5 * L) return false;
        u[0] = U * y / L, u[1] = -U * x / L;
        return true;
    };
    sph.relax_velocity_toward(field, w);
    sph.relax_velocity_toward(field, w);
    const auto& q = sph.particles();
    std::size_t fluid_left = 0, walls = 0;
    double worst = 0, untouched = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
        const double x = q.x[0][i], y = q.x[1][i];
        if (q.type[i] != ParticleType::fluid || x >= 0.5 * L) {
            untouched = std::max({untouched, std::abs(q.v[0][i]), std::abs(q.v[1][i])});
            walls += q.type[i] == ParticleType::wall;
            continue;
        }
        // Twice from rest: v = (1 - (1 - w)^2) u = 0.4375 u.
        const double f = 1 - (1 - w) * (1 - w);
        worst = std::max({worst, std::abs(q.v[0][i] - f * U * y / L), std::abs(q.v[1][i] + f * U * x / L)});
        ++fluid_left;
    }
    CHECK(walls == 10);
    CHECK(fluid_left == 200);
    CHECK(worst < 1e-15);
    CHECK(untouched == 0.0);
    CHECK_THROWS_AS(sph.relax_velocity_toward(field, 1.5), std::invalid_argument);
}
