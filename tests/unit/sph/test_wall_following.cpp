// SphParameters::follow_wall_displacement: the fluid is confined by the displaced compliant wall, not the rigid
// lumen of the Walls policy.
// Set-up: a channel periodic in x, rigid walls y = +-R (StraightChannelWalls), three layers of mobile wall
// particles anchored on the rigid lattice and all displaced outward by the same delta0 = 2 dx (no springs), the
// fluid lattice filling the distended lumen |y| < R + delta0, i.e. two rows per side beyond the rigid wall.
// Reference (the geometric expectation): the displaced channel is, particle for particle, the rigid channel of
// half-width R + delta0 with its walls at rest. With the option on, every fluid particle near a wall carries the
// offset delta_i = delta0 (every wall neighbour has s_w = delta0), so d_eff = R + delta0 - |y| is its distance to
// the displaced wall, and the accelerations (pressure, Morris term with the wall depth below the displaced surface,
// penalty) and the first step equal those of that wider rigid channel to round-off; a particle 0.2 dx from the
// displaced wall feels the penalty (D/r0)(1 - 0.2 dx/r0)^2 of that distance. With the option off the two rows
// beyond the rigid wall are leak candidates and projected back to d = 1e-3 dx.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "hemo/sph/analytic_walls.hpp"
#include "hemo/sph/particle_lattice.hpp"
#include "hemo/sph/weakly_compressible_sph.hpp"

using namespace hemo::sph;

namespace {

constexpr double dx = 1e-4, R = 10 * dx, L = 20 * dx, rho0 = 1000, delta0 = 2 * dx;
constexpr std::size_t moved = 5;  // a fluid particle of the outermost bottom row, moved 0.3 dx toward the wall

using Channel = WeaklyCompressibleSph<2, double, StraightChannelWalls<double>>;

SphParameters<2, double> parameters(bool follow, double r0) {
    SphParameters<2, double> p;
    p.particle_spacing_m = dx;
    p.h_m = 1.3 * dx;
    p.u_ref_m_s = 0.1;  // c0 = 1 m/s
    p.nu_m2_s = 1e-6;
    p.alpha = 0.05;
    p.wall_penalty_thickness_m = r0;
    p.domain_lo_m = {0.0, -R - 8 * dx};
    p.domain_hi_m = {L, R + 8 * dx};
    p.periodic = {true, false};
    p.wall_spring.depth_m = 1e-3;  // no springs, no damping: the walls feel the fluid only
    p.follow_wall_displacement = follow;
    return p;
}

// half_width: of the rigid walls; shift: the outward displacement of every wall particle from its anchor.
Channel channel(double half_width, double shift, bool follow, double r0) {
    const StraightChannelWalls<double> walls{0.0, half_width};
    const double outer = R + delta0;  // the fluid fills |y| < R + delta0 in every variant
    ParticleSet<2, double> ps(2000);
    fill_lattice<2, double>(ps, {0.0, -outer}, {L, outer}, dx, rho0, ParticleType::fluid, [](auto&) { return true; });
    fill_lattice<2, double>(ps, {0.0, -half_width - 3 * dx}, {L, half_width + 3 * dx}, dx, rho0, ParticleType::wall,
                            [&](const auto& x) { return walls.distance(x[0], x[1]) < 0.0; });
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.type[i] != ParticleType::wall) continue;
        ps.mobile[i] = 1;
        ps.x[1][i] += ps.x[1][i] > 0 ? shift : -shift;  // anchors stay on the rigid lattice
    }
    ps.x[1][moved] -= 0.3 * dx;
    return Channel(parameters(follow, r0), walls, std::move(ps));
}

double max_abs_difference(const ParticleSet<2, double>& a, const ParticleSet<2, double>& b, bool accel) {
    double m = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (a.type[i] != ParticleType::fluid) continue;
        for (int d = 0; d < 2; ++d) m = std::max(m, std::abs(accel ? a.a[d][i] - b.a[d][i] : a.x[d][i] - b.x[d][i]));
    }
    return m;
}

}  // namespace

