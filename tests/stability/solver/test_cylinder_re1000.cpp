// Stress cases 3 and 7: the DFG 2D cylinder geometry (Schaefer & Turek 1996, Notes Numer. Fluid Mech. 52:547:
// channel 2.2 x 0.41 m, D = 0.1 m at (0.2, 0.2), parabolic inflow) at Re = U_mean D / nu = 0.2 * 0.1 / 2e-5 = 1000,
// coarse: dx = 5 mm (D = 20 cells, 440 x 82), rho = 1, mu = 2e-5 Pa s, dt = 1 ms (tau = 0.5024, Ma_est = 0.137 with
// the blockage), 14 s (14000 steps). Case cases/stability/cylinder_re1000.json.
//
// What makes it run (measured, same grid and dt; docs/stability.md, "Cylinder at Re = 1000"):
//   - The start. Started impulsively (from rest at full inflow, or with the inlet profile carried through the
//     channel), the water hammer (a density pulse ~ Ma = 0.07, doubled where it reflects at the inlet: 12.5%) and
//     the quarter-wave mode between the velocity inlet and the pressure outlet (period 4 L / c_s = 3 s, barely
//     damped at tau = 0.5024) swing the density by 8% or more and drive the outlet cells past Ma 0.3
//     (regularized: step 900). The case ramps the inflow up over 4 s (ramp_s), longer than the mode's period:
//     the density then stays within 3.5% (the column's acceleration, L dU/dt / c_s^2), and the channel's acoustic
//     noise on the drag falls from +-1.5 to +-0.45 (rms of c_D).
//   - The wake. The under-resolved wake (boundary layers below a cell) needs the Smagorinsky subgrid viscosity
//     (C = 0.17, Lilly's value): without it (C = 0) regularized reaches Ma 0.31 and stops at 12.1 s; with C = 0.1
//     or 0.05 it completes (max Ma 0.20 and 0.26).
//   - The outlet sponge (the last 0.5 m, 100 cells, viscosity rising smoothly to 200x: tau = 0.98 at the outlet
//     cells). With the ramp it is not needed (without: completes, max Ma 0.197 against 0.194); it is what keeps an
//     impulsive start alive (regularized, inlet-profile start: Ma 0.276 at the outlet without it, 0.204 with it).
//   - The operator. With the same ramp, sponge and C: regularized and TRT complete (max Ma 0.19 and 0.20), MRT
//     stops at 4.1 s and BGK at 0.3 s (density band at the inlet corner).
//
// Physical sanity (not a benchmark: no published value exists for this confined geometry at Re = 1000). Strouhal
// number from the shedding (lift) frequency f: on the same channel at Re = 100, St = f D / U_mean = 0.295-0.305
// (Schaefer & Turek 1996, DFG 2D-2), i.e. f D / U_max = 0.20 with the inflow's centreline speed U_max = 1.5 U_mean,
// close to the unconfined value at that Re (0.18-0.19; Williamson 1996, Annu. Rev. Fluid Mech. 28:477). For
// unconfined 2D flow at Re = 1000, St = 0.23-0.24 (2D DNS: Jiang & Cheng 2017, J. Fluid Mech. 832:170; Henderson
// 1997, J. Fluid Mech. 352:65). The test asks f D / U_max in [0.18, 0.27]: shedding at the rate of a bluff body at
// this Re, not a mode of the channel. Drag: unconfined 2D c_D rises only ~10% from Re = 100 to 1000 (1.35 to 1.5;
// Henderson 1995, Phys. Fluids 7:2102), so on this channel c_D = F / (rho U_mean^2 D / 2) should stay near its
// Re = 100 value (3.2, Schaefer & Turek 1996): the test asks the mean over 6-14 s in [2.5, 4.5]. (The coarse LES
// does not pin c_D down better than that: over the variants above it ranged 2.95-4.32.)
//
// Case 7 (runs in ctest): the same case with BGK must be reported as diverged by hemo::run: status "diverged",
// exit code 3, a diagnosis naming the step and a likely cause, and fields.h5 written with the last fields that
// passed the guard (finite).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>

