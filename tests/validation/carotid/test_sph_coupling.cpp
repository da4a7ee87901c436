// The Coupler with SPH on the carotid vessel (0.2 mm lattice, particles at 0.4 mm), 40 ms of the shipped pulse.
// References and what is asserted:
//  - Composition (hemo issue 8): no sph block means no particles (has_sph() false, no `sph` summary block), and
//    the LBM fields of a scene with SPH equal those without it bit for bit: the coupling is one-way (the SPH
//    pressure is relaxed toward the LBM's; the LBM does not see the particles), so any difference is a bug.
//  - Particle conservation: the study's prototype lost 20.6% of its particles through the throat; here none may
//    leak and the fluid count may drift by less than 1% (inlet injection balanced by outlet recycling).
//  - Relaxation: after 40 ms with omega falling from 0.5 to 0.1 the SPH pressure (splatted to the grid) follows
//    the LBM pressure only roughly: the mean |p_SPH - p_LBM| over the lumen is 0.40 kPa against a 0.75 kPa range
//    (the SPH, with c0 = 28 m/s and an artificial viscosity alpha h c0 / 8 about 30x blood's, needs its own larger
//    pressure drop to pass the inflow). One snapshot of it moves by about 10% when the LBM fields change by
//    round-off (1e-13), so what is asserted is its mean over the second 20 ms (10 samples): the velocity
//    relaxation brings it below the pressure relaxation alone (277 against 335 Pa; docs/sph-coupling.md). The figures are printed and
//    the gap is a known limitation (docs/limitations.md). The fluid count drift (1.9% in
//    40 ms before the initial relaxation, 0.62% with the pressure relaxation alone, 0.09% with the velocity
//    relaxation) is asserted below 1% with the rest.
//  - Velocity relaxation (sph.velocity_omega, docs/sph-coupling.md, "Velocity relaxation"): the shipped w = 0.03
//    must bring the SPH pressure closer to the LBM's (over 20-40 ms) and the count drift lower than the pressure
//    relaxation alone (w = 0): both runs are this test's own, so the assertion compares the two, not against a
//    stored figure.
//  - Compliance: the wall particles' springs give dA/dP = 2 L s / (n_l k) per unit depth for a uniformly loaded
//    straight vessel (tests/validation/sph/test_compliant_channel.cpp); the pulse compliance measured from the
//    wall's area change against its mean pressure must have that order (the stenosis and the axial pressure
//    gradient make the load non-uniform, so a factor-2 band is asserted, and the value is printed).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "hemo/coupling/simulation.hpp"
#include "hemo/io/case_reader.hpp"
#include "../../support/carotid_coarse_case.hpp"

namespace {

nlohmann::json coarse_sph_case() {
  nlohmann::json c = hemo::test::coarse_carotid_case("carotid_stenosis.json");
  c["sph"] = hemo::test::shipped_sph_block();
  c["sph"].erase("wall_reference_pressure_Pa");  // this test's walls are unloaded at the LBM reference pressure
  c["sph"]["omega_ramp_s"] = 0.02;
  return c;
}

// The SPH pressure splatted to the grid against the LBM's over the lumen: the mean |p_SPH - p_LBM| over the cells
// a particle reaches, and the LBM's pressure range over all fluid cells.
struct GridMismatch {
  double mean_Pa = 0, range_Pa = 0, cells = 0;
};
GridMismatch grid_mismatch(const hemo::Simulation& a) {
  std::vector<double> u_sph, p_sph;
  a.sph_on_grid(u_sph, p_sph);
  const auto p = a.pressure();
  const auto mask = a.mask();
  double diff = 0, count = 0, lo = 1e300, hi = -1e300;
  for (std::size_t n = 0; n < p.size(); ++n) {
    if (!mask[n]) continue;
    lo = std::min(lo, p[n]), hi = std::max(hi, p[n]);
    if (std::isfinite(p_sph[n])) diff += std::abs(p_sph[n] - p[n]), count += 1;
  }
  return {diff / count, hi - lo, count};
}

}  // namespace

