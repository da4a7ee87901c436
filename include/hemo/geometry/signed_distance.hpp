#pragma once
// Signed distance field d(x, y) (d(x, y, z) in 3D) [m] to the fluid/solid interface: d > 0 in fluid, d < 0 in
// solid, and its unit wall normal n = grad d / |grad d| (pointing into the fluid). This is the `Walls` interface
// used by the SPH solver: distance(x_m, y_m) and normal(x_m, y_m).
//
// Storage: node values at the cell centres x = (i + 1/2) dx, y = (j + 1/2) dx of the mask grid PLUS one ghost
// ring (i = -1..nx, j = -1..ny), so bilinear interpolation covers the whole domain [0, nx dx] x [0, ny dx]; points
// further out are clamped to the outermost (ghost) centres. A 3D field (nz > 1) has the ghost ring in z too
// (k = -1..nz, centres z = (k + 1/2) dx) and interpolates trilinearly; nodes are stored x fastest, then y, then z.
// A 2D field has nz = 1 and no ghost layer in z; its 3-argument accessors ignore z.
//
// From a mask (from_mask): OpenCV distanceTransform (DIST_L2, DIST_MASK_PRECISE, i.e. the exact Euclidean
// transform of Felzenszwalb & Huttenlocher 2012, Theory Comput. 8:415) is applied to the fluid cells (distance
// D_f to the nearest solid cell centre) and to the solid cells (distance D_s to the nearest fluid cell centre).
// The interface of a binary mask lies half-way between a fluid and a solid centre, so the half-cell correction
//     d = (D_f - 1/2) dx   in fluid,      d = -(D_s - 1/2) dx   in solid
// puts the zero level on the face between adjacent fluid and solid cells (exact for axis-aligned walls, error
// below one cell for curved walls). The ghost ring is built before the transform: left and right ghost columns
// copy the edge columns (open inlet/outlet); top and bottom ghost rows are solid when
// `top_bottom_edges_are_walls` (the domain edges y = 0 and y = ny dx are then no-slip walls), else copies.
//
// Normals: central differences of the node values, one-sided on the ghost ring, normalised per node; normal(x, y)
// interpolates them bilinearly and renormalises (returns {0, 0} where they cancel, e.g. on a medial axis).
// For a mask field the node values are first filtered by a Gaussian of normal_smoothing_sigma_cells (default 2,
// border replicated) before differencing, for the normals only (distance() stays the unfiltered field): the raw
// transform measures distance to the nearest staircase cell centre, whose gradient snaps to the lattice
// directions near the wall. sigma = 2 takes the worst normal error near a curved wall from 25-27 degrees to below
// 3 (a disc of radius 20 cells; each sigma in docs/method.md, Geometry); sigma = 3 (below 2) rounds corners over
// ~3 cells. The filter is linear, so plane walls keep exact normals.
//
// From a function (from_function): node values are an exact signed distance evaluated at every node, e.g. the
// analytic one of a parametric shape; normals as above, without smoothing. 3D normals: central differences along
// the three axes, n = (g_x, g_y, g_z) / |g|. from_mask is 2D only (nz = 1).
//
// Replacing node values during a run (replace_cell_nodes, used by update_lumen in lumen_update.hpp): for each
// listed cell the node at its centre and the ghost nodes it is the nearest cell of (those across the domain faces
// it touches, corners and edges included) take the new distance, evaluated at the node centre exactly as
// from_function does; then every node normal whose stencil reads a replaced value is recomputed with the field's
// own rule: the central-difference neighbours (+-1 along each axis) when unsmoothed, and the nodes within the
// Gaussian's radius + 1 when smoothed (the blurred values are recomputed on that window only, with the border
// pixels of the whole field; bit-identical to a whole-field pass). Every other node is untouched.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "hemo/geometry/mask.hpp"

namespace hemo::geometry {

struct SignedDistanceOptions {
    bool top_bottom_edges_are_walls = true;  // the domain edges y = 0 and y = ny dx are solid walls
    double normal_smoothing_sigma_cells = 2.0;  // Gaussian filter before the normal gradient; 0 = none
};

class SignedDistanceField {
public:
    SignedDistanceField() = default;

    // 2D masks only (nz = 1): the distance transform is OpenCV's 2D one.
    [[nodiscard]] static SignedDistanceField from_mask(const Mask& mask, const SignedDistanceOptions& options = {});

