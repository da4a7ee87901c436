// RunMonitors: steady and periodic state, force history (run_monitors.hpp).
#include "run_monitors.hpp"

#include <algorithm>
#include <cmath>

#include "../io/state_table.hpp"

namespace hemo::detail {

namespace {

// Relative change of the velocity field since the last check: ||u - u_prev|| / ||u||.
double relative_change(const std::vector<double>& u, const std::vector<double>& prev) {
  if (prev.size() != u.size()) return INFINITY;
  double num = 0, den = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    num += (u[k] - prev[k]) * (u[k] - prev[k]);
    den += u[k] * u[k];
  }
  return den > 0 ? std::sqrt(num / den) : (num > 0 ? INFINITY : 0.0);
}

// Strouhal number f L / U from the zero up-crossings of a lift signal over its second half (0 if it does not
// oscillate there).
double strouhal(const std::vector<double>& t, const std::vector<double>& lift, double L, double U) {
  if (t.size() < 8 || !(U > 0)) return 0.0;
  const std::size_t start = t.size() / 2;
  double mean = 0;
  for (std::size_t k = start; k < t.size(); ++k) mean += lift[k] / double(t.size() - start);
  std::vector<double> up;
  for (std::size_t k = start + 1; k < t.size(); ++k)
    if (lift[k - 1] < mean && lift[k] >= mean)
      up.push_back(t[k - 1] + (t[k] - t[k - 1]) * (mean - lift[k - 1]) / (lift[k] - lift[k - 1]));
  if (up.size() < 3) return 0.0;
  const double period = (up.back() - up.front()) / double(up.size() - 1);
  return L / (period * U);
}

}  // namespace

RunMonitors::RunMonitors(Simulation& sim)
    : scene_(sim.scene()), params_(sim.parameters()), total_(params_.steps),
      check_(scene_.run.check_interval_steps > 0 ? scene_.run.check_interval_steps : std::max(50L, total_ / 100)),
      series_(scene_.run.timeseries_interval_steps > 0 ? scene_.run.timeseries_interval_steps
                                                       : std::max(1L, total_ / 1000)),
      last_good_(sim.snapshot(true)) {
  double period = 0;
  for (const auto& f : scene_.faces) period = std::max(period, f.period_s);
  const auto openings = sim.openings();
  for (std::size_t k = 0; k < openings.size() && windkessel_ < 0; ++k)
    if (openings[k].windkessel) windkessel_ = int(k);
  if (period > 0 && windkessel_ >= 0)
    cycles_.emplace(period, scene_.run.periodic_tolerance > 0 ? scene_.run.periodic_tolerance : 1e-3);
  track_forces_ = sim.summary_has_forces();
  stenosis_ = !openings.empty() && sim.sample_diagnostics();
}

bool RunMonitors::steady(const Simulation& sim) {
  // With the wall data (viscosity, WSS, the walls' profiles, the SPH): a diverged run's outputs end with these
  // fields, complete. One snapshot per check interval.
  FieldSnapshot now = sim.snapshot(true);
  last_change_ = relative_change(now.velocity, last_good_.velocity);
  last_good_ = std::move(now);
  return scene_.run.steady_tolerance > 0 && last_change_ < scene_.run.steady_tolerance;
}

bool RunMonitors::periodic(const Simulation& sim) {
  if (!cycles_) return false;
  if (auto r = cycles_->add_sample(sim.time_s(), sim.openings()[std::size_t(windkessel_)].pressure_Pa)) {
    last_cycle_ = r;
    if (scene_.run.periodic_tolerance > 0 && r->converged) periodic_reached_ = true;
  }
  return periodic_reached_;
}

void RunMonitors::sample(Simulation& sim) {
  if (stenosis_) sim.sample_diagnostics();
  if (!track_forces_) return;
  const auto F = sim.force_N_per_m();
  const double U = params_.reference_velocity_m_s;
  const double q = 0.5 * scene_.fluid.density_kg_m3 * U * U * params_.reference_length_m;
  force_t_.push_back(sim.time_s());
  force_cd_.push_back(F[0] / q);
  force_cl_.push_back(F[1] / q);
}

