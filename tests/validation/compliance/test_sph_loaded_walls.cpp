// Compliant walls loaded through the SPH fluid (compliant_wall.load sph_fluid, the study's chain LBM -> SPH fluid ->
// SPH wall particles -> lattice walls), beside the walls loaded directly by the LBM pressure.
// Reference: the wall law at rest. A wall particle at rest carries its transmural load with its spring, so the
// free wall of a straight lumen of width W under a uniform transmural pressure p moves out by xi = p / K0 with
// K0 = 2 / (D_s W) (sph/pressure_loaded_wall.hpp; the spring law k = 2 s / (n_l D_s W) of each of the SPH wall's
// n_l layers sums to the same, src/coupling/sph_coupling.hpp).
// Setup: a straight lumen W = 4 mm (40 cells) in a 6 mm high, 20 mm long domain, a test fluid of 1000 kg/m^3 and
// mu = 0.02 Pa s, a parabolic inlet of 2 cm/s (Re 4) and a pressure outlet at 0, TRT (tau 0.62), Bouzidi walls,
// D_s = 2e-5 1/Pa, walls unloaded at -3 kPa: a transmural pressure of about 3 kPa, xi = 0.12 mm (1.2 dx). SPH:
// spacing 0.4 mm (10 particles across), 3 wall layers, c0 = 5 m/s (P / (rho c0^2) = 0.12). 0.3 s, in which the
// lumen's quarter-wave ringing (about 30 Hz) has decayed.
// Asserted:
//  - LBM pressure: the free wall's mean displacement is its mean load / K0 within 2% (the static answer is exact).
//  - SPH fluid: the lattice's walls take the SPH walls' displacement (the free particles' mean against the mean
//    outward displacement of the SPH wall particles, all layers, over the same stretch: within 2%), and the SPH
//    wall moves outward by 0.5 to 1.1 of its spring law: a bound, not the law. Measured (docs/compliance.md):
//    0.68, the SPH wall's own static compliance (the SPH's summary: 2.99e-12 against its spring law's 4.50e-12
//    m^3/Pa); on the carotid its pulse compliance is 0.85 of the law (docs/sph-coupling.md).
//  - Both: the lattice's lumen width at mid-length is W + 2 xi within one cell (the lattice took the displacement),
//    and the mass ledger closes to 1e-6 of the throughput (tests/support/mass_ledger.hpp); SPH: no particle
//    leaked, and the SPH fluid is held at the displaced wall.
//  - With the walls held fixed the SPH-loaded run is the one-way run (the sph block alone, following its walls)
//    bit for bit.
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "hemo/coupling/simulation.hpp"
#include "hemo/io/case_reader.hpp"
#include "hemo/sph/particle_set.hpp"
#include "mass_ledger.hpp"

