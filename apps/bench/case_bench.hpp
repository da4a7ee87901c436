#pragma once
// hemo-bench --case FILE [--steps N]: runs the first N steps of a case exactly as hemo-solve would run the whole
// case (the same monitors, sampling intervals and outputs, written into a temporary directory that is removed
// afterwards; RunOptions::stop_after) and prints the time of a step split into its parts: LBM, SPH, the LBM-SPH
// coupling, the compliant walls, and the rest (monitors, stability guard, outputs), then the whole run projected
// from it. Exit 2 on a bad case, as hemo-solve. --teams runs it on one thread, on all with fixed OpenMP teams and on
// all with the teams chosen by measurement (lbm.threads and sph.threads 0, coupling/team_size_tuner.hpp); --busy
// keeps one core busy with another process meanwhile (the shared machine the tuner is for).
#include <omp.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include "hemo/coupling/simulation.hpp"
#include "hemo/io/case_reader.hpp"

namespace hemo::bench {

// Runs the first `steps` steps of a scene into a temporary directory (removed afterwards).
inline RunResult time_case(const Scene& scene, long steps, int threads) {
  namespace fs = std::filesystem;
  std::string dir = (fs::temp_directory_path() / "hemo-bench-case-XXXXXX").string();
  if (!mkdtemp(dir.data())) throw std::runtime_error("cannot create a temporary directory in " + fs::temp_directory_path().string());
  RunOptions opt;
  opt.output_directory = (fs::path(dir) / "out").string();
  opt.threads = threads;
  opt.quiet = true;
  opt.stop_after = steps;
  try {
    RunResult r = run(scene, opt);
    fs::remove_all(dir);
    return r;
  } catch (...) {
    fs::remove_all(dir);
    throw;
  }
}

inline void print_split(const std::string& file, const Scene& scene, const RunResult& r, int threads) {
  const auto& s = r.summary;
  const long done = s["steps"].get<long>();
  const double wall = s["wall_time_s"].get<double>(), fluid = s["lattice"]["fluid_cells"].get<double>();
  const auto& t = s["timing"];
  const double lbm = t["lbm_s"], sph = t["sph_s"], coupling = t["coupling_s"];
  const double walls = t.contains("walls_s") ? t["walls_s"].get<double>() : 0.0;
  const double rest = wall - lbm - sph - coupling - walls;
  const auto& team = t["lbm_threads"];
  std::printf("case %s: %ld of %ld steps (%s), %.0f fluid cells, %s %s, %d threads (LBM team: %s, %.0f%% of the "
              "steps on %d)\n",
              file.c_str(), done, r.planned_steps, r.status.c_str(), fluid,
              s["lattice"]["collision"].get<std::string>().c_str(), s["lattice"]["precision"].get<std::string>().c_str(),
              threads, team["chosen_by"].get<std::string>().c_str(), 100 * team["share_of_steps_on_max"].get<double>(),
              team["max"].get<int>());
  const auto row = [&](const char* part, double seconds) {
    std::printf("  %-34s %9.3f s  %8.2f us/step  %5.1f%%\n", part, seconds, 1e6 * seconds / double(done),
                100 * seconds / wall);
  };
  row("LBM (collide-stream, openings)", lbm);
  if (scene.sph) row("SPH", sph), row("coupling (LBM <-> SPH)", coupling);
  if (t.contains("walls_s")) row("compliant walls and lumen", walls);
  row("monitors, guard and outputs", rest);
  row("whole step", wall);
  std::printf("LBM M fluid-cell updates/s %.2f; whole step %.2f\n", fluid * double(done) / lbm / 1e6,
              fluid * double(done) / wall / 1e6);
  std::printf("projected run of %ld steps: %.1f s\n", r.planned_steps, wall / double(done) * double(r.planned_steps));
}

// A process that keeps one core busy until it is killed (hemo-bench --case --busy): the load a shared machine puts
// beside a run.
class BusyProcess {
 public:
  BusyProcess() : pid_(fork()) {
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlives the benchmark
      volatile unsigned long spin = 0;
      for (;;) spin = spin + 1;
    }
    if (pid_ < 0) throw std::runtime_error("cannot fork the busy process");
  }
  ~BusyProcess() {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  BusyProcess(const BusyProcess&) = delete;
  BusyProcess& operator=(const BusyProcess&) = delete;

 private:
  pid_t pid_;
};

// teams: the case three times, on one thread, on all threads with fixed teams (lbm.threads and sph.threads set to
// all), and on all threads with the teams chosen by measurement (both 0), in that order; busy: with one core kept
// busy by another process throughout.
inline int bench_case(const std::string& file, long steps, int threads, bool teams, bool busy) {
  Scene scene;
  try {
    scene = io::read_case_file(file);
  } catch (const io::CaseError& e) {
    std::cerr << "hemo-bench: error: " << e.what() << "\n";
    return 2;
  }
  const int all = threads > 0 ? threads : omp_get_max_threads();
  try {
    std::optional<BusyProcess> load;
    if (busy) load.emplace(), std::printf("one core kept busy by process beside the run\n");
    if (!teams) {
      const RunResult r = time_case(scene, steps, all);
      print_split(file, scene, r, all);
      return r.exit_code;
    }
    Scene fixed = scene, tuned = scene, one = scene;
    fixed.lbm.threads = all, tuned.lbm.threads = 0, one.lbm.threads = 1;
    if (scene.sph) fixed.sph->threads = all, tuned.sph->threads = 0, one.sph->threads = 1;
    double walls[3];
    const char* names[3] = {"1 thread", "all threads, fixed teams", "all threads, teams by measurement"};
    const Scene* scenes[3] = {&one, &fixed, &tuned};
    for (int k = 0; k < 3; ++k) {
      const RunResult r = time_case(*scenes[k], steps, k == 0 ? 1 : all);
      std::printf("--- %s\n", names[k]);
      print_split(file, *scenes[k], r, k == 0 ? 1 : all);
      walls[k] = r.summary["wall_time_s"].get<double>();
      if (r.exit_code != 0) return r.exit_code;
    }
    std::printf("wall time of %ld steps: 1 thread %.3f s, %d fixed %.3f s (%.2fx), %d by measurement %.3f s "
                "(%.2fx)\n",
                steps, walls[0], all, walls[1], walls[1] / walls[0], all, walls[2], walls[2] / walls[0]);
  } catch (const std::exception& e) {
    std::cerr << "hemo-bench: error: " << file << ": " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace hemo::bench
