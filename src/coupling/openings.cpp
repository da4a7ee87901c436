// Openings<L, Real>: Zou-He nodes of the open faces, inlet profiles, Windkessel outlets (equations in openings.hpp).
#include "openings.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "../io/state_table.hpp"
#include "hemo/io/json_section.hpp"
#include "hemo/physical_constants.hpp"
#include "hemo/windkessel/calibration.hpp"

namespace hemo::detail {

using Type = FaceSpec::Type;

namespace {

bool is_open(Type t) { return t == Type::VelocityInlet || t == Type::PressureOutlet || t == Type::Windkessel; }

// The fluid cells of a face as runs along its tangential axis (the face of a planar lattice is a line).
std::vector<std::pair<int, int>> fluid_runs(const geometry::Mask& mask, int axis, int side) {
  const int tangential = 1 - axis;
  const int n_normal = axis == 0 ? mask.nx : mask.ny, n_along = tangential == 0 ? mask.nx : mask.ny;
  const int at = side == 0 ? 0 : n_normal - 1;
  std::vector<std::pair<int, int>> runs;
  for (int t = 0; t < n_along; ++t) {
    const bool fluid = axis == 0 ? mask.fluid(at, t) : mask.fluid(t, at);
    if (!fluid) continue;
    if (runs.empty() || runs.back().second != t - 1) runs.push_back({t, t});
    else runs.back().second = t;
  }
  return runs;
}

// A Windkessel whose pressure at the case's peak inflow no vessel could hold: the implicit update would run and
// report it (R_p = 1e300 gave outlet pressures of 1e232 mmHg as "completed"). The estimate is the steady drop
// across the resistances at the peak inflow Q, (R_p + R_d) Q, with no distal resistance the pressure one step's
// inflow puts into the capacitor, Q dt / C, and the initial and distal pressures; 1e7 Pa (75,000 mmHg, about
// 100 atm) is far above any arterial pressure.
struct OutletScale {
  std::string where;  // "<case>: /boundaries/<face>[/outlets/<r>]"
  windkessel::RCRParameters p;
  double initial_pressure_Pa = 0;
  bool calibrated = false;
};

void check_outlet_scales(const std::vector<OutletScale>& outlets, double peak_inflow_m3_s, double dt_s) {
  constexpr double limit_Pa = 1e7;
  const double Q = peak_inflow_m3_s;
  for (const OutletScale& o : outlets) {
    const bool resistive = o.p.R_d_Pa_s_m3 > 0;
    const double proximal = o.p.R_p_Pa_s_m3 * Q, distal = resistive ? o.p.R_d_Pa_s_m3 * Q : Q * dt_s / o.p.C_m3_Pa;
    const double offsets = std::abs(o.initial_pressure_Pa) + std::abs(o.p.P_d_Pa);
    const double scale = proximal + distal + offsets;
    if (scale <= limit_Pa) continue;
    const char* key = o.calibrated                   ? "calibrate/mean_pressure_mmHg"
                      : offsets >= proximal + distal ? "initial_pressure_Pa"
                      : proximal >= distal           ? "R_p_Pa_s_m3"
                      : resistive                    ? "R_d_Pa_s_m3"
                                                     : "C_m3_Pa";
    throw io::CaseError(io::one_line(
        o.where + "/" + key + ": the outlet pressure would reach about " + io::show_number(scale) + " Pa (" +
        io::show_number(scale / units::mmHg_Pa) + " mmHg) at the peak inflow of " + io::show_number(Q) + " m^3/s (" +
        (resistive ? "(R_p + R_d) Q" : "R_p Q + Q dt / C") +
        " and the initial and distal pressures), beyond any vessel's: the limit is 1e7 Pa; check the value and its "
        "unit"));
  }
}

}  // namespace

template <class L, class Real>
Openings<L, Real>::Openings(const Scene& scene, const DerivedParameters& params, const lbm::UnitConverter& units)
    : scene_(scene), params_(params), units_(units) {}

// The planar model's one depth: the depth_m the Windkessels give (all the same), else pi W / 4 for the first
// velocity inlet's first opening of width W (else the first opening's): with one depth the flows of the openings
// add up as their fluxes per unit depth do (in = sum of outs + storage).
template <class L, class Real>
double Openings<L, Real>::model_depth_m(const geometry::Mask& mask) const {
  double given = 0;
  std::string given_at;
  for (int k = 0; k < 2 * L::D; ++k) {
    const FaceSpec& f = scene_.faces[std::size_t(k)];
    if (f.type != Type::Windkessel) continue;
    for (std::size_t w = 0; w < f.windkessels.size(); ++w) {
      const double d = f.windkessels[w].depth_m;
      if (!(d > 0)) continue;
      const std::string at = "/boundaries/" + std::string(face_names[std::size_t(k)]) +
                             (f.windkessels.size() > 1 ? "/outlets/" + std::to_string(w) : "") + "/depth_m";
      if (given > 0 && d != given)
        throw io::CaseError(scene_.case_file + ": " + at + ": " + io::show_number(d) + " m differs from " + given_at +
                            " (" + io::show_number(given) + " m): a planar model has one depth, so that the " +
                            "openings' flows add up");
      if (given == 0) given = d, given_at = at;
    }
  }
  if (given > 0 || L::D == 3) return L::D == 3 ? 1.0 : given;
  double width = 0;
  for (const bool inlets_only : {true, false})
    for (int k = 0; k < 2 * L::D && width == 0; ++k) {
      const FaceSpec& f = scene_.faces[std::size_t(k)];
      if (!is_open(f.type) || (inlets_only && f.type != Type::VelocityInlet)) continue;
      const auto runs = fluid_runs(mask, k / 2, k % 2);
      if (!runs.empty()) width = (runs[0].second - runs[0].first + 1) * params_.dx_m;
    }
  return std::numbers::pi * width / 4.0;
}

template <class L, class Real>
void Openings<L, Real>::build(const geometry::Mask& mask, Solver& solver, double p_ref_Pa) {
  p_ref_Pa_ = p_ref_Pa;
  const double depth_m = model_depth_m(mask);
  std::vector<OutletScale> scales;
  double peak_inflow_m3_s = 0;
  for (int k = 0; k < 2 * L::D; ++k) {
    const FaceSpec& f = scene_.faces[std::size_t(k)];
    if (!is_open(f.type)) continue;
    const std::string where = scene_.case_file + ": /boundaries/" + face_names[std::size_t(k)];
    if (L::D - 1 > 1)
      throw io::CaseError(where + ": openings on the faces of a " + std::to_string(L::D) +
                          "D lattice are not supported yet (periodic and wall faces only)");
    const int axis = k / 2, side = k % 2;
    const auto runs = fluid_runs(mask, axis, side);
    if (runs.empty()) throw io::CaseError(where + ": no fluid on this face");
    if (f.type == Type::Windkessel && f.windkessels.size() != 1 && f.windkessels.size() != runs.size())
      throw io::CaseError(where + "/outlets: the face has " + std::to_string(runs.size()) + " openings but " +
                          std::to_string(f.windkessels.size()) + " Windkessels are given");
    const int at = side == 0 ? 0 : solver.lattice().extent()[std::size_t(axis)] - 1;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      Opening o;
      o.face = k;
      o.axis = axis;
      o.side = side;
      o.first = runs[r].first;
      o.last = runs[r].second;
      o.width_m = (o.last - o.first + 1) * params_.dx_m;
      for (int t = o.first; t <= o.last; ++t) {
        lbm::OpenNode<L, Real> node{};
        node.cell = axis == 0 ? solver.lattice().index(at, t) : solver.lattice().index(t, at);
        node.axis = axis;
        node.sign = side == 0 ? +1 : -1;
        node.kind = f.type == Type::VelocityInlet ? lbm::OpenKind::Velocity : lbm::OpenKind::Pressure;
        node.rho = Real(units_.pressure_to_lattice_density(f.pressure_Pa - p_ref_Pa_));
        o.nodes.push_back(solver.add_open_node(node));
      }
      if (f.type == Type::VelocityInlet) {
        o.inlet.emplace(*f.waveform, f.profile, o.width_m, scene_.fluid.kinematic_viscosity());
        std::vector<double> s;
        for (int t = o.first; t <= o.last; ++t) s.push_back((t - o.first + 0.5) * params_.dx_m);
        o.inlet->bind_nodes(s);
      }
      o.depth_m = depth_m;
      if (f.type == Type::VelocityInlet) peak_inflow_m3_s += std::abs(f.peak_velocity_m_s) * o.width_m * depth_m;
      if (f.type == Type::Windkessel) {
        const WindkesselSpec& spec = f.windkessels.size() == 1 ? f.windkessels[0] : f.windkessels[r];
        windkessel::RCRParameters p = spec.parameters;
        if (spec.calibration) p = calibrate(spec, o);
        scales.push_back({where + (f.windkessels.size() > 1 ? "/outlets/" + std::to_string(r) : ""), p,
                          spec.initial_pressure_Pa, spec.calibration.has_value()});
        o.windkessel.emplace(p, spec.initial_pressure_Pa);
        o.pressure_Pa = o.windkessel->pressure(0.0);
        set_outlet_pressure(solver, o, o.pressure_Pa);
      } else if (f.type == Type::PressureOutlet) {
        o.pressure_Pa = f.pressure_Pa;
      }
      openings_.push_back(std::move(o));
    }
  }
  check_outlet_scales(scales, peak_inflow_m3_s, params_.dt_s);
}

