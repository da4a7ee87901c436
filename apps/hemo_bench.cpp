// hemo-bench: times the solver's own fused stream-collide on a periodic D2Q9 lattice (a shear wave, so the
// collision does real work) and prints "MLUPS <value>" as its last line.
//   --reference     also times, interleaved with it on the same lattice, the plain reference kernel and the copy
//                   kernel (the memory bound; apps/bench/reference_kernel.hpp), checks that the reference gives the
//                   solver's velocity field, and prints the ratios.
//   --case FILE     times a real case's step instead, with its split (bench/case_bench.hpp); --teams compares
//                   one thread, fixed teams and teams by measurement, --busy with one core loaded.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <vector>

#include "bench/case_bench.hpp"
#include "bench/reference_kernel.hpp"
#include "hemo/lbm/solver.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double shear_wave(double y, int ny) { return 0.05 * std::sin(2 * M_PI * y / ny); }

// Median MLUPS of `repeats` timings of `steps` steps each.
double median_mlups(std::vector<double> rates) {
  std::sort(rates.begin(), rates.end());
  return rates[rates.size() / 2];
}

double time_steps(const std::function<void()>& step, int steps, double cells) {
  const auto t0 = Clock::now();
  for (int t = 0; t < steps; ++t) step();
  return cells * steps / std::chrono::duration<double>(Clock::now() - t0).count() / 1e6;
}

struct Options {
  int nx = 4096, ny = 4096, steps = 50, threads = 0, repeats = 1;
  std::string precision = "double", collision = "trt";
  bool reference = false;
};