#include "hemo/io/output_files.hpp"
#include "stress_run.hpp"

namespace fs = std::filesystem;

namespace {

struct Shedding {
  double cd_mean = 0, cl_swing = 0, frequency_Hz = 0;
  int up_crossings = 0;
};

// c_D mean and the lift's frequency over t >= t0. The lift is first smoothed by a 0.25 s running mean: the
// channel's transverse acoustic modes (c_s / (2 H) = 3.5 Hz and neighbours, up to 4 Hz) ride on the force, and a
// 0.25 s box has its first zero at 4 Hz while passing the ~0.65 Hz shedding at 96%. f from the up-crossings of the
// smoothed lift through its mean: (count - 1) periods between the first and the last.
Shedding shedding(const std::vector<double>& t, const std::vector<double>& cd, const std::vector<double>& cl,
                  double t0, double sample_dt) {
  Shedding s;
  std::vector<double> T, L;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= t0) T.push_back(t[k]), L.push_back(cl[k]), s.cd_mean += cd[k];
  s.cd_mean /= double(T.size());
  const int half = int(std::lround(0.125 / sample_dt));
  std::vector<double> Ls(L.size());
  for (int k = 0; k < int(L.size()); ++k) {
    double sum = 0;
    int n = 0;
    for (int m = std::max(0, k - half); m <= std::min(int(L.size()) - 1, k + half); ++m) sum += L[m], ++n;
    Ls[k] = sum / n;
  }
  double mean = 0;
  for (double v : Ls) mean += v / double(Ls.size());
  const auto [lo, hi] = std::minmax_element(Ls.begin(), Ls.end());
  s.cl_swing = *hi - *lo;
  std::vector<double> up;
  for (std::size_t k = 1; k < Ls.size(); ++k)
    if (Ls[k - 1] < mean && Ls[k] >= mean)
      up.push_back(T[k - 1] + (T[k] - T[k - 1]) * (mean - Ls[k - 1]) / (Ls[k] - Ls[k - 1]));
  s.up_crossings = int(up.size());
  if (up.size() >= 2) s.frequency_Hz = double(up.size() - 1) / (up.back() - up.front());
  return s;
}

}  // namespace

TEST_CASE("Cylinder at Re = 1000 (regularized, Smagorinsky, outlet sponge): full length, vortex shedding",
          "[stability][solver]") {
  const hemo::Scene sc = hemo::io::read_case_file(hemo_stress::case_path("cylinder_re1000.json"));
  hemo::Simulation sim(sc);
  const auto& d = sim.parameters();
  const double U = 0.2, D = 0.1;
  REQUIRE(d.reynolds == Approx(1000).epsilon(1e-9));  // U_mean D / nu from the case's reference scales
  REQUIRE(U * D / sc.fluid.kinematic_viscosity() == Approx(1000).epsilon(1e-9));
  const double q = 0.5 * sc.fluid.density_kg_m3 * U * U * D;
  std::vector<double> t, cd, cl;
  const int every = 10;  // force samples every 10 steps (0.01 s)
  const auto r = hemo_stress::run_to_end(sim, 140, [&](const hemo::Simulation& s) {
    if (s.steps_done() % every) return;
    const auto F = s.force_N_per_m();
    t.push_back(s.time_s()), cd.push_back(F[0] / q), cl.push_back(F[1] / q);
  });
  hemo_stress::print_record("cylinder_re1000", sim, r);
  INFO(r.diagnosis);
  REQUIRE(r.diagnosis.empty());
  CHECK(r.steps == d.steps);
  CHECK(r.max_density_deviation < 0.05);
  CHECK(sim.mach_max() < 0.25);
  // Mass: the lattice mass changes only by what crosses the inlet and the outlet (measured per step).
  CHECK(std::abs(r.mass_budget_residual) < 1e-4 * r.mass_initial);

  const Shedding s = shedding(t, cd, cl, 6.0, every * d.dt_s);
  const double St_mean = s.frequency_Hz * D / U, St_max = s.frequency_Hz * D / (1.5 * U);
  std::printf("[stress cylinder_re1000] over 6-14 s: c_D mean %.3f, smoothed c_L swing %.2f, %d lift up-crossings, "
              "f = %.3f Hz: St = f D / U_mean = %.3f, f D / U_max = %.3f\n",
              s.cd_mean, s.cl_swing, s.up_crossings, s.frequency_Hz, St_mean, St_max);
  CHECK(s.up_crossings >= 4);  // a periodic wake, not a steady or drifting one
  CHECK(s.cl_swing > 1.0);
  CHECK(St_max > 0.18);
  CHECK(St_max < 0.27);
  CHECK(s.cd_mean > 2.5);
  CHECK(s.cd_mean < 4.5);
}