TEST_CASE("Coupler: SPH on the carotid vessel conserves particles, follows the LBM pressure, leaves the LBM alone",
          "[validation][carotid]") {
  const nlohmann::json with = coarse_sph_case();
  nlohmann::json without = with;
  without.erase("sph");
  hemo::Simulation a(hemo::io::read_case(with, "with_sph.json"));
  hemo::Simulation b(hemo::io::read_case(without, "without_sph.json"));
  REQUIRE(a.has_sph());
  REQUIRE_FALSE(b.has_sph());
  const long steps = 5000;  // 40 ms
  double mean_late = 0;  // the mismatch over the second 20 ms, sampled every 250 steps (2 ms)
  for (long k = 1; k <= steps; ++k) {
    a.step();
    b.step();
    if (k > steps / 2 && k % 250 == 0) mean_late += grid_mismatch(a).mean_Pa / 10;
  }
  REQUIRE(a.check_health().empty());
  REQUIRE(a.velocity() == b.velocity());
  REQUIRE(a.pressure() == b.pressure());
  CHECK(b.summary("completed", 0.0).count("sph") == 0);

  const auto s = a.sph_summary();
  const auto mask = a.mask();
  const GridMismatch g = grid_mismatch(a);
  const double range = g.range_Pa, mean_diff = g.mean_Pa, count = g.cells;
  const double C = s["compliance_pulse_m3_Pa"], C_law = s["compliance_spring_law_m3_Pa"];
  std::printf("[carotid sph 0.2/0.4 mm] fluid %zu -> %zu (drift %.4f), leaked %zu, recycled %zu, substeps %.2f "
              "(max %ld), mean |p_sph - p_lbm| %.1f Pa against a range of %.1f Pa over %.0f cells, C_pulse %.3e "
              "C_spring_law %.3e m^3/Pa, max wall displacement %.3e m\n",
              s["particles_initial"].get<std::size_t>(), s["particles_final"].get<std::size_t>(),
              s["count_drift"].get<double>(), s["particles_leaked"].get<std::size_t>(),
              s["particles_recycled"].get<std::size_t>(), s["substeps_mean"].get<double>(),
              s["substeps_max"].get<long>(), mean_diff, range, count, C, C_law,
              s["max_wall_displacement_m"].get<double>());
  CHECK(s["particles_leaked"].get<std::size_t>() == 0);
  CHECK(std::abs(s["count_drift"].get<double>()) < 0.01);
  CHECK(s["particles_recycled"].get<std::size_t>() > 0);
  CHECK(count > 0.8 * std::count(mask.begin(), mask.end(), 1));
  CHECK(C > 0.5 * C_law);
  CHECK(C < 2.0 * C_law);

  // The shipped velocity relaxation against the pressure relaxation alone (velocity_omega 0): measured 397 against
  // 450 Pa of grid mismatch and a drift of 0.09% against 0.62% (docs/sph-coupling.md, "Velocity relaxation").
  REQUIRE(s["velocity_omega"].get<double>() > 0);
  nlohmann::json pressure_only = coarse_sph_case();
  pressure_only["sph"]["velocity_omega"] = 0.0;
  hemo::Simulation c(hemo::io::read_case(pressure_only, "pressure_only.json"));
  double mean_late_c = 0;
  for (long k = 1; k <= steps; ++k) {
    c.step();
    if (k > steps / 2 && k % 250 == 0) mean_late_c += grid_mismatch(c).mean_Pa / 10;
  }

  REQUIRE(c.check_health().empty());
  const auto sc = c.sph_summary();
  const GridMismatch gc = grid_mismatch(c);
  std::printf("[carotid sph 0.2/0.4 mm] pressure relaxation only: drift %.4f, mean |p_sph - p_lbm| %.1f Pa; over "
              "20-40 ms %.1f Pa against %.1f Pa with the velocity relaxation\n",
              sc["count_drift"].get<double>(), gc.mean_Pa, mean_late_c, mean_late);
  CHECK(mean_late < mean_late_c);
  CHECK(std::abs(s["count_drift"].get<double>()) < std::abs(sc["count_drift"].get<double>()));
}
