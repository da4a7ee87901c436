#pragma once
// Simulation: the library's entry point for programs that build a case in code (or read one), set an initial
// state, step it, read its fields and add their own diagnostics each step. It holds the scene's Coupler
// (coupling/coupler.hpp: the modules and the step order) and the monitors every simulation carries: the
// stability guard and, for a stenosed vessel with a velocity inlet, the stenosis monitor. `run()` is what
// hemo-solve calls: the whole run with its outputs.
//
// Fields are SI, one value (or `dimension` components) per cell, cells numbered n = i + nx (j + ny k)
// (records.hpp). fields() gives views without a copy, valid until the next step; the named getters return copies.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hemo/coupling/coupler.hpp"
#include "hemo/coupling/derived.hpp"
#include "hemo/coupling/records.hpp"
#include "hemo/coupling/scene.hpp"

namespace hemo {

namespace detail {
struct SimulationAccess;  // checkpoints (src/coupling/checkpoint.cpp)
}

struct StepProgress {
  long step, total;
  double time_s, wall_s, mlups;
};

struct RunOptions {
  std::string output_directory;  // overrides the scene's when not empty
  int threads = 0;               // 0: OpenMP's default
  std::optional<long> steps;     // overrides the scene's run length
  bool quiet = false;
  bool force = false;            // overwrite an existing output directory
  bool write_outputs = true;
  std::function<void(const StepProgress&)> progress;  // called about every 1% (if set)
  // Checkpoints: > 0 writes <output directory>/checkpoint.h5 every this many steps (atomically: a ".part" file
  // renamed over the previous one, so only the latest is kept).
  long checkpoint_every = 0;
  // Continue from this checkpoint (written by a run of the same case): the run goes on to `steps` if given, else
  // to the end the interrupted run was going to, and writes the outputs an uninterrupted run would. With no
  // output_directory the outputs go to the checkpoint's directory; results there are replaced without `force`
  // (they are the interrupted run's own), results in another directory need `force`. See output_target().
  std::string restart;
  // > 0: stop after this many steps of the planned run (its intervals stay the whole run's; status "stopped"):
  // hemo-bench --case times the first steps of a case as the whole run would take them.
  long stop_after = 0;
  // Set (by a signal handler: hemo-solve's for SIGINT and SIGTERM) to a signal number, it ends the run after the
  // step in progress: a checkpoint in the output directory (as --checkpoint-every writes it, so that --restart
  // continues bit for bit), the outputs with status "interrupted", exit code 128 + the signal.
  const std::atomic<int>* interrupt = nullptr;
};

// Where run() writes and whether it may replace results already there (RunOptions::restart).
struct OutputTarget {
  std::string directory;
  bool overwrite = false;
};
OutputTarget output_target(const Scene& scene, const RunOptions& options);
// The step a checkpoint was written at, after checking that it was written from this scene: io::CaseError (one
// line) if it is missing, not a hemo checkpoint, or of another case (naming the first key that differs).
long checkpoint_step(const std::string& path, const Scene& scene);

struct RunResult {
  std::string status;   // completed | stopped (RunOptions::stop_after) | diverged | interrupted
  int exit_code = 0;    // 0 completed or stopped, 3 diverged, 128 + the signal interrupted
  std::string message;  // the divergence diagnosis, or what the interruption left
  nlohmann::json summary;
  long planned_steps = 0;  // the run's length (RunOptions::stop_after may end it sooner)
};

// One cell of an initial state a program sets (Simulation::set_initial_state): density [kg/m^3] and velocity [m/s]
// (the components beyond the dimension are ignored).
struct InitialCell {
  double density_kg_m3;
  std::array<double, 3> velocity_m_s;
};

class Simulation {
 public:
  explicit Simulation(const Scene& scene, std::optional<long> steps_override = {});
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  const Scene& scene() const;
  const DerivedParameters& parameters() const;
  const GridRecord& grid() const;
  const Coupler& coupler() const;

  // Sets every fluid cell to the equilibrium of the state the function gives at its centre x [m]: a decaying wave,
  // a vortex, a developed profile. Call before the first step (or between steps: the run goes on from it).
  void set_initial_state(const std::function<InitialCell(const std::array<double, 3>& x_m)>& state);
  // Called after every step with the simulation (its fields, openings, ... are those of the new step).
  void on_step(std::function<void(const Simulation&)> callback);