TEST_CASE("Cylinder at Re = 1000 with BGK: reported as diverged, with the last good fields written",
          "[stability][solver]") {
  hemo::Scene sc = hemo::io::read_case_file(hemo_stress::case_path("cylinder_re1000.json"));
  sc.lbm.collision = hemo::lbm::CollisionKind::BGK;
  // Snapshots every 250 steps, the guard every 100: the snapshots written before the divergence, none of the
  // non-finite state, and the XDMF ending with the last good fields.
  sc.run.output_interval_steps = 250;
  const fs::path dir = fs::temp_directory_path() / ("hemo_stress_bgk_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  hemo::RunOptions opt;
  opt.output_directory = dir.string();
  opt.threads = 1;
  opt.quiet = true;
  const hemo::RunResult res = hemo::run(sc, opt);
  std::printf("[stress cylinder_re1000 bgk] status %s, exit %d, steps %ld: %s\n", res.status.c_str(), res.exit_code,
              res.summary["steps"].get<long>(), res.message.c_str());
  CHECK(res.status == "diverged");
  CHECK(res.exit_code == 3);
  CHECK(res.summary["status"] == "diverged");
  CHECK(res.summary["steps"].get<long>() < 14000);
  CHECK(res.message.find("diverged at step ") != std::string::npos);
  CHECK(res.message.find("Likely cause: ") != std::string::npos);
  CHECK(res.message.find("\"trt\"") != std::string::npos);  // an operator more stable than the failing BGK
  CHECK(res.message.find("\"bgk\"") == std::string::npos);
  CHECK(res.summary["diagnosis"].get<std::string>() == res.message);
  REQUIRE(fs::exists(dir / "fields.h5"));
  REQUIRE(fs::exists(dir / "summary.json"));
  std::ifstream in(dir / "summary.json");
  CHECK(nlohmann::json::parse(in)["status"] == "diverged");
  std::vector<std::size_t> dims;
  const auto u = hemo::io::read_dataset((dir / "fields.h5").string(), "/fields/velocity", &dims);
  REQUIRE(dims.size() == 3);
  CHECK(dims[0] == 82);
  CHECK(dims[1] == 440);
  bool finite = true;
  for (double v : u) finite = finite && std::isfinite(v);
  CHECK(finite);  // the last fields that passed the guard, not the NaN state
  // With their wall data (docs/outputs.md): viscosity, WSS and the walls' profiles, finite, offered by the XDMF.
  for (const char* set : {"/fields/viscosity", "/fields/wss", "/fields/wss_signed"}) {
    INFO(set);
    const auto v = hemo::io::read_dataset((dir / "fields.h5").string(), set, &dims);
    CHECK(v.size() == u.size() / 2);
    CHECK(std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }));
  }
  CHECK(hemo::io::read_dataset((dir / "fields.h5").string(), "/fields/viscosity", nullptr)[0] == Approx(2e-5));
  const auto wss = hemo::io::read_dataset((dir / "fields.h5").string(), "/fields/wss", nullptr);
  CHECK(*std::max_element(wss.begin(), wss.end()) > 0);
  CHECK(hemo::io::read_dataset((dir / "fields.h5").string(), "/wall/bottom_wss_signed_Pa", &dims).size() == 440);
  std::ifstream xdmf_in(dir / "fields.xdmf");
  const std::string xdmf((std::istreambuf_iterator<char>(xdmf_in)), std::istreambuf_iterator<char>());
  CHECK(xdmf.find("fields.h5:/fields/velocity") != std::string::npos);
  CHECK(xdmf.find("fields.h5:/fields/wss_signed") != std::string::npos);
  std::size_t snapshot_velocity_sets = 0;  // per snapshot two XDMF attributes (2 and 3 components)
  for (std::size_t at = xdmf.find("fields.h5:/snapshots/"); at != std::string::npos;
       at = xdmf.find("fields.h5:/snapshots/", at + 1)) {
    const std::size_t start = at + std::string("fields.h5:").size(), end = xdmf.find_first_of("<\n ", start);
    const std::string set = xdmf.substr(start, end - start);
    if (set.find("/velocity") == std::string::npos) continue;
    INFO(set);
    const auto v = hemo::io::read_dataset((dir / "fields.h5").string(), set, nullptr);
    CHECK(std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }));
    ++snapshot_velocity_sets;
  }
  CHECK(snapshot_velocity_sets >= 1);  // the snapshot at step 250 (the guard stops the run at step 300)
  fs::remove_all(dir);
}

