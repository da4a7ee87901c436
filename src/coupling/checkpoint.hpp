#pragma once
// Checkpoint and restart (internal). A checkpoint is one HDF5 file (io/checkpoint_file.hpp) holding everything
// the run's future depends on, so that restoring it into a Simulation built from the same case and stepping on
// gives the same bits as the run that wrote it:
//   /hemo      format version, hemo version and commit, the case's resolved JSON and its hash, the lattice
//              (precision, nx, ny, dx, dt, tau), the step, time and run length
//   /engine    the engine's state (EngineBase::save_state): raw populations in the lattice's precision, the step
//              counter, the open nodes' imposed rho and u, the body force, the per-cell rheology arrays
//              (tau_cell, clamped), the openings (Windkessel capacitor pressures, last flow and pressure,
//              statistics) and the guard's bookkeeping (mach_max, mass_initial, density_deviation_max, ...)
//   /sph       scenes with SPH (SphCoupling::save): every particle array in the particles' order, the SPH
//              solver's clock, counters and wall bookkeeping, the coupler's substep and compliance statistics
//   /run       run()'s loop state (RunState): time-series rows, the last fields the guard passed, the steady and
//              periodic detectors, the snapshot list (with each snapshot's particle count), force samples and
//              the wall time so far (absent in a file written by Simulation::write_checkpoint)
//   /snapshots the snapshots run() wrote to fields.h5 so far (copied back into the new fields.h5 on restart)
// Not stored, because they are rebuilt identically from the case: geometry, wall links, openings' layout,
// sponge layers, the rheology relaxation table (built on the first step from the model), inlet waveforms, the SPH
// parameters and walls, and the SPH cell and neighbour lists (rebuilt from the particles every step before use).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../io/checkpoint_file.hpp"
#include "hemo/coupling/simulation.hpp"
#include "hemo/windkessel/cycle_convergence.hpp"

namespace hemo::detail {

using io::CheckpointReader;
using io::CheckpointWriter;

inline constexpr long checkpoint_format_version = 1;

// The case identity a checkpoint is tied to: FNV-1a (64 bit, hex) of the resolved case JSON without its /output
// block (where the results go does not change them). Keys are sorted by nlohmann::json, numbers printed to
// round-trip, so the text and the hash depend only on the values.
std::string case_identity(const nlohmann::json& resolved);
std::string case_hash(const nlohmann::json& resolved);

struct CheckpointHeader {
  long step = 0;         // steps done when it was written
  long total = 0;        // the run length of the run that wrote it
  double time_s = 0;
  bool has_run_state = false;
};

// Opens the checkpoint and refuses (io::CaseError, one line) a file that is missing, not a hemo checkpoint, of
// another format, or of another case (naming the first key that differs).
CheckpointHeader read_checkpoint_header(const std::string& path, const Scene& scene);

// run()'s loop state (src/coupling/run.cpp).
struct RunState {
  // The last fields that passed the guard (steady-state change, final fields after a divergence).
  std::vector<double> good_velocity, good_pressure, good_density;
  double good_time_s = 0;
  long good_step = 0;
  double last_change = 0;
  std::vector<std::vector<double>> series;  // timeseries.csv columns so far (column 0: time)
  std::vector<long> snapshot_steps;         // snapshots written to fields.h5 (group /snapshots/<step>)
  std::vector<double> snapshot_times;
  std::optional<windkessel::CycleConvergence::State> cycles;
  std::vector<double> force_t, force_cd, force_cl;
  double wall_s = 0;  // wall time spent so far
  // Particles in each snapshot's /snapshots/<step>/sph group (0: none), by snapshot: the restarted run's
  // fields.xdmf lists their particle grids. Absent (all 0) in files of runs without SPH.
  std::vector<std::int64_t> snapshot_particles;
};

// Throws io::CaseError if the simulation has state a checkpoint cannot hold, so that a run refuses
// --checkpoint-every before any work rather than at its first checkpoint, and no checkpoint that would restart
// wrongly is ever written. Every module's state is held now (the SPH particles since SphCoupling::save), so it
// passes every simulation; it stays the one place a future module without checkpoint support is refused.
void require_checkpointable(const Simulation& sim);

// Writes <path> atomically (path + ".part", then a rename): the header, the engine's state, the run state if
// given, and the /snapshots group of `snapshots_from` if that file exists and has one.
void write_checkpoint(const Simulation& sim, const std::string& path, const RunState* run,
                      const std::string& snapshots_from);

// Restores a checkpoint into a Simulation built from the case it was written from; returns the run state if the
// file has one. Throws io::CaseError (one line) for a file of another case or lattice.
std::optional<RunState> restore_checkpoint(Simulation& sim, const std::string& path);

// Copies the checkpoint's /snapshots group (if any) into an HDF5 file, typically the fields.h5.part that run()'s
// io::FieldFile holds open.
void copy_checkpoint_snapshots(const std::string& checkpoint, const std::string& fields_file);

// The EngineBase part of the engine state (openings and bookkeeping), called by EngineT::save_state/load_state.
void save_engine_bookkeeping(const EngineBase& e, CheckpointWriter& out);
void load_engine_bookkeeping(EngineBase& e, const CheckpointReader& in);

}  // namespace hemo::detail
