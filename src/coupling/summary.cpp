// summary.json, in one place (coupling/summary.hpp).
#include "hemo/coupling/summary.hpp"

#include <algorithm>
#include <cmath>

#include "hemo/physical_constants.hpp"
#include "hemo/coupling/simulation.hpp"
#include "hemo/diagnostics/analytic_validation.hpp"
#include "hemo/geometry/geometry.hpp"
#include "hemo/geometry/stenosis_metrics.hpp"
#include "hemo/version.hpp"
#include "sph_coupling.hpp"

namespace hemo {

using Type = FaceSpec::Type;

namespace {

nlohmann::json lattice_block(const Simulation& sim, long fluid) {
  const auto& d = sim.parameters();
  const auto& sc = sim.scene();
  const Coupler& c = sim.coupler();
  nlohmann::json l = {{"descriptor", std::string(c.descriptor())},
                      {"nx", d.nx},
                      {"ny", d.ny},
                      {"fluid_cells", fluid},
                      {"dx_m", d.dx_m},
                      {"dt_s", d.dt_s},
                      {"tau", d.tau},
                      {"nu_lattice", d.nu_lattice},
                      {"collision", std::string(name(sc.lbm.collision))},
                      {"Lambda", sc.lbm.Lambda},
                      {"walls", std::string(name(sc.lbm.walls))},
                      {"precision", std::string(name(sc.lbm.precision))},
                      {"mach_estimate", d.mach_estimate},
                      {"mach_max", sim.mach_max()},
                      {"reynolds", d.reynolds},
                      {"womersley", d.womersley},
                      {"reference_velocity_m_s", d.reference_velocity_m_s},
                      {"reference_length_m", d.reference_length_m},
                      {"bytes_per_cell", double(c.bytes()) / double(c.grid().cells())},
                      {"smagorinsky_constant", sc.lbm.smagorinsky_constant},
                      {"density_deviation_max", sim.density_deviation_max()}};
  if (d.dimension > 2) l["nz"] = d.nz;
  return l;
}

nlohmann::json geometry_block(const Simulation& sim, long fluid) {
  const Coupler& c = sim.coupler();
  nlohmann::json g = {{"type", std::string(name(sim.scene().geometry.type))},
                      {"fluid_cells", fluid},
                      {"pockets_removed", c.geometry().metadata.validation.pocket_count}};
  if (const auto* st = c.stenosis()) {
    g["stenosis_percent"] = st->stenosis_percent;
    g["min_lumen_m"] = st->min_lumen_m;
    g["reference_lumen_m"] = st->reference_lumen_m;
    g["throat_x_m"] = st->throat_x_m;
  }
  return g;
}

nlohmann::json viscosity_block(const Simulation& sim, const std::vector<std::uint8_t>& mask) {
  const auto& sc = sim.scene();
  const auto mu = sim.viscosity();
  double mu_min = 1e300, mu_max = 0;
  for (std::size_t n = 0; n < mask.size(); ++n)
    if (mask[n]) mu_min = std::min(mu_min, mu[n]), mu_max = std::max(mu_max, mu[n]);
  return {{"model", std::string(rheology::model_name(sc.fluid.viscosity))},
          {"preset", sc.fluid.preset},
          {"min_Pa_s", mu_min},
          {"max_Pa_s", mu_max},
          {"clamped_cells", sim.clamped_cells()},
          {"tau_min", sc.fluid.tau_min},
          {"tau_max", sc.fluid.tau_max}};
}

// The two-way compliant walls: their parameters, the lumen's area and the stations' displacement over the run,
// the vessel's compliance measured (depth x dA/dp of the area against the mean wall load) beside the
// Windkessels' C, and the cells and mass the moving walls exchanged with the lattice.
nlohmann::json compliant_wall_block(const Simulation& sim, const CompliantWallRecord& r) {
  double depth = 0, windkessel_C = 0;
  for (const auto& o : sim.openings()) {
    if (depth == 0) depth = o.depth_m;
    if (o.inlet) depth = o.depth_m;
    windkessel_C += o.windkessel_C_m3_Pa;
  }
  const auto finite = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  nlohmann::json j = {
      {"load", r.load}, {"particles", r.particles}, {"bytes", r.bytes}, {"stiffness_Pa_m", r.stiffness_Pa_m},
      {"distensibility_1_Pa", r.distensibility_1_Pa}, {"reference_width_m", r.reference_width_m},
      {"areal_mass_kg_m2", r.areal_mass_kg_m2}, {"unloaded_pressure_Pa", r.unloaded_pressure_Pa},
      {"band_m", r.band_m}, {"clamped_end_m", r.clamped_end_m}, {"update_interval_steps", r.update_interval_steps},
      {"updates", r.updates}, {"band_updates", r.band_updates}, {"link_moves", r.link_moves}, {"cells_became_fluid", r.cells_became_fluid},
      {"cells_became_solid", r.cells_became_solid}, {"added_mass_kg_per_m", r.added_mass_kg},
      {"removed_mass_kg_per_m", r.removed_mass_kg},
      {"area", {{"rest_m2", r.area_rest_m2}, {"final_m2", r.area_m2}, {"min_m2", r.area_min_m2},
                {"max_m2", r.area_max_m2}, {"change_over_run", (r.area_max_m2 - r.area_min_m2) / r.area_rest_m2}}},
      {"displacement_m", {{"min", r.xi_min_m}, {"max", r.xi_max_m}, {"free_mean_final", r.free_xi_mean_m}}},
      {"free_load_mean_final_Pa", r.free_load_mean_Pa},
      {"throat", {{"x_m", finite(r.throat_x_m)}, {"min_m", r.throat_xi_min_m}, {"max_m", r.throat_xi_max_m}}},
      {"outlet", {{"x_m", finite(r.outlet_x_m)}, {"min_m", r.outlet_xi_min_m}, {"max_m", r.outlet_xi_max_m}}},
      {"compliance", {{"area_per_pressure_m2_Pa", r.area_per_pressure_m2_Pa},
                      {"fit_r2", r.area_fit_r2},
                      {"fit_samples", r.fit_samples},
                      {"depth_m", depth},
                      {"vessel_m3_Pa", depth * r.area_per_pressure_m2_Pa},
                      {"windkessel_m3_Pa", windkessel_C}}}};
  if (r.plaque_particles > 0)
    j["plaque"] = {{"particles", r.plaque_particles}, {"stiffness_factor", r.plaque_stiffness_factor},
                   {"transition_m", r.plaque_transition_m},
                   {"displacement_mean_final_m", r.plaque_xi_mean_m}, {"load_mean_final_Pa", r.plaque_load_mean_Pa}};
  if (!r.failure.empty()) j["failure"] = r.failure;
  return j;
}

// The lattice's mass ledger in lattice units (a fluid cell at rest holds 1): initial and final, what the openings
// let in (openings_in: the node flux rho u summed over every step, as the openings' mean flows) and the
// throughput (the sum of the openings' inflows). With compliant walls also what they added (refilled cells),
// removed (covered cells) and exchanged through their links (Bouzidi's interpolation and the moving-wall term),
// and the openings' exchange counted as populations; the residual
//   final - initial - openings - walls_added + walls_removed - walls_links
// then closes to rounding, and its share of the throughput is the ledger's check. Without them the residual is
// taken with the node flux: it holds the rigid walls' interpolation defect and the change of the mass between the
// opening nodes and their faces.
nlohmann::json mass_block(const Simulation& sim, double mass0, double mass) {
  const auto& d = sim.parameters();
  nlohmann::json m = {{"initial", mass0}, {"final", mass}, {"relative_change", (mass - mass0) / mass0}};
  const auto openings = sim.openings();
  if (openings.empty() && !sim.coupler().compliant_wall()) return m;
  double in = 0, throughput = 0;
  const double per_flow = double(sim.steps_done()) * d.dt_s / std::pow(d.dx_m, double(d.dimension));
  for (const auto& o : openings) {
    const double net_in = -o.flow_mean_m3_s * per_flow / (o.depth_m > 0 ? o.depth_m : 1.0);
    in += net_in;
    throughput += std::max(net_in, 0.0);
  }
  double added = 0, removed = 0, links = 0;
  m["openings_in"] = in;
  if (const auto* cw = sim.coupler().compliant_wall()) {
    const double cell_kg = sim.scene().fluid.density_kg_m3 * std::pow(d.dx_m, double(d.dimension));
    added = cw->added_mass_kg / cell_kg, removed = cw->removed_mass_kg / cell_kg, links = cw->link_mass;
    m["walls_added"] = added;
    m["walls_removed"] = removed;
    m["walls_links"] = links;
    m["openings_exchange"] = cw->opening_mass;
    in = cw->opening_mass;  // the populations' exchange closes the ledger; the node flux is beside it
  }
  const double residual = mass - mass0 - in - added + removed - links;
  m["throughput"] = throughput;
  m["balance_residual"] = residual;
  m["balance_residual_of_throughput"] = throughput > 0 ? residual / throughput : 0.0;
  return m;
}

// The inlet's cross-section mean velocity (signed along +x), for the summary's inlet block.
double inlet_mean(const Scene& sc) {
  return sc.faces[0].type == Type::VelocityInlet ? sc.faces[0].mean_velocity_m_s : -sc.faces[1].mean_velocity_m_s;
}

void add_openings(const Simulation& sim, const RunRecord* run, nlohmann::json& s) {
  const auto& sc = sim.scene();
  nlohmann::json wk = nlohmann::json::array();
  for (const auto& o : sim.openings()) {
    if (o.inlet) {
      s["inlet"] = {{"mean_velocity_m_s", std::abs(inlet_mean(sc))},
                    {"peak_velocity_m_s", std::max(sc.faces[0].peak_velocity_m_s, sc.faces[1].peak_velocity_m_s)},
                    {"width_m", o.width_m},
                    {"depth_m", o.depth_m},
                    {"flow_mean_m3_s", -o.flow_mean_m3_s}};
    }
    if (o.windkessel) {
      wk.push_back({{"face", std::string(face_names[std::size_t(o.face)])},
                    {"width_m", o.width_m},
                    {"depth_m", o.depth_m},
                    {"pressure_mmHg", o.pressure_Pa / units::mmHg_Pa},
                    {"pressure_min_mmHg", o.pressure_min_Pa / units::mmHg_Pa},
                    {"pressure_max_mmHg", o.pressure_max_Pa / units::mmHg_Pa},
                    {"flow_mean_m3_s", o.flow_mean_m3_s}});
    }
  }
  if (wk.empty()) return;
  if (run && run->cycles) {
    auto& w = wk[0];
    w["cycles"] = run->cycles->completed;
    w["periodic_change"] = run->cycles->last_change;
    w["periodic_tolerance"] = run->cycles->tolerance;
    w["periodic_reached"] = run->cycles->reached;
  }
  s["windkessel"] = wk;
}

void add_forces(const Simulation& sim, const RunRecord* run, nlohmann::json& s) {
  if (!sim.coupler().has_wall_links() || !sim.summary_has_forces()) return;
  const auto& d = sim.parameters();
  const auto F = sim.force_N_per_m();
  s["forces"] = {{"drag_N_per_m", F[0]}, {"lift_N_per_m", F[1]}};
  const double q =
      0.5 * sim.scene().fluid.density_kg_m3 * d.reference_velocity_m_s * d.reference_velocity_m_s * d.reference_length_m;
  s["forces"]["c_D"] = F[0] / q;
  s["forces"]["c_L"] = F[1] / q;
  if (run && run->forces) {
    s["forces"]["c_D_max"] = run->forces->c_D_max;
    s["forces"]["c_L_max"] = run->forces->c_L_max;
    s["forces"]["strouhal"] = run->forces->strouhal;
    s["forces"]["samples"] = run->forces->samples;
  }
}

std::vector<std::string> warnings(const Simulation& sim) {
  const auto& d = sim.parameters();
  const auto& sc = sim.scene();
  auto w = d.warnings;
  const double deviation = sim.density_deviation_max();
  if (deviation > 0.05)
    w.push_back("the lattice density deviated by up to " + std::to_string(deviation) +
                " from 1: pressure swings are not small against rho c_s^2 = rho (dx/dt)^2 / 3, so the flow "
                "is measurably compressible; lower dt_s" +
                std::string(sc.lbm.collision == lbm::CollisionKind::Regularized && d.tau < 0.51
                                ? " or, near tau = 1/2, use collision \"trt\" (with \"regularized\" a "
                                  "lower dt_s moved tau closer to 1/2 and the deviation grew)"
                                : ""));
  return w;
}

}  // namespace

nlohmann::json build_summary(const Simulation& sim, const std::string& status, double wall_s, const RunRecord* run) {
  const auto& d = sim.parameters();
  const FieldViews f = sim.fields();
  const auto mask = sim.mask();
  double umax = 0;
  long fluid = 0;
  for (std::size_t n = 0; n < mask.size(); ++n) {
    if (!mask[n]) continue;
    ++fluid;
    umax = std::max(umax, speed(f.velocity, n, d.dimension));
  }
  const long steps = sim.steps_done();
  const double mass = sim.mass(), mass0 = sim.coupler().mass_initial();
  nlohmann::json s;
  s["name"] = sim.scene().name;
  s["status"] = status;
  s["version"] = hemo::version;
  s["git_commit"] = hemo::git_commit;
  s["steps"] = steps;
  s["simulated_time_s"] = sim.time_s();
  s["wall_time_s"] = wall_s;
  s["mlups"] = wall_s > 0 ? double(fluid) * double(steps) / wall_s / 1e6 : 0.0;
  s["lattice"] = lattice_block(sim, fluid);
  s["velocity"] = {{"max_m_s", umax}};
  s["mass"] = mass_block(sim, mass0, mass);
  s["geometry"] = geometry_block(sim, fluid);
  const WallShear w = sim.wall_shear();
  s["wss"] = {{"max_Pa", w.max_Pa}, {"mean_Pa", w.mean_Pa}, {"wall_cells", w.cells}};
  s["viscosity"] = viscosity_block(sim, mask);
  const nlohmann::json r = sim.stenosis_report();
  if (!r.is_null() && r["samples"].get<long>() > 0) {  // the stenosis diagnostics over the run, final values beside
    s["velocity"] = r["velocity"];
    s["velocity"]["final_max_m_s"] = umax;
    s["wss"] = {{"max_Pa", r["wss"]["max_Pa"]}, {"mean_Pa", r["wss"]["mean_Pa"]}, {"final_max_Pa", w.max_Pa},
                {"final_mean_Pa", w.mean_Pa}, {"wall_cells", w.cells}, {"samples", r["samples"]}};
    for (const char* key : {"pressure_drop_mmHg", "recirculation_length_m", "recirculation_length_final_m",
                            "reynolds_throat", "reynolds_jet"})
      s[key] = r[key];
    s["womersley"] = d.womersley;
  }
  add_forces(sim, run, s);
  add_openings(sim, run, s);
  if (const auto* sph = sim.coupler().sph()) {
    s["sph"] = sph->summary();
    s["sph"]["bytes"] = sph->bytes();
  }
  const auto t = sim.step_times_s();
  s["timing"] = {{"lbm_s", t[0]}, {"sph_s", t[1]}, {"coupling_s", t[2]}};
  const TeamRecord team = sim.coupler().lbm_team();
  s["timing"]["lbm_threads"] = {{"chosen_by", team.measured ? "measurement" : "case"}, {"now", team.threads},
                                {"max", team.max_threads}, {"measurements", team.measurements},
                                {"switches", team.switches}, {"share_of_steps_on_max", team.share_on_max}};
  if (const auto* cw = sim.coupler().compliant_wall()) {
    s["compliant_wall"] = compliant_wall_block(sim, *cw);
    s["timing"]["walls_s"] = t[3];
  }
  s["warnings"] = warnings(sim);
  const auto v = analytic_validation(sim);
  if (!v.is_null()) s["validation"] = v;
  if (run) {
    s["steady"] = {{"tolerance", run->steady.tolerance},
                   {"last_relative_change", run->steady.last_relative_change},
                   {"reached", run->steady.reached}};
    if (!run->diagnosis.empty()) s["diagnosis"] = run->diagnosis;
  }
  return s;
}

nlohmann::json Simulation::summary(const std::string& status, double wall_s) const {
  return build_summary(*this, status, wall_s);
}
nlohmann::json Simulation::validation() const { return analytic_validation(*this); }

}  // namespace hemo