TEST_CASE("summary.json reports whether the Smagorinsky model is on, and on it acts on the flow",
          "[stability][solver]") {
  // 300 steps of the Re = 1000 case started with the inlet profile carried through the channel and no ramp (so
  // that the flow past the cylinder is strained from the first step), through hemo::run as hemo-solve does, with
  // C = 0.17 and with the key left out (off by default). summary.json's resolved case carries C (0 when off) and
  // the sponge; the two runs differ (the drag on the cylinder), so "on" is not only a number in the file. The
  // viscosity field is the molecular one in both runs (the eddy part is not fluid viscosity;
  // src/coupling/lattice_coupler_fields.cpp).
  const double mu = 2e-5;
  double c_D[2] = {0, 0};
  int k = 0;
  for (double C : {0.17, 0.0}) {
    std::ifstream file(hemo_stress::case_path("cylinder_re1000.json"));
    auto json = nlohmann::json::parse(file);
    if (C == 0) json["lbm"].erase("smagorinsky_constant");  // off by default
    json["boundaries"]["left"].erase("ramp_s");
    json["run"]["initial"] = "inlet_profile";
    const hemo::Scene sc = hemo::io::read_case(json, "cylinder_re1000.json");
    const fs::path dir = fs::temp_directory_path() / ("hemo_stress_smag_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    hemo::RunOptions opt;
    opt.output_directory = dir.string();
    opt.threads = 1;
    opt.quiet = true;
    opt.steps = 300;
    const hemo::RunResult res = hemo::run(sc, opt);
    REQUIRE(res.status == "completed");
    std::ifstream in(dir / "summary.json");
    const auto j = nlohmann::json::parse(in);
    const double mu_min = j["viscosity"]["min_Pa_s"], mu_max = j["viscosity"]["max_Pa_s"];
    c_D[k++] = j["forces"]["c_D"].get<double>();
    std::printf("[stress summary C = %.2f] case.lbm.smagorinsky_constant %s, c_D %.6f, viscosity %.4e .. %.4e Pa s\n",
                C, j["case"]["lbm"]["smagorinsky_constant"].dump().c_str(), c_D[k - 1], mu_min, mu_max);
    INFO("C = " << C);
    CHECK(j["case"]["lbm"]["smagorinsky_constant"].get<double>() == C);
    CHECK(j["case"]["boundaries"]["right"]["sponge_length_m"].get<double>() == 0.5);
    CHECK(j["case"]["boundaries"]["right"]["sponge_viscosity_factor"].get<double>() == 200);
    CHECK(mu_max == Approx(mu).epsilon(1e-6));
    fs::remove_all(dir);
  }
  CHECK(std::abs(c_D[0] - c_D[1]) > 1e-3 * std::abs(c_D[1]));
}
