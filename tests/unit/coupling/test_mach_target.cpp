// lbm.mach_target: the time step taken from the lattice Mach number of the fastest flow the geometry implies
// (coupling/simulation.cpp, derive()'s estimate: the inlet peak x the parabolic profile's 1.5 x the 2D continuity
// ratio D / d_min through the throat). Reference: Ma = u dt / (dx c_s), c_s = 1 / sqrt(3) in lattice units, so
// dt = Ma dx / (sqrt(3) u) and tau = 1/2 + 3 nu dt / dx^2.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "hemo/coupling/simulation.hpp"
#include "hemo/io/case_reader.hpp"

namespace {

nlohmann::json stenosis_case(double severity_percent) {
  auto c = nlohmann::json::parse(R"({
    "name": "mach",
    "geometry": {"type": "stenosis", "length_m": 0.006, "height_m": 0.0024, "lumen_diameter_m": 0.002,
                 "sigma_m": 0.001, "dx_m": 1e-4},
    "fluid": {"density_kg_m3": 1060, "viscosity": {"model": "newtonian", "mu_Pa_s": 0.0035}},
    "lbm": {"collision": "trt", "mach_target": 0.05},
    "boundaries": {
      "left": {"type": "velocity_inlet", "profile": "parabolic", "mean_velocity_m_s": 0.1},
      "right": {"type": "pressure_outlet", "pressure_Pa": 0.0},
      "bottom": {"type": "wall"}, "top": {"type": "wall"}
    },
    "run": {"steps": 10}
  })");
  c["geometry"]["severity_percent"] = severity_percent;
  return c;
}

}  // namespace

TEST_CASE("mach_target sets dt from the jet the stenosis implies", "[unit][coupling]") {
  for (const double severity : {25.0, 50.0, 75.0}) {
    INFO("severity " << severity << "%");
    const hemo::Simulation sim(hemo::io::read_case(stenosis_case(severity), "mach.json"));
    const auto& d = sim.parameters();
    // The estimate the time step was taken from is the target, to rounding.
    CHECK(d.mach_estimate == Approx(0.05).epsilon(1e-12));
    const double u = d.peak_velocity_estimate_m_s;
    CHECK(d.dt_s == Approx(0.05 * 1e-4 / (std::sqrt(3.0) * u)).epsilon(1e-12));
    CHECK(d.tau == Approx(0.5 + 3.0 * (0.0035 / 1060) * d.dt_s / (1e-4 * 1e-4)).epsilon(1e-12));
    // The continuity ratio of the lattice: the inlet's fluid cells over the narrowest column's.
    const auto mask = sim.mask();
    const int nx = d.nx, ny = d.ny;
    int inlet = 0, narrowest = ny;
    for (int j = 0; j < ny; ++j) inlet += mask[std::size_t(j * nx)];
    for (int i = 0; i < nx; ++i) {
      int column = 0;
      for (int j = 0; j < ny; ++j) column += mask[std::size_t(j * nx + i)];
      narrowest = std::min(narrowest, column);
    }
    CHECK(u == Approx(0.1 * 1.5 * double(inlet) / double(narrowest)).epsilon(1e-12));
  }
  // A severer stenosis, a faster jet, a smaller time step at the same target.
  const hemo::Simulation mild(hemo::io::read_case(stenosis_case(25), "mach.json"));
  const hemo::Simulation severe(hemo::io::read_case(stenosis_case(75), "mach.json"));
  CHECK(severe.parameters().dt_s < 0.5 * mild.parameters().dt_s);
}

TEST_CASE("mach_target is refused with tau, at or above mach_limit, and without a flow", "[unit][coupling]") {
  auto both = stenosis_case(50);
  both["lbm"]["tau"] = 0.8;
  CHECK_THROWS_WITH(hemo::io::read_case(both, "mach.json"),
                    "mach.json: /lbm/mach_target: give exactly one of tau, dt_s and mach_target");
  auto fast = stenosis_case(50);
  fast["lbm"]["mach_target"] = 0.2;
  fast["run"]["mach_limit"] = 0.15;
  CHECK_THROWS_WITH(hemo::io::read_case(fast, "mach.json"),
                    Catch::Contains("/lbm/mach_target: 0.2 is not below /run/mach_limit = 0.15"));
  auto still = nlohmann::json::parse(R"({
    "name": "still",
    "geometry": {"type": "channel", "length_m": 1e-3, "width_m": 1e-3, "dx_m": 1e-4},
    "fluid": {"density_kg_m3": 1060, "viscosity": {"model": "newtonian", "mu_Pa_s": 0.0035}},
    "lbm": {"mach_target": 0.05},
    "run": {"steps": 10}
  })");
  CHECK_THROWS_WITH(hemo::Simulation(hemo::io::read_case(still, "still.json")),
                    Catch::Contains("/lbm/mach_target: the case drives no flow to take the velocity from"));
}
