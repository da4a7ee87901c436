// Wall links for any velocity set (wall_links.hpp) and the 3D grid of masks and signed distance fields.
// Reference for the D2Q9 guard: the pre-template implementation of wall_links_from_sdf / wall_links_from_shape,
// reproduced verbatim below (reference_links); the template instantiated with lbm::D2Q9 must return the same links
// in the same order with the same q, bit for bit (tolerance zero: it is the same arithmetic).
// References for 3D: plane walls on cell faces give q = 1/2 on every link; trilinear interpolation reproduces a
// linear function exactly (to round-off, 1e-15 relative); the normal of a plane is exact.
#include <catch2/catch.hpp>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <vector>

#include "geometry_test_support.hpp"
#include "hemo/geometry/geometry.hpp"
#include "hemo/geometry/wall_links.hpp"
#include "hemo/lbm/descriptors.hpp"

using namespace hemo::geometry;

namespace {

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// The D2Q9 wall-link loop and q rules as they were before the velocity set became a template parameter.
struct ReferenceLink {
    int cell, dir;
    double q;
};
template <class Q>
std::vector<ReferenceLink> reference_links(const Mask& mask, bool top_bottom_edges_are_walls, Q&& q_of) {
    std::vector<ReferenceLink> out;
    for (int j = 0; j < mask.ny; ++j) {
        for (int i = 0; i < mask.nx; ++i) {
            if (!mask.fluid(i, j)) continue;
            for (int dir = 1; dir < 9; ++dir) {
                const int in = i + kD2Q9Velocities[dir][0];
                const int jn = j + kD2Q9Velocities[dir][1];
                if (in < 0 || in >= mask.nx) continue;  // inlet / outlet
                const bool beyond = jn < 0 || jn >= mask.ny;
                if (beyond ? !top_bottom_edges_are_walls : mask.fluid(in, jn)) continue;
                out.push_back({static_cast<int>(mask.index(i, j)), dir, q_of(i, j, in, jn)});
            }
        }
    }
    return out;
}
std::vector<ReferenceLink> reference_sdf_links(const Mask& mask, const SignedDistanceField& sdf, bool walls) {
    return reference_links(mask, walls, [&](int i, int j, int in, int jn) {
        const double d_fluid = sdf.node_distance(i, j);
        const double d_solid = sdf.node_distance(in, jn);
        return (d_fluid > 0.0 && d_solid <= 0.0) ? d_fluid / (d_fluid - d_solid) : 0.5;
    });
}
template <class S>
std::vector<ReferenceLink> reference_shape_links(const Mask& mask, const S& shape, bool walls) {
    const double dx = mask.dx_m;
    const auto level = [&shape](double x, double y) { return static_cast<double>(shape.level(x, y)); };
    return reference_links(mask, walls, [&](int i, int j, int in, int jn) {
        const double q = first_crossing_fraction(level, (i + 0.5) * dx, (j + 0.5) * dx, (in + 0.5) * dx, (jn + 0.5) * dx);
        return q <= 0.0 ? 0.5 : q;
    });
}

int mismatches(const WallLinkSet& set, const std::vector<ReferenceLink>& reference) {
    if (set.links.size() != reference.size()) return -1;
    int bad = 0;
    for (std::size_t l = 0; l < reference.size(); ++l) {
        const WallLink& a = set.links[l];
        if (a.cell != reference[l].cell || a.dir != reference[l].dir || !same_bits(a.q, reference[l].q)) ++bad;
    }
    return bad;
}

}  // namespace

TEST_CASE("D2Q9 template links equal the pre-template links bit for bit: stenosis shape, stenosis field, image",
          "[unit][geometry]") {
    const GaussianStenosis st = geometry_test::carotid_stenosis();
    const Geometry stenosis = make_geometry(st, 1e-4, "carotid");
    const Geometry image = load_geometry_image(geometry_test::case_path("eccentric_plaque_handmade_mask.png"),
                                               {.image = {.dx_m = 1e-4}});
    const Geometry carotid_image = load_geometry_image(geometry_test::case_path("carotid_stenosis_mask.png"),
                                                       {.image = {.dx_m = 1e-4}});
    for (const bool walls : {true, false}) {
        INFO("top_bottom_edges_are_walls = " << walls);
        const WallLinkOptions options{.top_bottom_edges_are_walls = walls};
        const auto shape_ref = reference_shape_links(stenosis.mask, st, walls);
        CHECK(!shape_ref.empty());
        CHECK(mismatches(wall_links_from_shape<hemo::lbm::D2Q9>(stenosis.mask, st, options), shape_ref) == 0);
        CHECK(mismatches(wall_links_from_shape(stenosis.mask, st, options), shape_ref) == 0);
        for (const Geometry* g : {&stenosis, &image, &carotid_image}) {
            const auto ref = reference_sdf_links(g->mask, g->sdf, walls);
            CHECK(!ref.empty());
            CHECK(mismatches(wall_links_from_sdf<hemo::lbm::D2Q9>(g->mask, g->sdf, options), ref) == 0);
            CHECK(mismatches(wall_links_from_sdf(g->mask, g->sdf, options), ref) == 0);
        }
    }
}