    // signed_distance(x_m, y_m) -> metres, positive in fluid; evaluated at all (nx+2)(ny+2) nodes.
    template <class Function>
    [[nodiscard]] static SignedDistanceField from_function(int nx, int ny, double dx_m, Function&& signed_distance) {
        SignedDistanceField f(nx, ny, 1, dx_m);
        for (int j = -1; j <= ny; ++j) {
            for (int i = -1; i <= nx; ++i) f.d_[f.node(i, j)] = signed_distance((i + 0.5) * dx_m, (j + 0.5) * dx_m);
        }
        f.compute_normals(0.0);
        return f;
    }
    // signed_distance(x_m, y_m, z_m) -> metres at all (nx+2)(ny+2)(nz+2) nodes; nz = 1 gives a 2D field whose
    // nodes are evaluated at z = dx / 2.
    template <class Function>
    [[nodiscard]] static SignedDistanceField from_function(int nx, int ny, int nz, double dx_m,
                                                           Function&& signed_distance) {
        SignedDistanceField f(nx, ny, nz, dx_m);
        const int k_lo = nz > 1 ? -1 : 0, k_hi = nz > 1 ? nz : 0;
        for (int k = k_lo; k <= k_hi; ++k) {
            for (int j = -1; j <= ny; ++j) {
                for (int i = -1; i <= nx; ++i) f.d_[f.node(i, j, k)] = f.evaluate(signed_distance, i, j, k);
            }
        }
        f.compute_normals(0.0);
        return f;
    }

    // Bilinear interpolation of the node values [m], clamped to the ghost-ring centres. Inline: the SPH wall
    // policy calls it per particle.
    [[nodiscard]] double distance(double x_m, double y_m) const noexcept {
        const Stencil s = stencil(x_m, y_m);
        const std::size_t row = static_cast<std::size_t>(nx_ + 2);
        const double d0 = d_[s.k00] + s.wx * (d_[s.k00 + 1] - d_[s.k00]);
        const double d1 = d_[s.k00 + row] + s.wx * (d_[s.k00 + row + 1] - d_[s.k00 + row]);
        return d0 + s.wy * (d1 - d0);
    }
    // Unit normal pointing into the fluid (bilinear interpolation of node normals, renormalised; {0, 0} where
    // the interpolated vector vanishes).
    [[nodiscard]] std::array<double, 2> normal(double x_m, double y_m) const noexcept {
        const Stencil s = stencil(x_m, y_m);
        const std::size_t row = static_cast<std::size_t>(nx_ + 2);
        const std::size_t k = s.k00;
        const double w00 = (1.0 - s.wx) * (1.0 - s.wy), w10 = s.wx * (1.0 - s.wy);
        const double w01 = (1.0 - s.wx) * s.wy, w11 = s.wx * s.wy;
        const double ax = w00 * nxv_[k] + w10 * nxv_[k + 1] + w01 * nxv_[k + row] + w11 * nxv_[k + row + 1];
        const double ay = w00 * nyv_[k] + w10 * nyv_[k + 1] + w01 * nyv_[k + row] + w11 * nyv_[k + row + 1];
        const double a = std::hypot(ax, ay);
        if (!(a > 1e-12)) return {0.0, 0.0};
        return {ax / a, ay / a};
    }

    // Trilinear interpolation of the node values [m], clamped to the ghost-ring centres; a 2D field ignores z.
    [[nodiscard]] double distance(double x_m, double y_m, double z_m) const noexcept {
        if (nz_ == 1) return distance(x_m, y_m);
        const Stencil3 s = stencil(x_m, y_m, z_m);
        const auto lerp2 = [&](std::size_t k) {
            const double d0 = d_[k] + s.wx * (d_[k + 1] - d_[k]);
            const double d1 = d_[k + s.row] + s.wx * (d_[k + s.row + 1] - d_[k + s.row]);
            return d0 + s.wy * (d1 - d0);
        };
        const double lower = lerp2(s.k000);
        return lower + s.wz * (lerp2(s.k000 + s.layer) - lower);
    }
    // Unit normal pointing into the fluid (trilinear interpolation of node normals, renormalised; {0, 0, 0} where
    // the interpolated vector vanishes); a 2D field gives {n_x, n_y, 0} of normal(x, y).
    [[nodiscard]] std::array<double, 3> normal(double x_m, double y_m, double z_m) const noexcept {
        if (nz_ == 1) {
            const auto n = normal(x_m, y_m);
            return {n[0], n[1], 0.0};
        }
        const Stencil3 s = stencil(x_m, y_m, z_m);
        std::array<double, 3> a{0.0, 0.0, 0.0};
        for (int c = 0; c < 8; ++c) {
            const int ox = c & 1, oy = (c >> 1) & 1, oz = c >> 2;
            const double w = (ox ? s.wx : 1.0 - s.wx) * (oy ? s.wy : 1.0 - s.wy) * (oz ? s.wz : 1.0 - s.wz);
            const std::size_t k = s.k000 + static_cast<std::size_t>(ox) + oy * s.row + oz * s.layer;
            a[0] += w * nxv_[k];
            a[1] += w * nyv_[k];
            a[2] += w * nzv_[k];
        }
        const double norm = std::hypot(a[0], a[1], a[2]);
        if (!(norm > 1e-12)) return {0.0, 0.0, 0.0};
        return {a[0] / norm, a[1] / norm, a[2] / norm};
    }

