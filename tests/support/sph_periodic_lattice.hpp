#pragma once
// A periodic 20 x 20 lattice of fluid particles at rest (spacing 1 mm, h = 1.3 dx, rho0 = 1000 kg/m^3,
// c0 = 10 u_ref = 1 m/s), shared by the SPH unit tests of the solver's step and of its pressure filter.
#include "hemo/sph/particle_lattice.hpp"
#include "hemo/sph/particle_set.hpp"
#include "hemo/sph/sph_parameters.hpp"

namespace sph_periodic_lattice {

constexpr double dx = 1e-3, L = 20 * dx;

inline hemo::sph::SphParameters<2, double> parameters() {
  hemo::sph::SphParameters<2, double> p;
  p.particle_spacing_m = dx;
  p.h_m = 1.3 * dx;
  p.u_ref_m_s = 0.1;  // c0 = 1 m/s
  p.domain_lo_m = {0, 0};
  p.domain_hi_m = {L, L};
  p.periodic = {true, true};
  return p;
}

inline hemo::sph::ParticleSet<2, double> particles() {
  hemo::sph::ParticleSet<2, double> ps(400);
  hemo::sph::fill_lattice<2, double>(ps, {0, 0}, {L, L}, dx, 1000.0, hemo::sph::ParticleType::fluid,
                                     [](auto&) { return true; });
  return ps;
}

}  // namespace sph_periodic_lattice
