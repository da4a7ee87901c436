#pragma once
// SphCoupling's parts (internal to sph_coupling.cpp and sph_coupling_state.cpp): the shared signed distance as the
// SPH's wall policy, the solver type, and the module's state.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "hemo/coupling/team_size_tuner.hpp"
#include "hemo/sph/weakly_compressible_sph.hpp"
#include "sph_coupling.hpp"

namespace hemo::detail {

// The shared signed distance as an SPH Walls policy over the LBM domain [0, L] x [0, H] and its buffers: x is
// clamped to the outermost cell centres (the open faces continue straight), and beyond the bottom and top edges
// the distance falls on with the distance to the edge (exact for walls along the edges).
struct GridWalls {
  const geometry::SignedDistanceField* field;
  double x_lo, x_hi, y_lo, y_hi;  // outermost cell centres

  // A non-finite position (a diverging particle) is reported as deep inside a wall, never looked up: the SPH
  // solver then counts it and stops with a diagnosis instead of reading outside the field.
  double distance(double x, double y) const {
    if (!std::isfinite(x) || !std::isfinite(y)) return -std::numeric_limits<double>::max();
    const double xc = std::clamp(x, x_lo, x_hi), yc = std::clamp(y, y_lo, y_hi);
    return field->distance(xc, yc) - std::abs(y - yc);
  }
  std::array<double, 2> normal(double x, double y) const {
    if (!std::isfinite(x) || !std::isfinite(y)) return {0.0, 0.0};
    const double xc = std::clamp(x, x_lo, x_hi), yc = std::clamp(y, y_lo, y_hi);
    if (y != yc) return {0.0, y < yc ? 1.0 : -1.0};
    return field->normal(xc, yc);
  }
};

using Sph = sph::WeaklyCompressibleSph<2, double, GridWalls>;

struct SphCoupling::Impl {
  Scene::Sph cfg;
  inflow::InletVelocity inlet;
  double y0 = 0, width = 0, p_wall_ref = 0, p_background = 0, length = 0, relaxation_move = 0, volume0 = 0;
  double spacing = 0, rho0 = 0, h = 0, c0 = 0, u_max = 0, stiffness = 0, damping = 0, depth = 0, buffer = 0;
  double clamped = 0;
  std::size_t mobile_walls = 0;
  // The wall particles by their anchor's cell of the particle lattice (origin anchor_lo, anchor_nx columns): their
  // slot in feet / foot_normal (wall_feet()), or -1.
  std::vector<std::array<double, 2>> feet, foot_normal;
  std::vector<std::int32_t> foot_slot;
  std::array<double, 2> anchor_lo{};
  int anchor_nx = 0, anchor_ny = 0;
  // The index into foot_slot of the anchor cell holding (x, y), or -1 outside the particle lattice.
  std::ptrdiff_t anchor_cell(double x, double y) const {
    const int a = int(std::floor((x - anchor_lo[0]) / spacing)), b = int(std::floor((y - anchor_lo[1]) / spacing));
    if (a < 0 || b < 0 || a >= anchor_nx || b >= anchor_ny) return -1;
    return std::ptrdiff_t(b) * anchor_nx + a;
  }
  std::optional<Sph> sph;
  // Statistics: substeps per LBM step and the (wall pressure, area change) pairs for the pulse compliance
  // dA/dP by least squares over the relaxed part of the run (t >= omega_ramp_s).
  long lbm_steps = 0, substeps_total = 0, substeps_max = 0;
  double sp = 0, sa = 0, spp = 0, spa = 0, n_pairs = 0;
  double wall_p_min = std::numeric_limits<double>::infinity(), wall_p_max = -std::numeric_limits<double>::infinity();
  double displacement_max = 0;
  double smoothing_calls = 0, smoothing_change_sum = 0;  // pressure smoothing: calls, sum of mean |P - P~| [Pa]
  // The SPH team size: sph.threads if given, else measured (one thread against all of the run's; its counts are
  // this process's, not checkpointed).
  std::optional<TeamSizeTuner> tuner;

  Impl(const Scene::Sph& c, const inflow::InletVelocity& in) : cfg(c), inlet(in) {}

  double inlet_velocity(double y, double t) const { return inlet.velocity(y - y0, t); }
};

}  // namespace hemo::detail
