// LbmSolver::update_walls: a lattice whose disc is moved during a run must equal the lattice built from scratch at
// the new position: every cell's kernel path, the rows' fluid spans, the list pass and its links; and one step of
// both from the same populations must give the same arrays, bit for bit (tolerance zero: the same kernel runs over
// the same paths, lists and links). The disc's links are computed here from the analytic circle (the smaller root
// of |x_f + t c_i - c|^2 = r^2), so the test needs nothing outside lbm.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "hemo/lbm/solver.hpp"

using namespace hemo::lbm;

namespace {

constexpr int kNx = 64, kNy = 30;
constexpr double kRadius = 5.0;  // lattice units

struct Disc {
  double cx, cy;
  bool solid(int i, int j) const { return std::hypot(i + 0.5 - cx, j + 0.5 - cy) <= kRadius; }
};

// Links of every fluid cell whose D2Q9 neighbour inside the lattice lies in the disc, by cell then direction.
std::vector<WallLink> disc_links(const Disc& disc) {
  std::vector<WallLink> links;
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i) {
      if (disc.solid(i, j)) continue;
      for (int d = 1; d < D2Q9::Q; ++d) {
        const int in = i + D2Q9::c[d][0], jn = j + D2Q9::c[d][1];
        if (in < 0 || in >= kNx || jn < 0 || jn >= kNy || !disc.solid(in, jn)) continue;
        const double ox = i + 0.5 - disc.cx, oy = j + 0.5 - disc.cy, vx = D2Q9::c[d][0], vy = D2Q9::c[d][1];
        const double a = vx * vx + vy * vy, b = 2.0 * (ox * vx + oy * vy), c = ox * ox + oy * oy - kRadius * kRadius;
        const double q = 2.0 * c / (-b + std::sqrt(b * b - 4.0 * a * c));
        links.push_back({std::ptrdiff_t(j) * kNx + i, d, q});
      }
    }
  return links;
}

// A channel: velocity inlet on the left column, pressure outlet on the right, walls at the bottom and top faces;
// or (periodic) the same box periodic along x, with no openings.
LbmSolver<D2Q9, double> build(const Disc& disc, bool periodic = false) {
  LbmSolver<D2Q9, double> s({kNx, kNy});
  auto& lat = s.lattice();
  lat.face(0, 0).kind = lat.face(0, 1).kind = periodic ? FaceKind::Periodic : FaceKind::Open;
  lat.face(1, 0).kind = lat.face(1, 1).kind = FaceKind::Wall;
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i) lat.solid()[lat.index(i, j)] = disc.solid(i, j) ? 1 : 0;
  for (int j = 0; j < kNy && !periodic; ++j) {
    s.add_open_node({lat.index(0, j), 0, +1, OpenKind::Velocity, {0.03, 0.0}, 1.0});
    s.add_open_node({lat.index(kNx - 1, j), 0, -1, OpenKind::Pressure, {}, 1.0});
  }
  s.set_wall_links(disc_links(disc));
  s.set_collision(CollisionKind::TRT);
  s.set_tau(0.8);
  s.finalize();
  return s;
}

// The cells whose solid flag differs, split by direction (as geometry::LumenChange reports them).
void changed_cells(const Disc& from, const Disc& to, std::vector<std::ptrdiff_t>& fluid,
                   std::vector<std::ptrdiff_t>& solid) {
  for (int j = 0; j < kNy; ++j)
    for (int i = 0; i < kNx; ++i) {
      if (from.solid(i, j) == to.solid(i, j)) continue;
      (to.solid(i, j) ? solid : fluid).push_back(std::ptrdiff_t(j) * kNx + i);
    }
}

