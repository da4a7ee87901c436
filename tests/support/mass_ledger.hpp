#pragma once
// The lattice's mass ledger with compliant walls (the summary's mass block, coupling/summary.cpp): every change of
// the lattice's mass is one of the openings' exchange (populations set by Zou-He less those leaving through the
// face), the cells the walls uncovered (refilled) or covered (retired), and the wall links' exchange (interpolated
// bounce-back with the moving-wall term); streaming and collision conserve mass. Returned: the residual
//   final - initial - openings - refilled + retired - links
// as a share of the run's throughput (the inlets' node flux summed over the steps), all in lattice units.
#include <cmath>

#include "hemo/coupling/simulation.hpp"

namespace mass_ledger {

inline double residual_of_throughput(const hemo::Simulation& sim) {
  const auto& w = *sim.coupler().compliant_wall();
  const auto& d = sim.parameters();
  const double cell_kg = sim.scene().fluid.density_kg_m3 * d.dx_m * d.dx_m;
  const double residual = sim.mass() - sim.coupler().mass_initial() - w.opening_mass - w.added_mass_kg / cell_kg +
                          w.removed_mass_kg / cell_kg - w.link_mass;
  double throughput = 0;
  for (const auto& o : sim.openings())
    if (o.inlet)
      throughput += std::abs(o.flow_mean_m3_s) * double(sim.steps_done()) * d.dt_s / (d.dx_m * d.dx_m * o.depth_m);
  return residual / throughput;
}

}  // namespace mass_ledger
