#pragma once
// Records: what the Coupler hands to its observers (the monitors, the writers, a program linking hemo), as plain
// data in SI units. An observer reads a simulation only through these; it never reaches into a module.
//
// Grid convention: a lattice of `dimension` axes (x, y[, z]) with extent[a] cells along axis a (1 beyond the
// dimension), cell centres at (i + 1/2) dx, cells numbered n = i + nx (j + ny k) (x fastest). A field of C
// components stores component c of cell n at C n + c; written to HDF5 with the slowest axis first, e.g. [j][i][c]
// in 2D and [k][j][i][c] in 3D.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hemo/coupling/scene.hpp"

namespace hemo {

struct GridRecord {
  int dimension = 2;
  std::array<int, 3> extent{1, 1, 1};
  double dx_m = 0;

  std::size_t cells() const { return std::size_t(extent[0]) * std::size_t(extent[1]) * std::size_t(extent[2]); }
  // The cell's index along each axis.
  std::array<int, 3> coordinates(std::size_t n) const {
    const std::size_t nx = std::size_t(extent[0]), ny = std::size_t(extent[1]);
    return {int(n % nx), int((n / nx) % ny), int(n / (nx * ny))};
  }
  double centre_m(int index) const { return (index + 0.5) * dx_m; }
  // Dimensions of a field of `components` values per cell as HDF5 stores it: slowest axis first, then the
  // components (left out for a scalar field).
  std::vector<std::size_t> dataset_dims(std::size_t components) const {
    std::vector<std::size_t> d;
    for (int a = dimension - 1; a >= 0; --a) d.push_back(std::size_t(extent[std::size_t(a)]));
    if (components > 1) d.push_back(components);
    return d;
  }
};

// |u| of cell n of a velocity field with `dimension` components per cell.
inline double speed(std::span<const double> velocity, std::size_t n, int dimension) {
  const double* u = velocity.data() + std::size_t(dimension) * n;
  return dimension == 3 ? std::hypot(u[0], u[1], u[2]) : std::hypot(u[0], u[1]);
}

// The stability guard's view of the lattice: one pass over the fluid cells.
struct HealthRecord {
  bool finite = true;
  double rho_min = 0, rho_max = 0;  // lattice density band
  double u_max = 0;                 // lattice units
  double mass = 0;                  // sum of rho over the fluid cells, lattice units
  std::ptrdiff_t worst_cell = -1;   // the first non-finite cell, else the fastest one
};

// An opening (a connected run of fluid cells on an open face) with its last flow and pressure and their
// statistics since the start. Flow is positive out of the domain.
struct OpeningState {
  Face face = Face::Left;
  bool inlet = false, windkessel = false;
  double width_m = 0, depth_m = 0;  // 2D: the opening's width and the depth that turns a flux per unit depth into a flow
  double flow_m3_s = 0, pressure_Pa = 0;
  double flow_mean_m3_s = 0, pressure_min_Pa = 0, pressure_max_Pa = 0;
  double windkessel_C_m3_Pa = 0;  // the Windkessel's C as it runs (after a calibration), 0 for other openings
};

// Wall shear stress at the fluid cells next to a wall: |t - (t.n) n| with t = sigma n, sigma extrapolated from the
// cell to the wall along the normal; signed along the wall tangent that points downstream (+x).
struct WallShear {
  std::vector<double> magnitude_Pa;  // per cell, 0 away from walls
  std::vector<double> signed_Pa;     // per cell
  // Per column i (x index), in the plane k = nz / 2: the signed WSS at the lowest wall cell facing +y (bottom) and
  // at the highest facing -y (top); NaN where the column has none.
  std::vector<double> bottom_Pa, top_Pa;
  double max_Pa = 0, mean_Pa = 0;
  long cells = 0;
};

// SPH particles for output (active ones only): positions and velocities N x 2 [m, m/s], absolute pressure N [Pa],
// displacement N x 2 from the spring anchor [m] (wall particles; 0 for the others), type N (0 fluid, 1 wall,
// 2 inlet buffer, 3 outlet buffer).
struct SphParticles {
  std::vector<double> positions, velocity, pressure, displacement;
  std::vector<std::uint8_t> type;
  std::size_t count = 0;
};

// Views of the lattice's fields in SI at step `step`, held by the Coupler and valid until the next step or state
// change: velocity has `dimension` components per cell, pressure [Pa] and density [kg/m^3] one (solid cells: zero
// velocity, the reference pressure and density).
struct FieldViews {
  std::span<const double> velocity, pressure, density;
  long step = 0;
  double time_s = 0;
};

// The fields of one instant as the writers take them: the lattice's SI fields and, with the wall data, the
// viscosity and the wall shear stress, and with SPH the particles and their splat onto the grid.
struct FieldSnapshot {
  long step = 0;
  double time_s = 0;
  std::vector<double> velocity, pressure, density;
  std::vector<double> viscosity, wss, wss_signed;   // empty without the wall data
  std::vector<double> wall_bottom_Pa, wall_top_Pa;  // and the signed WSS along each wall (WallShear)
  SphParticles sph;                                 // scenes with SPH: the particles
  std::vector<double> sph_velocity, sph_pressure;   // and their splat onto the grid
};

// Wall time spent in the step's parts [s]: the LBM (inlet, collide-stream, openings, Windkessels), the SPH
// substeps, and the coupling between them (the SPH pressure and velocity relaxed toward the LBM's).
struct StepTimes {
  double lbm_s = 0, sph_s = 0, coupling_s = 0, walls_s = 0;  // walls_s: compliant walls, lumen updates, mass ledger
};

// The OpenMP team of the LBM's collide-stream: fixed by the case (lbm.threads), or chosen by measurement between
// one thread and max_threads (coupling/team_size_tuner.hpp). It sets the wall time only, never a result.
struct TeamRecord {
  bool measured = false;
  int threads = 1, max_threads = 1;  // the size in use now, and the run's (--threads)
  long measurements = 0, switches = 0;
  double share_on_max = 0;           // share of the steps whose collide-stream ran on max_threads
};

// The two-way compliant walls (compliant_wall block) since the start. Displacements xi are outward [m]; the
// lumen area is the fluid cells' area [m^2 per m of depth]; masses are per metre of depth [kg/m], and the
// lattice's mass after a lumen update is the mass before - removed + added (Coupler::update_lumen).
// One interpolated bounce-back link of the lattice (lbm::WallLink): the fluid cell, the lattice direction toward the
// wall, the wall's fraction q along it and the wall velocity [lattice units].
struct WallLinkRecord {
  std::ptrdiff_t cell = 0;
  int dir = 0;
  double q = 0;
  std::array<double, 3> wall_velocity{};
  bool operator==(const WallLinkRecord&) const = default;
};

struct CompliantWallRecord {
  std::string load = "lbm_pressure";     // what moves the walls: lbm_pressure or sph_fluid (compliant_wall.load)
  std::size_t particles = 0, bytes = 0;  // bytes: what the walls hold beside the lattice
  double stiffness_Pa_m = 0, distensibility_1_Pa = 0, reference_width_m = 0, areal_mass_kg_m2 = 0;
  double unloaded_pressure_Pa = 0, band_m = 0, clamped_end_m = 0;
  int update_interval_steps = 1;
  long updates = 0, cells_became_fluid = 0, cells_became_solid = 0;  // updates: reclassifying lumen updates
  long link_moves = 0;  // lattice updates that only moved the links (no cell changed class)
  long band_updates = 0;  // of the updates, those over the whole band (the others: over the cells that flipped)
  double added_mass_kg = 0, removed_mass_kg = 0;
  // What the wall links added to the lattice [lattice units]: per link and step the population the bounce-back
  // returned less the one that left toward the wall (LbmSolver::wall_link_mass). Bouzidi's interpolation and the
  // moving-wall term 2 w_i c_i . u_w / c_s^2 make it nonzero: a receding wall draws mass out of the fluid.
  double link_mass = 0;
  // What the openings exchanged [lattice units], counted as populations (LbmSolver::open_node_mass), not as the
  // node flux rho u the flows report: the two differ by the change of the mass between the node and the face.
  double opening_mass = 0;
  double area_rest_m2 = 0, area_m2 = 0, area_min_m2 = 0, area_max_m2 = 0;
  double xi_min_m = 0, xi_max_m = 0;                  // over all particles and steps
  // At the last lattice update, over the free particles (clamp 1) of the healthy wall and of the plaque: the mean
  // displacement and transmural load.
  double free_xi_mean_m = 0, free_load_mean_Pa = 0;
  std::size_t plaque_particles = 0;
  double plaque_stiffness_factor = 1, plaque_transition_m = 0, plaque_xi_mean_m = 0, plaque_load_mean_Pa = 0;
  double throat_x_m = 0, throat_xi_min_m = 0, throat_xi_max_m = 0;  // the particles within dx of the throat
  double outlet_x_m = 0, outlet_xi_min_m = 0, outlet_xi_max_m = 0;  // ... of the last free station upstream
  // Least squares of the lumen area against the particles' mean transmural load over the lumen updates:
  // dA/dp [m^2/Pa per m depth] and its coefficient of determination.
  double area_per_pressure_m2_Pa = 0, area_fit_r2 = 0;
  long fit_samples = 0;
  std::string failure;  // empty, or why the walls stopped (beyond the band, closing the lumen)
};

}  // namespace hemo
