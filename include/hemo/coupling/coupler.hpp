#pragma once
// Coupler: the modules a scene turns on, and the step that joins them. One lattice of one descriptor (D2Q9 or
// D3Q19, by the scene's dimension) and precision (double or float), built with:
//   the lumen     mask, signed distance, wall links (Bouzidi q) and wall cells of the geometry; it can be updated
//                 during a run (update_lumen: a new signed distance over a band of cells)
//   the lattice   populations, collision operator, body force and the fluid's relaxation policy (per-cell tau)
//   openings      only for open faces: velocity inlets (waveform x profile), pressure and Windkessel outlets
//   SPH           only with an sph block: particles and compliant walls on the same lumen
//   walls         only with a compliant_wall block: wall particles loaded by the LBM pressure, or moved with
//                 the SPH's wall particles (load sph_fluid), that move the lumen (coupling/compliant_walls.hpp)
// One step, t_n -> t_{n+1}, in this order:
//   1. inlet velocities and an oscillating body force at t_{n+1}
//   2. each Windkessel outlet's density, solved implicitly with the step's own outflow
//   3. collide-stream (the relaxation policy chosen once when the scene was built)
//   4. the flow through every opening; each Windkessel advanced with its outlet's flow
//   5. SPH substeps to t_{n+1}
//   6. the SPH pressure (and velocity) relaxed toward the LBM's at the particles
//   7. the compliant walls advanced under the LBM pressure (or set to the SPH walls' motion of 5.); every
//      update_interval_steps the lumen takes the displaced wall (update_lumen with the wall velocity; cells
//      uncovered refilled, covered ones retired)
// Observers (the stability guard and the other monitors, the writers, a program's own code) read the state
// between steps as records (records.hpp) through this interface; none reaches a module.
//
// The interface is abstract so that one run can hold the Coupler of any descriptor and precision; its calls are
// per step or per field, never per cell.
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "hemo/coupling/derived.hpp"
#include "hemo/coupling/records.hpp"
#include "hemo/coupling/scene.hpp"
#include "hemo/lbm/refill_rule.hpp"

namespace hemo {

namespace geometry {
struct Geometry;
struct StenosisMetrics;
}  // namespace geometry
namespace io {
class StateTable;
}
namespace detail {
class SphCoupling;
}

// How the walls move in a lumen update (Coupler::update_lumen): the wall velocity u_w(x) [m/s] (unset: walls at
// rest), taken at the wall point of every new link and at the cells that turn fluid, and the rule that refills
// those cells (hemo/lbm/refill.hpp).
struct LumenMotion {
  std::function<std::array<double, 3>(const std::array<double, 3>& x_m)> wall_velocity_m_s;
  lbm::RefillRule refill = lbm::RefillRule::EquilibriumNonEquilibrium;
};

// What a lumen update changed (Coupler::update_lumen): cell indices, ascending, and the mass ledger: the fluid's
// mass after the update is the mass before - removed_mass_kg + added_mass_kg (kg per metre of depth in 2D).
struct LumenChange {
  std::vector<std::size_t> became_fluid, became_solid;
  double removed_mass_kg = 0;  // carried by the cells that turned solid
  double added_mass_kg = 0;    // given to the refilled cells
};

class Coupler {
 public:
  virtual ~Coupler() = default;

  virtual const Scene& scene() const = 0;
  virtual const DerivedParameters& parameters() const = 0;
  virtual const GridRecord& grid() const = 0;
  virtual std::string_view descriptor() const = 0;  // "D2Q9", "D3Q19"

  virtual void step() = 0;
  virtual long steps() const = 0;
  double time_s() const { return double(steps()) * parameters().dt_s; }

  // The lattice's state, SI.
  virtual FieldViews fields() const = 0;
  virtual std::vector<double> viscosity() const = 0;   // dynamic viscosity per cell [Pa s] (0 in solid)
  virtual std::vector<double> stress() const = 0;      // viscous stress, D (D + 1) / 2 components per cell [Pa]
  virtual WallShear wall_shear() const = 0;
  virtual std::vector<OpeningState> openings() const = 0;
  // Force of the fluid on the mask's solid walls by momentum exchange, `dimension` components [N; N/m in 2D].
  virtual std::vector<double> wall_force() const = 0;
  virtual bool has_wall_links() const = 0;             // the mask has solid cells next to fluid
  virtual HealthRecord health() const = 0;
  // The health pass over the rows r (y + ny z) with r % sampled_rows == phase % sampled_rows: every row once in
  // sampled_rows consecutive phases, at 1 / sampled_rows of the cost (no mass: 0).
  static constexpr int sampled_rows = 32;
  virtual HealthRecord sampled_health(long phase) const = 0;
  virtual long clamped_cells() const = 0;              // cells whose local tau hit a bound at the last step
  virtual double mass_initial() const = 0;             // lattice mass at t = 0
  virtual double reference_pressure_Pa() const = 0;    // the lattice's pressure reference
  virtual std::size_t bytes() const = 0;               // memory the lattice and its modules hold
  virtual StepTimes step_times() const = 0;
  virtual TeamRecord lbm_team() const = 0;

  virtual const geometry::Geometry& geometry() const = 0;
  virtual const geometry::StenosisMetrics* stenosis() const = 0;  // null unless the mask is a stenosed vessel

  // The SPH module, or null when the scene has no sph block.
  virtual const detail::SphCoupling* sph() const = 0;
  // The two-way compliant walls' record, or null when the scene has no compliant_wall block.
  virtual const CompliantWallRecord* compliant_wall() const = 0;
  // The lattice's wall links as the next step uses them (empty with halfway walls), in the lattice's order.
  virtual std::vector<WallLinkRecord> wall_links() const = 0;

  // Sets every fluid cell to the equilibrium of the given density [kg/m^3] (one per cell) and velocity [m/s]
  // (`dimension` per cell); solid cells are left as they are. An initial state for programs that pose one (a
  // decaying wave, a vortex); the run then starts from it.
  virtual void set_equilibrium(std::span<const double> density_kg_m3, std::span<const double> velocity_m_s) = 0;

  // Moves the walls: the signed distance d(x) [m] (positive in fluid) replaces the stored one at the cells of
  // `band`; those cells are reclassified (fluid iff d > 0), the wall links with their q and the wall cells are
  // rebuilt, and the lattice follows: the links carry the wall velocity (the Bouzidi moving-wall term), the cells
  // that turn solid leave with their mass, and those that turn fluid are refilled by motion.refill. A wall
  // velocity needs Bouzidi walls (std::invalid_argument with halfway walls, nothing changed).
  virtual LumenChange update_lumen(std::span<const std::size_t> band,
                                   const std::function<double(const std::array<double, 3>&)>& distance_m,
                                   const LumenMotion& motion) = 0;

  // Everything the future of the run depends on, as tables of named entries (checkpoint / restart): the
  // lattice's under /engine, the SPH's under /sph.
  virtual void state(io::StateTable& root) = 0;
};

// The Coupler of the scene's descriptor and precision.
std::unique_ptr<Coupler> make_coupler(const Scene& scene, const DerivedParameters& params, geometry::Geometry geo);

// The scene's geometry: its mask with the signed distance (channel and box: walls on the domain faces).
geometry::Geometry build_geometry(const Scene& scene);

}  // namespace hemo
