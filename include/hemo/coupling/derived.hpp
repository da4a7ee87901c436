#pragma once
// DerivedParameters: the lattice parameters a scene implies, derived once when it is built (printed at the start
// and stored in the summary): the grid from the geometry, dt or tau from the other and the viscosity,
//   tau = 1/2 + nu dt / (c_s^2 dx^2),
// the reference velocity and length (the boundaries' and body force's mean velocity, the inlet opening or the
// channel width), Re = U L / nu, the Womersley number alpha = (L / 2) sqrt(2 pi / (T nu)) of a periodic inlet, the
// peak velocity the geometry implies (an inlet's peak x its profile factor x the 2D continuity ratio of the
// narrowest lumen: in 2D the mean velocity rises by the width ratio, not the area ratio of a round vessel) and
// the lattice Mach number it gives, Ma = u dt / (dx c_s). Warnings for Ma > 0.1, tau near 1/2 and tau > 2.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hemo/coupling/scene.hpp"

namespace hemo {

namespace geometry {
struct Geometry;
}

struct DerivedParameters {
  int dimension = 2;
  int nx = 0, ny = 0, nz = 1;
  double dx_m = 0, dt_s = 0, tau = 0, nu_lattice = 0;
  double reference_velocity_m_s = 0, reference_length_m = 0, reynolds = 0;
  double peak_velocity_estimate_m_s = 0, mach_estimate = 0;
  double womersley = 0;  // alpha = (L/2) sqrt(omega / nu) of the inlet waveform (0 if steady)
  long steps = 0;
  std::vector<std::string> warnings;
};

// The flow's velocity scales, which the time step does not enter: the mean and the peak that the boundaries and
// the body force drive (the inlet peak x its profile factor x the 2D continuity ratio inlet width / narrowest
// lumen; a moving wall; a body force's plane-Poiseuille g W^2 / (8 nu)), and the widths they came from.
struct FlowScales {
  double width_m = 0, inlet_width_m = 0;  // the domain's (y) and the widest inlet run's (0: no velocity inlet)
  double mean_velocity_m_s = 0, period_s = 0;
  double reference_velocity_m_s = 0;  // reference.velocity_m_s, or the mean
  double peak_velocity_m_s = 0;       // the larger of the peak and the reference: the Mach estimate's velocity
};
FlowScales flow_scales(const Scene& scene, const geometry::Geometry& geo);

DerivedParameters derive(const Scene& scene, const geometry::Geometry& geo, std::optional<long> steps_override = {});

}  // namespace hemo
