#pragma once
// Run report of the SPH solver. Compliance estimates (2D, depth L_z = WallSpringParameters::depth_m):
//  displacement-based:  C_disp = L_z dA / dP,  dA = -sum_w l (delta_w . n_w)  over mobile wall particles,
//                       dP = change of the mean wall pressure (mean of the Adami wall pressures of the mobile
//                       particles) since the reference state (mark_compliance_reference(); default: t = 0).
//                       n_w is the wall normal (into the fluid) at the anchor, l the wall length per particle.
//  strain-based (the study's estimate from near-wall density):
//                       C_strain = V_f (rho_nw / rho_nw,ref - 1) / dP,  V_f = L_z sum_f m_f / rho_f,
//                       rho_nw = mean density of fluid particles within 2h of the wall. It measures the
//                       volumetric strain of the weakly compressible fluid, i.e. ~ V_f / (rho0 c0^2), which is the
//                       artificial compressibility of WCSPH and NOT the wall's compliance: use C_disp.
#include <cstddef>

namespace hemo::sph {

struct SphSummary {
    std::size_t particles_initial = 0;   // fluid particles at initialisation
    std::size_t particles_final = 0;     // fluid particles now
    std::size_t particles_leaked = 0;    // crossed a wall and could not be returned (parked); target 0
    std::size_t leak_candidates = 0;     // fluid particles found with d < 0 after a drift (all returned unless leaked)
    std::size_t particles_recycled = 0;  // fluid particles that left through the outlet and were parked
    std::size_t particles_injected = 0;  // inlet buffer particles that became fluid
    std::size_t particles_left_inlet = 0;      // fluid particles that left back through the inlet (reversed flow)
    std::size_t particles_entered_outlet = 0;  // outlet-buffer particles that turned fluid (reversed flow)
    std::size_t particles_created = 0;   // new buffer particles appended because no parked particle was free
    double compliance_m3_Pa = 0;         // C_disp
    double compliance_strain_m3_Pa = 0;  // C_strain (see above)
    double wall_pressure_Pa = 0;         // mean wall pressure of the mobile (else all) wall particles
    double max_wall_displacement_m = 0;  // max |delta| over mobile wall particles
    double time_s = 0;
    std::size_t steps = 0;
};

}  // namespace hemo::sph