template <class L, class Real>
const FaceSpec* Openings<L, Real>::inlet_face() const {
  for (const FaceSpec& f : scene_.faces)
    if (f.type == Type::VelocityInlet) return &f;
  return nullptr;
}

template <class L, class Real>
const Opening* Openings<L, Real>::first_inlet() const {
  for (const Opening& o : openings_)
    if (o.inlet) return &o;
  return nullptr;
}

template <class L, class Real>
double Openings<L, Real>::inlet_mean_flow_m3_s() const {
  const FaceSpec* inlet = inlet_face();
  double W = 0;
  for (const auto& o : openings_)
    if (o.inlet) W = std::max(W, o.width_m);
  return inlet ? std::abs(inlet->mean_velocity_m_s) * W * (std::numbers::pi * W / 4.0) : 0.0;
}

// The pulse-pressure calibration for this outlet, driven by the inlet waveform's shape scaled to its mean flow.
template <class L, class Real>
windkessel::RCRParameters Openings<L, Real>::calibrate(const WindkesselSpec& spec, const Opening& outlet) const {
  const auto& cal = *spec.calibration;
  const FaceSpec* inlet = inlet_face();
  double Q = cal.mean_flow_m3_s;
  if (Q <= 0) {
    if (!inlet)
      throw io::CaseError(scene_.case_file + ": calibrate: mean_flow_m3_s is needed when there is no velocity inlet");
    Q = inlet_mean_flow_m3_s();
    const auto& outlets = scene_.faces[std::size_t(outlet.face)].windkessels;
    if (outlets.size() > 1) Q /= double(outlets.size());
  }
  const double period = inlet && inlet->period_s > 0 ? inlet->period_s : 1.0;
  windkessel::RCRCalibrationTarget t{cal.mean_pressure_Pa, cal.pulse_pressure_Pa, Q, period, cal.R_p_fraction,
                                     spec.parameters.P_d_Pa};
  try {
    if (inlet && inlet->period_s > 0 && inlet->waveform)
      return windkessel::calibrate_rcr(t, [&](double ts) { return inlet->waveform->periodic_value(ts); });
    return windkessel::calibrate_rcr(t.mean_pressure_Pa, t.pulse_pressure_Pa, Q, t.heart_period_s, t.R_p_fraction,
                                     t.P_d_Pa);
  } catch (const std::exception& e) {
    throw io::CaseError(scene_.case_file + ": /boundaries/" + face_names[std::size_t(outlet.face)] +
                        "/calibrate: " + e.what());
  }
}

