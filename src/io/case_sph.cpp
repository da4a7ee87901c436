// The sph block: particle resolution, sound speed, compliant wall law and the pressure relaxation toward the LBM.
// Only checks that need no geometry are made here; the particle count against the lumen is checked when built.
#include "case_sections.hpp"

namespace hemo::io {

void read_sph(JsonSection& s, Scene& sc) {
  Scene::Sph p;
  p.particle_spacing_m = s.at_least("particle_spacing_m", s.number("particle_spacing_m", 0.0), 0.0);
  if (p.particle_spacing_m > 0 && p.particle_spacing_m < sc.geometry.dx_m)
    s.fail("particle_spacing_m", "must be at least the lattice spacing dx_m = " + show_number(sc.geometry.dx_m) +
                                     " m (0: 4 dx)");
  p.h_over_spacing = s.number("h_over_spacing", 1.3);
  if (!(p.h_over_spacing >= 1.0 && p.h_over_spacing <= 2.0)) s.fail("h_over_spacing", "must be in [1, 2] (1.3 usual)");
  p.u_max_m_s = s.at_least("u_max_m_s", s.number("u_max_m_s", 0.0), 0.0);
  p.c0_m_s = s.at_least("c0_m_s", s.number("c0_m_s", 0.0), 0.0);
  p.alpha = s.at_least("alpha", s.number("alpha", 0.05), 0.0);
  p.wall_layers = int(s.integer("wall_layers", 3));
  if (p.wall_layers < 2 || p.wall_layers > 6) s.fail("wall_layers", "must be 2 to 6 (the kernel support needs >= 2)");
  p.wall_law = s.choice("wall_law", {"linear", "exponential"}, "linear");
  if (s.has("stiffness_N_m2") && s.has("distensibility_1_Pa"))
    s.fail("stiffness_N_m2", "give either stiffness_N_m2 or distensibility_1_Pa, not both");
  p.stiffness_N_m2 = s.at_least("stiffness_N_m2", s.number("stiffness_N_m2", 0.0), 0.0);
  p.distensibility_1_Pa = s.positive("distensibility_1_Pa", s.number("distensibility_1_Pa", 2e-5));
  if (p.wall_law == "exponential")
    p.stiffening_length_m = s.positive("stiffening_length_m", s.number("stiffening_length_m"));
  p.damping_ratio = s.at_least("damping_ratio", s.number("damping_ratio", 1.0), 0.0);
  p.depth_m = s.at_least("depth_m", s.number("depth_m", 0.0), 0.0);
  if (s.has("wall_reference_pressure_Pa")) p.wall_reference_pressure_Pa = s.number("wall_reference_pressure_Pa");
  if (s.has("background_pressure_Pa"))
    p.background_pressure_Pa = s.at_least("background_pressure_Pa", s.number("background_pressure_Pa"), 0.0);
  p.relaxation_steps = int(s.integer("relaxation_steps", 200));
  if (p.relaxation_steps < 0) s.fail("relaxation_steps", "must be >= 0 (0: start from the particle lattice)");
  p.density = s.choice("density", {"continuity", "summation"}, "continuity");
  if (s.has("clamped_end_m")) p.clamped_end_m = s.at_least("clamped_end_m", s.number("clamped_end_m"), 0.0);
  p.coupled = s.boolean("coupled", true);
  p.pressure_smoothing_interval_steps = int(s.integer("pressure_smoothing_interval_steps", 1));
  if (p.pressure_smoothing_interval_steps < 0)
    s.fail("pressure_smoothing_interval_steps", "must be >= 0 (0: no pressure smoothing)");
  p.omega_start = s.number("omega_start", 0.5);
  p.omega_end = s.number("omega_end", 0.1);
  if (!(p.omega_start >= 0 && p.omega_start <= 1)) s.fail("omega_start", "must be in [0, 1]");
  if (!(p.omega_end >= 0 && p.omega_end <= 1)) s.fail("omega_end", "must be in [0, 1]");
  p.omega_ramp_s = s.at_least("omega_ramp_s", s.number("omega_ramp_s", 0.05), 0.0);
  p.velocity_omega = s.number("velocity_omega", 0.0);
  if (!(p.velocity_omega >= 0 && p.velocity_omega <= 1))
    s.fail("velocity_omega", "must be in [0, 1] (0: the SPH velocity is not relaxed toward the LBM's)");
  p.follow_wall_displacement = s.boolean("follow_wall_displacement", false);
  p.threads = int(s.integer("threads", 0));
  if (p.threads < 0) s.fail("threads", "must be >= 0 (0: chosen by measurement between 1 and --threads)");
  sc.sph = p;
}

}  // namespace hemo::io
