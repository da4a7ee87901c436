// The LBM collide-stream's OpenMP team (lbm.threads; coupling/lattice_coupler_step.cpp): fixed by the case or
// chosen by measurement between one thread and the run's (coupling/team_size_tuner.hpp). Reference: the run on one
// thread. The team sets the wall time only: each cell's update reads and writes its own populations and the kernel
// has no reduction, so every team size, and a team that changes during the run, gives the same bits.
#include <catch2/catch.hpp>

#include <omp.h>

#include <string>

#include "hemo/coupling/simulation.hpp"
#include "hemo/io/case_reader.hpp"

namespace {

// A 50% stenosis of Carreau-Yasuda blood (per-cell tau, Bouzidi walls) behind a pulsatile inlet, 240 x 80 cells:
// above the kernel's parallel threshold (16384 cells), so a team of two really splits the rows.
nlohmann::json stenosis(int lbm_threads) {
  auto c = nlohmann::json::parse(R"({
    "name": "lbm_team",
    "geometry": {"type": "stenosis", "length_m": 0.024, "height_m": 0.008, "lumen_diameter_m": 0.007,
                 "severity_percent": 50, "sigma_m": 0.002, "dx_m": 1e-4},
    "fluid": {"density_kg_m3": 1060, "viscosity": {"preset": "carreau_yasuda_boyd_2007"}},
    "lbm": {"collision": "trt", "walls": "bouzidi", "dt_s": 2e-5},
    "boundaries": {
      "left": {"type": "velocity_inlet", "profile": "parabolic",
               "waveform": {"type": "sinusoid", "mean_m_s": 0.1, "amplitude_m_s": 0.05, "frequency_Hz": 50.0}},
      "right": {"type": "pressure_outlet", "pressure_Pa": 0},
      "bottom": {"type": "wall"}, "top": {"type": "wall"}
    },
    "run": {"steps": 600}
  })");
  c["lbm"]["threads"] = lbm_threads;
  return c;
}

struct Ran {
  std::vector<double> velocity, pressure;
  hemo::TeamRecord team;
};

Ran run_steps(int lbm_threads, long steps) {
  hemo::Simulation sim(hemo::io::read_case(stenosis(lbm_threads), "lbm_team.json"));
  for (long n = 0; n < steps; ++n) sim.step();
  return {sim.velocity(), sim.pressure(), sim.coupler().lbm_team()};
}

}  // namespace

TEST_CASE("The LBM team chosen by measurement gives the one-thread run's bits, and reports its choice",
          "[unit][coupling]") {
  const int before = omp_get_max_threads();
  omp_set_num_threads(2);  // a run of two threads, also on a one-core machine
  const long steps = 600;  // the tuner settles 50 steps, measures 50, tries the other size for up to 50
  const Ran one = run_steps(1, steps), two = run_steps(2, steps), tuned = run_steps(0, steps);
  omp_set_num_threads(before);

  CHECK_FALSE(one.team.measured);
  CHECK(one.team.threads == 1);
  CHECK(one.team.share_on_max == 0.0);
  CHECK(two.team.threads == 2);
  CHECK(two.team.share_on_max == 1.0);
  CHECK(tuned.team.measured);
  CHECK(tuned.team.max_threads == 2);
  CHECK(tuned.team.measurements >= 1);  // a trial on two threads ran: both sizes stepped this lattice
  CHECK(tuned.team.share_on_max > 0.0);

  REQUIRE(one.velocity.size() == 2 * 240 * 80);
  CHECK(two.velocity == one.velocity);
  CHECK(two.pressure == one.pressure);
  CHECK(tuned.velocity == one.velocity);
  CHECK(tuned.pressure == one.pressure);
}

TEST_CASE("lbm.threads below zero is refused in one line naming the key", "[unit][coupling]") {
  auto c = stenosis(-1);
  REQUIRE_THROWS_WITH(hemo::io::read_case(c, "lbm_team.json"),
                      Catch::Matchers::Contains("/lbm/threads") && Catch::Matchers::Contains(">= 0"));
}