template <class L, class Real>
void Openings<L, Real>::set_inlet_velocities(Solver& solver, double t) {
  for (auto& o : openings_) {
    if (!o.inlet) continue;
    node_u_.resize(o.nodes.size());
    o.inlet->evaluate(t, node_u_);
    const double sign = o.side == 0 ? 1.0 : -1.0;
    for (std::size_t k = 0; k < o.nodes.size(); ++k) {
      lbm::Vec<L, Real> u{};
      u[std::size_t(o.axis)] = Real(sign * units_.velocity_to_lattice(node_u_[k]));
      solver.open_nodes()[std::size_t(o.nodes[k])].u = u;
    }
  }
}

template <class L, class Real>
void Openings<L, Real>::set_outlet_pressure(Solver& solver, const Opening& o, double p_Pa) const {
  const Real rho = Real(units_.pressure_to_lattice_density(p_Pa - p_ref_Pa_));
  for (int k : o.nodes) solver.open_nodes()[std::size_t(k)].rho = rho;
}

template <class L, class Real>
void Openings<L, Real>::solve_outlet_pressures(Solver& solver) const {
  const double dt = params_.dt_s, dx = params_.dx_m;
  const double kappa = dt * dt / (lbm::UnitConverter::cs2 * scene_.fluid.density_kg_m3 * dx * dx);
  for (const auto& o : openings_) {
    if (!o.windkessel) continue;
    const auto response = o.windkessel->step_response(dt);
    double sum_A = 0;
    for (int k : o.nodes) {
      const auto& node = solver.open_nodes()[std::size_t(k)];
      Real g[L::Q];
      solver.pre_collision(node.cell, g);
      sum_A += lbm::zou_he_known_sum<L, Real>(node, g);
    }
    double s = dx;
    for (int a = 1; a < L::D; ++a) s *= dx;
    s = s * o.depth_m / dt;
    const double R = response.dp_dq_Pa_s_m3, N = double(o.nodes.size());
    const double rho = (response.pressure_at_zero_flow_Pa - p_ref_Pa_ + R * s * sum_A + 1.0 / kappa) /
                       (1.0 / kappa + R * s * N);
    for (int k : o.nodes) solver.open_nodes()[std::size_t(k)].rho = Real(rho);
  }
}