namespace {

constexpr double dx = 1e-4, width = 4e-3, distensibility = 2e-5, unloaded = -3000.0;

nlohmann::json channel(const std::string& load) {
  nlohmann::json c = {
      {"name", "inflated_channel_" + load},
      {"geometry", {{"type", "stenosis"}, {"length_m", 0.02}, {"height_m", 6e-3}, {"dx_m", dx},
                    {"lumen_diameter_m", width}, {"severity_percent", 0}, {"sigma_m", 2e-3}}},
      {"fluid", {{"density_kg_m3", 1000}, {"viscosity", {{"model", "newtonian"}, {"mu_Pa_s", 0.02}}}}},
      {"lbm", {{"collision", "trt"}, {"dt_s", 2e-5}, {"walls", "bouzidi"}}},
      {"boundaries", {{"left", {{"type", "velocity_inlet"}, {"mean_velocity_m_s", 0.02}, {"profile", "parabolic"},
                                {"ramp_s", 0.01}}},
                      {"right", {{"type", "pressure_outlet"}, {"pressure_Pa", 0.0}}},
                      {"bottom", {{"type", "wall"}}},
                      {"top", {{"type", "wall"}}}}},
      {"run", {{"duration_s", 0.3}}}};
  if (load == "sph_fluid") {
    c["sph"] = {{"particle_spacing_m", 4e-4}, {"c0_m_s", 5.0}, {"distensibility_1_Pa", distensibility},
                {"wall_reference_pressure_Pa", unloaded}};
    c["compliant_wall"] = {{"load", "sph_fluid"}};
  } else if (load == "lbm_pressure") {
    c["compliant_wall"] = {{"distensibility_1_Pa", distensibility}, {"unloaded_pressure_Pa", unloaded}};
  }
  return c;
}

// Fluid cells of the column at x [m].
int column_cells(const hemo::Simulation& sim, double x_m) {
  const auto& d = sim.parameters();
  const auto mask = sim.mask();
  int cells = 0;
  for (int j = 0; j < d.ny; ++j) cells += mask[std::size_t(j) * std::size_t(d.nx) + std::size_t(x_m / d.dx_m)] != 0;
  return cells;
}

// The SPH wall particles' mean outward displacement (all layers) over the anchors with x in [x0, x1] [m]; the
// lumen's axis is at y_axis (a straight channel: outward is -y below it, +y above).
double sph_wall_outward_mean(const hemo::SphParticles& p, double x0, double x1, double y_axis) {
  double sum = 0, n = 0;
  for (std::size_t i = 0; i < p.count; ++i) {
    if (p.type[i] != std::uint8_t(hemo::sph::ParticleType::wall)) continue;
    const double ax = p.positions[2 * i] - p.displacement[2 * i], ay = p.positions[2 * i + 1] - p.displacement[2 * i + 1];
    if (ax < x0 || ax > x1) continue;
    sum += (ay > y_axis ? 1.0 : -1.0) * p.displacement[2 * i + 1];
    n += 1;
  }
  return sum / n;
}

}  // namespace

TEST_CASE("walls loaded through the SPH fluid carry its pressure with their spring law and move the lattice",
          "[compliance][sph]") {
  const double K0 = 2 / (distensibility * width);
  for (const std::string load : {"lbm_pressure", "sph_fluid"}) {
    hemo::Simulation sim(hemo::io::read_case(channel(load), load + ".json"));
    std::string message;
    while (sim.steps_done() < sim.parameters().steps && message.empty()) {
      sim.step();
      if (sim.steps_done() % 500 == 0) message = sim.check_health();
    }
    INFO(message);
    REQUIRE(message.empty());
    const auto* w = sim.coupler().compliant_wall();
    REQUIRE(w != nullptr);
    const double xi = w->free_xi_mean_m, law = w->free_load_mean_Pa / K0;
    const int cells = column_cells(sim, 0.01);
    std::printf("inflated channel, load %s: free wall xi = %.4f mm, load / K0 = %.4f mm (%+.2f%%), load %.0f Pa, "
                "mid-length width %d cells (W + 2 xi = %.2f), %ld lumen updates, %ld link moves\n",
                load.c_str(), xi * 1e3, law * 1e3, 100 * (xi / law - 1), w->free_load_mean_Pa, cells,
                (width + 2 * xi) / dx, w->updates, w->link_moves);
    CHECK(w->load == load);
    CHECK(w->failure.empty());
    CHECK(std::abs(cells - (width + 2 * xi) / dx) <= 1.0);
    CHECK(std::abs(mass_ledger::residual_of_throughput(sim)) < 1e-6);
    if (load == "lbm_pressure") {
      CHECK(xi == Approx(law).epsilon(0.02));
    } else {
      // The free particles lie 2 W / 2 = 4 mm and more from the openings (the clamp's default).
      const double sph_xi = sph_wall_outward_mean(sim.sph_particles(), 4e-3, 16e-3, 3e-3);
      std::printf("  SPH wall particles over the same stretch: mean outward displacement %.4f mm (lattice %+.2f%%), "
                  "%.3f of the spring law\n", sph_xi * 1e3, 100 * (xi / sph_xi - 1), sph_xi / law);
      CHECK(xi == Approx(sph_xi).epsilon(0.02));
      CHECK(sph_xi / law >= 0.5);
      CHECK(sph_xi / law <= 1.1);
      const auto s = sim.sph_summary();
      CHECK(s["particles_leaked"] == 0);
      CHECK(s["follow_wall_displacement"] == true);
    }
  }
}

