#pragma once
// A viscous sponge (absorbing) layer in front of an open face, as a relaxation-policy wrapper.
//
// Near tau = 1/2 the lattice carries vortices and pressure waves with almost no damping, and a Zou-He pressure
// outlet reflects both: a reflected start-up pulse, or a wake or jet crossing the outlet with backflow, can drive
// the outlet cells past the stability limit (the Re = 1000 cylinder and the carotid cases: docs/stability.md). A
// sponge damps what reaches the face before it gets there:
// over the last L cells the viscosity is raised smoothly from its physical value to F times the reference value,
//   nu(x) = nu_phys(x) + (F - 1) nu_ref sigma(xi),   xi = distance into the layer / L in [0, 1],
//   sigma(xi) = xi^2 (3 - 2 xi)  (zero value and slope where the layer starts, so the layer itself reflects little),
// i.e. in lattice units tau(x) = tau_phys(x) + dtau(x), dtau = (F - 1)(tau_ref - 1/2) sigma(xi). The layer damps a
// disturbance of wavenumber k at the rate nu k^2 (shear waves and, because the lattice's bulk viscosity is tied to
// tau, sound as well), short scales most. Raising tau toward the face also moves the Zou-He nodes away from
// tau = 1/2, where they are least stable. This is the "viscous sponge" of the absorbing-layer literature
// (Israeli & Orszag 1981, J. Comput. Phys. 41:115; Colonius 2004, Annu. Rev. Fluid Mech. 36:315, sec. 4); the
// flow inside the layer is not physical and is not meant to be read.
//
// The additive form keeps a rheology policy's local viscosity underneath (the layer adds, it does not rescale a
// clamped value). A wrapped policy that reads the strain from Pi^neq (rheology, Smagorinsky) assumes the cell
// relaxed with its own tau, not tau + dtau, so inside the layer it overestimates |S| by (tau + dtau) / tau and
// adds correspondingly more viscosity there: more damping where the flow is not meant to be read, and no effect
// outside the layer. The wrapper reads one float per cell (dtau, 0 outside the layers; 4 B/cell while a sponge is on)
// and is otherwise free: no flux of its own, needs_flux only if the wrapped policy needs it.
#include <algorithm>
#include <array>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "hemo/lbm/descriptors.hpp"
#include "hemo/lbm/staged_relaxation.hpp"

namespace hemo::lbm {

// The layer's ramp: 0 at the start of the layer (xi = 0), 1 at the face (xi = 1), C1 at both ends.
inline double sponge_ramp(double xi) {
  xi = std::clamp(xi, 0.0, 1.0);
  return xi * xi * (3.0 - 2.0 * xi);
}

// Adds a layer in front of the face `side` (0: low, 1: high) of axis `axis` to the per-cell extra relaxation time
// `dtau` (one entry per cell of a lattice of the given extent, x fastest; cell centres at i + 1/2 along the axis):
// dtau += dtau_max sigma(xi), xi = 1 - distance to the face / length_cells. Solid cells are included (they are
// never collided).
inline void add_sponge_layer(std::vector<float>& dtau, const std::array<int, 3>& extent, int axis, int side,
                             double length_cells, double dtau_max) {
  const std::size_t cells = std::size_t(extent[0]) * std::size_t(extent[1]) * std::size_t(extent[2]);
  const int along = extent[std::size_t(axis)];
  if (dtau.size() != cells) throw std::invalid_argument("sponge: dtau size is not the lattice's cell count");
  if (!(length_cells > 0) || length_cells > along)
    throw std::invalid_argument("sponge: length must be in (0, extent] cells");
  if (!(dtau_max >= 0)) throw std::invalid_argument("sponge: the added relaxation time must be >= 0");
  std::vector<double> add(static_cast<std::size_t>(along), 0.0);
  for (int i = 0; i < along; ++i) {
    const double to_face = side == 0 ? i + 0.5 : along - (i + 0.5);
    add[std::size_t(i)] = dtau_max * sponge_ramp(1.0 - to_face / length_cells);
  }
  std::size_t stride = 1;
  for (int a = 0; a < axis; ++a) stride *= std::size_t(extent[std::size_t(a)]);
  for (std::size_t n = 0; n < cells; ++n) {
    const double a = add[(n / stride) % std::size_t(along)];
    if (a != 0) dtau[n] += float(a);
  }
}

// The same in front of an x face (side 0: x = 0, side 1: x = nx) of an nx * ny lattice.
inline void add_sponge_layer(std::vector<float>& dtau, int nx, int ny, int side, double length_cells,
                             double dtau_max) {
  if (dtau.size() != std::size_t(nx) * std::size_t(ny)) throw std::invalid_argument("sponge: dtau size is not nx * ny");
  if (!(length_cells > 0) || length_cells > nx) throw std::invalid_argument("sponge: length must be in (0, nx] cells");
  add_sponge_layer(dtau, {nx, ny, 1}, 0, side, length_cells, dtau_max);
}

// tau = 1 / inner.omega + dtau[n]. dtau must cover every cell the kernel collides. Dtau is float in the lattice's
// array and double in the kernel's stage (staged_relaxation.hpp), where cell n's entry sits at n - base.
template <class Inner, class Real, class Dtau = float>
struct SpongeRelaxation {
  static constexpr bool needs_flux = Inner::needs_flux;
  static constexpr int stage_slots = 1 + stage_slots_of<Inner>;  // dtau, then the wrapped policy's
  Inner inner;
  const Dtau* dtau;
  std::ptrdiff_t base = 0;
  HEMO_INLINE Real omega(Real flux_norm, Real rho, std::ptrdiff_t n) const {
    const Real tau = Real(1) / inner.omega(flux_norm, rho, n) + Real(dtau[n - base]);
    return Real(1) / tau;
  }

  auto stage_view(double* stage, std::size_t stride, std::ptrdiff_t begin, std::ptrdiff_t end) const {
    for (std::ptrdiff_t n = begin; n < end; ++n) stage[n - begin] = double(dtau[n - base]);
    auto inner_view = stage_view_of(inner, stage + stride, stride, begin, end);
    return SpongeRelaxation<decltype(inner_view), Real, double>{inner_view, stage, begin};
  }
  void publish(const double* stage, std::size_t stride, std::ptrdiff_t begin, std::ptrdiff_t end) const {
    publish_of(inner, stage + stride, stride, begin, end);
  }
};

}  // namespace hemo::lbm