template <class L, class Real>
double Openings<L, Real>::outflow(const Solver& solver, const Opening& o) const {
  double q = 0;
  const double sign = o.side == 1 ? 1.0 : -1.0;
  for (int k : o.nodes) {
    const auto n = solver.open_nodes()[std::size_t(k)].cell;
    q += sign * double(solver.density(n)) * double(solver.velocity(n)[std::size_t(o.axis)]);
  }
  double flow = units_.velocity_to_si(q);
  for (int a = 1; a < L::D; ++a) flow *= params_.dx_m;
  return flow * o.depth_m;
}

template <class L, class Real>
void Openings<L, Real>::measure_and_advance(const Solver& solver, double dt) {
  for (auto& o : openings_) {
    o.flow_m3_s = outflow(solver, o);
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

template <class L, class Real>
std::vector<OpeningState> Openings<L, Real>::states() const {
  std::vector<OpeningState> out;
  for (const auto& o : openings_) {
    OpeningState s;
    s.face = Face(o.face);
    s.inlet = o.inlet.has_value();
    s.windkessel = o.windkessel.has_value();
    s.width_m = o.width_m;
    s.depth_m = o.depth_m;
    s.flow_m3_s = o.flow_m3_s;
    s.pressure_Pa = o.pressure_Pa;
    s.flow_mean_m3_s = o.samples ? o.flow_sum / double(o.samples) : 0.0;
    s.pressure_min_Pa = o.samples ? o.pressure_min : o.pressure_Pa;
    s.pressure_max_Pa = o.samples ? o.pressure_max : o.pressure_Pa;
    if (o.windkessel) s.windkessel_C_m3_Pa = o.windkessel->parameters().C_m3_Pa;
    out.push_back(s);
  }
  return out;
}

// The openings' state: per opening its last flow and pressure, the statistics and the Windkessel's capacitor
// pressure (its only state variable), one dataset a column.
template <class L, class Real>
void Openings<L, Real>::state(io::StateTable& table) {
  const std::size_t n = openings_.size();
  const auto column = [&](const char* name, double Opening::*member) {
    table.values<double>(
        name,
        [this, member] {
          std::vector<double> v;
          for (const Opening& o : openings_) v.push_back(o.*member);
          return v;
        },
        [this, member](std::vector<double> v) {
          for (std::size_t k = 0; k < v.size(); ++k) openings_[k].*member = v[k];
        },
        n);
  };
  column("flow_m3_s", &Opening::flow_m3_s);
  column("pressure_Pa", &Opening::pressure_Pa);
  column("flow_sum", &Opening::flow_sum);
  column("pressure_min", &Opening::pressure_min);
  column("pressure_max", &Opening::pressure_max);
  table.values<std::int64_t>(
      "samples",
      [this] {
        std::vector<std::int64_t> v;
        for (const Opening& o : openings_) v.push_back(o.samples);
        return v;
      },
      [this](std::vector<std::int64_t> v) {
        for (std::size_t k = 0; k < v.size(); ++k) openings_[k].samples = long(v[k]);
      },
      n);
  table.values<double>(
      "capacitor_pressure_Pa",
      [this] {
        std::vector<double> v;
        for (const Opening& o : openings_) v.push_back(o.windkessel ? o.windkessel->capacitor_pressure() : 0.0);
        return v;
      },
      [this](std::vector<double> v) {
        for (std::size_t k = 0; k < v.size(); ++k)
          if (openings_[k].windkessel) openings_[k].windkessel->set_capacitor_pressure(v[k]);
      },
      n);
}

template class Openings<lbm::D2Q9, float>;
template class Openings<lbm::D2Q9, double>;
template class Openings<lbm::D3Q19, float>;
template class Openings<lbm::D3Q19, double>;

}  // namespace hemo::detail
