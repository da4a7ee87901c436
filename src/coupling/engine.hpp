#pragma once
// The Simulation's engine (internal): the lattice built from the scene's geometry, its openings (inlets with
// their waveform and profile, pressure or Windkessel outlets), the relaxation policy chosen once (Newtonian or a
// rheology model), and the step in the documented order:
//   inlet velocity at t_{n+1} -> implicit Windkessel outlet density -> collide-stream (per-cell tau) -> SPH
//   substeps (if any) -> outlet flux -> Windkessel update -> SPH pressure relaxed toward the LBM's (if any).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hemo/coupling/simulation.hpp"
#include "hemo/geometry/geometry.hpp"
#include "hemo/geometry/stenosis_metrics.hpp"
#include "hemo/inflow/inlet_velocity.hpp"
#include "hemo/lbm/solver.hpp"
#include "hemo/lbm/units.hpp"
#include "hemo/windkessel/windkessel.hpp"
#include "sph_coupling.hpp"
#include "stenosis_monitor.hpp"

namespace hemo::io {
class CheckpointWriter;
class CheckpointReader;
}  // namespace hemo::io

namespace hemo::detail {

// A connected run of fluid cells on the left or right face.
struct Opening {
  int face = 0;                  // 0 left, 1 right
  int j0 = 0, j1 = 0;            // first and last fluid row
  std::vector<int> nodes;        // indices into the solver's open nodes, bottom to top
  double width_m = 0, depth_m = 0;
  std::optional<inflow::InletVelocity> inlet;      // a velocity inlet
  std::optional<windkessel::Windkessel> windkessel;  // a Windkessel outlet
  double flow_m3_s = 0;          // last measured flow, positive out of the domain
  double pressure_Pa = 0;        // last imposed pressure (outlets)
  double flow_sum = 0, pressure_min = 1e300, pressure_max = -1e300;  // statistics since the start
  long samples = 0;
};

// Per-cell wall data for the wall shear stress: the fluid cells next to a wall with their normal.
struct WallCell {
  std::ptrdiff_t cell;
  double nx, ny;   // unit normal into the fluid
  double d_m;      // distance of the cell centre to the wall
  std::ptrdiff_t behind = -1;  // the next fluid cell along the normal (for the extrapolation), or -1
  double behind_m = 0;         // its distance from the cell
};

struct EngineBase {
  virtual ~EngineBase() = default;
  Scene scene;
  DerivedParameters params;
  geometry::Geometry geo;
  std::optional<geometry::StenosisMetrics> stenosis;
  std::vector<Opening> openings;
  std::vector<WallCell> wall_cells;
  std::vector<lbm::WallLink> links;  // every fluid-solid link of the mask (forces); used by the kernel if bouzidi
  double mach_max = 0, mass_initial = 0;
  double p_ref_Pa = 0;  // the lattice's pressure reference (Pa)
  double density_deviation_max = 0;  // max |rho_lb - 1| seen by the guard: the lattice's compressibility
  long clamped_last = 0;
  // The stability guard's last passing check: its step, fastest cell and lattice Mach number (where a later
  // divergence most likely started; not checkpointed, -1 until the first check).
  long guard_ok_step = -1;
  std::ptrdiff_t guard_ok_cell = -1;
  double guard_ok_mach = 0;
  std::unique_ptr<SphCoupling> sph;  // only when the scene has an sph block
  std::unique_ptr<StenosisMonitor> monitor;  // a stenosed mask with a velocity inlet
  // Wall time of the step's parts [s]: the LBM (inlet, collide-stream, Windkessel), the SPH substeps, and the
  // coupling (pressure relaxation toward the LBM).
  double time_lbm_s = 0, time_sph_s = 0, time_coupling_s = 0;

  virtual void step() = 0;
  virtual long steps() const = 0;
  virtual const lbm::UnitConverter& units() const = 0;
  virtual std::size_t bytes() const = 0;
  virtual lbm::Health health() const = 0;
  virtual std::vector<double> velocity() const = 0;
  virtual std::vector<double> density_lattice() const = 0;
  virtual std::vector<double> viscosity() const = 0;
  // Viscous stress (xx, xy, yy) in Pa at every fluid cell; stress_at() at one fluid cell (the same values: the
  // wall shear stress reads only the wall cells and the cells behind them).
  virtual std::vector<double> stress() const = 0;
  virtual std::array<double, 3> stress_at(std::ptrdiff_t cell) const = 0;
  virtual std::array<double, 2> force_N_per_m() const = 0;
  virtual long clamped_cells() const = 0;
  // Checkpoint / restart (coupling/checkpoint.hpp): everything the engine's future depends on, bit for bit.
  virtual void save_state(io::CheckpointWriter& out) const = 0;
  virtual void load_state(const io::CheckpointReader& in) = 0;
  double time_s() const { return double(steps()) * params.dt_s; }
};

std::unique_ptr<EngineBase> make_engine(const Scene& scene, const DerivedParameters& params, geometry::Geometry geo);

// Geometry from the scene (also used by derive() for image sizes).
geometry::Geometry build_geometry(const Scene& scene);

}  // namespace hemo::detail