TEST_CASE("per-face wall rules: an x face set to wall links like a y face, open faces never link", "[unit][geometry]") {
    const Mask all_fluid(6, 4, 1.0, 1);
    const SignedDistanceField field = SignedDistanceField::from_function(6, 4, 1.0, [](double x, double y) {
        return std::min({x, 6.0 - x, y, 4.0 - y});  // every face of the box a wall, half a cell from the centres
    });
    WallLinkOptions box;
    box.face_is_wall = {true, true, true, true, std::nullopt, std::nullopt};
    const WallLinkSet links = wall_links_from_sdf<hemo::lbm::D2Q9>(all_fluid, field, box);
    // 3 links per edge cell on each face, the 4 corner cells having 5 (the corner diagonal counted once).
    CHECK(links.links.size() == 2u * (3u * 6u) + 2u * (3u * 4u) - 4u);
    CHECK(links.fallback_links == 0);
    for (const WallLink& l : links.links) CHECK(l.q == Approx(0.5).epsilon(1e-12));
    WallLinkOptions only_left;
    only_left.top_bottom_edges_are_walls = false;
    only_left.face_is_wall[0] = true;
    CHECK(wall_links_from_sdf<hemo::lbm::D2Q9>(all_fluid, field, only_left).links.size() == 3u * 4u - 2u);
}

TEST_CASE("3D mask: x-fastest index i + nx (j + ny k), 2D index unchanged, face connectivity", "[unit][geometry]") {
    Mask m(5, 4, 3, 1e-3, 0);
    CHECK(m.cells.size() == 60u);
    CHECK(m.index(2, 3, 1) == 2u + 5u * (3u + 4u * 1u));
    CHECK(m.index(2, 3, 0) == m.index(2, 3));
    CHECK(m.coordinates(m.index(4, 1, 2)) == std::array<int, 3>{4, 1, 2});
    CHECK(m.in_bounds(4, 3, 2));
    CHECK(!m.in_bounds(4, 3, 3));
    // A straight tube along x at (j, k) = (1, 1) plus a cell touching it only along an edge: two components.
    for (int i = 0; i < 5; ++i) m.set(i, 1, 1, true);
    m.set(2, 2, 2, true);
    const FluidComponents comps = label_fluid_components(m);
    CHECK(comps.count() == 2);
    CHECK(comps.cell_count[0] == 5u);
    Mask two_d(5, 4, 1e-3, 1);
    CHECK(two_d.nz == 1);
    CHECK(two_d.cells.size() == 20u);
    CHECK_THROWS_AS(Mask(5, 4, 0, 1e-3, 0), std::invalid_argument);
}

