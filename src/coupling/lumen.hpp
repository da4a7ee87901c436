#pragma once
// Lumen<L> (internal to the Coupler): the scene's geometry as the lattice of descriptor L sees it.
//   mask, signed distance  from the geometry module (fluid iff d > 0 at the cell centre)
//   wall links             every link from a fluid cell x along c_j into a solid cell of the mask, with the wall
//                          at the fraction q of the link: exact from a parametric shape, else the linear zero
//                          of d, q = d(x) / (d(x) - d(x + c_j)) (Bouzidi walls use them; the momentum-exchange
//                          force always does). Links to the domain faces are the kernel's face rule.
//   wall cells             the fluid cells with a solid neighbour or a wall face among their L-neighbours, with
//                          the unit normal n = grad d / |grad d| into the fluid, their distance to the wall and the
//                          fluid cell "behind" them along the lattice direction closest to n (for extrapolating
//                          the stress to the wall)
//   stenosis metrics       narrowest lumen, reference lumen, throat position (a planar vessel)
// update() moves the walls: a new signed distance over a band of cells, the cells reclassified, the links and
// wall cells rebuilt.
#include <array>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "hemo/coupling/coupler.hpp"
#include "hemo/coupling/scene.hpp"
#include "hemo/geometry/geometry.hpp"
#include "hemo/geometry/stenosis_metrics.hpp"
#include "hemo/geometry/wall_links.hpp"
#include "hemo/lbm/boundaries.hpp"

namespace hemo::detail {

template <int D>
struct WallCell {
  std::ptrdiff_t cell;
  std::array<double, D> n;      // unit normal into the fluid
  double d_m;                   // distance of the cell centre to the wall
  std::ptrdiff_t behind = -1;   // the next fluid cell along the normal (for the extrapolation), or -1
  double behind_m = 0;          // its distance from the cell
};

template <class L>
class Lumen {
 public:
  using WallFace = std::function<bool(int axis, int side)>;  // whether a domain face is a wall

  Lumen(const Scene& scene, geometry::Geometry geo);

  const geometry::Geometry& geometry() const { return geo_; }
  const std::vector<lbm::WallLink>& links() const { return links_; }
  // Rebuilt on the first call after a lumen update (only the wall shear stress reads them, at the monitors' and
  // outputs' intervals, while a compliant wall updates the lumen up to every step).
  const std::vector<WallCell<L::D>>& wall_cells() const {
    if (wall_cells_stale_) const_cast<Lumen*>(this)->build_wall_cells(wall_face_);
    return wall_cells_;
  }
  const geometry::StenosisMetrics* stenosis() const { return stenosis_ ? &*stenosis_ : nullptr; }
  bool fluid(std::size_t n) const { return geo_.mask.cells[n] != 0; }

  void build_wall_cells(const WallFace& wall_face);

  // The new signed distance over `band` (ascending cell indices); links and wall cells rebuilt.
  LumenChange update(std::span<const std::size_t> band,
                     const std::function<double(const std::array<double, 3>&)>& distance_m, const WallFace& wall_face);

 private:
  std::array<int, 3> extent() const;
  std::array<double, L::D> centre(std::size_t n) const;
  void build_links();
  void convert_links();

  const Scene& scene_;
  geometry::Geometry geo_;
  geometry::WallLinkOptions link_options_;
  geometry::WallLinkSet link_set_;
  std::vector<lbm::WallLink> links_;
  std::vector<WallCell<L::D>> wall_cells_;
  bool wall_cells_stale_ = false;
  WallFace wall_face_;
  std::optional<geometry::StenosisMetrics> stenosis_;
};

}  // namespace hemo::detail
