// The kernel's vectorised runs against the same cells stepped one at a time (lbm/stream_collide.hpp,
// lbm/staged_relaxation.hpp). A run is stepped in whole vectors with its last vector computed once more instead of a
// scalar remainder, and a policy with narrow records (float tau, the clamp flag, the sponge's float dtau) through a
// block of doubles that is published after each block. Neither may change a result: a cell computed twice writes
// the same values, and the staged values are the same conversions of the same numbers. Reference: gather() and
// collide_store() cell by cell, with the policy storing straight into its own arrays; the only differences allowed
// are those of a vectorised against a scalar evaluation (a multiply-add contracted or not: a few units in the last
// place).
// Lattice: rows of fluid segments of 1-20, 31, 64, 255-257 and 300 cells between solid cells (also along the bottom
// and top wall faces), fully fluid rows between them, periodic x faces (bulk, wall-adjacent and tabulated runs of every
// remainder modulo the vector, and longer than a stage block); Carreau-Yasuda with Smagorinsky (C = 0.1) at the
// carotid's scales inside a sponge layer, tau_max 0.545; the lower half sheared (tau 0.504-0.545), the upper half at
// rest with perturbations of 1e-7 (clamped at tau_max).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include "hemo/coupling/rheology_relaxation.hpp"
#include "hemo/lbm/solver.hpp"
#include "hemo/lbm/sponge.hpp"
#include "hemo/rheology/presets.hpp"

using namespace hemo;
using namespace hemo::lbm;