RunRecord RunMonitors::record() const {
  RunRecord r;
  r.steady.tolerance = scene_.run.steady_tolerance;
  r.steady.last_relative_change = std::isfinite(last_change_) ? last_change_ : -1.0;
  r.steady.reached = scene_.run.steady_tolerance > 0 && last_change_ < scene_.run.steady_tolerance;
  if (track_forces_ && !force_t_.empty()) {
    const std::size_t h = force_t_.size() / 2;
    RunRecord::Forces f;
    f.c_D_max = *std::max_element(force_cd_.begin() + std::ptrdiff_t(h), force_cd_.end());
    f.c_L_max = *std::max_element(force_cl_.begin() + std::ptrdiff_t(h), force_cl_.end());
    f.strouhal = strouhal(force_t_, force_cl_, params_.reference_length_m, params_.reference_velocity_m_s);
    f.samples = force_t_.size();
    r.forces = f;
  }
  if (cycles_)
    r.cycles = RunRecord::Cycles{cycles_->completed_cycles(), last_cycle_ ? last_cycle_->relative_change : -1.0,
                                 scene_.run.periodic_tolerance, periodic_reached_};
  return r;
}

// The loop state a restart needs: the last good fields and the change there, the periodic detector's cycle in
// progress and its history, the force samples.
void RunMonitors::state(io::StateTable& t) {
  t.vector("good/velocity", last_good_.velocity);
  t.vector("good/pressure", last_good_.pressure);
  t.vector("good/density", last_good_.density);
  t.scalar("good/time_s", last_good_.time_s);
  t.scalar("good/step", last_good_.step);
  t.scalar("last_change", last_change_);
  t.vector("forces/t", force_t_);
  t.vector("forces/c_D", force_cd_);
  t.vector("forces/c_L", force_cl_);
  if (!cycles_) return;
  using State = windkessel::CycleConvergence::State;
  auto staged = std::make_shared<State>();  // filled entry by entry, handed to the detector by the last one
  t.values<double>("cycles/current", [this] { return cycles_->state().current; },
                   [staged](std::vector<double> v) { staged->current = std::move(v); });
  t.values<double>("cycles/previous", [this] { return cycles_->state().previous; },
                   [staged](std::vector<double> v) { staged->previous = std::move(v); });
  t.values<double>(
      "cycles/scalars",
      [this] {
        const State s = cycles_->state();
        return std::vector<double>{double(s.next_phase), s.cycle_min, s.cycle_max, s.previous_t_s, s.previous_value,
                                   double(s.has_previous_sample)};
      },
      [staged](std::vector<double> v) {
        staged->next_phase = std::size_t(v[0]), staged->cycle_min = v[1], staged->cycle_max = v[2];
        staged->previous_t_s = v[3], staged->previous_value = v[4], staged->has_previous_sample = v[5] != 0;
      },
      6);
  const auto column = [&](const char* name, auto get, auto set) {
    t.values<double>(
        std::string("cycles/history/") + name,
        [this, get] {
          std::vector<double> v;
          for (const auto& h : cycles_->state().history) v.push_back(get(h));
          return v;
        },
        [staged, set](std::vector<double> v) {
          staged->history.resize(v.size());
          for (std::size_t k = 0; k < v.size(); ++k) set(staged->history[k], v[k]);
        });
  };
  using Report = windkessel::CycleReport;
  column("cycle", [](const Report& h) { return double(h.cycle); }, [](Report& h, double v) { h.cycle = std::size_t(v); });
  column("start_time_s", [](const Report& h) { return h.start_time_s; }, [](Report& h, double v) { h.start_time_s = v; });
  column("mean", [](const Report& h) { return h.mean; }, [](Report& h, double v) { h.mean = v; });
  column("min", [](const Report& h) { return h.min; }, [](Report& h, double v) { h.min = v; });
  column("max", [](const Report& h) { return h.max; }, [](Report& h, double v) { h.max = v; });
  column("relative_change", [](const Report& h) { return h.relative_change; },
         [](Report& h, double v) { h.relative_change = v; });
  column("converged", [](const Report& h) { return double(h.converged); },
         [](Report& h, double v) { h.converged = v != 0; });
  t.custom(
      "cycles/restored", [](io::CheckpointWriter&) {},
      [this, staged](const io::CheckpointReader&) {
        cycles_->restore(*staged);
        last_cycle_.reset();
        if (!staged->history.empty()) last_cycle_ = staged->history.back();
      });
}

}  // namespace hemo::detail