TEST_CASE("SPH-loaded walls held fixed are the one-way SPH run bit for bit", "[compliance][sph]") {
  nlohmann::json held = channel("sph_fluid"), oneway = channel("sph_fluid");
  held["compliant_wall"]["hold_fixed"] = true;
  oneway.erase("compliant_wall");
  oneway["sph"]["follow_wall_displacement"] = true;
  held["run"] = oneway["run"] = {{"steps", 1000}};
  hemo::Simulation a(hemo::io::read_case(held, "held.json")), b(hemo::io::read_case(oneway, "oneway.json"));
  for (int n = 0; n < 1000; ++n) a.step(), b.step();
  CHECK(a.velocity() == b.velocity());
  CHECK(a.pressure() == b.pressure());
  const auto pa = a.sph_particles(), pb = b.sph_particles();
  CHECK(pa.positions == pb.positions);
  REQUIRE(a.coupler().compliant_wall() != nullptr);
  CHECK(a.coupler().compliant_wall()->xi_max_m == 0.0);
}

// A plaque (compliant_wall.plaque): the bottom wall over x = 8..12 mm ten times stiffer than the healthy wall, its
// compliance ramped over the default W / 4 = 1 mm at each end.
// Reference: each wall particle is its own spring, so at rest the plaque moves by its load / (10 K0) and the
// healthy wall by its load / K0 (the same channel and load as above). Asserted: both within 2% (the plaque's mean
// over its particles at the full stiffness), the lattice's lumen at x = 10 mm is W + xi_top + xi_plaque wide within
// one cell, and the mass ledger closes to 1e-6.
TEST_CASE("a plaque ten times stiffer than the wall moves a tenth as far under the same load", "[compliance]") {
  const double K0 = 2 / (distensibility * width);
  nlohmann::json c = channel("lbm_pressure");
  c["compliant_wall"]["plaque"] = {{"x_min_m", 8e-3}, {"x_max_m", 12e-3}, {"stiffness_factor", 10}, {"side", "bottom"}};
  hemo::Simulation sim(hemo::io::read_case(c, "plaque.json"));
  while (sim.steps_done() < sim.parameters().steps) sim.step();
  const auto* w = sim.coupler().compliant_wall();
  REQUIRE(w != nullptr);
  const double xi = w->free_xi_mean_m, law = w->free_load_mean_Pa / K0;
  const double xi_plaque = w->plaque_xi_mean_m, law_plaque = w->plaque_load_mean_Pa / (10 * K0);
  const int cells = column_cells(sim, 0.01);
  std::printf("plaque: %zu particles, xi = %.4f mm against load / (10 K0) = %.4f mm (%+.2f%%); healthy wall xi = "
              "%.4f mm against %.4f mm (%+.2f%%); width at x = 10 mm %d cells (W + xi + xi_plaque = %.2f)\n",
              w->plaque_particles, xi_plaque * 1e3, law_plaque * 1e3, 100 * (xi_plaque / law_plaque - 1), xi * 1e3,
              law * 1e3, 100 * (xi / law - 1), cells, (width + xi + xi_plaque) / dx);
  CHECK(w->failure.empty());
  CHECK(w->plaque_particles > 30);  // 4 mm of one wall at dx = 0.1 mm
  CHECK(w->plaque_transition_m == Approx(1e-3));
  CHECK(xi_plaque == Approx(law_plaque).epsilon(0.02));
  CHECK(xi == Approx(law).epsilon(0.02));
  CHECK(std::abs(cells - (width + xi + xi_plaque) / dx) <= 1.0);
  CHECK(std::abs(mass_ledger::residual_of_throughput(sim)) < 1e-6);
}
