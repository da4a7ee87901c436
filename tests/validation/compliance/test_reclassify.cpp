// How the lattice takes a wall that moved across a cell centre (compliant_wall.reclassify).
// Reference: the update over the whole band ("band") gives the lattice a geometry rebuilt from the moved wall
// gives (geometry/lumen_update.hpp, tested in the geometry suite). The update over the cells that flipped
// ("flipped_cells", the default) must give the same mask and the same wall links: no other cell can have changed
// class while the particles stay within max_drift of the last band update, the links' cells and directions follow
// from the mask, and their q and wall velocity come from the same node values (coupling/compliant_walls.hpp).
// It leaves the signed distance beyond the flipped cells at the last band update's values (within half a cell of
// the wall's), whose normals the refill of an uncovered cell reads, so the fields may differ after the first
// update by what that refill puts in.
// Setup: the compliant channel of tests/support/compliant_channel.hpp (D_s = 0.075 1/Pa), one run with each rule,
// step for step from the start.
// Asserted: at the first update over flipped cells (the runs are the same until then) the masks and the wall
// links are equal bit for bit; 6000 steps later the masks are still equal and the velocities differ by less than
// 1e-3 of the mean inlet velocity; the flipped-cell run updates over the band at most once in ten reclassifying
// updates; both mass ledgers balance to 1e-6 of the throughput. Measured (Zen 5): first at step 92, the
// velocities equal bit for bit after 6000 steps, 5 of 203 updates over the band, walls 0.25 s against 0.36 s.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "compliant_channel.hpp"

namespace cc = compliant_channel;

namespace {

hemo::Simulation channel(const char* rule, long steps) {
  nlohmann::json c = cc::case_json(0.075, 1);
  c["compliant_wall"]["reclassify"] = rule;
  c["run"] = {{"steps", steps}};
  return hemo::Simulation(hemo::io::read_case(c, std::string(rule) + ".json"));
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t n = 0; n < a.size(); ++n) d = std::max(d, std::abs(a[n] - b[n]));
  return d;
}

}  // namespace

TEST_CASE("a wall that crosses cell centres updates the lattice over those cells as over the whole band",
          "[compliance]") {
  const long total = 12000;
  hemo::Simulation cells = channel("flipped_cells", total), band = channel("band", total);
  const auto walls = [](const hemo::Simulation& s) { return *s.coupler().compliant_wall(); };
  const auto local = [&](const hemo::Simulation& s) { return walls(s).updates - walls(s).band_updates; };
  while (local(cells) == 0 && cells.steps_done() < total) cells.step(), band.step();
  REQUIRE(local(cells) == 1);
  const long first = cells.steps_done();
  CHECK(walls(band).updates == walls(cells).updates);
  CHECK(cells.mask() == band.mask());
  CHECK(cells.coupler().wall_links() == band.coupler().wall_links());
  CHECK(cells.coupler().wall_links().size() > 0);

  while (band.steps_done() < first + 6000) cells.step(), band.step();
  const auto u_cells = cells.velocity(), u_band = band.velocity();
  const double du = max_difference(u_cells, u_band) / 0.01;  // of the mean inlet velocity
  const auto* wc = cells.coupler().compliant_wall();
  const auto* wb = band.coupler().compliant_wall();
  const double ledger_cells = mass_ledger::residual_of_throughput(cells);
  const double ledger_band = mass_ledger::residual_of_throughput(band);
  std::printf("reclassify: first update at step %ld; after 6000 more steps: max |du| / U = %.2e, updates %ld (%ld over "
              "the band) against %ld, walls %.3f s against %.3f s, ledgers %.1e and %.1e\n",
              first, du, wc->updates, wc->band_updates, wb->updates, cells.step_times_s()[3], band.step_times_s()[3],
              ledger_cells, ledger_band);
  CHECK(cells.mask() == band.mask());
  CHECK(du < 1e-3);
  CHECK(wb->band_updates == wb->updates);
  CHECK(wc->band_updates * 10 <= wc->updates);
  CHECK(std::abs(ledger_cells) < 1e-6);
  CHECK(std::abs(ledger_band) < 1e-6);
}