void require_same_structure(const LbmSolver<D2Q9, double>& a, const LbmSolver<D2Q9, double>& b) {
  CHECK(a.lattice().solid() == b.lattice().solid());
  CHECK(a.lattice().path() == b.lattice().path());
  for (int j = 0; j < kNy; ++j) CHECK(a.lattice().row_span(j, 0) == b.lattice().row_span(j, 0));
  REQUIRE(a.listed_nodes().size() == b.listed_nodes().size());
  for (std::size_t k = 0; k < a.listed_nodes().size(); ++k) {
    const ListedNode &x = a.listed_nodes()[k], &y = b.listed_nodes()[k];
    CHECK(x.cell == y.cell);
    CHECK(x.open == y.open);
    CHECK(x.link_begin == y.link_begin);
    CHECK(x.link_end == y.link_end);
  }
  REQUIRE(a.wall_links().size() == b.wall_links().size());
  for (std::size_t l = 0; l < a.wall_links().size(); ++l) {
    CHECK(a.wall_links()[l].cell == b.wall_links()[l].cell);
    CHECK(a.wall_links()[l].dir == b.wall_links()[l].dir);
    CHECK(std::memcmp(&a.wall_links()[l].q, &b.wall_links()[l].q, sizeof(double)) == 0);
  }
}

}  // namespace

TEST_CASE("update_walls: a disc moved by (0.3, 0.17) and by (3.4, -2.6) cells equals a lattice built there, "
          "and steps bit for bit like it", "[unit][lbm]") {
  const Disc start{20.0, 15.2};
  for (const auto& [sx, sy] : {std::pair{0.3, 0.17}, std::pair{3.4, -2.6}}) {
    const Disc moved{start.cx + sx, start.cy + sy};
    INFO("shift (" << sx << ", " << sy << ") cells");
    LbmSolver<D2Q9, double> s = build(start);
    s.initialize([](std::ptrdiff_t n) {
      const double x = double(n % kNx), y = double(n / kNx);
      return std::pair{1.0 + 0.01 * std::sin(0.3 * x + 0.2 * y), Vec<D2Q9, double>{0.03 + 0.01 * std::cos(0.2 * y), 0.005 * std::sin(0.4 * x)}};
    });
    for (int t = 0; t < 3; ++t) s.step();

    std::vector<std::ptrdiff_t> fluid, solid;
    changed_cells(start, moved, fluid, solid);
    CHECK(!fluid.empty());
    CHECK(!solid.empty());
    s.update_walls(fluid, solid, disc_links(moved));
    LbmSolver<D2Q9, double> fresh = build(moved);
    require_same_structure(s, fresh);

    // Same populations in both arrays (new fluid cells keep their stale values in both), then steps.
    const std::size_t values = s.lattice().cells() * D2Q9::Q;
    std::memcpy(fresh.lattice().current(), s.lattice().current(), values * sizeof(double));
    std::memcpy(fresh.lattice().next(), s.lattice().next(), values * sizeof(double));
    for (int t = 0; t < 4; ++t) {
      s.step();
      fresh.step();
      CHECK(std::memcmp(fresh.lattice().current(), s.lattice().current(), values * sizeof(double)) == 0);
    }
  }
}

// Lattice::reclassify derives the paths only around the changed cells and the fluid spans only of their rows: a
// disc pushed across the periodic face at x = 0 and onto the bottom wall face changes rows' first fluid cells and
// the paths of cells that pull through a face (Near), which must still equal a lattice built there.
TEST_CASE("update_walls: a disc pushed across the periodic face and onto a wall face equals a lattice built there",
          "[unit][lbm]") {
  const Disc start{8.0, 12.0}, moved{1.2, 4.6};
  LbmSolver<D2Q9, double> s = build(start, true);
  std::vector<std::ptrdiff_t> fluid, solid;
  changed_cells(start, moved, fluid, solid);
  s.update_walls(fluid, solid, disc_links(moved));
  const LbmSolver<D2Q9, double> fresh = build(moved, true);
  require_same_structure(s, fresh);
  int rows_starting_solid = 0, near_solid_cells = 0;
  for (int j = 0; j < kNy; ++j) rows_starting_solid += s.lattice().row_span(j, 0)[0] > 0;
  for (int i = 0; i < kNx; ++i) near_solid_cells += s.lattice().is_solid(s.lattice().index(i, 0));
  CHECK(rows_starting_solid > 0);  // the disc covers the first cells of some rows
  CHECK(near_solid_cells > 0);     // and cells of the bottom row, whose paths pull through the wall face
  // and back again: the spans of those rows return to the whole row
  s.update_walls(solid, fluid, disc_links(start));
  require_same_structure(s, build(start, true));
}

