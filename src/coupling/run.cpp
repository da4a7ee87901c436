// run(): a scene from the first step to its outputs. The loop steps the simulation and hands each step to the
// monitors (stability guard, steady and periodic state, forces) and the writers (snapshots, time series,
// checkpoints) at their intervals; what they hold goes into the summary and the output files at the end.
#include <omp.h>

#include <algorithm>
#include <csignal>
#include <chrono>
#include <filesystem>
#include <iostream>

#include "../io/state_table.hpp"
#include "checkpoint.hpp"
#include "hemo/coupling/summary.hpp"
#include "hemo/io/case_reader.hpp"
#include "hemo/io/json_section.hpp"
#include "run_monitors.hpp"
#include "run_writers.hpp"

namespace hemo {

namespace fs = std::filesystem;

namespace {

// The run length (a restart runs to --steps if given, else to the end the interrupted run was going to) and the
// checkpoint's step.
struct RunPlan {
  OutputTarget target;
  std::optional<long> steps;
  long restart_step = 0;
};

RunPlan plan(const Scene& scene, const RunOptions& opt) {
  RunPlan p{output_target(scene, opt), opt.steps, 0};
  if (opt.restart.empty()) return p;
  const detail::CheckpointHeader h = detail::read_checkpoint_header(opt.restart, scene);
  p.restart_step = h.step;
  if (!p.steps) p.steps = h.total;
  if (*p.steps <= h.step)
    throw io::CaseError(opt.restart + ": the checkpoint is at step " + std::to_string(h.step) +
                        " and the run ends at step " + std::to_string(*p.steps) +
                        ": nothing to continue (give --steps beyond it)");
  return p;
}

void announce(const Simulation& sim, const RunOptions& opt, const RunPlan& p) {
  if (opt.quiet) return;
  const DerivedParameters& d = sim.parameters();
  const Scene& scene = sim.scene();
  std::cerr << "hemo: " << scene.name << ": " << sim.coupler().descriptor() << " " << d.nx << " x " << d.ny
            << (d.dimension > 2 ? " x " + std::to_string(d.nz) : "") << ", dx = " << d.dx_m << " m, dt = " << d.dt_s
            << " s, tau = " << d.tau << ", nu_lb = " << d.nu_lattice << ", Ma ~ " << d.mach_estimate
            << ", Re = " << d.reynolds << " (U = " << d.reference_velocity_m_s << " m/s, L = " << d.reference_length_m
            << " m), " << d.steps << " steps, collision " << name(scene.lbm.collision) << ", " << name(scene.lbm.precision)
            << "\n";
  for (const auto& w : d.warnings) std::cerr << "hemo: warning: " << w << "\n";
  if (!opt.restart.empty()) std::cerr << "hemo: restarting from " << opt.restart << " at step " << p.restart_step << "\n";
}

// The loop state of a restart: the monitors', the writers' and the wall time so far.
detail::RunStateTable run_state(detail::RunMonitors& monitors, detail::RunWriters& writers, double& wall_s) {
  return [&monitors, &writers, &wall_s](io::StateTable& t) {
    monitors.state(t);
    writers.state(t);
    t.scalar("wall_s", wall_s);
  };
}

// What an interrupted run says: the signal, the step, and the checkpoint write_checkpoint() returns the path of
// (or why there is none: a lumen the walls moved cannot be checkpointed yet).
template <class Write>
std::string interruption(const Simulation& sim, int signal, long total, Write&& write_checkpoint) {
  const std::string name = signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "signal " + std::to_string(signal);
  std::string m = "interrupted by " + name + " at step " + std::to_string(sim.steps_done()) + " of " +
                  std::to_string(total) + " (t = " + io::show_number(sim.time_s()) + " s)";
  try {
    const std::string file = write_checkpoint();
    return m + "; checkpoint " + file + " (continue with --restart " + file + ")";
  } catch (const std::exception& e) {
    return m + "; no checkpoint: " + e.what();
  }
}

}  // namespace

RunResult run(const Scene& scene, const RunOptions& opt) {
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const RunPlan p = plan(scene, opt);
  Simulation sim(scene, p.steps);
  announce(sim, opt, p);
  const std::string& dir = p.target.directory;
  if (opt.write_outputs || opt.checkpoint_every > 0) io::prepare_output_directory(dir, p.target.overwrite);
  detail::RunMonitors monitors(sim);
  detail::RunWriters writers(sim, dir, opt.write_outputs, monitors.has_stenosis());
  // The snapshots written before the checkpoint go into the new fields.h5 first.
  if (opt.write_outputs && !opt.restart.empty()) detail::copy_checkpoint_snapshots(opt.restart, writers.fields_part());
  double wall_before = 0;  // wall time of the run before its checkpoint
  // Restored after the setup above, which samples the fresh simulation (the stenosis monitor's first sample): the
  // restored state replaces it with the interrupted run's own.
  if (!opt.restart.empty() && !detail::restore_checkpoint(sim, opt.restart, run_state(monitors, writers, wall_before)))
    monitors.restart_from(sim);  // a Simulation::write_checkpoint file: no loop state
  const long total = sim.parameters().steps, first_step = sim.steps_done();
  const long out_every = scene.run.output_interval_steps, progress_every = std::max(1L, total / 100);
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::string status = "completed", message;
  const long last_step = opt.stop_after > 0 ? std::min(total, first_step + opt.stop_after) : total;
  int signal = 0;
  while (sim.steps_done() < last_step) {
    if (opt.interrupt && (signal = opt.interrupt->load()) != 0) break;  // the state of the last whole step
    sim.step();
    const long s = sim.steps_done();
    // The guard's whole-lattice check at its interval; between, one row in 32 each step, so that a
    // divergence is caught within 32 steps of crossing a limit, while its values still say where it started.
    const bool check_due = monitors.due(s, monitors.check_interval());
    if (check_due || sim.sampled_health_trips()) {
      message = sim.check_health();
      if (!message.empty()) {
        status = "diverged";
        break;
      }
      if (check_due && monitors.steady(sim)) break;
    }
    const bool periodic = monitors.periodic(sim);
    if (out_every > 0 && s % out_every == 0) writers.snapshot(sim);
    if (periodic) break;
    if (monitors.due(s, monitors.series_interval())) {
      monitors.sample(sim);
      writers.series_row(sim);
    }
    if (opt.checkpoint_every > 0 && s % opt.checkpoint_every == 0) {  // a restart continues with step s + 1
      double wall_s = wall_before + elapsed();
      detail::write_checkpoint(sim, (fs::path(dir) / "checkpoint.h5").string(), run_state(monitors, writers, wall_s),
                               writers.fields_part());
    }
    if (opt.progress && (s % progress_every == 0 || s == total))
      opt.progress(StepProgress{s, total, sim.time_s(), wall_before + elapsed(),
                                double(s - first_step) * double(sim.grid().cells()) / std::max(elapsed(), 1e-9) / 1e6});
  }
  if (status == "completed" && last_step < total && sim.steps_done() == last_step) status = "stopped";
  if (signal != 0) {
    status = "interrupted";
    message = interruption(sim, signal, total, [&] {
      double wall_s = wall_before + elapsed();
      detail::write_checkpoint(sim, (fs::path(dir) / "checkpoint.h5").string(), run_state(monitors, writers, wall_s),
                               writers.fields_part());
      return (fs::path(dir) / "checkpoint.h5").string();
    });
  }
  RunRecord record = monitors.record();
  record.diagnosis = message;
  const int code = status == "diverged" ? 3 : status == "interrupted" ? 128 + signal : 0;
  RunResult result{status, code, message, build_summary(sim, status, wall_before + elapsed(), &record), total};
  if (opt.write_outputs) {
    result.summary["case"] = detail::resolved_case(sim);
    writers.finish(sim, status, monitors.last_good(), result.summary);
  }
  return result;
}

}  // namespace hemo
