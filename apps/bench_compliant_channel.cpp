// hemo-bench-compliant-channel: the two-way compliant walls on steady flow through a compliant channel against
// lubrication theory (tests/support/compliant_channel.hpp), for several lattice update intervals N and
// distensibilities: the flux's gap to the lubrication flux and to the rigid flux at the measured pressures, how
// steady the end is, the largest wall displacement, the lumen updates and the wall time (walls and lumen updates
// against the whole run). Figures: docs/compliance.md.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <vector>

#include "compliant_channel.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hemo-bench-compliant-channel: compliant channel against lubrication theory, by update interval"};
  std::vector<int> intervals{1, 5, 20, 100};
  std::vector<double> distensibilities{0.075};
  app.add_option("--intervals", intervals, "lattice update intervals N [steps]");
  app.add_option("--distensibilities", distensibilities, "D_s [1/Pa]");
  CLI11_PARSE(app, argc, argv);
  std::printf("%10s %6s %10s %10s %12s %12s %12s %10s %8s %9s\n", "D_s_1/Pa", "N", "beta_p1", "q/q_lub-1",
              "q/q_rigid-1", "pred_excess", "steady_gap", "xi_max_mm", "updates", "wall_s");
  for (double ds : distensibilities)
    for (int n : intervals) {
      const auto r = compliant_channel::run(ds, n);
      const double q = r.a.flux_m2_s;
      std::printf("%10.4g %6d %10.4f %10.2e %12.4e %12.4e %12.2e %10.4f %8ld %9.2f\n", ds, n, ds * r.a.pressure_Pa,
                  q / r.lubrication_flux - 1, q / r.rigid_flux - 1, r.lubrication_flux / r.rigid_flux - 1,
                  r.flux_change, r.walls.xi_max_m * 1e3, r.walls.updates, r.seconds);
      std::fflush(stdout);
    }
  return 0;
}
