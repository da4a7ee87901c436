#pragma once
// The SPH test channel through a 75% Gaussian stenosis, shared by the SPH validation and stability tests:
// half-width R = 1 mm, length 8 mm, particle spacing 0.1 mm (h = 1.3 dx), blood-like rho0 = 1060 kg/m^3 and
// nu = 3.3e-6 m^2/s, three wall layers, inlet/outlet buffers of 6 dx. u_ref sets c0 = 10 u_ref; length_m the
// distance from the inlet (x = 0) to the outlet.
#include "hemo/sph/sph_parameters.hpp"

struct SphStenosisChannel {
  static constexpr double R = 1e-3, Lx = 8e-3, dx = 1e-4, rho0 = 1060.0;
  static constexpr int layers = 3;
  static constexpr double Lb = 6 * dx;

  static hemo::sph::SphParameters<2, double> parameters(double u_ref_m_s, double length_m = Lx) {
    hemo::sph::SphParameters<2, double> p;
    p.rho0_kg_m3 = rho0;
    p.nu_m2_s = 3.3e-6;
    p.particle_spacing_m = dx;
    p.h_m = 1.3 * dx;
    p.u_ref_m_s = u_ref_m_s;
    p.alpha = 0.05;
    p.wall_penalty_thickness_m = 0.5 * dx;
    p.inlet_outlet = true;
    p.x_inlet_m = 0.0;
    p.x_outlet_m = length_m;
    p.buffer_length_m = Lb;
    p.domain_lo_m = {-Lb - dx, -R - (layers + 1) * dx};
    p.domain_hi_m = {length_m + Lb + dx, R + (layers + 1) * dx};
    return p;
  }
};