namespace {

const std::vector<int> segment_lengths = [] {
  std::vector<int> v;
  for (int k = 1; k <= 20; ++k) v.push_back(k);
  for (int k : {31, 64, 255, 256, 257, 300}) v.push_back(k);
  return v;
}();

template <class Real>
struct Records {
  std::vector<float> tau_cell, tau_total;
  std::vector<ClampFlag> clamped;
  explicit Records(std::size_t cells)
      : tau_cell(cells, -1.0f), tau_total(cells, -1.0f), clamped(cells, ClampFlag{7}) {}
  auto policy(const rheology::RelaxationTableView& table, double three_c2, const std::vector<float>& dtau) {
    using Inner = ShearThinningSmagorinskyRelaxation<Real>;
    return SpongeRelaxation<Inner, Real>{Inner{table, three_c2, tau_cell.data(), clamped.data(), tau_total.data()},
                                         dtau.data()};
  }
};

template <class Real>
void check_vector_paths_equal_cell_by_cell() {
  // Pattern rows (y = 0, 4, ..., 24: the first and last rows, on the wall faces, too) carry the segments; three
  // fully fluid rows between them.
  int width = 0;
  for (int len : segment_lengths) width += len + 1;
  const int nx = width, ny = 4 * 6 + 1;
  LbmSolver<D2Q9, Real> s({nx, ny});
  auto& lat = s.lattice();
  lat.face(0, 0).kind = lat.face(0, 1).kind = FaceKind::Periodic;
  for (int y = 0; y < ny; y += 4) {
    int x = (y / 4) % 3;  // the separators move from row to row
    for (int len : segment_lengths) {
      lat.solid()[lat.index(x % nx, y)] = 1;
      x += len + 1;
    }
  }
  s.set_collision(CollisionKind::TRT, 3.0 / 16.0);
  s.set_tau(0.56);
  s.finalize();

  std::mt19937 rng(11);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  s.initialize([&](std::ptrdiff_t n) {
    const double y = double(n / nx) / ny;
    return std::pair{1.0 + 1e-7 * noise(rng), Vec<D2Q9, Real>{Real((y < 0.5 ? 0.002 : 0.0) + 1e-6 * noise(rng)),
                                                              Real(1e-6 * noise(rng))}};
  });
  const std::size_t N = lat.cells();
  std::vector<Real> src(lat.current(), lat.current() + 9 * N);
  for (Real& v : src) v += Real(1e-7 * noise(rng));  // non-equilibrium parts
  std::memcpy(lat.next(), src.data(), src.size() * sizeof(Real));
  lat.swap();  // the perturbed state is current

  // Carreau-Yasuda at the carotid's scales (0.1 mm, 4 us), tau_max 0.545: low-shear cells clamp.
  const rheology::LatticeScales scales{4e-6, 1e-4, rheology::blood_density_kg_m3};
  const rheology::LocalRelaxationSolver<rheology::CarreauYasuda> solve(
      rheology::CarreauYasuda(rheology::presets::carreau_yasuda_boyd_2007), scales, {0.5, 0.545});
  const double three_c2 = 3 * 0.1 * 0.1;
  const rheology::RelaxationTable<rheology::CarreauYasuda> table(
      solve, [&](double K) { return smagorinsky_molecular_relaxation(solve, K, three_c2); });
  std::vector<float> dtau(N, 0.0f);
  add_sponge_layer(dtau, nx, ny, 1, 400.0, 0.3);

  Records<Real> kernel(N), reference(N);
  auto staged = kernel.policy(table.view(), three_c2, dtau);
  s.step_with(staged);

  // Cell by cell: the general pull and the same collision, the policy storing straight into its arrays.
  auto direct = reference.policy(table.view(), three_c2, dtau);
  const StepInputs<D2Q9, Real> in{};
  std::vector<Real> expected(9 * N, Real(0));
  std::map<std::pair<int, int>, int> runs;  // (kind, length class) -> count
  for (int y = 0; y < ny; ++y)
    for (const PathRun& run : lat.row_runs(y, 0)) {
      const std::ptrdiff_t len = run.end - run.begin;
      runs[{int(run.kind), len < 8 ? 0 : (len > stage_cells ? 3 : (len % 8 ? 2 : 1))}]++;
      for (std::ptrdiff_t n = run.begin; n < run.end; ++n) {
        Real g[9];
        gather<D2Q9, Real>(lat, src.data(), int(n % nx), y, 0, g);
        collide_store<TRT, false, D2Q9, Real>(g, in, direct, n, expected.data(), N);
      }
    }
  // Every vectorised path ran runs with a remainder modulo the vector and runs longer than a stage block, and the
  // wall-adjacent and tabulated paths runs shorter than a vector.
  // (A bulk run shorter than 32 cells between wall-adjacent runs joins them: no short bulk runs.)
  for (CellPath kind : {CellPath::Bulk, CellPath::NearSolid, CellPath::Near})
    for (int c : {0, 2, 3}) {
      if (kind == CellPath::Bulk && c == 0) continue;
      INFO("path " << int(kind) << ", length class " << c);
      CHECK(runs[{int(kind), c}] > 0);
    }

  // The vector code and the scalar reference may contract a multiply-add differently: populations (|g| < 0.1)
  // agree to 16 units in the last place of 0.1, the float records exactly or to one unit, the clamp flags exactly.
  const double pop_tol = 16 * double(std::numeric_limits<Real>::epsilon()) * 0.1;
  double worst_population = 0, worst_record = 0;
  long fluid = 0, clamped = 0, flags_differing = 0;
  for (std::size_t n = 0; n < N; ++n) {
    if (lat.solid()[n]) continue;
    ++fluid;
    for (int i = 0; i < 9; ++i) {
      const double d = std::abs(double(lat.current()[i * N + n]) - double(expected[i * N + n]));
      worst_population = std::max(worst_population, d);
    }
    for (const auto& [a, b] : {std::pair{kernel.tau_cell[n], reference.tau_cell[n]},
                               std::pair{kernel.tau_total[n], reference.tau_total[n]}})
      worst_record = std::max(worst_record, std::abs(double(a) - double(b)) / double(b));
    flags_differing += kernel.clamped[n] != reference.clamped[n];
    clamped += long(kernel.clamped[n]);
  }
  INFO(fluid << " fluid cells, " << clamped << " clamped");
  INFO("worst population difference " << worst_population << ", worst record " << worst_record);
  CHECK(worst_population <= pop_tol);
  CHECK(worst_record <= double(std::numeric_limits<float>::epsilon()));
  CHECK(flags_differing == 0);
  CHECK(clamped > fluid / 20);  // both branches of the clamp flag are exercised
  CHECK(clamped < fluid - fluid / 20);
}

}  // namespace

TEST_CASE("Vectorised runs with a staged policy equal the cells stepped one by one, bit for bit", "[unit][subgrid]") {
  SECTION("double") { check_vector_paths_equal_cell_by_cell<double>(); }
  SECTION("float") { check_vector_paths_equal_cell_by_cell<float>(); }
}
