#include "hemo/io/case_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "case_sections.hpp"

namespace hemo::io {

namespace {

void read_lbm(JsonSection& l, Scene& sc) {
  namespace k = keys::lbm;
  sc.lbm.collision = l.choice(k::collision);
  sc.lbm.Lambda = l.positive(k::Lambda);
  sc.lbm.precision = l.choice(k::precision);
  sc.lbm.walls = l.choice(k::walls);
  sc.lbm.smagorinsky_constant = l.at_least(k::smagorinsky_constant, 0.0);
  if (!(sc.lbm.smagorinsky_constant < 1))
    l.fail(k::smagorinsky_constant, "must be below 1 (0: off; 0.1 to 0.2 is the usual range)");
  sc.lbm.threads = int(l.integer(k::threads));
  if (sc.lbm.threads < 0) l.fail(k::threads, "must be >= 0 (0: chosen by measurement between 1 and --threads)");
  if (sc.lbm.threads > 4096) l.fail(k::threads, "must be at most 4096 (as --threads)");
  const bool has_tau = l.has(k::tau), has_dt = l.has(k::dt_s), has_mach = l.has(k::mach_target);
  if (int(has_tau) + int(has_dt) + int(has_mach) != 1)
    l.fail(has_tau && has_dt ? k::dt_s : has_mach ? k::mach_target : k::tau,  // the second one given, or tau
           "give exactly one of tau, dt_s and mach_target");
  if (has_mach) {
    sc.lbm.mach_target = l.positive(k::mach_target);
    if (!(*sc.lbm.mach_target < 0.3))
      l.fail(k::mach_target, "must be below 0.3 (got " + show_number(*sc.lbm.mach_target) +
                                 "): the lattice is weakly compressible; 0.05 to 0.1 is the usual range");
  } else if (has_tau) {
    const double tau = l.number(k::tau);
    if (!(tau > 0.5))
      l.fail(k::tau, "must be > 0.5 (got " + std::to_string(tau) + "): tau <= 1/2 means a zero or negative viscosity");
    sc.lbm.tau = tau;
  } else {
    sc.lbm.dt_s = l.positive(k::dt_s);
    const double nu_lb = sc.fluid.kinematic_viscosity() * *sc.lbm.dt_s / (sc.geometry.dx_m * sc.geometry.dx_m);
    const double tau = 0.5 + 3.0 * nu_lb;
    if (!(tau > 0.5 + 1e-12)) l.fail(k::dt_s, "gives tau = " + std::to_string(tau) + " <= 0.5");
  }
}

void read_run(JsonSection& r, Scene& sc) {
  namespace k = keys::run;
  const int given = int(r.has(k::steps)) + int(r.has(k::duration_s)) + int(r.has(k::cycles));
  if (given != 1) r.fail(k::steps, "give exactly one of steps, duration_s and cycles");
  if (r.has(k::steps)) {
    sc.run.steps = r.integer(k::steps);
    if (*sc.run.steps < 1) r.fail(k::steps, "must be >= 1");
    if (*sc.run.steps > 1000000000000L) r.fail(k::steps, "must be at most 10^12 (as --steps)");
  } else if (r.has(k::duration_s)) {
    sc.run.duration_s = r.positive(k::duration_s);
  } else {
    sc.run.cycles = int(r.positive(k::cycles, double(r.integer(k::cycles))));
    const double T = std::max(sc.faces[0].period_s, sc.faces[1].period_s);
    if (!(T > 0)) r.fail(k::cycles, "needs a periodic inlet waveform");
  }
  auto count = [&](const keys::Count& key) { return long(r.at_least(key, double(r.integer(key)), 0)); };
  sc.run.output_interval_steps = count(k::output_interval_steps);
  sc.run.timeseries_interval_steps = count(k::timeseries_interval_steps);
  sc.run.check_interval_steps = count(k::check_interval_steps);
  sc.run.steady_tolerance = r.at_least(k::steady_tolerance, 0.0);
  sc.run.mach_limit = r.positive(k::mach_limit);
  // The equilibrium is a low-Mach expansion with errors of order Ma^2; above 0.5 the guard would let a run go on
  // that no longer solves the flow it claims.
  if (sc.run.mach_limit > 0.5)
    r.fail(k::mach_limit, "must be at most 0.5 (got " + show_number(sc.run.mach_limit) + ")");
  sc.run.initial = r.choice(k::initial);
  const auto is_inlet = [](const FaceSpec& f) { return f.type == FaceSpec::Type::VelocityInlet; };
  if (sc.run.initial == InitialState::InletProfile && std::none_of(sc.faces.begin(), sc.faces.end(), is_inlet))
    r.fail(k::initial, "inlet_profile needs a velocity inlet (no face is one)");
  sc.run.periodic_tolerance = r.at_least(k::periodic_tolerance, 0.0);
  if (sc.run.periodic_tolerance > 0 && !(std::max(sc.faces[0].period_s, sc.faces[1].period_s) > 0))
    r.fail(k::periodic_tolerance, "needs a periodic inlet waveform");
  sc.run.density_band = r.positive(k::density_band);
}

// The lattice Mach number at the fastest boundary velocity (inlet peak with its profile factor, or a moving
// wall). The narrowing of the lumen and the body force are added once the geometry is known (derive()), so this
// is a lower bound of that estimate: a case refused here would be stopped by the stability guard at once.
void check_mach(const Scene& sc, const std::string& file) {
  double u = 0;
  for (const auto& f : sc.faces) {
    if (f.type == FaceSpec::Type::VelocityInlet)
      u = std::max(u, f.peak_velocity_m_s * (f.profile == inflow::InletProfileShape::Uniform ? 1.0 : 1.5));
    if (f.type == FaceSpec::Type::MovingWall) {
      double speed2 = 0;
      for (const double c : f.wall_velocity_m_s) speed2 += c * c;
      u = std::max(u, sc.dimension == 2 ? std::hypot(f.wall_velocity_m_s[0], f.wall_velocity_m_s[1])
                                        : std::sqrt(speed2));
    }
  }
  if (sc.lbm.mach_target) {  // dt follows from it once the geometry is known
    if (!(*sc.lbm.mach_target < sc.run.mach_limit))
      throw CaseError(one_line(file + ": /lbm/mach_target: " + show_number(*sc.lbm.mach_target) +
                               " is not below /run/mach_limit = " + show_number(sc.run.mach_limit) +
                               " (the stability guard would stop the run at once)"));
    return;
  }
  const double dx = sc.geometry.dx_m, nu = sc.fluid.kinematic_viscosity();
  const double dt = sc.lbm.dt_s ? *sc.lbm.dt_s : (*sc.lbm.tau - 0.5) * dx * dx / (3 * nu);
  const double mach = u * dt / dx * std::sqrt(3.0);
  if (!(mach > sc.run.mach_limit)) return;
  const bool by_dt = sc.lbm.dt_s.has_value();
  throw CaseError(one_line(file + (by_dt ? ": /lbm/dt_s: " : ": /lbm/tau: ") + "gives a lattice Mach number of " +
                           show_number(mach) + " at the peak boundary velocity " + show_number(u) +
                           " m/s, above /run/mach_limit = " + show_number(sc.run.mach_limit) +
                           " (the run would diverge): " + (by_dt ? "lower dt_s" : "lower tau or refine dx_m")));
}

}  // namespace

Scene read_case(const nlohmann::json& root, const std::string& file) {
  JsonSection top(root, "", file);
  Scene sc;
  sc.case_file = file;
  sc.name = top.string(keys::case_name);
  if (sc.name.empty() || sc.name.find_first_of("/\\") != std::string::npos ||
      std::any_of(sc.name.begin(), sc.name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20; }))
    top.fail(keys::case_name, "must be a non-empty name without '/', '\\' or control characters");
  read_block(top, keys::geometry_block, [&](JsonSection& s) { read_geometry(s, sc); });
  read_block(top, keys::fluid_block, [&](JsonSection& s) { read_fluid(s, sc); });
  read_block(top, keys::lbm_block, [&](JsonSection& s) { read_lbm(s, sc); });
  read_block(top, keys::body_force_block, [&](JsonSection& s) {
    sc.body_acceleration_m_s2 = s.numbers(keys::body_force::acceleration_m_s2, sc.dimension);
    sc.body_force_frequency_Hz = s.at_least(keys::body_force::oscillation_frequency_Hz, 0.0);
  });
  const bool rectangle = sc.geometry.type == GeometryType::Channel || sc.geometry.type == GeometryType::Box;
  read_block(top, keys::boundaries_block, !rectangle, [&](JsonSection& s) { read_boundaries(s, sc); });
  read_block(top, keys::run_block, [&](JsonSection& s) { read_run(s, sc); });
  if (top.has(keys::sph_block)) {
    if (sc.dimension == 3)
      top.fail(keys::sph_block, std::string("not in 3D yet (it needs an inlet and an outlet): ") + three_d_faces);
    read_block(top, keys::sph_block, false, [&](JsonSection& s) { read_sph(s, sc); });
  }
  if (top.has(keys::compliant_wall_block)) {
    if (sc.dimension == 3) top.fail(keys::compliant_wall_block, "not in 3D yet (the wall particles are planar)");
    if (sc.lbm.walls != WallRule::Bouzidi)
      top.fail(keys::compliant_wall_block, "needs lbm.walls = \"bouzidi\" (a moving wall needs its link fractions)");
    read_block(top, keys::compliant_wall_block, false, [&](JsonSection& s) { read_compliant_wall(s, sc); });
  }
  read_block(top, keys::output_block, [&](JsonSection& s) {
    sc.output.directory = s.string(keys::output::directory, "out/" + sc.name);
    sc.output.xdmf = s.boolean(keys::output::xdmf);
    sc.output.png_fields = s.choice_list(keys::output::png);
  });
  read_block(top, keys::validation_block, [&](JsonSection& s) {
    sc.validation.reference = s.choice(keys::validation::reference);
    const auto ref = sc.validation.reference;
    if (sc.dimension == 3 && ref != ValidationReference::None && ref != ValidationReference::Poiseuille)
      s.fail(keys::validation::reference, std::string(name(ref)) + ": a 3D case compares with none or poiseuille "
                                                                 "only (the others come with the 3D issue)");
    // A reference whose flow the scene cannot produce would compare with nothing (its error is undefined).
    const auto moving = [&sc](int face) {
      return sc.faces[std::size_t(face)].type == FaceType::MovingWall &&
             sc.faces[std::size_t(face)].wall_velocity_m_s[0] != 0;
    };
    if (ref == ValidationReference::Couette && !moving(2) && !moving(3))
      s.fail(keys::validation::reference, "couette needs a moving_wall at the bottom or top with a velocity along x");
    if ((ref == ValidationReference::Poiseuille || ref == ValidationReference::GeneralizedPoiseuille) &&
        sc.body_acceleration_m_s2[0] == 0)
      s.fail(keys::validation::reference, std::string(name(ref)) + " is the body-force channel: it needs "
                                                                   "body_force.acceleration_m_s2 along x");
  });
  read_block(top, keys::reference_block, [&](JsonSection& s) {
    sc.reference.velocity_m_s = s.at_least(keys::reference::velocity_m_s, 0.0);
    sc.reference.length_m = s.at_least(keys::reference::length_m, 0.0);
  });
  top.finish();
  check_mach(sc, file);
  sc.resolved = top.resolved();
  return sc;
}

Scene read_case_file(const std::string& path) { return read_case(read_case_json(path), path); }

}  // namespace hemo::io