TEST_CASE("3D field: trilinear distance of a linear function and plane normals are exact, and 2D forms unchanged",
          "[unit][geometry]") {
    const double dx = 0.5e-3;
    const auto linear = [](double x, double y, double z) { return 0.3 * x - 0.2 * y + 0.9 * z - 1e-3; };
    const SignedDistanceField f = SignedDistanceField::from_function(8, 6, 5, dx, linear);
    CHECK(f.nz() == 5);
    for (double x : {0.1e-3, 1.7e-3, 3.9e-3})
        for (double y : {0.2e-3, 2.1e-3})
            for (double z : {0.05e-3, 1.3e-3, 2.45e-3}) CHECK(f.distance(x, y, z) == Approx(linear(x, y, z)).margin(1e-15));
    const double g = std::sqrt(0.3 * 0.3 + 0.2 * 0.2 + 0.9 * 0.9);
    const auto n = f.normal(1.1e-3, 0.9e-3, 1.2e-3);
    CHECK(n[0] == Approx(0.3 / g).margin(1e-12));
    CHECK(n[1] == Approx(-0.2 / g).margin(1e-12));
    CHECK(n[2] == Approx(0.9 / g).margin(1e-12));
    CHECK(f.node_distance(-1, -1, -1) == Approx(linear(-0.5 * dx, -0.5 * dx, -0.5 * dx)).margin(1e-15));
    CHECK(f.node_distance(8, 6, 5) == Approx(linear(8.5 * dx, 6.5 * dx, 5.5 * dx)).margin(1e-15));

    // nz = 1: the 3-argument build evaluates at z = dx / 2 and equals the 2D build of the same function, to the
    // round-off of GCC's FMA contraction of (i + 1/2) dx into the function's subtraction, which may differ between
    // two call sites (a few ulps of the coordinate: tolerance 8 eps x_max; with -ffp-contract=off bit for bit).
    const auto planar = [](double x, double y) { return std::hypot(x - 1e-3, y - 1.2e-3) - 0.7e-3; };
    const SignedDistanceField a = SignedDistanceField::from_function(8, 6, dx, planar);
    const SignedDistanceField b =
        SignedDistanceField::from_function(8, 6, 1, dx, [&](double x, double y, double) { return planar(x, y); });
    const double tol = 8.0 * DBL_EPSILON * 10 * dx;
    double worst_d = 0.0, worst_n = 0.0;
    for (int j = -1; j <= 6; ++j)
        for (int i = -1; i <= 8; ++i) {
            worst_d = std::max(worst_d, std::abs(a.node_distance(i, j) - b.node_distance(i, j, 0)));
            for (int c = 0; c < 2; ++c) worst_n = std::max(worst_n, std::abs(a.node_normal(i, j)[c] - b.node_normal(i, j, 0)[c]));
        }
    CHECK(worst_d <= tol);
    CHECK(worst_n <= tol / dx);
    CHECK(std::abs(a.distance(1.3e-3, 0.4e-3) - b.distance(1.3e-3, 0.4e-3, 7.0)) <= tol);
    // The 3-argument accessors of a 2D field are its 2D ones, bit for bit.
    CHECK(same_bits(b.distance(1.3e-3, 0.4e-3), b.distance(1.3e-3, 0.4e-3, 7.0)));
    CHECK(same_bits(b.normal(1.3e-3, 0.4e-3)[0], b.normal(1.3e-3, 0.4e-3, 7.0)[0]));
    CHECK(b.normal(1.3e-3, 0.4e-3, 7.0)[2] == 0.0);
    CHECK_THROWS_AS(SignedDistanceField::from_mask(Mask(4, 4, 4, dx, 1)), std::invalid_argument);
}

TEST_CASE("D3Q19 links in a box with wall faces: q = 1/2 on every link, counted per face", "[unit][geometry]") {
    // All-fluid 4 x 5 x 6 box; the distance to the nearest face makes every ghost node a wall at half a cell.
    const int nx = 4, ny = 5, nz = 6;
    const Mask m(nx, ny, nz, 1.0, 1);
    const SignedDistanceField f = SignedDistanceField::from_function(nx, ny, nz, 1.0, [&](double x, double y, double z) {
        return std::min({x, nx - x, y, ny - y, z, nz - z});
    });
    WallLinkOptions box;
    box.face_is_wall = {true, true, true, true, true, true};
    const WallLinkSet links = wall_links_from_sdf<hemo::lbm::D3Q19>(m, f, box);
    CHECK(links.fallback_links == 0);
    for (const WallLink& l : links.links) CHECK(l.q == Approx(0.5).epsilon(1e-12));
    // Count by brute force: every (cell, dir) of D3Q19 whose target lies outside the box.
    std::size_t expected = 0;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                for (int d = 1; d < hemo::lbm::D3Q19::Q; ++d) {
                    const auto& c = hemo::lbm::D3Q19::c[d];
                    expected += !m.in_bounds(i + c[0], j + c[1], k + c[2]);
                }
    CHECK(links.links.size() == expected);
    // Ordered by cell, then direction.
    for (std::size_t l = 1; l < links.links.size(); ++l) {
        const WallLink& a = links.links[l - 1];
        const WallLink& b = links.links[l];
        CHECK((a.cell < b.cell || (a.cell == b.cell && a.dir < b.dir)));
    }
    // The default rule opens the x faces (inlet, outlet): the links through them are gone.
    const WallLinkSet duct = wall_links_from_sdf<hemo::lbm::D3Q19>(m, f);
    for (const WallLink& l : duct.links) {
        const auto p = m.coordinates(std::size_t(l.cell));
        const int in = p[0] + hemo::lbm::D3Q19::c[l.dir][0];
        CHECK((in >= 0 && in < nx));
    }
    CHECK(duct.links.size() < links.links.size());
    CHECK_THROWS_WITH(wall_links_from_sdf<hemo::lbm::D2Q9>(m, f), Catch::Contains("2D velocity set on a 3D mask"));
}
