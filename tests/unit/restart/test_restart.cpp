// Checkpoint and restart. Reference: the uninterrupted run itself. A restart is exact or wrong, so every
// comparison is == on the raw doubles (no tolerance): 2N steps straight against N steps, a checkpoint, and N more
// steps of a fresh Simulation restored from the file; and run() killed after a checkpoint then restarted against
// run() straight through. The same for a coupled LBM + SPH case (particles, compliant walls, buffers), where the
// particle arrays, the SPH solver's counters and the summary's sph block must match bit for bit too.
#include <catch2/catch.hpp>

#include <atomic>
#include <csignal>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "hemo/coupling/simulation.hpp"
#include "hemo/io/case_reader.hpp"
#include "hemo/io/output_files.hpp"

namespace fs = std::filesystem;

namespace {

// A pulsatile stenosis (50%, Bouzidi walls) of Carreau-Yasuda blood behind a sinusoidal inlet, with an RCR
// outlet: every kind of state a checkpoint carries (populations, per-cell tau, Windkessel, opening statistics).
// 100 Hz so that the run's periodic-state detector completes cycles within a few thousand steps.
nlohmann::json case_json(const std::string& precision) {
  return nlohmann::json::parse(R"({
    "name": "restart_test",
    "geometry": {"type": "stenosis", "length_m": 0.01, "height_m": 0.0024, "lumen_diameter_m": 0.002,
                 "severity_percent": 50, "sigma_m": 0.001, "dx_m": 1e-4},
    "fluid": {"density_kg_m3": 1060, "viscosity": {"preset": "carreau_yasuda_boyd_2007"}},
    "lbm": {"collision": "trt", "walls": "bouzidi", "dt_s": 2e-5, "precision": ")" + precision + R"("},
    "boundaries": {
      "left": {"type": "velocity_inlet", "profile": "parabolic",
               "waveform": {"type": "sinusoid", "mean_m_s": 0.1, "amplitude_m_s": 0.05, "frequency_Hz": 100.0}},
      "right": {"type": "windkessel", "model": "rcr", "R_p_Pa_s_m3": 1e8, "C_m3_Pa": 2e-10, "R_d_Pa_s_m3": 9e8,
                "initial_pressure_Pa": 300},
      "bottom": {"type": "wall"}, "top": {"type": "wall"}
    },
    "run": {"steps": 1300, "output_interval_steps": 250},
    "output": {"png": [], "xdmf": false}
  })");
}

