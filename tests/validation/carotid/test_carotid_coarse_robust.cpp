// The coarse carotid case (tests/support/carotid_coarse_case.hpp) must not sit on the edge of stability: a
// last-digit change of its input may move the jet's vortices (the jet is unsteady, so its peak moves by a few
// per cent) but must not decide whether the cycle completes.
// Measured without the outlet sponge (0.2 mm, study RCR, one cycle, double, 1 thread): inlet amplitude 0.35 ->
// 0.3499999 m/s diverged at t = 0.236 s (NaN; the outlet column had reversed flow down to -2.8 m/s first), and
// Smagorinsky C 0.1 -> 0.0999999 at t = 0.284 s (Mach 0.40 at the outlet cell (249, 25)); the unperturbed case
// diverged the same way (t = 0.312 s, outlet cell (249, 35)) once the kernel's rounding changed. With the sponge
// every variant tried completed: 8 last-digit inputs (dt, amplitude, C, initial pressure) and 4 larger ones
// (amplitude +-0.01 m/s, dt 7.9e-6 and 8.1e-6 s), each with two builds (the kernel before and after the
// relaxation-time patch), and the calibrated case's 11 likewise.
// What is asserted, for the two inputs that diverged before:
//  - the cycle completes;
//  - the quantities the cycle integrates agree with the unperturbed run: the Windkessel's final pressure and the
//    mean outlet flow are set by the prescribed inflow and R, C (mass balance), not by where a vortex is, so a
//    change of 1e-7 in one input (3e-7 and 1e-6 relative) may move them only by the vortices' passage through
//    the outlet (measured spread over the 16 last-digit runs: 1.1e-4 of the mean flow, 2.5e-5 of the final
//    pressure): 1e-3 asserted;
//  - the jet still carries continuity's amplification (> 0.9 x D / d_min, as test_carotid_coarse.cpp asserts).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "hemo/coupling/simulation.hpp"
#include "hemo/io/case_reader.hpp"
#include "../../support/carotid_coarse_case.hpp"

namespace {

nlohmann::json run_summary(const nlohmann::json& c) {
  const hemo::Scene scene = hemo::io::read_case(c, "carotid_coarse_robust.json");
  hemo::RunOptions opt;
  opt.quiet = true;
  opt.write_outputs = false;
  return hemo::run(scene, opt).summary;
}

}  // namespace

TEST_CASE("Carotid 75% stenosis, study RCR, 0.2 mm: a last-digit change of the input does not decide stability",
          "[validation][carotid]") {
  nlohmann::json base = hemo::test::coarse_carotid_case("carotid_stenosis.json");
  base.erase("sph");
  const nlohmann::json ref = run_summary(base);
  REQUIRE(ref["status"] == "completed");
  const auto& wr = ref["windkessel"][0];
  const double p_ref = wr["pressure_mmHg"], q_ref = wr["flow_mean_m3_s"];

  // The measured inputs exactly (the shipped case's 0.35 m/s and C = 0.1, each 1e-7 lower).
  REQUIRE(base["boundaries"]["left"]["waveform"]["amplitude_m_s"].get<double>() == 0.35);
  REQUIRE(base["lbm"]["smagorinsky_constant"].get<double>() == 0.1);
  nlohmann::json amplitude = base, smagorinsky = base;
  amplitude["boundaries"]["left"]["waveform"]["amplitude_m_s"] = 0.3499999;
  smagorinsky["lbm"]["smagorinsky_constant"] = 0.0999999;
  const std::pair<const char*, const nlohmann::json*> variants[] = {{"amplitude - 1e-7 m/s", &amplitude},
                                                                    {"Smagorinsky C - 1e-7", &smagorinsky}};
  for (const auto& [label, c] : variants) {
    INFO(label);
    const nlohmann::json s = run_summary(*c);
    const std::string status = s["status"];
    INFO("status " << status << (s.contains("diagnosis") ? ": " + s["diagnosis"].get<std::string>() : ""));
    REQUIRE(status == "completed");
    const auto& w = s["windkessel"][0];
    const double p = w["pressure_mmHg"], q = w["flow_mean_m3_s"];
    std::printf("[carotid 0.2 mm, %s] jet %.3f m/s (unperturbed %.3f), P_out %.4f mmHg (%.4f), Q_out %.5e m^3/s "
                "(%.5e)\n", label, s["velocity"]["max_m_s"].get<double>(), ref["velocity"]["max_m_s"].get<double>(),
                p, p_ref, q, q_ref);
    CHECK(std::abs(p - p_ref) < 1e-3 * p_ref);
    CHECK(std::abs(q - q_ref) < 1e-3 * q_ref);
    CHECK(s["velocity"]["amplification"].get<double>() > 0.9 * s["velocity"]["continuity_ratio"].get<double>());
  }
}
