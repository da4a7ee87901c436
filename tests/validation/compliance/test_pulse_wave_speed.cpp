// Pulse wave speed in a compliant channel. Reference (the long-wave limit of a compressible fluid in a compliant
// tube, Korteweg-Moens with the lattice's own sound speed): 1 / c^2 = 1 / c_s^2 + rho (dA/dp) / A, where
// dA/dp / A = D_s for these walls and c_s = dx / (dt sqrt 3) is the lattice's sound speed (at these dx and dt
// it is 3 times the wall's wave speed 1 / sqrt(rho D_s), so it cannot be left out).
// Setup: a straight lumen 2 mm wide (20 cells), 60 mm long, water-like mu = 1 mPa s, TRT tau = 0.52 (dt = 66.7
// us, c_s = 0.866 m/s), D_s = 0.0111 1/Pa (wall wave speed 0.300 m/s; with c_s, c = 0.2836 m/s), the block's
// default wall (0.2 kg/m^2, zeta = 1: its own frequency 107 Hz, above the pulse's ~25 Hz) unloaded at the outlet
// pressure 0; the inlet mean velocity is one sin^2 pulse of 40 ms and 1 cm/s (0.03 mm of wall motion: linear).
// The delay between the pressures averaged over the stations' fluid cells at x1 = 15 mm and x2 = 45 mm is the lag
// of their cross-correlation over the run (0.25 s), compared with (x2 - x1) / c. Measured: +2.5% (the pulse also
// spreads and halves: at Womersley ~10 the viscous layers slow it by a few per cent). Asserted: within 5%, and
// farther than 5% from the wall-only speed 1 / sqrt(rho D_s) (+8.5%): the lattice's sound speed matters.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "compliant_channel.hpp"

namespace {

constexpr double rho = 1000, distensibility = 0.0111, x1 = 15e-3, x2 = 45e-3, pulse_s = 0.04;

// The delay tau that maximises the cross-correlation sum_n p1(t_n) p2(t_n + tau) of two series sampled every
// step, refined between samples by the parabola through the best lag and its two neighbours.
double cross_correlation_delay(const std::vector<double>& p1, const std::vector<double>& p2, double dt) {
  const std::size_t n = p1.size();
  std::vector<double> r(n, 0.0);
  for (std::size_t lag = 0; lag < n; ++lag)
    for (std::size_t k = 0; k + lag < n; ++k) r[lag] += p1[k] * p2[k + lag];
  std::size_t best = 1;
  for (std::size_t lag = 1; lag + 1 < n; ++lag)
    if (r[lag] > r[best]) best = lag;
  const double a = r[best - 1], b = r[best], c = r[best + 1];
  return (double(best) + 0.5 * (a - c) / (a - 2 * b + c)) * dt;
}

}  // namespace

TEST_CASE("a pressure pulse crosses a compliant channel at the Korteweg-Moens speed of the lattice", "[compliance]") {
  const auto dir = std::filesystem::temp_directory_path() / "hemo_pulse_wave";
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / "pulse.csv");
    for (int k = 0; k <= 40; ++k) {
      const double t = pulse_s * k / 40;
      csv << t << "," << 0.01 * std::pow(std::sin(std::numbers::pi * t / pulse_s), 2) << "\n";
    }
  }
  nlohmann::json c = compliant_channel::case_json(distensibility, 1);
  c["geometry"]["length_m"] = 0.06;
  c["fluid"]["viscosity"]["mu_Pa_s"] = 1e-3;
  c["lbm"]["tau"] = 0.52;
  c["boundaries"]["left"] = {{"type", "velocity_inlet"}, {"profile", "parabolic"},
                             {"waveform", {{"type", "table"}, {"file", "pulse.csv"}, {"period_s", 10.0}}}};
  c["run"] = {{"duration_s", 0.25}};
  hemo::Simulation sim(hemo::io::read_case(c, (dir / "pulse.json").string()));
  const auto& d = sim.parameters();
  std::vector<double> p1, p2;
  while (sim.steps_done() < d.steps) {
    sim.step();
    p1.push_back(compliant_channel::station(sim, x1).pressure_Pa);
    p2.push_back(compliant_channel::station(sim, x2).pressure_Pa);
  }
  const double cs = d.dx_m / (d.dt_s * std::sqrt(3.0));
  const double c_wave = 1 / std::sqrt(1 / (cs * cs) + rho * distensibility);
  const double delay = cross_correlation_delay(p1, p2, d.dt_s), predicted = (x2 - x1) / c_wave;
  std::printf("pulse wave: c_s = %.4f m/s, c = %.4f m/s, delay %.5f s against %.5f s (%+.2f%%), wall-only %+.2f%%; "
              "wall %.4f mm\n", cs, c_wave, delay, predicted, 100 * (delay / predicted - 1),
              100 * (delay / ((x2 - x1) * std::sqrt(rho * distensibility)) - 1),
              sim.coupler().compliant_wall()->xi_max_m * 1e3);
  CHECK(delay == Approx(predicted).epsilon(0.05));
  const double wall_only = (x2 - x1) * std::sqrt(rho * distensibility);
  CHECK(std::abs(delay / wall_only - 1) > 0.05);
}