    // Node value at cell centre (i, j), i in [-1, nx], j in [-1, ny] (ghost ring included) [m]; of layer k = 0 in 3D.
    [[nodiscard]] double node_distance(int i, int j) const noexcept { return d_[node(i, j)]; }
    [[nodiscard]] std::array<double, 2> node_normal(int i, int j) const noexcept {
        return {nxv_[node(i, j)], nyv_[node(i, j)]};
    }
    // Node value at cell centre (i, j, k), k in [-1, nz] for a 3D field, k = 0 for a 2D one [m].
    [[nodiscard]] double node_distance(int i, int j, int k) const noexcept { return d_[node(i, j, k)]; }
    [[nodiscard]] std::array<double, 3> node_normal(int i, int j, int k) const noexcept {
        const std::size_t n = node(i, j, k);
        return {nxv_[n], nyv_[n], nz_ > 1 ? nzv_[n] : 0.0};
    }

    [[nodiscard]] int nx() const noexcept { return nx_; }
    [[nodiscard]] int ny() const noexcept { return ny_; }
    [[nodiscard]] int nz() const noexcept { return nz_; }
    [[nodiscard]] double dx_m() const noexcept { return dx_; }
    [[nodiscard]] bool empty() const noexcept { return d_.empty(); }
    // Gaussian sigma [cells] of the normals' pre-filter: the option of from_mask, 0 for from_function.
    [[nodiscard]] double normal_smoothing_sigma_cells() const noexcept { return sigma_; }

    // Calls visit(i, j, k) for the node at the centre of cell (index i + nx (j + ny k)) and for the ghost nodes
    // across the domain faces the cell touches (edges and corners included): the nodes the cell "owns".
    template <class Visit>
    void for_each_cell_node(std::size_t cell, Visit&& visit) const {
        const int i = static_cast<int>(cell % static_cast<std::size_t>(nx_));
        const int j = static_cast<int>((cell / static_cast<std::size_t>(nx_)) % static_cast<std::size_t>(ny_));
        const int k = static_cast<int>(cell / (static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_)));
        const int k_lo = (nz_ > 1 && k == 0) ? -1 : 0, k_hi = (nz_ > 1 && k == nz_ - 1) ? 1 : 0;
        const int j_lo = j == 0 ? -1 : 0, j_hi = j == ny_ - 1 ? 1 : 0;
        const int i_lo = i == 0 ? -1 : 0, i_hi = i == nx_ - 1 ? 1 : 0;
        for (int dk = k_lo; dk <= k_hi; ++dk) {
            for (int dj = j_lo; dj <= j_hi; ++dj) {
                for (int di = i_lo; di <= i_hi; ++di) visit(i + di, j + dj, k + dk);
            }
        }
    }

    // Replaces the node values of the listed cells (index i + nx (j + ny k)) and of the ghost nodes next to them by
    // new_distance(x_m, y_m, z_m) (or new_distance(x_m, y_m) for a 2D field) at the node centres, then recomputes
    // the normals that read them (see the header comment). Throws std::out_of_range for a cell index beyond the
    // grid (nothing is changed then) and std::invalid_argument for a 2-argument function on a 3D field.
    template <class Function>
    void replace_cell_nodes(std::span<const std::size_t> cells, Function&& new_distance) {
        const std::size_t count = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) * nz_;
        for (const std::size_t c : cells) {
            if (c >= count) {
                throw std::out_of_range("SignedDistanceField::replace_cell_nodes: cell " + std::to_string(c) +
                                        " is outside the " + std::to_string(count) + "-cell grid");
            }
        }
        std::vector<std::size_t> replaced;
        replaced.reserve(cells.size() + cells.size() / 4 + 8);
        for (const std::size_t c : cells) {
            for_each_cell_node(c, [&](int i, int j, int k) {
                const std::size_t n = node(i, j, k);
                d_[n] = evaluate(new_distance, i, j, k);
                replaced.push_back(n);
            });
        }
        refresh_normals(replaced);
    }

