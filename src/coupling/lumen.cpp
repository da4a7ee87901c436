// Lumen<L>: wall links, wall cells and stenosis metrics of the scene's geometry (lumen.hpp).
#include "lumen.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "axis_sum.hpp"
#include "hemo/geometry/lumen_update.hpp"
#include "hemo/geometry/wall_links.hpp"

namespace hemo::detail {

namespace {

constexpr int shape_dimension = 2;  // the parametric shapes (geometry/shapes.hpp) are planar

template <std::size_t D>
double sdf_distance(const geometry::SignedDistanceField& f, const std::array<double, D>& x) {
  return std::apply([&](auto... c) { return f.distance(c...); }, x);
}

template <std::size_t D>
std::array<double, D> sdf_normal(const geometry::SignedDistanceField& f, const std::array<double, D>& x) {
  const auto n = std::apply([&](auto... c) { return f.normal(c...); }, x);
  std::array<double, D> out{};
  for (std::size_t a = 0; a < D; ++a) out[a] = n[a];
  return out;
}

}  // namespace

template <class L>
Lumen<L>::Lumen(const Scene& scene, geometry::Geometry geo) : scene_(scene), geo_(std::move(geo)) {
  build_links();
  try {
    if (geo_.mask.nx >= 8) stenosis_ = geometry::measure_stenosis(geo_.mask);
  } catch (const std::exception&) {
    stenosis_.reset();  // no downstream reference (e.g. a closed box): no stenosis metrics
  }
}

template <class L>
std::array<int, 3> Lumen<L>::extent() const {
  return {geo_.mask.nx, geo_.mask.ny, geo_.mask.nz};
}

template <class L>
std::array<double, L::D> Lumen<L>::centre(std::size_t n) const {
  const auto e = extent();
  const std::size_t nx = std::size_t(e[0]), ny = std::size_t(e[1]);
  const std::size_t index[3] = {n % nx, (n / nx) % ny, n / (nx * ny)};
  std::array<double, L::D> x{};
  for (int a = 0; a < L::D; ++a) x[std::size_t(a)] = (double(index[a]) + 0.5) * geo_.mask.dx_m;
  return x;
}

// Links of every fluid cell to the solid cells of the mask (not to the domain faces, which the kernel's face rule
// handles): exact q from the parametric shape, or from the signed distance for images.
template <class L>
void Lumen<L>::build_links() {
  link_options_.top_bottom_edges_are_walls = false;
  const auto& G = scene_.geometry;
  if constexpr (L::D == shape_dimension) {
    if (G.type == GeometryType::Stenosis)
      link_set_ = geometry::wall_links_from_shape<L>(geo_.mask, geometry::GaussianStenosis(G.stenosis), link_options_);
    else if (G.type == GeometryType::Cylinder)
      link_set_ = geometry::wall_links_from_shape<L>(geo_.mask, geometry::CylinderInChannel(G.cylinder), link_options_);
    else if (G.type == GeometryType::Bifurcation)
      link_set_ = geometry::wall_links_from_shape<L>(geo_.mask, geometry::Bifurcation(G.bifurcation), link_options_);
  }
  if (G.type == GeometryType::Image) link_set_ = geometry::wall_links_from_sdf<L>(geo_.mask, geo_.sdf, link_options_);
  convert_links();
}

template <class L>
void Lumen<L>::convert_links() {
  links_.clear();
  links_.reserve(link_set_.links.size());
  for (const auto& l : link_set_.links) links_.push_back(lbm::WallLink{l.cell, l.dir, l.q});
}

template <class L>
LumenChange Lumen<L>::update(std::span<const std::size_t> band,
                             const std::function<double(const std::array<double, 3>&)>& distance_m,
                             const WallFace& wall_face) {
  const geometry::LumenChange c = geometry::update_lumen(
      geo_.mask, geo_.sdf, band, [&](double x, double y, double z) { return distance_m({x, y, z}); });
  geometry::update_wall_links<L>(link_set_, geo_.mask, geo_.sdf, band, link_options_);
  convert_links();
  wall_face_ = wall_face;
  wall_cells_stale_ = true;
  return LumenChange{c.became_fluid, c.became_solid};
}

template <class L>
void Lumen<L>::build_wall_cells(const WallFace& wall_face) {
  const auto e = extent();
  const double dx = geo_.mask.dx_m;
  const std::size_t cells = geo_.mask.cells.size();
  wall_cells_.clear();
  wall_cells_stale_ = false;
  for (std::size_t n = 0; n < cells; ++n) {
    if (!fluid(n)) continue;
    const std::array<int, 3> p{int(n % std::size_t(e[0])), int((n / std::size_t(e[0])) % std::size_t(e[1])),
                               int(n / (std::size_t(e[0]) * std::size_t(e[1])))};
    // The neighbour along c_q: inside the domain (its index), or beyond a face (wall or not).
    const auto neighbour = [&](int q, bool& beyond_wall) -> std::ptrdiff_t {
      std::ptrdiff_t index = 0, stride = 1;
      bool inside = true;
      beyond_wall = false;
      for (int a = 0; a < L::D; ++a) {
        const int s = p[std::size_t(a)] + L::c[std::size_t(q)][std::size_t(a)];
        if (s < 0 || s >= e[std::size_t(a)]) {
          inside = false;
          if (wall_face(a, s < 0 ? 0 : 1)) beyond_wall = true;
        }
        index += std::ptrdiff_t(s) * stride;
        stride *= e[std::size_t(a)];
      }
      return inside ? index : -1;
    };
    bool near = false;
    for (int q = 1; q < L::Q && !near; ++q) {
      bool beyond_wall;
      const std::ptrdiff_t m = neighbour(q, beyond_wall);
      near = beyond_wall || (m >= 0 && !fluid(std::size_t(m)));
    }
    if (!near) continue;
    const auto x = centre(n);
    WallCell<L::D> w{std::ptrdiff_t(n), sdf_normal(geo_.sdf, x), std::max(sdf_distance(geo_.sdf, x), 0.0), -1, 0};
    // The lattice direction closest to the normal gives the neighbour used to extrapolate to the wall.
    int best = 0;
    double best_dot = 0, best_len = 0;
    for (int q = 1; q < L::Q; ++q) {
      const auto& c = L::c[std::size_t(q)];
      const double len = std::sqrt(axis_sum<L::D>([&](std::size_t a) { return double(c[a] * c[a]); }));
      const double dot = axis_sum<L::D>([&](std::size_t a) { return c[a] * w.n[a]; }) / len;
      if (dot > best_dot) best_dot = dot, best = q, best_len = len;
    }
    bool beyond_wall;
    const std::ptrdiff_t m = best > 0 ? neighbour(best, beyond_wall) : -1;
    if (m >= 0 && fluid(std::size_t(m))) {
      w.behind = m;
      w.behind_m = dx * best_len * best_dot;
    }
    wall_cells_.push_back(w);
  }
}

template class Lumen<lbm::D2Q9>;
template class Lumen<lbm::D3Q19>;

}  // namespace hemo::detail
