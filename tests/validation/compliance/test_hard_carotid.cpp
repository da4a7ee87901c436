// Hard case: the compliant carotid (cases/carotid_stenosis_compliant.json) at four times its distensibility, over a
// whole cardiac cycle, at 0.2 mm (tests/support/carotid_coarse_case.hpp: the same vessel from the parametric
// generator, dt doubled).
// Reference: the wall law. A free wall of the lumen W = 4 mm under a transmural pressure p moves out by
// xi = p D_s W / 2, so the lumen widens by D_s p: with D_s = 8e-5 1/Pa and the systolic outlet pressure about
// 125 mmHg against walls unloaded at 82.5 mmHg (11 kPa, the SPH cases' wall reference, just below the diastolic
// pressure: the vessel imaged in diastole), D_s p ~ 0.45, about +40% at systole where the wall is free.
// Setup: as shipped but compliant_wall {distensibility_1_Pa 8e-5, unloaded_pressure_Pa 11000, band_m 2 mm (the
// wall may move by 1.4 mm each way)}.
// Asserted: the cycle completes (the guard found nothing non-finite, no Mach or density excursion); the lumen's
// area grows by more than a quarter and less than D_s (p_max - p_w), the free wall's bound, over the cycle; the
// walls never closed the lumen nor left their band; the mass ledger closes to 1e-6 of the throughput.
// Unloaded at the mean pressure (93 mmHg) instead, the throat is sucked inward in diastole until the walls would
// close the lumen, and the run stops there with where (docs/compliance.md; the diagnosis itself is asserted on the
// channel, test_compliant_channel.cpp). With the shipped case's plaque (ten times stiffer over the stenosed stretch)
// the same walls unloaded at the mean pressure complete the cycle: asserted as above, and the throat's walls move
// inward by less than 0.1 mm (of the 0.5 mm to the axis; without the plaque they reached 0.405 mm at t = 0.656 s).
#include <catch2/catch.hpp>

#include <cstdio>

#include "../../support/carotid_coarse_case.hpp"
#include "hemo/coupling/simulation.hpp"
#include "hemo/io/case_reader.hpp"
#include "hemo/physical_constants.hpp"

namespace {

hemo::RunResult run_hard(double unloaded_Pa, bool plaque = false) {
  nlohmann::json c = hemo::test::coarse_carotid_case("carotid_stenosis_compliant.json");
  c["compliant_wall"] = {{"distensibility_1_Pa", 8e-5}, {"unloaded_pressure_Pa", unloaded_Pa}, {"band_m", 2e-3}};
  if (plaque)  // the shipped case's: the stenosed stretch, where the lumen is narrowed by more than 10%
    c["compliant_wall"]["plaque"] = {{"x_min_m", 0.0188}, {"x_max_m", 0.0282}, {"stiffness_factor", 10}};
  hemo::RunOptions opt;
  opt.quiet = true;
  opt.write_outputs = false;
  return hemo::run(hemo::io::read_case(c, "carotid_hard.json"), opt);
}

// What the asserts read from a hard run's summary: the area's growth over the rest area, the free-wall bound
// D_s (p_max - p_w), the throat's range [m] and the mass ledger's residual over the throughput; printed in one line.
struct HardFigures {
  double grow, bound, throat_min, throat_max, ledger;
};

HardFigures figures(const nlohmann::json& s, double unloaded_Pa, const char* label) {
  const auto& w = s["compliant_wall"];
  const double p_max = s["windkessel"][0]["pressure_max_mmHg"].get<double>() * hemo::units::mmHg_Pa;
  const HardFigures f{w["area"]["max_m2"].get<double>() / w["area"]["rest_m2"].get<double>() - 1,
                      8e-5 * (p_max - unloaded_Pa), w["throat"]["min_m"], w["throat"]["max_m"],
                      s["mass"]["balance_residual_of_throughput"]};
  std::printf("%s: area %+.1f%% at most (free-wall bound %+.1f%%), walls %.3f to %.3f mm, throat %.3f to %.3f mm, "
              "jet %.2f m/s, outlet %.1f-%.1f mmHg, mass ledger %.1e, %.1f s\n",
              label, 100 * f.grow, 100 * f.bound, 1e3 * w["displacement_m"]["min"].get<double>(),
              1e3 * w["displacement_m"]["max"].get<double>(), 1e3 * f.throat_min, 1e3 * f.throat_max,
              s["velocity"]["max_m_s"].get<double>(), s["windkessel"][0]["pressure_min_mmHg"].get<double>(),
              s["windkessel"][0]["pressure_max_mmHg"].get<double>(), f.ledger, s["wall_time_s"].get<double>());
  return f;
}

}  // namespace

TEST_CASE("Carotid at four times the distensibility, 0.2 mm: a whole cycle completes, the lumen grows by about 40%",
          "[compliance][carotid]") {
  const double unloaded = 11000;
  const auto r = run_hard(unloaded);
  const auto& s = r.summary;
  INFO(r.message);
  REQUIRE(s["status"] == "completed");
  const HardFigures f = figures(s, unloaded, "hard carotid, 0.2 mm");
  CHECK(f.grow > 0.25);
  CHECK(f.grow < f.bound);
  CHECK_FALSE(s["compliant_wall"].contains("failure"));
  CHECK(std::abs(f.ledger) < 1e-6);
}

TEST_CASE("Carotid at four times the distensibility unloaded at the mean pressure: with a stiffer plaque the throat "
          "stays open for the whole cycle", "[compliance][carotid]") {
  const double unloaded = 93 * hemo::units::mmHg_Pa;
  const auto r = run_hard(unloaded, true);
  const auto& s = r.summary;
  INFO(r.message);
  REQUIRE(s["status"] == "completed");
  const HardFigures f = figures(s, unloaded, "hard carotid with a plaque, unloaded at 93 mmHg, 0.2 mm");
  const auto& w = s["compliant_wall"];
  CHECK_FALSE(w.contains("failure"));
  CHECK(w["plaque"]["particles"].get<long>() > 0);
  CHECK(f.throat_min > -1e-4);
  CHECK(f.grow > 0.1);
  CHECK(f.grow < f.bound);
  CHECK(std::abs(f.ledger) < 1e-6);
}