TEST_CASE("update_walls takes the geometry's unsigned cell lists and refuses bad updates with nothing changed",
          "[unit][lbm]") {
  const Disc start{20.0, 15.2}, moved{20.3, 15.37};
  LbmSolver<D2Q9, double> s = build(start);
  const auto solid_before = s.lattice().solid();
  const auto path_before = s.lattice().path();

  // An opening on a cell that would become solid.
  const std::vector<std::ptrdiff_t> none, inlet_cell{s.lattice().index(0, 4)};
  CHECK_THROWS_WITH(s.update_walls(none, inlet_cell, disc_links(start)), Catch::Contains("open boundary node"));
  // A cell in both lists, a cell outside the lattice, a link on a solid cell, a link with the rest direction.
  const std::vector<std::ptrdiff_t> one{s.lattice().index(30, 3)}, beyond{std::ptrdiff_t(kNx * kNy)};
  CHECK_THROWS_WITH(s.update_walls(one, one, disc_links(start)), Catch::Contains("both lists"));
  CHECK_THROWS_WITH(s.update_walls(beyond, none, disc_links(start)), Catch::Contains("outside the lattice"));
  std::vector<WallLink> on_solid = disc_links(start);
  on_solid.push_back({s.lattice().index(20, 15), 1, 0.5});
  CHECK_THROWS_WITH(s.update_walls(none, none, on_solid), Catch::Contains("not a fluid cell"));
  std::vector<WallLink> rest = disc_links(start);
  rest.front().dir = 0;
  CHECK_THROWS_WITH(s.update_walls(none, none, rest), Catch::Contains("direction 0"));
  CHECK(s.lattice().solid() == solid_before);
  CHECK(s.lattice().path() == path_before);
  CHECK(s.wall_links().size() == disc_links(start).size());

  // The unsigned form, as geometry::LumenChange holds the cells.
  std::vector<std::ptrdiff_t> fluid, solid;
  changed_cells(start, moved, fluid, solid);
  const std::vector<std::size_t> ufluid(fluid.begin(), fluid.end()), usolid(solid.begin(), solid.end());
  s.update_walls(ufluid, usolid, disc_links(moved));
  require_same_structure(s, build(moved));
}

// The moving walls' mass ledger as the kernel counts it (LbmSolver::count_exchange): streaming and collision
// conserve mass, so a step changes the lattice's mass by exactly what the openings and the wall links exchanged,
// which open_node_mass() and wall_link_mass() give from the state before the step. The kernel's list pass sums the
// same terms as it applies the rules; asserted per step over 200 steps of the channel with its disc's wall moving
// (Bouzidi q != 1/2 and the moving-wall term make the links' share nonzero): the kernel's count equals the two
// functions to 1e-12 of the step's mass change scale, and closes the mass change to round-off (1e-12 of the mass).
TEST_CASE("The kernel counts the mass its openings and moving wall links exchange, as the ledger functions do",
          "[unit][lbm]") {
  LbmSolver<D2Q9, double> s = build({20.0, 15.2});
  std::vector<WallLink> links = s.wall_links();
  for (WallLink& l : links) l.wall_velocity = {0.01, -0.004, 0.0};
  CHECK(s.move_links([&](std::size_t k, WallLink& l) { return l = links[k], true; }));
  s.initialize([](std::ptrdiff_t) { return std::pair{1.0, Vec<D2Q9, double>{0.03, 0.0}}; });
  s.count_exchange(true);
  double worst_count = 0, worst_close = 0, links_total = 0;
  for (int t = 0; t < 200; ++t) {
    const double openings = s.open_node_mass(), walls = s.wall_link_mass(), before = s.health().mass;
    s.step();
    const auto counted = s.exchanged();
    worst_count = std::max({worst_count, std::abs(counted[0] - openings), std::abs(counted[1] - walls)});
    worst_close = std::max(worst_close, std::abs(s.health().mass - before - counted[0] - counted[1]) / before);
    links_total += std::abs(counted[1]);
  }
  CHECK(links_total > 1e-3);  // the walls did exchange mass
  CHECK(worst_count < 1e-12);
  CHECK(worst_close < 1e-12);
  s.count_exchange(false);
  s.step();
  CHECK(s.exchanged()[1] == 0.0);
}