private:
    SignedDistanceField(int nx, int ny, int nz, double dx_m);
    [[nodiscard]] std::size_t node(int i, int j) const noexcept {
        return static_cast<std::size_t>(j + 1) * static_cast<std::size_t>(nx_ + 2) + static_cast<std::size_t>(i + 1);
    }
    // For nz = 1 identical to node(i, j) at k = 0 (no ghost layer in z).
    [[nodiscard]] std::size_t node(int i, int j, int k) const noexcept {
        const std::size_t layer = static_cast<std::size_t>(k + (nz_ > 1 ? 1 : 0));
        return (layer * static_cast<std::size_t>(ny_ + 2) + static_cast<std::size_t>(j + 1)) *
                   static_cast<std::size_t>(nx_ + 2) +
               static_cast<std::size_t>(i + 1);
    }
    // The function at the centre of node (i, j, k): f(x, y, z) if it takes three coordinates, else f(x, y) (2D only).
    template <class Function>
    [[nodiscard]] double evaluate(Function& f, int i, int j, int k) const {
        const double x = (i + 0.5) * dx_, y = (j + 0.5) * dx_;
        if constexpr (std::is_invocable_v<Function&, double, double, double>) {
            return static_cast<double>(f(x, y, (k + 0.5) * dx_));
        } else {
            static_assert(std::is_invocable_v<Function&, double, double>,
                          "a signed distance takes (x_m, y_m, z_m) or, for a 2D field, (x_m, y_m)");
            if (nz_ > 1) throw std::invalid_argument("SignedDistanceField: a 3D field needs a distance f(x, y, z)");
            return static_cast<double>(f(x, y));
        }
    }
    // Fractional node coordinates (clamped) and bilinear weights shared by distance() and normal().
    struct Stencil {
        std::size_t k00;
        double wx, wy;
    };
    [[nodiscard]] Stencil stencil(double x_m, double y_m) const noexcept {
        // Node (i, j) sits at fractional position (i + 1, j + 1) of the padded array.
        const double fx = std::clamp(x_m / dx_ + 0.5, 0.0, static_cast<double>(nx_ + 1));
        const double fy = std::clamp(y_m / dx_ + 0.5, 0.0, static_cast<double>(ny_ + 1));
        const int i0 = std::min(static_cast<int>(fx), nx_);
        const int j0 = std::min(static_cast<int>(fy), ny_);
        return {static_cast<std::size_t>(j0) * static_cast<std::size_t>(nx_ + 2) + static_cast<std::size_t>(i0),
                fx - i0, fy - j0};
    }
    struct Stencil3 {
        std::size_t k000, row, layer;
        double wx, wy, wz;
    };
    [[nodiscard]] Stencil3 stencil(double x_m, double y_m, double z_m) const noexcept {  // 3D fields only
        const Stencil s = stencil(x_m, y_m);
        const double fz = std::clamp(z_m / dx_ + 0.5, 0.0, static_cast<double>(nz_ + 1));
        const int k0 = std::min(static_cast<int>(fz), nz_);
        const std::size_t row = static_cast<std::size_t>(nx_ + 2);
        const std::size_t layer = row * static_cast<std::size_t>(ny_ + 2);
        return {static_cast<std::size_t>(k0) * layer + s.k00, row, layer, s.wx, s.wy, fz - k0};
    }
    void compute_normals(double smoothing_sigma_cells);
    // Recomputes the normals whose stencil reads one of the given (replaced) nodes.
    void refresh_normals(std::span<const std::size_t> replaced_nodes);
    void refresh_smoothed_window(int x0, int x1, int y0, int y1, int R);
    // Normal of node (i, j, k) from the node values value(i, j, k) (the field, or its filtered copy).
    template <class Value>
    void set_node_normal(const Value& value, int i, int j, int k);

    int nx_ = 0;
    int ny_ = 0;
    int nz_ = 1;
    double dx_ = 0.0;
    double sigma_ = 0.0;       // normal_smoothing_sigma_cells of from_mask, 0 for from_function
    std::vector<double> d_;    // (nx+2)(ny+2)[(nz+2)] node distances [m]
    std::vector<double> nxv_;  // node normal x components
    std::vector<double> nyv_;  // node normal y components
    std::vector<double> nzv_;  // node normal z components (3D fields only)
};

}  // namespace hemo::geometry