hemo::Scene scene(const std::string& precision) { return hemo::io::read_case(case_json(precision), "restart_test.json"); }

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("hemo_test_restart_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// Steps with the stability guard every 50 steps, as run() does (it feeds mach_max and density_deviation_max).
void advance(hemo::Simulation& sim, long n) {
  for (long k = 0; k < n; ++k) {
    sim.step();
    if (sim.steps_done() % 50 == 0) REQUIRE(sim.check_health().empty());
  }
}

void require_same_state(const hemo::Simulation& a, const hemo::Simulation& b) {
  REQUIRE(a.steps_done() == b.steps_done());
  REQUIRE(a.time_s() == b.time_s());
  CHECK(a.velocity() == b.velocity());
  CHECK(a.pressure() == b.pressure());
  CHECK(a.viscosity() == b.viscosity());
  CHECK(a.stress() == b.stress());
  CHECK(a.mach_max() == b.mach_max());
  const auto oa = a.openings(), ob = b.openings();
  REQUIRE(oa.size() == ob.size());
  for (std::size_t k = 0; k < oa.size(); ++k) {
    CHECK(oa[k].pressure_Pa == ob[k].pressure_Pa);  // the Windkessel's outlet pressure
    CHECK(oa[k].flow_m3_s == ob[k].flow_m3_s);
    CHECK(oa[k].flow_mean_m3_s == ob[k].flow_mean_m3_s);
    CHECK(oa[k].pressure_min_Pa == ob[k].pressure_min_Pa);
    CHECK(oa[k].pressure_max_Pa == ob[k].pressure_max_Pa);
  }
}

// The restart case with SPH: particles at 0.2 mm (2 lattice cells) through the stenosis, ~1100 particles with the
// wall layers and buffers, compliant walls (distensibility as the carotid case's), and an omega ramp of 4 ms
// (200 steps) so that the compliance regression sums are running at the checkpoint. The particles are re-sorted
// by cell every 50 SPH steps; the checkpoint at LBM step 426 (about two SPH substeps per LBM step from the relaxed
// start) lies between two re-sorts, in a permuted particle order (asserted below).
nlohmann::json sph_case_json() {
  nlohmann::json c = case_json("double");
  c["name"] = "restart_sph_test";
  c["sph"] = {{"particle_spacing_m", 2e-4},
              {"distensibility_1_Pa", 2e-5},
              {"omega_ramp_s", 0.004},
              {"velocity_omega", 0.03}};
  return c;
}

// Bit for bit (NaN matches NaN, -0 does not match +0), for the splatted fields that hold NaN where no particle
// reaches and for the arrays whose signed zeros matter to nothing but must still be restored exactly.
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Every state dataset of two checkpoints: the raw populations (the LBM state itself), every SPH particle array,
// the SPH solver's clock and counters and the coupler's statistics (the named entries of their state tables).
// Not /engine/step_times (wall clock).
void require_same_checkpoint_state(const std::string& fa, const std::string& fb) {
  for (const std::string set :
       {"/engine/populations", "/engine/steps", "/engine/openings/capacitor_pressure_Pa", "/sph/particles/count",
        "/sph/particles/x", "/sph/particles/v", "/sph/particles/a", "/sph/particles/anchor",
        "/sph/particles/rest_offset", "/sph/particles/wall_force", "/sph/particles/rho", "/sph/particles/drho",
        "/sph/particles/p", "/sph/particles/mass", "/sph/particles/wall_distance", "/sph/particles/type",
        "/sph/particles/mobile", "/sph/solver/wetted", "/sph/solver/time_s", "/sph/solver/last_dt_s",
        "/sph/solver/density_half_dt_s", "/sph/solver/mobile_mass_min", "/sph/solver/steps",
        "/sph/solver/fluid_initial", "/sph/solver/leak_candidates", "/sph/solver/leaked", "/sph/solver/recycled",
        "/sph/solver/injected", "/sph/solver/created", "/sph/solver/initialized", "/sph/solver/has_mobile_walls",
        "/sph/solver/reference_pressure_Pa", "/sph/solver/reference_area_change_m2",
        "/sph/solver/reference_density_kg_m3", "/sph/coupling/lbm_steps", "/sph/coupling/substeps_total",
        "/sph/coupling/substeps_max", "/sph/coupling/compliance_sum_p", "/sph/coupling/compliance_sum_pa",
        "/sph/coupling/compliance_pairs", "/sph/coupling/wall_pressure_min_Pa", "/sph/coupling/wall_pressure_max_Pa",
        "/sph/coupling/pressure_smoothing_calls", "/sph/coupling/pressure_smoothing_change_sum_Pa"}) {
    INFO(set);
    const auto a = hemo::io::read_dataset(fa, set, nullptr), b = hemo::io::read_dataset(fb, set, nullptr);
    CHECK(!a.empty());
    CHECK(same_bits(a, b));
  }
}

void require_same_particles(const hemo::Simulation& a, const hemo::Simulation& b) {
  const hemo::SphParticles pa = a.sph_particles(), pb = b.sph_particles();
  REQUIRE(pa.count == pb.count);
  CHECK(same_bits(pa.positions, pb.positions));
  CHECK(same_bits(pa.velocity, pb.velocity));
  CHECK(same_bits(pa.pressure, pb.pressure));
  CHECK(same_bits(pa.displacement, pb.displacement));
  CHECK(pa.type == pb.type);
  // All but the SPH team-size record, which the wall clock sets (coupling/team_size_tuner.hpp).
  const auto without_threads = [](nlohmann::json j) {
    j.erase("threads");
    return j;
  };
  CHECK(without_threads(a.sph_summary()) == without_threads(b.sph_summary()));
  CHECK(without_threads(a.summary("completed", 0.0)["sph"]) == without_threads(b.summary("completed", 0.0)["sph"]));
  std::vector<double> ua, qa, ub, qb;
  a.sph_on_grid(ua, qa);
  b.sph_on_grid(ub, qb);
  CHECK(same_bits(ua, ub));
  CHECK(same_bits(qa, qb));
}

// Runs a scene straight into base/straight, then into base/interrupted killed at kill_step after a checkpoint every
// checkpoint_every steps, and restarts it from that checkpoint (outputs to its directory). Returns both
// summaries without the wall-clock keys.
std::pair<nlohmann::json, nlohmann::json> straight_and_restarted(const hemo::Scene& sc, const fs::path& base,
                                                                 long checkpoint_every, long kill_step,
                                                                 long expected_checkpoint_step) {
  hemo::RunOptions opt;
  opt.quiet = true;
  opt.output_directory = (base / "straight").string();
  const hemo::RunResult straight = hemo::run(sc, opt);
  REQUIRE(straight.exit_code == 0);

  opt.output_directory = (base / "interrupted").string();
  opt.checkpoint_every = checkpoint_every;
  opt.progress = [kill_step](const hemo::StepProgress& p) {
    if (p.step == kill_step) throw std::runtime_error("simulated kill");
  };
  // Any failure mid-run removes the run's staged outputs and names the checkpoint that stays (docs/outputs.md).
  const std::string checkpoint = (base / "interrupted" / "checkpoint.h5").string();
  REQUIRE_THROWS_WITH(hemo::run(sc, opt), Catch::StartsWith("simulated kill; this run's outputs were removed") &&
                                              Catch::EndsWith(checkpoint + " is kept (continue with --restart " +
                                                              checkpoint + ")"));
  REQUIRE(fs::exists(base / "interrupted" / "checkpoint.h5"));
  REQUIRE_FALSE(fs::exists(base / "interrupted" / "summary.json"));

  hemo::RunOptions again;
  again.quiet = true;
  again.restart = (base / "interrupted" / "checkpoint.h5").string();
  REQUIRE(hemo::checkpoint_step(again.restart, sc) == expected_checkpoint_step);
  const hemo::RunResult resumed = hemo::run(sc, again);
  REQUIRE(resumed.exit_code == 0);
  auto a = straight.summary, b = resumed.summary;
  for (auto* s : {&a, &b}) {
    for (const char* key : {"mlups", "wall_time_s", "timing"}) s->erase(key);
    if (s->contains("sph")) (*s)["sph"].erase("threads");  // the measured SPH team size (team_size_tuner.hpp)
  }
  return {a, b};
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST_CASE("A Simulation restored from a checkpoint continues bit for bit", "[unit][restart]") {
  const std::string precision = GENERATE(as<std::string>{}, "double", "float");
  INFO("precision " << precision);
  const hemo::Scene sc = scene(precision);
  const long N = 400;
  const fs::path dir = scratch("sim_" + precision);
  const std::string file = (dir / "checkpoint.h5").string();

  hemo::Simulation straight(sc);
  advance(straight, 2 * N);

  hemo::Simulation first(sc);
  advance(first, N);
  first.write_checkpoint(file);
  REQUIRE(fs::exists(file));
  REQUIRE_FALSE(fs::exists(file + ".part"));

  hemo::Simulation second(sc);
  REQUIRE(second.velocity() != first.velocity());  // a fresh Simulation is at rest: the comparison below has teeth
  second.restore_checkpoint(file);
  require_same_state(first, second);  // the state at step N, before any further step
  REQUIRE(second.viscosity() != straight.viscosity());
  advance(second, N);
  require_same_state(straight, second);
  fs::remove_all(dir);
}

TEST_CASE("run() killed after a checkpoint and restarted writes the uninterrupted run's outputs", "[unit][restart]") {
  // The checkpoint at step 650 lies inside the periodic detector's second cycle (period 500 steps) and between
  // snapshots (every 250 steps); the run's check and time-series intervals are the derived ones.
  const hemo::Scene sc = scene("double");
  const fs::path base = scratch("run");
  const auto [a, b] = straight_and_restarted(sc, base, 650, 663, 650);

  // The whole summary but for what the wall clock sets: Windkessel pressures, statistics, cycles and periodic
  // change, mass, mach_max, the steady detector, viscosity and WSS (over the run and final).
  CHECK(a["windkessel"][0]["cycles"] == 2);
  CHECK(a["steps"] == 1300);
  CHECK(a == b);
  for (const std::string set : {"/fields/velocity", "/fields/pressure", "/fields/viscosity", "/fields/wss",
                                "/snapshots/500/velocity", "/snapshots/1000/viscosity", "/snapshots/1250/pressure"}) {
    INFO(set);
    CHECK(hemo::io::read_dataset((base / "straight" / "fields.h5").string(), set, nullptr) ==
          hemo::io::read_dataset((base / "interrupted" / "fields.h5").string(), set, nullptr));
  }
  const std::string csv = text_of(base / "straight" / "timeseries.csv");
  CHECK(csv.size() > 1000);
  CHECK(csv == text_of(base / "interrupted" / "timeseries.csv"));
  fs::remove_all(base);
}

TEST_CASE("run() interrupted by a signal checkpoints, says so, and its restart writes the uninterrupted run's outputs",
          "[unit][restart]") {
  // hemo-solve's SIGINT / SIGTERM handler sets RunOptions::interrupt; here the progress callback sets it at step 663
  // (between snapshots, inside the periodic detector's second cycle), as a signal arriving during that step would.
  const hemo::Scene sc = scene("double");
  const fs::path base = scratch("interrupt");
  hemo::RunOptions opt;
  opt.quiet = true;
  opt.output_directory = (base / "straight").string();
  const hemo::RunResult straight = hemo::run(sc, opt);
  REQUIRE(straight.exit_code == 0);

  std::atomic<int> signal{0};
  opt.output_directory = (base / "interrupted").string();
  opt.interrupt = &signal;
  opt.progress = [&signal](const hemo::StepProgress& p) {
    if (p.step == 663) signal = SIGTERM;
  };
  const hemo::RunResult stopped = hemo::run(sc, opt);
  CHECK(stopped.status == "interrupted");
  CHECK(stopped.exit_code == 128 + SIGTERM);
  CHECK(stopped.summary["status"] == "interrupted");
  CHECK(stopped.summary["steps"] == 663);
  const std::string checkpoint = (base / "interrupted" / "checkpoint.h5").string();
  CHECK_THAT(stopped.message, Catch::StartsWith("interrupted by SIGTERM at step 663 of 1300 (t = ") &&
                                  Catch::EndsWith(" s); checkpoint " + checkpoint + " (continue with --restart " +
                                                  checkpoint + ")"));
  REQUIRE(hemo::checkpoint_step(checkpoint, sc) == 663);
  CHECK(text_of(base / "interrupted" / "summary.json").find("\"interrupted\"") != std::string::npos);

  hemo::RunOptions again;
  again.quiet = true;
  again.restart = checkpoint;
  const hemo::RunResult resumed = hemo::run(sc, again);
  REQUIRE(resumed.exit_code == 0);
  auto a = straight.summary, b = resumed.summary;
  for (auto* s : {&a, &b})
    for (const char* key : {"mlups", "wall_time_s", "timing"}) s->erase(key);
  CHECK(a == b);
  for (const std::string set : {"/fields/velocity", "/fields/pressure", "/snapshots/1000/viscosity"}) {
    INFO(set);
    CHECK(hemo::io::read_dataset((base / "straight" / "fields.h5").string(), set, nullptr) ==
          hemo::io::read_dataset((base / "interrupted" / "fields.h5").string(), set, nullptr));
  }
  CHECK(text_of(base / "straight" / "timeseries.csv") == text_of(base / "interrupted" / "timeseries.csv"));
  fs::remove_all(base);
}

TEST_CASE("run() stopped after N steps holds the state of N steps and reports the planned run", "[unit][restart]") {
  // Reference: a Simulation advanced N steps by hand. hemo-bench --case times a case through this stop; the run's
  // intervals stay those of the whole run, so the fields after N steps are the straight run's at step N.
  const hemo::Scene sc = scene("double");
  const long N = 400;
  hemo::Simulation by_hand(sc);
  advance(by_hand, N);

  const fs::path dir = scratch("stop_after");
  hemo::RunOptions opt;
  opt.quiet = true;
  opt.output_directory = dir.string();
  opt.force = true;
  opt.stop_after = N;
  const hemo::RunResult stopped = hemo::run(sc, opt);
  CHECK(stopped.status == "stopped");
  CHECK(stopped.exit_code == 0);
  CHECK(stopped.planned_steps == 1300);
  CHECK(stopped.summary["steps"] == N);
  CHECK(stopped.summary["status"] == "stopped");
  CHECK(hemo::io::read_dataset((dir / "fields.h5").string(), "/fields/velocity", nullptr) ==
        by_hand.snapshot(true).velocity);
  fs::remove_all(dir);
}

TEST_CASE("A checkpoint is refused for another case, precision or a missing file, in one line", "[unit][restart]") {
  const fs::path dir = scratch("bad");
  const std::string file = (dir / "checkpoint.h5").string();
  hemo::Simulation sim(scene("double"));
  advance(sim, 10);
  sim.write_checkpoint(file);

  auto other = case_json("double");
  other["lbm"]["dt_s"] = 2.5e-5;
  hemo::Simulation different(hemo::io::read_case(other, "other.json"));
  REQUIRE_THROWS_AS(different.restore_checkpoint(file), hemo::io::CaseError);
  REQUIRE_THROWS_WITH(different.restore_checkpoint(file),
                      file + ": checkpoint of another case: /lbm/dt_s is 2e-05 there, 2.5e-05 in other.json "
                             "(restart with the case it was written from)");
  hemo::Simulation in_float(scene("float"));
  REQUIRE_THROWS_WITH(in_float.restore_checkpoint(file), Catch::Contains("/lbm/precision is \"double\" there"));
  REQUIRE_THROWS_WITH(sim.restore_checkpoint(file + ".missing"), file + ".missing: no such checkpoint file");
  // Where the results go is not part of the case's identity.
  auto elsewhere = case_json("double");
  elsewhere["output"]["directory"] = "somewhere/else";
  hemo::Simulation moved(hemo::io::read_case(elsewhere, "restart_test.json"));
  REQUIRE_NOTHROW(moved.restore_checkpoint(file));
  REQUIRE(moved.steps_done() == 10);
  fs::remove_all(dir);
}

TEST_CASE("A coupled LBM + SPH Simulation restored from a checkpoint continues bit for bit", "[unit][restart][sph]") {
  const hemo::Scene sc = hemo::io::read_case(sph_case_json(), "restart_sph_test.json");
  const long N = 426;
  const fs::path dir = scratch("sph");
  const std::string file = (dir / "checkpoint.h5").string();

  hemo::Simulation straight(sc);
  REQUIRE(straight.has_sph());
  advance(straight, 2 * N);

  hemo::Simulation first(sc);
  advance(first, N);
  first.write_checkpoint(file);
  // The state at the checkpoint exercises the buffers and the walls: particles injected at the inlet and
  // recycled at the outlet (parked slots reused), walls displaced, the regression sums running.
  const auto at_checkpoint = first.sph_summary();
  INFO(at_checkpoint.dump());
  REQUIRE(at_checkpoint["particles_injected"].get<long>() > 0);
  REQUIRE(at_checkpoint["particles_recycled"].get<long>() > 0);
  REQUIRE(at_checkpoint["max_wall_displacement_m"].get<double>() > 0);
  REQUIRE(at_checkpoint["steps"].get<long>() > 400);
  REQUIRE(at_checkpoint["steps"].get<long>() % 50 != 0);  // between two re-sorts by cell

  hemo::Simulation second(sc);
  REQUIRE_FALSE(same_bits(second.sph_particles().positions, first.sph_particles().positions));  // teeth
  second.restore_checkpoint(file);
  require_same_state(first, second);
  require_same_particles(first, second);
  advance(second, N);
  require_same_state(straight, second);
  require_same_particles(straight, second);
  REQUIRE_FALSE(same_bits(second.sph_particles().positions, first.sph_particles().positions));

  // The whole raw state at 2N: both runs checkpointed and compared dataset by dataset.
  straight.write_checkpoint((dir / "straight.h5").string());
  second.write_checkpoint((dir / "restarted.h5").string());
  require_same_checkpoint_state((dir / "straight.h5").string(), (dir / "restarted.h5").string());
  fs::remove_all(dir);
}

TEST_CASE("run() of an SPH case killed after a checkpoint and restarted writes the uninterrupted run's outputs",
          "[unit][restart][sph]") {
  // Snapshots (with their particle groups) every 150 steps, the checkpoint at step 350 between the second and third.
  nlohmann::json c = sph_case_json();
  c["run"] = {{"steps", 600}, {"output_interval_steps", 150}, {"check_interval_steps", 50},
              {"timeseries_interval_steps", 10}};
  c["output"]["xdmf"] = true;
  const hemo::Scene sc = hemo::io::read_case(c, "restart_sph_test.json");
  const fs::path base = scratch("sph_run");
  const auto [a, b] = straight_and_restarted(sc, base, 350, 360, 350);
  REQUIRE(a.contains("sph"));
  CHECK(a["sph"]["particles_recycled"].get<long>() > 0);
  CHECK(a["sph"] == b["sph"]);
  CHECK(a == b);
  for (const std::string set :
       {"/fields/velocity", "/fields/pressure", "/fields/sph_velocity", "/fields/sph_pressure",
        "/fields/sph/positions", "/fields/sph/velocity", "/fields/sph/pressure", "/fields/sph/displacement",
        "/fields/sph/type", "/snapshots/150/sph/positions", "/snapshots/300/sph/pressure",
        "/snapshots/450/sph/displacement", "/snapshots/600/sph/velocity", "/snapshots/450/sph_pressure"}) {
    INFO(set);
    const auto x = hemo::io::read_dataset((base / "straight" / "fields.h5").string(), set, nullptr);
    CHECK(!x.empty());
    CHECK(same_bits(x, hemo::io::read_dataset((base / "interrupted" / "fields.h5").string(), set, nullptr)));
  }
  // fields.xdmf lists the particle grids of the snapshots written before the checkpoint, as the straight run's.
  const std::string xdmf = text_of(base / "straight" / "fields.xdmf");
  CHECK(xdmf.find("/snapshots/150/sph/positions") != std::string::npos);
  CHECK(xdmf.find("/snapshots/300/sph/positions") != std::string::npos);
  CHECK(xdmf == text_of(base / "interrupted" / "fields.xdmf"));
  CHECK(text_of(base / "straight" / "timeseries.csv") == text_of(base / "interrupted" / "timeseries.csv"));
  fs::remove_all(base);
}
