#pragma once
// One run of a study: the case at one refinement, run by hemo::run without outputs, and what it cost and gave.
// Cost: wall time of the step loop (summary wall_time_s) and of the whole run (setup included), CPU time of the
// process during the run (all threads; on a shared machine cpu/wall < threads says the cores were busy), MLUPS
// (fluid-cell updates / s / 1e6). Memory: the model's lattice bytes (summary lattice.bytes_per_cell x nx ny) and the
// process high-water mark VmHWM (/proc/self/status) read after the run; levels share one process, so VmHWM only
// grows and is the peak of every run so far.
// Key outputs (in this order, when the summary has them): velocity.max_m_s, wss.max_Pa, wss.mean_Pa,
// forces.c_D, forces.c_L, geometry.stenosis_percent, velocity.amplification, pressure_drop_mmHg.max / .mean,
// recirculation_length_m (stenosed vessels), windkessel.<face><k>.pressure[_min|_max]_mmHg, and every
// number of the summary's validation block (validation.<name>) except the cell counts and analytic values.
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "hemo/coupling/scene.hpp"
#include "level_scene.hpp"

namespace hemo::study {

struct RunRecord {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::string series;          // the series label ("case", "collision=bgk", ...)
  Variant variant;
  int level = 0;               // 0: the study's coarsest level
  int refinement = 0;          // k: dx = dx_case 2^-k
  double dx_m = 0, dt_s = 0, tau = 0, mach_estimate = 0;
  std::string collision, walls, precision;  // as run
  int nx = 0, ny = 0;
  long cells = 0, fluid_cells = 0, steps = 0;
  std::string status, message;  // completed | diverged | failed
  double wall_time_s = 0, total_time_s = 0, cpu_time_s = 0, mlups = 0;
  double bytes_per_cell = 0, model_bytes = 0;
  double vmhwm_bytes = 0;      // process peak after this run
  double load_average = nan;   // 1-minute load average at the end of the run
  bool steady_reached = false;
  double steady_last_change = nan;
  std::vector<std::pair<std::string, double>> outputs;  // key outputs
  nlohmann::json validation;   // the summary's validation block (null without a reference)
  double error = nan;          // the run's error (see study_report.hpp)
  std::string error_kind;
  double output(const std::string& key) const {
    for (const auto& [k, v] : outputs)
      if (k == key) return v;
    return nan;
  }
};

// VmHWM of this process in bytes (0 if /proc is not readable).
double peak_resident_bytes();

// The key outputs of a summary, in the documented order.
std::vector<std::pair<std::string, double>> key_outputs(const nlohmann::json& summary);

// Runs one scene (no output files) and records it; a divergence or an exception is recorded, not thrown.
RunRecord run_one(const Scene& scene, int threads);

}  // namespace hemo::study