TEST_CASE("Wall following: the fluid fills a distended lumen as it fills the rigid channel of that width",
          "[unit][sph]") {
    const double r0 = 0.5 * dx;
    auto displaced = channel(R, delta0, true, r0);       // option on
    auto wide = channel(R + delta0, 0.0, false, r0);     // the reference: rigid walls at the displaced position
    auto rigid = channel(R, delta0, false, r0);          // option off
    displaced.initialize();
    wide.initialize();
    rigid.initialize();
    REQUIRE(displaced.particles().type[moved] == ParticleType::fluid);
    REQUIRE(std::abs(displaced.particles().x[1][moved] + R + 1.8 * dx) < 1e-9 * dx);  // 0.2 dx from the wall

    // delta_i = delta0 for the two rows beyond the rigid wall (the displaced inner wall layer 1 and 2 dx away,
    // within the support 2h = 2.6 dx), 0 for the rows inside it (the nearest wall particle 3 dx or more away).
    const auto& q = displaced.particles();
    std::size_t beyond = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
        if (q.type[i] != ParticleType::fluid) continue;
        const double y = std::abs(q.x[1][i]);
        if (y > R) ++beyond;
        if (y > R) CHECK(std::abs(displaced.wall_offset(i) - delta0) < 1e-12 * dx);
        if (y < R) CHECK(displaced.wall_offset(i) == 0.0);
        CHECK(rigid.wall_offset(i) == 0.0);
    }
    CHECK(beyond == 2 * 2 * 20);  // two rows of 20 per side

    // Forces of the initial state: those of the wider rigid channel.
    double a_scale = 0;
    for (std::size_t i = 0; i < q.size(); ++i)
        if (q.type[i] == ParticleType::fluid)
            a_scale = std::max(a_scale, std::hypot(wide.particles().a[0][i], wide.particles().a[1][i]));
    INFO("max |a| of the reference " << a_scale << " m/s^2");
    CHECK(max_abs_difference(displaced.particles(), wide.particles(), true) < 1e-9 * a_scale);

    // The penalty alone (the same system without it): (D/r0)(1 - d/r0)^2 along +y at d = 0.2 dx from the
    // displaced wall; the rigid confinement sees the particle beyond its wall, the full D/r0.
    const double pen_D = displaced.eos().c0_m_s * displaced.eos().c0_m_s;  // strength factor 1
    auto displaced_free = channel(R, delta0, true, 0.0), rigid_free = channel(R, delta0, false, 0.0);
    displaced_free.initialize();
    rigid_free.initialize();
    const double expected = pen_D / r0 * (1 - 0.2 * dx / r0) * (1 - 0.2 * dx / r0);
    const double got = displaced.particles().a[1][moved] - displaced_free.particles().a[1][moved];
    CHECK(got == Approx(expected).epsilon(1e-9));
    CHECK(rigid.particles().a[1][moved] - rigid_free.particles().a[1][moved] == Approx(pen_D / r0).epsilon(1e-9));
    CHECK(std::abs(displaced.particles().a[0][moved] - displaced_free.particles().a[0][moved]) < 1e-9 * expected);

    // One step: no particle beyond the rigid wall is projected with the option on, the motion is the reference's;
    // with it off every one of them is a leak candidate and lands inside the rigid lumen.
    displaced.step();
    wide.step();
    rigid.step();
    CHECK(displaced.leak_candidates() == 0);
    CHECK(wide.leak_candidates() == 0);
    CHECK(max_abs_difference(displaced.particles(), wide.particles(), false) < 1e-9 * dx);
    std::size_t still_beyond = 0;
    for (std::size_t i = 0; i < displaced.particles().size(); ++i)
        still_beyond +=
            displaced.particles().type[i] == ParticleType::fluid && std::abs(displaced.particles().x[1][i]) > R;
    CHECK(still_beyond == beyond);
    CHECK(rigid.leak_candidates() == beyond);
    CHECK(rigid.leaked() == 0);
    for (std::size_t i = 0; i < rigid.particles().size(); ++i)
        if (rigid.particles().type[i] == ParticleType::fluid) CHECK(rigid.particles().wall_distance[i] >= 0.0);
}
