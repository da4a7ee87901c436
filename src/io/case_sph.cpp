// The sph block: particle resolution, sound speed, compliant wall law and the pressure relaxation toward the LBM;
// the compliant_wall block: the wall particles, loaded by the LBM pressure or by the SPH fluid, that move the
// lattice's walls.
// Only checks that need no geometry are made here; the particle count against the lumen is checked when built.
#include <algorithm>

#include "case_sections.hpp"

namespace hemo::io {

void read_sph(JsonSection& s, Scene& sc) {
  namespace k = keys::sph;
  Scene::Sph p;
  p.particle_spacing_m = s.at_least(k::particle_spacing_m, 0.0);
  if (p.particle_spacing_m > 0 && p.particle_spacing_m < sc.geometry.dx_m)
    s.fail(k::particle_spacing_m, "must be at least the lattice spacing dx_m = " + show_number(sc.geometry.dx_m) +
                                      " m (0: 4 dx)");
  p.h_over_spacing = s.number(k::h_over_spacing);
  if (!(p.h_over_spacing >= 1.0 && p.h_over_spacing <= 2.0)) s.fail(k::h_over_spacing, "must be in [1, 2] (1.3 usual)");
  p.u_max_m_s = s.at_least(k::u_max_m_s, 0.0);
  p.c0_m_s = s.at_least(k::c0_m_s, 0.0);
  p.alpha = s.at_least(k::alpha, 0.0);
  p.wall_layers = int(s.integer(k::wall_layers));
  if (p.wall_layers < 2 || p.wall_layers > 6) s.fail(k::wall_layers, "must be 2 to 6 (the kernel support needs >= 2)");
  p.wall_law = s.choice(k::wall_law);
  if (s.has(k::stiffness_N_m2) && s.has(k::distensibility_1_Pa))
    s.fail(k::stiffness_N_m2, "give either stiffness_N_m2 or distensibility_1_Pa, not both");
  p.stiffness_N_m2 = s.at_least(k::stiffness_N_m2, 0.0);
  p.distensibility_1_Pa = s.positive(k::distensibility_1_Pa);
  if (p.wall_law == sph::WallLaw::exponential) p.stiffening_length_m = s.positive(k::stiffening_length_m);
  p.damping_ratio = s.at_least(k::damping_ratio, 0.0);
  p.depth_m = s.at_least(k::depth_m, 0.0);
  if (s.has(k::wall_reference_pressure_Pa)) p.wall_reference_pressure_Pa = s.number(k::wall_reference_pressure_Pa);
  if (s.has(k::background_pressure_Pa)) p.background_pressure_Pa = s.at_least(k::background_pressure_Pa, 0.0);
  p.relaxation_steps = int(s.integer(k::relaxation_steps));
  if (p.relaxation_steps < 0) s.fail(k::relaxation_steps, "must be >= 0 (0: start from the particle lattice)");
  p.density = s.choice(k::density);
  if (s.has(k::clamped_end_m)) p.clamped_end_m = s.at_least(k::clamped_end_m, 0.0);
  p.coupled = s.boolean(k::coupled);
  p.pressure_smoothing_interval_steps = int(s.integer(k::pressure_smoothing_interval_steps));
  if (p.pressure_smoothing_interval_steps < 0)
    s.fail(k::pressure_smoothing_interval_steps, "must be >= 0 (0: no pressure smoothing)");
  p.omega_start = s.number(k::omega_start);
  p.omega_end = s.number(k::omega_end);
  if (!(p.omega_start >= 0 && p.omega_start <= 1)) s.fail(k::omega_start, "must be in [0, 1]");
  if (!(p.omega_end >= 0 && p.omega_end <= 1)) s.fail(k::omega_end, "must be in [0, 1]");
  p.omega_ramp_s = s.at_least(k::omega_ramp_s, 0.0);
  p.velocity_omega = s.number(k::velocity_omega);
  if (!(p.velocity_omega >= 0 && p.velocity_omega <= 1))
    s.fail(k::velocity_omega, "must be in [0, 1] (0: the SPH velocity is not relaxed toward the LBM's)");
  p.follow_wall_displacement = s.boolean(k::follow_wall_displacement);
  p.threads = int(s.integer(k::threads));
  if (p.threads < 0) s.fail(k::threads, "must be >= 0 (0: chosen by measurement between 1 and --threads)");
  sc.sph = p;
}

namespace {

// The law of walls loaded by the LBM pressure (with load sph_fluid the sph block's is used).
void read_wall_law(JsonSection& s, Scene::CompliantWall& w) {
  namespace k = keys::compliant_wall;
  if (s.has(k::stiffness_Pa_m) && s.has(k::distensibility_1_Pa))
    s.fail(k::stiffness_Pa_m, "give either stiffness_Pa_m or distensibility_1_Pa, not both");
  if (s.has(k::stiffness_Pa_m)) w.stiffness_Pa_m = s.positive(k::stiffness_Pa_m);
  else w.distensibility_1_Pa = s.positive(k::distensibility_1_Pa);
  w.wall_law = s.choice(k::wall_law);
  if (w.wall_law == sph::WallLaw::exponential) w.stiffening_length_m = s.positive(k::stiffening_length_m);
  if (s.has(k::areal_mass_kg_m2)) w.areal_mass_kg_m2 = s.positive(k::areal_mass_kg_m2);
  w.damping_ratio = s.at_least(k::damping_ratio, 0.0);
  if (s.has(k::unloaded_pressure_Pa)) w.unloaded_pressure_Pa = s.number(k::unloaded_pressure_Pa);
}

Scene::CompliantWall::Plaque read_plaque(JsonSection& s) {
  namespace p = keys::plaque;
  JsonSection ps = s.child(keys::compliant_wall::plaque);
  Scene::CompliantWall::Plaque out;
  out.x_min_m = ps.number(p::x_min_m);
  out.x_max_m = ps.number(p::x_max_m);
  if (!(out.x_max_m > out.x_min_m))
    ps.fail(p::x_max_m, "must be greater than x_min_m (" + show_number(out.x_min_m) + " m)");
  out.stiffness_factor = ps.positive(p::stiffness_factor);
  out.side = ps.choice(p::side);
  if (ps.has(p::transition_m)) out.transition_m = ps.at_least(p::transition_m, 0.0);
  ps.finish();
  s.attach(std::string(keys::compliant_wall::plaque.name()), ps.resolved());
  return out;
}

}  // namespace

void read_compliant_wall(JsonSection& s, Scene& sc) {
  namespace k = keys::compliant_wall;
  Scene::CompliantWall w;
  w.load = s.choice(k::load);
  if (w.load == WallLoad::SphFluid) {
    // The SPH wall particles move the walls under the SPH fluid: their law is the sph block's.
    if (!sc.sph) s.fail(k::load, "sph_fluid needs an sph block (its fluid and wall particles load the walls)");
    const auto refuse = [&](const auto& key) {
      if (s.has(key))
        s.fail(key, "with load sph_fluid the wall's law is the sph block's (sph.distensibility_1_Pa, wall_law, "
                    "damping_ratio, wall_reference_pressure_Pa): give it there");
    };
    refuse(k::distensibility_1_Pa), refuse(k::stiffness_Pa_m), refuse(k::wall_law), refuse(k::stiffening_length_m);
    refuse(k::areal_mass_kg_m2), refuse(k::damping_ratio), refuse(k::unloaded_pressure_Pa);
    if (s.has(k::plaque)) s.fail(k::plaque, "with load sph_fluid the SPH wall has one stiffness (sph block): not yet");
  } else if (sc.sph) {
    s.fail(k::load, "lbm_pressure with an sph block would leave the SPH fluid in the rigid lumen: use sph_fluid");
  }
  if (w.load == WallLoad::LbmPressure) read_wall_law(s, w);
  if (s.has(k::reference_width_m)) w.reference_width_m = s.positive(k::reference_width_m);
  const long every = s.integer(k::update_interval_steps);
  if (every < 1) s.fail(k::update_interval_steps, "must be >= 1 (1: the lattice takes the wall every step)");
  w.update_interval_steps = int(std::min(every, 1000000L));
  // Against the domain and dx when the walls are built (CompliantWalls), where the default band is known too.
  if (s.has(k::band_m)) w.band_m = s.positive(k::band_m);
  if (s.has(k::clamped_end_m)) w.clamped_end_m = s.at_least(k::clamped_end_m, 0.0);
  w.hold_fixed = s.boolean(k::hold_fixed);
  w.refill = s.choice(k::refill);
  w.reclassify = s.choice(k::reclassify);
  if (s.has(k::plaque)) w.plaque = read_plaque(s);
  sc.compliant_wall = w;
}

}  // namespace hemo::io
