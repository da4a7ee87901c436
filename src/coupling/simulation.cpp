// Simulation: the Coupler of a scene with its stability guard and stenosis monitor, behind the library's API.
#include "hemo/coupling/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hemo/diagnostics/stability_guard.hpp"
#include "hemo/diagnostics/stenosis_monitor.hpp"
#include "hemo/geometry/geometry.hpp"
#include "hemo/io/case_reader.hpp"
#include "compliant_walls.hpp"
#include "simulation_impl.hpp"
#include "sph_coupling.hpp"

namespace hemo {

namespace {

// lbm.mach_target resolved into dt_s: dt = Ma dx / (sqrt(3) u) at the fastest velocity the geometry implies
// (flow_scales(): the inlet peak with its profile factor and the 2D continuity ratio, a moving wall, a body force).
Scene with_time_step(const Scene& scene, const geometry::Geometry& geo) {
  if (!scene.lbm.mach_target) return scene;
  Scene s = scene;
  const double dx = scene.geometry.dx_m, nu = scene.fluid.kinematic_viscosity();
  const double u = flow_scales(scene, geo).peak_velocity_m_s;
  if (!(u > 0))
    throw io::CaseError(scene.case_file + ": /lbm/mach_target: the case drives no flow to take the velocity from "
                                          "(no velocity inlet, moving wall or body force); give tau or dt_s");
  s.lbm.dt_s = *scene.lbm.mach_target * dx / (std::sqrt(3.0) * u);
  const double tau = 0.5 + 3.0 * nu * *s.lbm.dt_s / (dx * dx);
  if (!(tau > 0.5 + 1e-6))
    throw io::CaseError(io::one_line(scene.case_file + ": /lbm/mach_target: gives dt = " +
                                     io::show_number(*s.lbm.dt_s) + " s and tau = 1/2 + " + io::show_number(tau - 0.5) +
                                     ", too close to 1/2: refine dx_m or raise mach_target"));
  return s;  // mach_target stays: derive()'s warnings name it
}

std::unique_ptr<Coupler> build(const Scene& scene, std::optional<long> steps_override) {
  geometry::Geometry geo = build_geometry(scene);
  const Scene resolved = with_time_step(scene, geo);
  const DerivedParameters d = derive(resolved, geo, steps_override);
  return make_coupler(resolved, d, std::move(geo));
}

// A stenosed vessel (a stenosis or an image mask, narrowed by at least 10%) with a velocity inlet is monitored.
std::optional<StenosisMonitor> stenosis_monitor(const Coupler& c) {
  const Scene& sc = c.scene();
  const bool vessel = sc.geometry.type == GeometryType::Stenosis || sc.geometry.type == GeometryType::Image;
  const auto openings = c.openings();
  const bool inlet = std::any_of(openings.begin(), openings.end(), [](const auto& o) { return o.inlet; });
  const geometry::StenosisMetrics* m = c.stenosis();
  if (!vessel || !inlet || !m || m->stenosis_percent < 10.0) return std::nullopt;
  return StenosisMonitor(*m, c.parameters(), sc.fluid.kinematic_viscosity());
}

}  // namespace

Simulation::Impl::Impl(std::unique_ptr<Coupler> c)
    : coupler(std::move(c)), guard(coupler->scene(), coupler->parameters(), coupler->grid()),
      stenosis(stenosis_monitor(*coupler)) {}

Simulation::Simulation(const Scene& scene, std::optional<long> steps_override)
    : impl_(std::make_unique<Impl>(build(scene, steps_override))) {}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

const Scene& Simulation::scene() const { return impl_->coupler->scene(); }
const DerivedParameters& Simulation::parameters() const { return impl_->coupler->parameters(); }
const GridRecord& Simulation::grid() const { return impl_->coupler->grid(); }
const Coupler& Simulation::coupler() const { return *impl_->coupler; }

void Simulation::set_initial_state(const std::function<InitialCell(const std::array<double, 3>& x_m)>& state) {
  const GridRecord& g = grid();
  const std::size_t N = g.cells(), D = std::size_t(g.dimension);
  std::vector<double> density(N), velocity(D * N);
  for (std::size_t n = 0; n < N; ++n) {
    const auto p = g.coordinates(n);
    std::array<double, 3> x{0, 0, 0};
    for (std::size_t a = 0; a < D; ++a) x[a] = g.centre_m(p[a]);
    const InitialCell cell = state(x);
    density[n] = cell.density_kg_m3;
    for (std::size_t a = 0; a < D; ++a) velocity[D * n + a] = cell.velocity_m_s[a];
  }
  impl_->coupler->set_equilibrium(density, velocity);
}

void Simulation::on_step(std::function<void(const Simulation&)> callback) {
  impl_->callbacks.push_back(std::move(callback));
}

LumenChange Simulation::update_lumen(std::span<const std::size_t> band,
                                     const std::function<double(const std::array<double, 3>&)>& distance_m,
                                     const LumenMotion& motion) {
  return impl_->coupler->update_lumen(band, distance_m, motion);
}

void Simulation::step() {
  impl_->coupler->step();
  for (const auto& callback : impl_->callbacks) callback(*this);
}

long Simulation::steps_done() const { return impl_->coupler->steps(); }
double Simulation::time_s() const { return impl_->coupler->time_s(); }

FieldViews Simulation::fields() const { return impl_->coupler->fields(); }
std::vector<double> Simulation::velocity() const {
  const auto v = fields().velocity;
  return {v.begin(), v.end()};
}
std::vector<double> Simulation::pressure() const {
  const auto v = fields().pressure;
  return {v.begin(), v.end()};
}
std::vector<double> Simulation::density() const {
  const auto v = fields().density;
  return {v.begin(), v.end()};
}
FieldSnapshot Simulation::snapshot(bool with_wall) const {
  const FieldViews f = fields();
  FieldSnapshot s;
  s.velocity.assign(f.velocity.begin(), f.velocity.end());
  s.pressure.assign(f.pressure.begin(), f.pressure.end());
  s.density.assign(f.density.begin(), f.density.end());
  s.time_s = f.time_s;
  s.step = f.step;
  if (!with_wall) return s;
  s.viscosity = viscosity();
  WallShear w = wall_shear();
  s.wss = std::move(w.magnitude_Pa);
  s.wss_signed = std::move(w.signed_Pa);
  s.wall_bottom_Pa = std::move(w.bottom_Pa);
  s.wall_top_Pa = std::move(w.top_Pa);
  if (has_sph()) {
    s.sph = sph_particles();
    sph_on_grid(s.sph_velocity, s.sph_pressure);
  }
  return s;
}
std::vector<double> Simulation::viscosity() const { return impl_->coupler->viscosity(); }
std::vector<double> Simulation::stress() const { return impl_->coupler->stress(); }
std::vector<std::uint8_t> Simulation::mask() const { return impl_->coupler->geometry().mask.cells; }
std::vector<double> Simulation::signed_distance() const {
  const auto& g = impl_->coupler->geometry();
  std::vector<double> d(g.mask.cells.size());
  for (std::size_t n = 0; n < d.size(); ++n) {
    const auto p = g.mask.coordinates(n);
    d[n] = g.sdf.node_distance(p[0], p[1], p[2]);
  }
  return d;
}
WallShear Simulation::wall_shear() const { return impl_->coupler->wall_shear(); }
std::vector<OpeningState> Simulation::openings() const { return impl_->coupler->openings(); }
std::vector<double> Simulation::force_N_per_m() const { return impl_->coupler->wall_force(); }
long Simulation::clamped_cells() const { return impl_->coupler->clamped_cells(); }
bool Simulation::summary_has_forces() const {
  // Drag and lift of a body in the flow; a monitored vessel's walls are not a body (no c_D for a stenosis).
  const auto& d = parameters();
  return impl_->coupler->has_wall_links() && !impl_->stenosis && d.reference_velocity_m_s > 0 &&
         d.reference_length_m > 0;
}

bool Simulation::has_sph() const { return impl_->coupler->sph() != nullptr; }
SphParticles Simulation::sph_particles() const {
  const auto* s = impl_->coupler->sph();
  return s ? s->particle_fields() : SphParticles{};
}
nlohmann::json Simulation::sph_summary() const {
  const auto* s = impl_->coupler->sph();
  return s ? s->summary() : nlohmann::json();
}
void Simulation::sph_on_grid(std::vector<double>& velocity, std::vector<double>& pressure) const {
  velocity.clear();
  pressure.clear();
  const auto& d = parameters();
  if (const auto* s = impl_->coupler->sph()) s->splat(d.nx, d.ny, d.dx_m, velocity, pressure);
}
std::array<double, 4> Simulation::step_times_s() const {
  const StepTimes t = impl_->coupler->step_times();
  return {t.lbm_s, t.sph_s, t.coupling_s, t.walls_s};
}

bool Simulation::sample_diagnostics() {
  if (!impl_->stenosis) return false;
  const Coupler& c = *impl_->coupler;
  const FieldViews f = c.fields();
  const WallShear w = c.wall_shear();
  const auto openings = c.openings();
  impl_->stenosis->sample(FlowSample{f, c.geometry().mask.cells, w, openings});
  return true;
}
std::array<double, 3> Simulation::last_diagnostics() const {
  const auto& m = impl_->stenosis;
  if (!m) return {0, 0, 0};
  return {m->last_pressure_drop_Pa(), m->last_wss_max_Pa(), m->last_jet_velocity_m_s()};
}
nlohmann::json Simulation::stenosis_report() const {
  return impl_->stenosis ? impl_->stenosis->report() : nlohmann::json();
}

std::string Simulation::check_health() {
  const Coupler& c = *impl_->coupler;
  std::string failure = c.sph() ? c.sph()->health() : std::string();
  const CompliantWallRecord* walls = c.compliant_wall();
  if (failure.empty() && walls) failure = walls->failure;
  std::string message = impl_->guard.check(c.health(), c.steps(), c.time_s(), failure);
  if (!message.empty() && walls && walls->failure.empty()) message += detail::compliant_wall_context(*walls);
  return message;
}
bool Simulation::sampled_health_trips() const {
  const Coupler& c = *impl_->coupler;
  return impl_->guard.trips(c.sampled_health(c.steps()));
}
double Simulation::mach_max() const { return impl_->guard.mach_max(); }
double Simulation::density_deviation_max() const { return impl_->guard.density_deviation_max(); }
double Simulation::mass() const { return impl_->coupler->health().mass; }

}  // namespace hemo
