#pragma once
// Steady flow through a 2D channel with compliant walls (the compliant_wall block), against lubrication theory.
// Reference (thin-film flow between two walls at y = +-h(p), slowly varying): the flux per unit depth is
// q = -(2 h^3 / (3 mu)) dp/dx; with linear springs h(p) = h0 (1 + beta p) it integrates between two stations
// x1 < x2 to
//   q (x2 - x1) = (2 h0^3 / (3 mu)) [(1 + beta p1)^4 - (1 + beta p2)^4] / (4 beta),
// and the rigid channel carries q_rigid = 2 h0^3 (p1 - p2) / (3 mu (x2 - x1)). The walls of the compliant_wall
// block have h = h0 + xi, xi = p / K0 with K0 = 2 / (D_s W), W = 2 h0: beta = 1 / (K0 h0) = D_s.
// Setup: a straight lumen of width 2 h0 = 2 mm (20 cells) in a 3.2 mm high, 20 mm long domain (a 0 % stenosis,
// so the walls are solid cells of the mask that can move), blood-like mu = 4 mPa s, a parabolic velocity inlet of
// mean 1 cm/s (Re 5), a pressure outlet at the walls' unloaded pressure 0, TRT with tau = 0.6, Bouzidi walls.
// The walls are clamped within 1 mm of each opening and free beyond 2 mm; the stations are x1 = 5 mm and
// x2 = 15 mm, where the walls are free and the flow developed. Measured at a station: the pressure averaged over
// the column's fluid cells and the flux sum_j u_x dx over them.
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hemo/coupling/simulation.hpp"
#include "hemo/io/case_reader.hpp"
#include "mass_ledger.hpp"

namespace compliant_channel {

constexpr double dx = 1e-4, h0 = 1e-3, mu = 4e-3, length = 0.02, height = 3.2e-3;
constexpr double x1 = 5e-3, x2 = 15e-3;

inline nlohmann::json case_json(double distensibility_1_Pa, int update_interval_steps) {
  nlohmann::json c = {
      {"name", "compliant_channel"},
      {"geometry", {{"type", "stenosis"}, {"length_m", length}, {"height_m", height}, {"dx_m", dx},
                    {"lumen_diameter_m", 2 * h0}, {"severity_percent", 0}, {"sigma_m", 2e-3}}},
      {"fluid", {{"density_kg_m3", 1000}, {"viscosity", {{"model", "newtonian"}, {"mu_Pa_s", mu}}}}},
      {"lbm", {{"collision", "trt"}, {"tau", 0.6}, {"walls", "bouzidi"}}},
      {"boundaries", {{"left", {{"type", "velocity_inlet"}, {"mean_velocity_m_s", 0.01}, {"profile", "parabolic"}}},
                      {"right", {{"type", "pressure_outlet"}, {"pressure_Pa", 0.0}}},
                      {"bottom", {{"type", "wall"}}},
                      {"top", {{"type", "wall"}}}}},
      {"run", {{"duration_s", 2.5}}}};
  if (distensibility_1_Pa > 0)
    c["compliant_wall"] = {{"distensibility_1_Pa", distensibility_1_Pa},
                           {"update_interval_steps", update_interval_steps}};
  return c;
}

struct Station {
  double pressure_Pa = 0, flux_m2_s = 0;
};

inline Station station(const hemo::Simulation& sim, double x_m) {
  const auto& d = sim.parameters();
  const int i = int(x_m / d.dx_m);
  const auto p = sim.pressure();
  const auto u = sim.velocity();
  const auto mask = sim.mask();
  Station s;
  double cells = 0;
  for (int j = 0; j < d.ny; ++j) {
    const std::size_t n = std::size_t(j) * std::size_t(d.nx) + std::size_t(i);
    if (!mask[n]) continue;
    s.pressure_Pa += p[n];
    s.flux_m2_s += u[2 * n] * d.dx_m;
    cells += 1;
  }
  s.pressure_Pa /= cells;
  return s;
}

struct Result {
  Station a, b;              // at x1 and x2, at the end
  double flux_change = 0;    // |q(t_end) - q(0.8 t_end)| / q at x1: how steady the end is
  double lubrication_flux = 0, rigid_flux = 0;  // from the measured p1, p2
  double seconds = 0;        // wall time of the run
  double ledger = 0;         // the mass ledger's residual over the throughput (mass_ledger.hpp)
  hemo::CompliantWallRecord walls;
};

inline double lubrication_flux(double beta, double p1, double p2) {
  return 2 * h0 * h0 * h0 / (3 * mu) * (std::pow(1 + beta * p1, 4) - std::pow(1 + beta * p2, 4)) / (4 * beta) /
         (x2 - x1);
}
inline double rigid_flux(double p1, double p2) { return 2 * h0 * h0 * h0 * (p1 - p2) / (3 * mu * (x2 - x1)); }

inline Result run(double distensibility_1_Pa, int update_interval_steps) {
  hemo::Simulation sim(hemo::io::read_case(case_json(distensibility_1_Pa, update_interval_steps), "channel.json"));
  const long total = sim.parameters().steps, early = long(0.8 * double(total));
  const auto t0 = std::chrono::steady_clock::now();
  double q_early = 0;
  while (sim.steps_done() < total) {
    sim.step();
    if (sim.steps_done() == early) q_early = station(sim, x1).flux_m2_s;
  }
  Result r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.a = station(sim, x1);
  r.b = station(sim, x2);
  r.flux_change = std::abs(r.a.flux_m2_s - q_early) / r.a.flux_m2_s;
  r.lubrication_flux = lubrication_flux(distensibility_1_Pa, r.a.pressure_Pa, r.b.pressure_Pa);
  r.rigid_flux = rigid_flux(r.a.pressure_Pa, r.b.pressure_Pa);
  if (const auto* w = sim.coupler().compliant_wall()) r.walls = *w, r.ledger = mass_ledger::residual_of_throughput(sim);
  return r;
}

}  // namespace compliant_channel
