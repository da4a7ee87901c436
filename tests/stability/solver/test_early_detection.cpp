// A divergence caught while its values still say where it started (issue: a lid-driven cavity at Re 10000 on
// 128^2 was first checked 768 steps in, its density already [-4e148, 8e148], the diagnosis "non-finite values at
// cell (0, 0)", naming neither the limit that tripped nor the place).
//
// Case cases/stability/cavity_re10000.json: the square cavity L = 12.8 mm, dx = 0.1 mm (128 x 128), the lid at
// U = 0.78 m/s, nu = 1e-6 m^2/s: Re = U L / nu = 9984; BGK at tau = 0.50384 (nu_lb = 0.00128, dt = 12.8 us, the
// lid at 0.1 in lattice units, Ma 0.17). BGK this close to tau = 1/2 is unstable there (Ghia et al. 1982 resolve
// Re 10000 on 257^2 with a stable scheme; the lattice Boltzmann needs a finer grid, TRT or a larger tau).
//
// Reference: the same run with the guard's whole-lattice check after every step, which trips at the first step
// with a lattice Mach number above run.mach_limit (0.3) at the lid's upstream corner. Asserted: with the guard at
// its default interval (767 steps here) the run between checks, which tests one row in 32 each step
// (Simulation::sampled_health_trips), stops within 32 steps of that one (every row is tested once in 32 steps),
// and its diagnosis names the Mach limit and a cell next to the lid, as the every-step check does (measured: the
// every-step check trips at step 175 at Mach 0.308, the sampled one at step 190 at Mach 0.70, both at the lid's
// upstream corner; with one row in 16 it tripped at step 175 too, at twice the cost).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "hemo/coupling/simulation.hpp"
#include "hemo/io/case_reader.hpp"

namespace fs = std::filesystem;

namespace {

hemo::RunResult run_cavity(long check_interval_steps, const std::string& tag) {
  hemo::Scene sc = hemo::io::read_case_file(std::string(HEMO_SOURCE_DIR) + "/cases/stability/cavity_re10000.json");
  sc.run.check_interval_steps = check_interval_steps;
  const fs::path dir = fs::temp_directory_path() / ("hemo_cavity_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  hemo::RunOptions opt;
  opt.output_directory = dir.string();
  opt.threads = 1;
  opt.quiet = true;
  opt.write_outputs = false;
  hemo::RunResult res = hemo::run(sc, opt);
  fs::remove_all(dir);
  std::printf("[cavity Re 10000, check every %ld steps] %s at step %ld: %s\n", check_interval_steps,
              res.status.c_str(), res.summary["steps"].get<long>(), res.message.c_str());
  return res;
}

}  // namespace

TEST_CASE("A cavity at Re 10000 with BGK at tau 0.5038 stops within 32 steps of the limit it crossed, saying which",
          "[stability][solver]") {
  const hemo::RunResult every_step = run_cavity(1, "every");
  REQUIRE(every_step.status == "diverged");
  const long first = every_step.summary["steps"].get<long>();
  CHECK(every_step.message.find("lattice Mach number") != std::string::npos);

  const hemo::RunResult between = run_cavity(0, "default");  // 0: the guard's default interval
  REQUIRE(between.status == "diverged");
  CHECK(between.exit_code == 3);
  const long caught = between.summary["steps"].get<long>();
  CHECK(caught >= first);
  CHECK(caught < first + 32);
  CHECK(caught < 767);  // before the guard's first whole-lattice check
  CHECK(between.message.find("lattice Mach number") != std::string::npos);
  CHECK(between.message.find("non-finite") == std::string::npos);
  CHECK(between.message.find(", y = 0.012") != std::string::npos);  // y >= 12.0 mm: the 8 rows under the lid
}
