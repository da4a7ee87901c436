// EngineT<Real>'s step (engine_t.hpp), in the order of engine.hpp: inlet velocity at t_{n+1}, the implicit
// Windkessel outlet density, collide-stream with the relaxation policy of the fluid and the layers that are on
// (sponge, Smagorinsky), the SPH substeps, the outlet flux and Windkessel update, then the SPH pressure relaxed
// toward the LBM's (pressure_at).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <variant>

#include "engine_t.hpp"
#include "hemo/lbm/smagorinsky.hpp"
#include "hemo/lbm/sponge.hpp"

namespace hemo::detail {

template <class Real>
void EngineT<Real>::set_inlet_velocities(double t) {
  for (auto& o : openings) {
    if (!o.inlet) continue;
    node_u.resize(o.nodes.size());
    o.inlet->evaluate(t, node_u);
    const double sign = o.face == 0 ? 1.0 : -1.0;
    for (std::size_t k = 0; k < o.nodes.size(); ++k)
      solver.open_nodes()[o.nodes[k]].u = {Real(sign * conv.velocity_to_lattice(node_u[k])), Real(0)};
  }
}

template <class Real>
void EngineT<Real>::set_outlet_pressure(Opening& o, double p_Pa) {
  const Real rho = Real(conv.pressure_to_lattice_density(p_Pa - p_ref_Pa));
  for (int k : o.nodes) solver.open_nodes()[k].rho = rho;
}

// Implicit Windkessel coupling. Over the step the outlet pressure is p = a + R Q (the RCR block's exact step
// response with Q held), and at a Zou-He pressure node the outgoing mass flux is rho u_out = A - rho with
// A = S0 + 2 S- from the populations the node will receive (known now: the pull reads the current array).
// With Q = s sum(A_k - rho), s = dx^2 depth / dt, and rho = 1 + kappa (p - p_ref), kappa = dt^2 / (c_s^2 rho dx^2):
//   rho = (a - p_ref + R s sum(A) + 1 / kappa) / (1 / kappa + R s N).
// Solving the resistive feedback implicitly keeps the coupling stable for any R_p (an explicit p = R_p Q(t_n)
// oscillates and diverges once R_p is a fair fraction of the lattice's acoustic impedance), so no pressure clamp
// is ever needed.
template <class Real>
void EngineT<Real>::solve_outlet_pressures() {
  const double dt = params.dt_s, dx = params.dx_m;
  const double kappa = dt * dt / (lbm::UnitConverter::cs2 * scene.fluid.density_kg_m3 * dx * dx);
  for (auto& o : openings) {
    if (!o.windkessel) continue;
    const auto response = o.windkessel->step_response(dt);
    double sum_A = 0;
    for (int k : o.nodes) {
      const auto& node = solver.open_nodes()[k];
      Real g[9];
      solver.pre_collision(node.cell, g);
      sum_A += lbm::zou_he_known_sum<D2Q9, Real>(node, g);
    }
    const double s = dx * dx * o.depth_m / dt, R = response.dp_dq_Pa_s_m3, N = double(o.nodes.size());
    const double rho = (response.pressure_at_zero_flow_Pa - p_ref_Pa + R * s * sum_A + 1.0 / kappa) /
                       (1.0 / kappa + R * s * N);
    for (int k : o.nodes) solver.open_nodes()[k].rho = Real(rho);
  }
}

// The run's tau(K) table, built on the first step from the Newton solver (rheology/relaxation_table.hpp).
template <class Real>
template <class Model>
const rheology::RelaxationTable<Model>& EngineT<Real>::relaxation_table(const Model& model) {
  if (!std::holds_alternative<rheology::RelaxationTable<Model>>(tables)) {
    const rheology::LatticeScales scales{params.dt_s, params.dx_m, scene.fluid.density_kg_m3};
    tables.template emplace<rheology::RelaxationTable<Model>>(
        rheology::LocalRelaxationSolver<Model>(model, scales, {scene.fluid.tau_min, scene.fluid.tau_max}));
  }
  return std::get<rheology::RelaxationTable<Model>>(tables);
}

// The layered table: the molecular tau at the fixed point of the Smagorinsky composition (C = 0: the plain
// table's values), built on the first step of a rheology run with a sponge or a subgrid model.
template <class Real>
template <class Model>
const rheology::RelaxationTable<Model>& EngineT<Real>::layered_table(const Model& model) {
  if (!std::holds_alternative<rheology::RelaxationTable<Model>>(layered_tables)) {
    const rheology::LatticeScales scales{params.dt_s, params.dx_m, scene.fluid.density_kg_m3};
    const rheology::LocalRelaxationSolver<Model> solve(model, scales, {scene.fluid.tau_min, scene.fluid.tau_max});
    const double three_c2 = double(smagorinsky_3c2);
    layered_tables.template emplace<rheology::RelaxationTable<Model>>(
        solve, [&](double K) { return smagorinsky_molecular_relaxation(solve, K, three_c2); });
  }
  return std::get<rheology::RelaxationTable<Model>>(layered_tables);
}

// A rheology fluid: the plain policy, or with any layer on the tabulated Smagorinsky composition inside the
// sponge (a zero dtau or C = 0 standing for a layer that is off: two kernel types per model, not four).
template <class Real>
template <class Model>
void EngineT<Real>::step_rheology(const Model& model) {
  if (sponge_on || smagorinsky_3c2 > 0) {
    const ShearThinningSmagorinskyRelaxation<Real> layered{layered_table(model).view(), double(smagorinsky_3c2),
                                                          tau_cell.data(), clamped.data(), tau_total.data()};
    lbm::SpongeRelaxation<ShearThinningSmagorinskyRelaxation<Real>, Real> r{layered, sponge_dtau.data()};
    solver.step_with(r);
  } else {
    ShearThinningRelaxation<Model, Real> r{relaxation_table(model).view(), tau_cell.data(), clamped.data()};
    solver.step_with(r);
  }
}

// A Newtonian fluid: one step with `base` wrapped by the layers that are on, sponge outside the subgrid model so
// that the recorded tau is that of the physical viscosity (inside a layer the strain estimate reads |S| high by
// (tau + dtau) / tau, which only adds damping there; lbm/sponge.hpp). Each combination is its own type.
template <class Real>
template <class Base>
void EngineT<Real>::step_with_layers(const Base& base) {
  using Smag = lbm::SmagorinskyRelaxation<Base, Real>;
  const bool sponge = sponge_on, smag = smagorinsky_3c2 > 0;
  if (sponge && smag) {
    lbm::SpongeRelaxation<Smag, Real> r{Smag{base, smagorinsky_3c2, tau_total.data()}, sponge_dtau.data()};
    solver.step_with(r);
  } else if (smag) {
    Smag r{base, smagorinsky_3c2, tau_total.data()};
    solver.step_with(r);
  } else if (sponge) {
    lbm::SpongeRelaxation<Base, Real> r{base, sponge_dtau.data()};
    solver.step_with(r);
  } else {
    Base r = base;
    solver.step_with(r);
  }
}

// Flow out of the domain through an opening: Q = depth * sum rho_lb u.n_out dx, the 2D flux per unit depth
// times the depth. The mass flux (over the reference density) is used, not u alone: it is what the lattice
// conserves, so in a periodic state the mean inflow and outflow agree although the weakly compressible lattice
// density differs between inlet and outlet by O(dp / (rho c_s^2)).
template <class Real>
double EngineT<Real>::outflow(const Opening& o) const {
  double q = 0;
  const double sign = o.face == 1 ? 1.0 : -1.0;
  for (int k : o.nodes) {
    const auto n = solver.open_nodes()[k].cell;
    q += sign * double(solver.density(n)) * double(solver.velocity(n)[0]);
  }
  return conv.velocity_to_si(q) * params.dx_m * o.depth_m;
}

// Inlet -> collide-stream -> SPH substeps -> outlet flux and Windkessel (the relaxation follows in step()).
template <class Real>
void EngineT<Real>::step_lbm() {
  // The step produces the state at t_{n+1} = t_n + dt (the collision there uses these values), so the inlet
  // waveform and an oscillating body force are evaluated at t_{n+1}.
  const double t = time_s() + params.dt_s;
  set_inlet_velocities(t);
  if (scene.body_force_frequency_Hz > 0) {  // an oscillating body force g cos(omega t)
    const double c = std::cos(2 * std::numbers::pi * scene.body_force_frequency_Hz * t);
    solver.set_force({Real(c * conv.acceleration_to_lattice(scene.body_acceleration_m_s2[0])),
                      Real(c * conv.acceleration_to_lattice(scene.body_acceleration_m_s2[1]))});
  }
  solve_outlet_pressures();
  if (scene.fluid.newtonian()) {
    if (!sponge_on && !(smagorinsky_3c2 > 0)) solver.step();
    else step_with_layers(lbm::ConstantRelaxation<Real>{Real(1.0 / params.tau)});
  } else {
    std::visit([&](const auto& model) { step_rheology(model); }, scene.fluid.viscosity);
  }
  if (sph) {
    const auto s0 = std::chrono::steady_clock::now();
    sph->advance(t);
    sph_last_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
  }
  const double dt = params.dt_s;
  for (auto& o : openings) {  // the outlet flux, the Windkessel update and its pressure for the next step
    o.flow_m3_s = outflow(o);
    // A diverging lattice gives a non-finite flow: the Windkessel keeps its state and the stability guard
    // reports the divergence (with its step, place and advice) at its next check.
    if (o.windkessel && std::isfinite(o.flow_m3_s)) {
      o.windkessel->advance(o.flow_m3_s, dt);
      o.pressure_Pa = o.windkessel->pressure(o.flow_m3_s);  // equals the pressure solved before the step
    }
    o.flow_sum += o.flow_m3_s;
    o.pressure_min = std::min(o.pressure_min, o.pressure_Pa);
    o.pressure_max = std::max(o.pressure_max, o.pressure_Pa);
    ++o.samples;
  }
}

namespace {

// Bilinear interpolation over the fluid cells among the four cell centres around (x, y): calls add(i, j, w) for
// each with its weight and returns the weight sum (0: none is fluid). A tiny floor keeps a point on a cell centre
// line from dropping its neighbours' weights to exactly zero.
template <class Mask, class Add>
double fluid_bilinear(const DerivedParameters& params, const Mask& mask, double x, double y, const Add& add) {
  const double fx = x / params.dx_m - 0.5, fy = y / params.dx_m - 0.5;
  const int i0 = int(std::floor(fx)), j0 = int(std::floor(fy));
  const double wx = fx - i0, wy = fy - j0;
  double weight = 0;
  for (int b = 0; b < 2; ++b)
    for (int a = 0; a < 2; ++a) {
      const int i = i0 + a, j = j0 + b;
      if (i < 0 || j < 0 || i >= params.nx || j >= params.ny || !mask.fluid(i, j)) continue;
      const double w = (a ? wx : 1 - wx) * (b ? wy : 1 - wy) + 1e-12;
      add(i, j, w);
      weight += w;
    }
  return weight;
}

}  // namespace

// The LBM pressure [Pa] at (x, y), interpolated bilinearly over the fluid cells among the four around it.
template <class Real>
double EngineT<Real>::pressure_at(double x, double y) const {
  double sum = 0;
  const double weight = fluid_bilinear(params, geo.mask, x, y, [&](int i, int j, double w) {
    sum += w * conv.pressure_to_si(double(solver.density(solver.lattice().index(i, j))));
  });
  return p_ref_Pa + (weight > 0 ? sum / weight : 0.0);
}

// The LBM velocity [m/s] at (x, y), interpolated the same way; false where none of the four cells is fluid.
template <class Real>
bool EngineT<Real>::velocity_at(double x, double y, double* u) const {
  double su = 0, sv = 0;
  const double weight = fluid_bilinear(params, geo.mask, x, y, [&](int i, int j, double w) {
    const auto v = solver.velocity(solver.lattice().index(i, j));
    su += w * double(v[0]);
    sv += w * double(v[1]);
  });
  if (!(weight > 0)) return false;
  u[0] = conv.velocity_to_si(su / weight);
  u[1] = conv.velocity_to_si(sv / weight);
  return true;
}

template <class Real>
void EngineT<Real>::step() {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  step_lbm();
  if (!sph) {
    time_lbm_s += std::chrono::duration<double>(clock::now() - t0).count();
    return;
  }
  const auto t1 = clock::now();
  sph->relax([this](double x, double y) { return pressure_at(x, y); }, time_s(),
             [this](double x, double y, double* u) { return velocity_at(x, y, u); });
  const auto t2 = clock::now();
  time_lbm_s += std::chrono::duration<double>(t1 - t0).count() - sph_last_s;
  time_sph_s += sph_last_s;
  time_coupling_s += std::chrono::duration<double>(t2 - t1).count();
}

// The members defined here, for both precisions (the class itself is explicitly instantiated once, in engine.cpp;
// a class may be explicitly instantiated only once in a program).
#define HEMO_ENGINE_STEP_MEMBERS(R)                                               \
  template void EngineT<R>::set_inlet_velocities(double);                         \
  template void EngineT<R>::set_outlet_pressure(Opening&, double);                \
  template void EngineT<R>::solve_outlet_pressures();                             \
  template double EngineT<R>::outflow(const Opening&) const;                      \
  template void EngineT<R>::step_lbm();                                           \
  template double EngineT<R>::pressure_at(double, double) const;                  \
  template bool EngineT<R>::velocity_at(double, double, double*) const;           \
  template void EngineT<R>::step();
HEMO_ENGINE_STEP_MEMBERS(float)
HEMO_ENGINE_STEP_MEMBERS(double)
#undef HEMO_ENGINE_STEP_MEMBERS

}  // namespace hemo::detail