template <class Real>
int bench(const Options& o, hemo::lbm::CollisionKind kind) {
  using namespace hemo::lbm;
  const double tau = 0.8, cells = double(o.nx) * o.ny;
  LbmSolver<D2Q9, Real> s({o.nx, o.ny});
  auto& lat = s.lattice();
  lat.face(0, 0).kind = lat.face(0, 1).kind = FaceKind::Periodic;
  lat.face(1, 0).kind = lat.face(1, 1).kind = FaceKind::Periodic;
  s.set_collision(kind);
  s.set_tau(tau);
  s.finalize();
  s.initialize([&](std::ptrdiff_t n) {
    return std::pair{1.0, Vec<D2Q9, Real>{Real(shear_wave(double(n / o.nx), o.ny)), Real(0)}};
  });
  const bool trt = kind == CollisionKind::TRT;
  const bool compare = o.reference && (trt || kind == CollisionKind::BGK);
  std::unique_ptr<hemo::bench::ReferenceKernel<Real>> ref;
  std::unique_ptr<hemo::bench::CopyKernel<Real>> copy;
  if (compare) {
    ref = std::make_unique<hemo::bench::ReferenceKernel<Real>>(o.nx, o.ny, tau, trt);
    for (std::size_t n = 0; n < ref->cells(); ++n) ref->set(n, 1, Real(shear_wave(double(n / o.nx), o.ny)), 0);
    copy = std::make_unique<hemo::bench::CopyKernel<Real>>(o.nx, o.ny, Real(1));
    ref->step();
    copy->step();
  } else if (o.reference) {
    std::fprintf(stderr, "hemo-bench: the reference kernel is BGK or TRT; timing the solver alone\n");
  }
  s.step();  // first touch and warm-up
  std::vector<double> hemo_rates, ref_rates, copy_rates;
  for (int r = 0; r < o.repeats; ++r) {  // interleaved, so that a change in the machine's load hits all three
    hemo_rates.push_back(time_steps([&] { s.step(); }, o.steps, cells));
    if (!compare) continue;
    ref_rates.push_back(time_steps([&] { ref->step(); }, o.steps, cells));
    copy_rates.push_back(time_steps([&] { copy->step(); }, o.steps, cells));
  }
  if (!s.health().finite) std::fprintf(stderr, "hemo-bench: warning: the benchmark lattice diverged\n");
  std::printf("lattice %d x %d, %s, %s, %d threads, %d steps x %d\n", o.nx, o.ny, o.precision.c_str(),
              o.collision.c_str(), omp_get_max_threads(), o.steps, o.repeats);
  const double bytes_per_cell = sizeof(Real) * 9 * 3;  // read + write + write-allocate
  const double mlups = median_mlups(hemo_rates);
  std::printf("effective bandwidth %.1f GB/s (%.0f B per cell update)\n", mlups * bytes_per_cell / 1e3,
              bytes_per_cell);
  if (compare) {
    // Both kernels ran 1 + repeats * steps steps from the same state: their velocities agree to round-off.
    const long ref_steps = 1 + long(o.repeats) * o.steps;
    double diff = 0, scale = 0;
    const std::size_t N = ref->cells();
    const Real* f = ref->populations();
    for (std::size_t n = 0; n < N; n += 97) {
      const Real rho = f[n] + f[N + n] + f[2 * N + n] + f[3 * N + n] + f[4 * N + n] + f[5 * N + n] +
                       f[6 * N + n] + f[7 * N + n] + f[8 * N + n];
      const Real ux = (f[N + n] - f[3 * N + n] + f[5 * N + n] - f[6 * N + n] - f[7 * N + n] + f[8 * N + n]) / rho;
      diff = std::max(diff, std::abs(double(ux) - double(s.velocity(std::ptrdiff_t(n))[0])));
      scale = std::max(scale, std::abs(double(ux)));
    }
    const bool same_steps = ref_steps == s.steps();
    std::printf("reference agreement: max |u_x(hemo) - u_x(reference)| / max |u_x| = %.2e after %ld steps%s\n",
                diff / scale, ref_steps, same_steps ? "" : " (step counts differ)");
    const double ref_mlups = median_mlups(ref_rates), copy_mlups = median_mlups(copy_rates);
    std::printf("reference MLUPS %.2f (hemo / reference %.2f)\n", ref_mlups, mlups / ref_mlups);
    std::printf("bound MLUPS %.2f (copy kernel, %.1f GB/s; hemo / bound %.2f)\n", copy_mlups,
                copy_mlups * bytes_per_cell / 1e3, mlups / copy_mlups);
  }
  std::printf("MLUPS %.2f\n", mlups);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hemo-bench: MLUPS of the fused D2Q9 stream-collide kernel on a periodic lattice, or of a case"};
  Options o;
  std::string case_file;
  app.add_option("--nx", o.nx, "cells along x")->check(CLI::PositiveNumber);
  app.add_option("--ny", o.ny, "cells along y")->check(CLI::PositiveNumber);
  app.add_option("--steps", o.steps, "timed steps (per repeat; with --case, of the case: default 2000)")->check(CLI::PositiveNumber);
  app.add_option("--repeats", o.repeats, "timings, interleaved with the reference's; the median is printed")
      ->check(CLI::PositiveNumber);
  app.add_option("--precision", o.precision, "float | double")->check(CLI::IsMember({"float", "double"}));
  app.add_option("--threads", o.threads, "OpenMP threads (default: all)")->check(CLI::NonNegativeNumber);
  app.add_option("--collision", o.collision, "bgk | trt | regularized | mrt")
      ->check(CLI::IsMember({"bgk", "trt", "regularized", "mrt"}));
  app.add_flag("--reference", o.reference, "also time the plain reference kernel and the memory bound");
  app.add_option("--case", case_file, "time this case's step (LBM, SPH, coupling, output) instead");
  bool teams = false, busy = false;
  app.add_flag("--teams", teams, "with --case: on 1 thread, on all with fixed teams and with teams by measurement");
  app.add_flag("--busy", busy, "with --case: keep one core busy with another process while timing");
  CLI11_PARSE(app, argc, argv);
  if (o.threads > 0) omp_set_num_threads(o.threads);
  if (!case_file.empty()) return hemo::bench::bench_case(case_file, app.count("--steps") ? o.steps : 2000, o.threads, teams, busy);
  using hemo::lbm::CollisionKind;
  const CollisionKind kind = o.collision == "bgk"   ? CollisionKind::BGK
                             : o.collision == "trt" ? CollisionKind::TRT
                             : o.collision == "mrt" ? CollisionKind::MRT
                                                    : CollisionKind::Regularized;
  return o.precision == "double" ? bench<double>(o, kind) : bench<float>(o, kind);
}
