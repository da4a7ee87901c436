#pragma once
// The keys of the particle modules' blocks, /sph and /compliant_wall (with its plaque), declared as in
// case_keys.hpp, which includes this header at its end: include case_keys.hpp.
#include "hemo/coupling/case_keys.hpp"

namespace hemo::keys {

namespace sph {
inline constexpr Number particle_spacing_m{
    .path = "/sph/particle_spacing_m", .fallback = 0.0, .unit = "m",
    .meaning = "the particle lattice spacing s, at least dx_m", .rule = "4 dx"};
inline constexpr Number h_over_spacing{.path = "/sph/h_over_spacing", .fallback = 1.3,
                                       .meaning = "the smoothing length h / s, in [1, 2]"};
inline constexpr Number u_max_m_s{
    .path = "/sph/u_max_m_s", .fallback = 0.0, .unit = "m/s", .meaning = "the peak velocity that sets c0",
    .rule = "the inlet peak x profile factor x the lumen's narrowing"};
inline constexpr Number c0_m_s{.path = "/sph/c0_m_s", .fallback = 0.0, .unit = "m/s",
                               .meaning = "the Tait sound speed", .rule = "10 u_max"};
inline constexpr Number alpha{.path = "/sph/alpha", .fallback = 0.05,
                              .meaning = "Monaghan artificial viscosity"};
inline constexpr Count wall_layers{
    .path = "/sph/wall_layers", .fallback = 3,
    .meaning = "layers of mobile wall particles behind every wall, 2 to 6 (the kernel support needs >= 2)"};
inline constexpr Key<WallLaw> wall_law{
    .path = "/sph/wall_law", .fallback = WallLaw::linear,
    .meaning = "the wall springs: k = k0, or exponential stiffening k0 exp(|delta| / d0)"};
inline constexpr Number distensibility_1_Pa{
    .path = "/sph/distensibility_1_Pa", .fallback = 2e-5, .unit = "1/Pa",
    .meaning = "D_s = dA / (A dP) of the wall, which sets the spring k = 2 s / (n_l D_s W)"};
inline constexpr Number stiffness_N_m2{
    .path = "/sph/stiffness_N_m2", .fallback = 0.0, .unit = "N/m^2",
    .meaning = "instead of distensibility_1_Pa: the spring stiffness per wall particle per unit depth",
    .rule = "from distensibility_1_Pa"};
inline constexpr Key<Required<double>> stiffening_length_m{
    .path = "/sph/stiffening_length_m", .unit = "m", .meaning = "exponential law: d0", .rule = "for wall_law exponential"};
inline constexpr Number damping_ratio{
    .path = "/sph/damping_ratio", .fallback = 1.0,
    .meaning = "zeta of the wall damping c = 2 zeta sqrt(k m_w) (1: critically damped)"};
inline constexpr Number depth_m{.path = "/sph/depth_m", .fallback = 0.0, .unit = "m",
                                .meaning = "the depth for particle volumes and masses",
                                .rule = "pi D / 4 of the inlet opening"};
inline constexpr Key<Derived<double>> wall_reference_pressure_Pa{
    .path = "/sph/wall_reference_pressure_Pa", .unit = "Pa",
    .meaning = "the pressure at which the walls are unloaded (the SPH pressure is the transmural pressure)",
    .rule = "the LBM reference pressure"};
inline constexpr Key<Derived<double>> background_pressure_Pa{
    .path = "/sph/background_pressure_Pa", .unit = "Pa",
    .meaning = "background pressure p_b of the SPH momentum equation (P + p_b; the walls carry P alone), >= 0",
    .rule = "the wall reference + rho0 u_max^2"};
inline constexpr Count relaxation_steps{
    .path = "/sph/relaxation_steps", .fallback = 200,
    .meaning = "overdamped steps at zero inflow that relax the particle lattice before t = 0 (0: none)"};
inline constexpr Key<DensityMode> density{
    .path = "/sph/density", .fallback = DensityMode::continuity,
    .meaning = "continuity: d rho / dt from the flow's divergence (the relaxed pressure persists); summation: rho = "
               "m sum W (the SPH runs on its own pressure)"};
inline constexpr Key<Derived<double>> clamped_end_m{
    .path = "/sph/clamped_end_m", .unit = "m", .meaning = "the wall length held fixed at each open end",
    .rule = "the kernel support 2 h"};
inline constexpr Flag coupled{.path = "/sph/coupled", .fallback = true,
                              .meaning = "relax the SPH pressure toward the LBM's after each step"};
inline constexpr Count pressure_smoothing_interval_steps{
    .path = "/sph/pressure_smoothing_interval_steps", .fallback = 1, .unit = "LBM steps",
    .meaning = "Shepard filter of the SPH pressure before the relaxation, every this many steps (0: off)"};
inline constexpr Number omega_start{.path = "/sph/omega_start", .fallback = 0.5,
                                    .meaning = "the pressure relaxation's weight at t = 0, in [0, 1]"};
inline constexpr Number omega_end{.path = "/sph/omega_end", .fallback = 0.1,
                                  .meaning = "the weight after the ramp, in [0, 1]"};
inline constexpr Number omega_ramp_s{.path = "/sph/omega_ramp_s", .fallback = 0.05, .unit = "s",
                                     .meaning = "the weight falls linearly from omega_start to omega_end over this"};
inline constexpr Number velocity_omega{
    .path = "/sph/velocity_omega", .fallback = 0.0,
    .meaning = "after the pressure, relax the SPH velocity toward the LBM's, v <- (1 - w) v + w u_LBM, in [0, 1] "
               "(0: off)"};
inline constexpr Flag follow_wall_displacement{
    .path = "/sph/follow_wall_displacement", .fallback = false,
    .meaning = "hold the fluid at the displaced compliant wall instead of the rigid lumen"};
inline constexpr Count threads{
    .path = "/sph/threads", .fallback = 0,
    .meaning = "OpenMP threads of the SPH substeps (results do not depend on it)",
    .rule = "measured, one thread against all of --threads"};
}  // namespace sph

namespace compliant_wall {
inline constexpr Key<WallLoad> load{
    .path = "/compliant_wall/load", .fallback = WallLoad::LbmPressure,
    .meaning = "what moves the walls: the LBM pressure on wall particles, or the sph block's fluid and wall "
               "particles (then the wall's law is the sph block's)"};
inline constexpr Number distensibility_1_Pa{
    .path = "/compliant_wall/distensibility_1_Pa", .fallback = 2e-5, .unit = "1/Pa",
    .meaning = "D_s = dA / (A dp) of a straight lumen of the reference width W; sets K0 = 2 / (D_s W)"};
inline constexpr Key<Derived<double>> stiffness_Pa_m{
    .path = "/compliant_wall/stiffness_Pa_m", .unit = "Pa/m",
    .meaning = "instead of distensibility_1_Pa: the wall's stiffness K0 per unit area", .rule = "2 / (D_s W)"};
inline constexpr Key<Derived<double>> reference_width_m{
    .path = "/compliant_wall/reference_width_m", .unit = "m", .meaning = "W of the distensibility",
    .rule = "the inlet opening's width"};
inline constexpr Key<WallLaw> wall_law{
    .path = "/compliant_wall/wall_law", .fallback = WallLaw::linear,
    .meaning = "the wall springs: K = K0, or exponential stiffening K0 exp(|xi| / d0)"};
inline constexpr Key<Required<double>> stiffening_length_m{.path = "/compliant_wall/stiffening_length_m",
                                                           .unit = "m", .meaning = "exponential law: d0",
                                                           .rule = "for wall_law exponential"};
inline constexpr Key<Derived<double>> areal_mass_kg_m2{
    .path = "/compliant_wall/areal_mass_kg_m2", .unit = "kg/m^2", .meaning = "the wall's mass per unit area",
    .rule = "the fluid density x W / 10"};
inline constexpr Number damping_ratio{
    .path = "/compliant_wall/damping_ratio", .fallback = 1.0,
    .meaning = "zeta of the wall damping c = 2 zeta sqrt(K0 m) (1: critically damped)"};
inline constexpr Key<Derived<double>> unloaded_pressure_Pa{
    .path = "/compliant_wall/unloaded_pressure_Pa", .unit = "Pa",
    .meaning = "the pressure at which the walls have the geometry's shape", .rule = "the LBM reference pressure"};
inline constexpr Count update_interval_steps{
    .path = "/compliant_wall/update_interval_steps", .fallback = 1, .unit = "LBM steps",
    .meaning = "the lattice takes the moved wall every this many steps (the wall moves every step), >= 1"};
inline constexpr Key<Derived<double>> band_m{
    .path = "/compliant_wall/band_m", .unit = "m",
    .meaning = "half width of the band around the rest wall in which the wall may move (beyond it: diverged)",
    .rule = "W / 8 + 2 sqrt(2) dx"};
inline constexpr Key<Derived<double>> clamped_end_m{
    .path = "/compliant_wall/clamped_end_m", .unit = "m",
    .meaning = "the wall is fixed within this of an open face and free beyond twice this (linear in between)",
    .rule = "W / 2"};
inline constexpr Flag hold_fixed{
    .path = "/compliant_wall/hold_fixed", .fallback = false,
    .meaning = "keep the walls at rest (loads measured, nothing moves): the rigid run bit for bit, at the walls' cost"};
inline constexpr Key<RefillRule> refill{
    .path = "/compliant_wall/refill", .fallback = RefillRule::EquilibriumNonEquilibrium,
    .meaning = "how cells the wall uncovers are filled (docs/moving-walls.md compares the three)"};
inline constexpr Key<Derived<Section>> plaque{
    .path = "/compliant_wall/plaque",
    .meaning = "a stiffer stretch of wall (a plaque): K = stiffness_factor x K0 for the wall points with x in "
               "[x_min_m, x_max_m] on the given side, ramped at its ends",
    .rule = "absent: one stiffness for the whole wall"};
inline constexpr Key<LumenReclassify> reclassify{
    .path = "/compliant_wall/reclassify", .fallback = LumenReclassify::FlippedCells,
    .meaning = "a cell the wall crosses updates the lattice over the cells that flipped, or over the whole band "
               "(the same mask and links, at more cost; docs/compliance.md)"};
}  // namespace compliant_wall

namespace plaque {
inline constexpr Key<Required<double>> x_min_m{.path = "/compliant_wall/plaque/x_min_m", .unit = "m",
                                               .meaning = "where the plaque begins along x"};
inline constexpr Key<Required<double>> x_max_m{.path = "/compliant_wall/plaque/x_max_m", .unit = "m",
                                               .meaning = "where it ends, > x_min_m"};
inline constexpr Key<Required<double>> stiffness_factor{
    .path = "/compliant_wall/plaque/stiffness_factor",
    .meaning = "its stiffness over the healthy wall's K0, > 0 (the shipped carotid: 10, a modelling choice)"};
inline constexpr Key<PlaqueSide> side{.path = "/compliant_wall/plaque/side", .fallback = PlaqueSide::Both,
                                      .meaning = "the walls it is on: bottom, top or both"};
inline constexpr Key<Derived<double>> transition_m{
    .path = "/compliant_wall/plaque/transition_m", .unit = "m",
    .meaning = "within this of each end the wall's compliance 1 / K ramps linearly to the plaque's (a step would "
               "tear the displaced wall at the plaque's edge)",
    .rule = "W / 4"};
}  // namespace plaque

}  // namespace hemo::keys
