#pragma once
// StabilityGuard: the check that stops a run that diverges, and says why, before it writes NaN as results. At each
// check it reads the lattice's health pass (records.hpp) and, with SPH, the particles' own check:
//   diverged when  a value is not finite | the lattice density leaves 1 +- density_band (|rho - 1| grows as
//                  Ma^2 and with pressure swings against rho c_s^2) | the lattice Mach number u_max / c_s exceeds
//                  mach_limit | the SPH reports a failure.
// The diagnosis names the step, the time, what tripped and where: for non-finite values the fastest cell of the
// last passing check (a NaN spreads a cell per step and lands anywhere by the next check), else the failing cell,
// and, when that cell lies next to an open face (within the larger of 8 cells, 5% of the extent and the face's
// sponge), that face. The likely cause and the advice come from divergence_advice() (coupling/
// divergence_advice.hpp). Between checks it tracks the largest lattice Mach number and density deviation seen
// (checkpointed: the summary reports them over the whole run).
#include <string>

#include "hemo/coupling/derived.hpp"
#include "hemo/coupling/records.hpp"
#include "hemo/coupling/scene.hpp"

namespace hemo::io {
class StateTable;
}

namespace hemo {

class StabilityGuard {
 public:
  StabilityGuard(const Scene& scene, const DerivedParameters& params, const GridRecord& grid);

  // Empty when healthy, else the diagnosis. `sph_failure`: the particles' own check (empty when healthy).
  std::string check(const HealthRecord& health, long step, double time_s, const std::string& sph_failure);
  // Whether check() would find the lattice diverged from this record (SPH aside); records nothing.
  bool trips(const HealthRecord& health) const;

  double mach_max() const { return mach_max_; }
  double density_deviation_max() const { return density_deviation_max_; }
  void state(io::StateTable& table);

 private:
  std::string cell_text(std::ptrdiff_t cell, std::ptrdiff_t origin, const std::string& face_note) const;

  const Scene& scene_;
  const DerivedParameters& params_;
  GridRecord grid_;
  double mach_max_ = 0, density_deviation_max_ = 0;
  // The last passing check: its step, fastest cell and lattice Mach number (where a later divergence most likely
  // started; -1 until the first check).
  long ok_step_ = -1;
  std::ptrdiff_t ok_cell_ = -1;
  double ok_mach_ = 0;
};

}  // namespace hemo