  // Moves the walls during a run (Coupler::update_lumen): the signed distance distance_m(x) [m] over the band of
  // cells, the wall velocity and refill rule of `motion` (default: walls at rest, the equilibrium plus
  // non-equilibrium refill); returns the cells that turned fluid (refilled) and solid, and the mass they carry.
  LumenChange update_lumen(std::span<const std::size_t> band,
                           const std::function<double(const std::array<double, 3>&)>& distance_m,
                           const LumenMotion& motion = {});

  void step();
  long steps_done() const;
  double time_s() const;

  // Views of velocity, pressure and density without a copy (valid until the next step).
  FieldViews fields() const;
  // The fields of this instant as the writers take them (with_wall: viscosity, wall shear stress and particles too).
  FieldSnapshot snapshot(bool with_wall) const;
  // Copies, row-major [j][i] in 2D: velocity has `dimension` components per cell, stress D (D + 1) / 2
  // (2D: xx, xy, yy).
  std::vector<double> velocity() const;
  std::vector<double> pressure() const;
  std::vector<double> density() const;
  std::vector<double> viscosity() const;
  std::vector<double> stress() const;
  std::vector<std::uint8_t> mask() const;
  std::vector<double> signed_distance() const;
  WallShear wall_shear() const;
  std::vector<OpeningState> openings() const;
  std::vector<double> force_N_per_m() const;  // on the solid walls of the mask (momentum exchange)
  bool summary_has_forces() const;            // solid walls in the mask and reference scales for c_D, c_L
  long clamped_cells() const;

  // SPH (scenes with an sph block): has_sph() false means no particles exist and the others return empty values.
  bool has_sph() const;
  SphParticles sph_particles() const;
  nlohmann::json sph_summary() const;
  // The particles splatted to the grid (Shepard-normalised cubic spline), beside the LBM fields: velocity
  // ny x nx x 2 and pressure ny x nx, NaN where no fluid particle reaches.
  void sph_on_grid(std::vector<double>& velocity, std::vector<double>& pressure) const;
  // Wall time spent so far in the LBM, the SPH substeps and the coupling between them [s].
  std::array<double, 4> step_times_s() const;

  // Stenosis diagnostics (a stenosed mask with a velocity inlet): one sample of the jet velocity, pressure drop,
  // WSS and recirculation (run() samples at every time-series row); the summary reports peaks and means.
  // Returns false (and does nothing) when the scene has no stenosis to monitor.
  bool sample_diagnostics();
  // The latest sample: pressure drop [Pa], max WSS [Pa], jet velocity [m/s] (zeros before the first).
  std::array<double, 3> last_diagnostics() const;
  nlohmann::json stenosis_report() const;  // null without a stenosis monitor

  // The stability guard: empty when healthy, else the diagnosis.
  std::string check_health();
  // The guard's limits on one row in 32 of the lattice, rotating with the step (Coupler::sampled_health): a
  // cheap test between the guard's checks; true when it trips (then check_health() gives the diagnosis).
  bool sampled_health_trips() const;
  double mach_max() const;
  double density_deviation_max() const;
  double mass() const;

  nlohmann::json validation() const;  // the analytic comparison named by the scene, or null
  nlohmann::json summary(const std::string& status, double wall_s) const;

  // Checkpoint / restart (src/coupling/checkpoint.cpp). write_checkpoint stores atomically (path + ".part", then
  // a rename) everything this simulation's future depends on (the Coupler's state table, the monitors'), with the
  // case's resolved JSON and its hash. restore_checkpoint loads such a file into a Simulation built from the same
  // scene (else io::CaseError, one line naming the first key that differs); stepping on gives bit for bit what
  // the simulation that wrote it would have given.
  void write_checkpoint(const std::string& path) const;
  void restore_checkpoint(const std::string& path);

 private:
  friend struct detail::SimulationAccess;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Runs a scene to the end and writes its outputs. Throws std::runtime_error for I/O failures.
RunResult run(const Scene& scene, const RunOptions& options);

}  // namespace hemo
