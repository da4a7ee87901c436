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

// After a failure while the outputs were being written (a full disk, say): the files this run wrote are removed
// (its staging directory; the earlier results were not touched), and the message says so and names the
// checkpoint that stays (a CaseError is bad input and stays one).
[[noreturn]] void fail_outputs(detail::RunWriters& writers, const std::string& dir) {
  writers.discard();
  try {
    throw;
  } catch (const io::CaseError&) {
    throw;
  } catch (const std::exception& e) {
    const fs::path checkpoint = fs::path(dir) / "checkpoint.h5";
    std::error_code ec;
    std::string m = std::string(e.what()) + "; this run's outputs were removed and " + dir +
                    " holds what it held before";
    if (fs::exists(checkpoint, ec))
      m += "; " + checkpoint.string() + " is kept (continue with --restart " + checkpoint.string() + ")";
    throw std::runtime_error(m);
  }
}

// Whether a restart continues from a checkpoint in its own output directory: then the publication keeps that
// checkpoint and the pictures of the steps before it (io::publish_outputs).
bool restarts_here(const std::string& dir, const RunOptions& opt) {
  std::error_code ec;
  return !opt.restart.empty() && fs::equivalent(fs::path(opt.restart).parent_path(), dir, ec);
}

// How the step loop ended: "completed", "stopped" (RunOptions::stop_after), "diverged" with the guard's message,
// or "interrupted" by `signal` with the checkpoint's message; and the wall time of this process's steps.
struct LoopEnd {
  std::string status = "completed", message;
  int signal = 0;
  double wall_s = 0;
  bool checkpointed = false;  // this run wrote checkpoint.h5
};

// The steps from the simulation's current one to the end (or stop_after steps), with the monitors and writers at
// their intervals; wall_before is the wall time of the run before its checkpoint.
LoopEnd step_loop(Simulation& sim, detail::RunMonitors& monitors, detail::RunWriters& writers, const RunOptions& opt,
                  const std::string& dir, double wall_before) {
  const long total = sim.parameters().steps, first_step = sim.steps_done();
  const long out_every = sim.scene().run.output_interval_steps, progress_every = std::max(1L, total / 100);
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const std::string checkpoint = (fs::path(dir) / "checkpoint.h5").string();
  LoopEnd end;
  const auto write_checkpoint = [&] {
    double wall_s = wall_before + elapsed();
    detail::write_checkpoint(sim, checkpoint, run_state(monitors, writers, wall_s), writers.fields_part());
    end.checkpointed = true;
    return checkpoint;
  };
  const long last_step = opt.stop_after > 0 ? std::min(total, first_step + opt.stop_after) : total;
  while (sim.steps_done() < last_step) {
    if (opt.interrupt && (end.signal = opt.interrupt->load()) != 0) break;  // the state of the last whole step
    sim.step();
    const long s = sim.steps_done();
    // The guard's whole-lattice check at its interval; between, one row in 32 each step, so that a
    // divergence is caught within 32 steps of crossing a limit, while its values still say where it started.
    const bool check_due = monitors.due(s, monitors.check_interval());
    if (check_due || sim.sampled_health_trips()) {
      end.message = sim.check_health();
      if (!end.message.empty()) {
        end.status = "diverged";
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
    if (opt.checkpoint_every > 0 && s % opt.checkpoint_every == 0) write_checkpoint();  // a restart goes on at s + 1
    if (opt.progress && (s % progress_every == 0 || s == total))
      opt.progress(StepProgress{s, total, sim.time_s(), wall_before + elapsed(),
                                double(s - first_step) * double(sim.grid().cells()) / std::max(elapsed(), 1e-9) / 1e6});
  }
  if (end.status == "completed" && last_step < total && sim.steps_done() == last_step) end.status = "stopped";
  if (end.signal != 0) {
    end.status = "interrupted";
    end.message = interruption(sim, end.signal, total, write_checkpoint);
  }
  end.wall_s = wall_before + elapsed();
  return end;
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
  try {
    // The snapshots written before the checkpoint go into the new fields.h5 first.
    if (opt.write_outputs && !opt.restart.empty())
      detail::copy_checkpoint_snapshots(opt.restart, writers.fields_part());
    double wall_before = 0;  // wall time of the run before its checkpoint
    // Restored after the setup above, which samples the fresh simulation (the stenosis monitor's first sample):
    // the restored state replaces it with the interrupted run's own.
    const bool restart = !opt.restart.empty();
    if (restart && !detail::restore_checkpoint(sim, opt.restart, run_state(monitors, writers, wall_before)))
      monitors.restart_from(sim);  // a Simulation::write_checkpoint file: no loop state
    const LoopEnd end = step_loop(sim, monitors, writers, opt, dir, wall_before);
    RunRecord record = monitors.record();
    record.diagnosis = end.message;
    const int code = end.status == "diverged" ? 3 : end.status == "interrupted" ? 128 + end.signal : 0;
    RunResult result{end.status, code, end.message, build_summary(sim, end.status, end.wall_s, &record),
                     sim.parameters().steps};
    if (opt.write_outputs) {
      result.summary["case"] = detail::resolved_case(sim);
      // An earlier run's checkpoint.h5 goes with its results, unless this run continued from it or replaced it.
      const bool here = restarts_here(dir, opt);
      writers.finish(sim, end.status, monitors.last_good(), result.summary, here ? p.restart_step : -1,
                     !here && !end.checkpointed);
    }
    return result;
  } catch (...) {
    fail_outputs(writers, dir);
  }
}

}  // namespace hemo
