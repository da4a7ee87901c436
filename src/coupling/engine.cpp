// EngineT<Real>: the lattice, openings and Windkessels built from a scene, and the coupled step.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <type_traits>
#include <variant>

#include "engine.hpp"
#include "hemo/coupling/rheology_relaxation.hpp"
#include "hemo/lbm/smagorinsky.hpp"
#include "hemo/lbm/sponge.hpp"
#include "hemo/geometry/wall_links.hpp"
#include "hemo/io/json_section.hpp"
#include "hemo/windkessel/calibration.hpp"
#include "checkpoint.hpp"

namespace hemo::detail {

using lbm::D2Q9;
using Type = FaceSpec::Type;

namespace {

lbm::CollisionKind collision_kind(const std::string& name) {
  if (name == "bgk") return lbm::CollisionKind::BGK;
  if (name == "trt") return lbm::CollisionKind::TRT;
  if (name == "mrt") return lbm::CollisionKind::MRT;
  if (name == "regularized") return lbm::CollisionKind::Regularized;
  throw io::CaseError("/lbm/collision: \"" + name + "\" is not available in this build");
}

// Links of every fluid cell to the solid cells of the mask (not to the domain faces): exact q from the
// parametric shape, or from the signed distance for images.
std::vector<lbm::WallLink> mask_links(const Scene& sc, const geometry::Geometry& g) {
  geometry::WallLinkOptions opt;
  opt.top_bottom_edges_are_walls = false;  // face walls are handled by the kernel's face rule
  geometry::WallLinkSet set;
  const auto& G = sc.geometry;
  if (G.type == "stenosis") set = geometry::wall_links_from_shape(g.mask, geometry::GaussianStenosis(G.stenosis), opt);
  else if (G.type == "cylinder") set = geometry::wall_links_from_shape(g.mask, geometry::CylinderInChannel(G.cylinder), opt);
  else if (G.type == "bifurcation") set = geometry::wall_links_from_shape(g.mask, geometry::Bifurcation(G.bifurcation), opt);
  else if (G.type == "image") set = geometry::wall_links_from_sdf(g.mask, g.sdf, opt);
  std::vector<lbm::WallLink> out;
  out.reserve(set.links.size());
  for (const auto& l : set.links) out.push_back(lbm::WallLink{l.cell, l.dir, l.q});
  return out;
}

}  // namespace

template <class Real>
struct EngineT final : EngineBase {
  lbm::LbmSolver<D2Q9, Real> solver;
  lbm::UnitConverter conv;
  std::vector<float> tau_cell;        // rheology only: the molecular (rheological) tau per cell
  std::vector<float> tau_total;       // Smagorinsky only: molecular + eddy tau the cell relaxed with
  std::vector<ClampFlag> clamped;  // rheology only
  std::vector<double> node_s, node_u;  // scratch for the inlet profile
  std::vector<float> sponge_dtau;      // sponge layers only: the tau added per cell (lbm/sponge.hpp)
  bool sponge_on = false;
  Real smagorinsky_3c2 = 0;            // 3 C^2 of the Smagorinsky subgrid viscosity; 0: off
  std::variant<std::monostate, rheology::RelaxationTable<rheology::Newtonian>, rheology::RelaxationTable<rheology::PowerLaw>,
               rheology::RelaxationTable<rheology::Carreau>, rheology::RelaxationTable<rheology::CarreauYasuda>,
               rheology::RelaxationTable<rheology::Casson>>
      tables;           // rheology only
  decltype(tables) layered_tables;  // rheology with a sponge or a subgrid model (layered_table)

  EngineT(const Scene& sc, const DerivedParameters& d, geometry::Geometry g)
      : solver({d.nx, d.ny}),
        conv(lbm::UnitConverter::from_dt(d.dx_m, d.dt_s, sc.fluid.density_kg_m3, sc.fluid.kinematic_viscosity())) {
    scene = sc;
    params = d;
    geo = std::move(g);
    auto& lat = solver.lattice();
    for (std::size_t n = 0; n < lat.cells(); ++n) lat.solid()[n] = geo.mask.cells[n] ? 0 : 1;
    set_faces();
    // The lattice carries pressure relative to p_ref: the first Windkessel's initial pressure (so that its
    // tens of mmHg do not become a large lattice density), else 0.
    for (const auto& f : sc.faces)
      if (f.type == Type::Windkessel && p_ref_Pa == 0) p_ref_Pa = f.windkessels.front().initial_pressure_Pa;
    links = mask_links(sc, geo);
    if (sc.lbm.walls == "bouzidi") solver.set_wall_links(links);
    build_openings();
    solver.set_collision(collision_kind(sc.lbm.collision), sc.lbm.Lambda);
    solver.set_tau(d.tau);
    solver.set_force({Real(conv.acceleration_to_lattice(sc.body_acceleration_m_s2[0])),
                      Real(conv.acceleration_to_lattice(sc.body_acceleration_m_s2[1]))});
    solver.finalize();
    if (!sc.fluid.newtonian()) {
      tau_cell.assign(lat.cells(), float(d.tau));
      clamped.assign(lat.cells(), ClampFlag{0});
    }
    build_stability_layers();
    double rho0 = 1;  // start at rest at the outlet's density where there is one
    for (const auto& node : solver.open_nodes())
      if (node.kind == lbm::OpenKind::Pressure) rho0 = double(node.rho);
    set_inlet_velocities(params.dt_s);
    // Initial state: rest, or the inlet's profile carried along x into every fluid cell of its rows (a fast
    // start for steady benchmarks such as the DFG cylinder).
    std::vector<Real> u0(lat.cells(), Real(0));
    if (sc.run.initial == "inlet_profile")
      for (const auto& o : openings)
        if (o.inlet)
          for (std::size_t k = 0; k < o.nodes.size(); ++k) {
            const int j = o.j0 + int(k);
            for (int i = 0; i < params.nx; ++i)
              if (geo.mask.fluid(i, j)) u0[lat.index(i, j)] = solver.open_nodes()[o.nodes[k]].u[0];
          }
    solver.initialize([&](std::ptrdiff_t n) { return std::pair{rho0, lbm::Vec<D2Q9, Real>{u0[n], Real(0)}}; });
    build_wall_cells();
    mass_initial = solver.health().mass;
    if (sc.sph) build_sph();
    try {
      if (geo.mask.nx >= 8) stenosis = geometry::measure_stenosis(geo.mask);
    } catch (const std::exception&) {
      stenosis.reset();  // no downstream reference (e.g. a closed box): no stenosis metrics
    }
  }

  // The optional sponge layers in front of open faces and the Smagorinsky constant. With the subgrid viscosity on,
  // the tau each cell relaxed with (molecular + eddy) is recorded in tau_total (also for a Newtonian fluid), so
  // that stress() can take the strain rate from Pi^neq; the sponge's tau is not recorded (its layer is not
  // physical flow).
  void build_stability_layers() {
    const auto& lat = solver.lattice();
    for (int side = 0; side < 2; ++side) {
      const FaceSpec& f = scene.faces[side];
      if (!(f.sponge_length_m > 0)) continue;
      const double cells = f.sponge_length_m / params.dx_m;
      if (cells > params.nx - 1)
        throw io::CaseError(scene.case_file + ": /boundaries/" + face_names[side] + "/sponge_length_m: " +
                            io::show_number(cells) + " cells, longer than the domain (" +
                            std::to_string(params.nx) + " cells)");
      if (sponge_dtau.empty()) sponge_dtau.assign(lat.cells(), 0.0f);
      sponge_on = true;
      lbm::add_sponge_layer(sponge_dtau, params.nx, params.ny, side, cells,
                            (f.sponge_viscosity_factor - 1.0) * (params.tau - 0.5));
    }
    const double C = scene.lbm.smagorinsky_constant;
    smagorinsky_3c2 = Real(3.0 * C * C);
    // A rheology fluid with a sponge steps through the layered policy even at C = 0 (step_rheology), which always
    // stores the tau it relaxed with, so tau_total is needed then too.
    if (C > 0 || (sponge_on && !scene.fluid.newtonian())) tau_total.assign(lat.cells(), float(params.tau));
    if (C > 0 && !scene.fluid.newtonian() && sponge_dtau.empty()) sponge_dtau.assign(lat.cells(), 0.0f);
  }

  // The SPH module on the same geometry, fed by the left face's velocity inlet (sph_coupling.hpp).
  void build_sph() {
    const Opening* inlet = nullptr;
    for (const auto& o : openings)
      if (o.inlet && o.face == 0) inlet = &o;
    const bool outlet = scene.faces[1].type == Type::PressureOutlet || scene.faces[1].type == Type::Windkessel;
    if (!inlet || !outlet || openings.size() != 2)
      throw io::CaseError(scene.case_file + ": /sph: needs one velocity_inlet opening on the left face and one "
                          "pressure_outlet or windkessel opening on the right (the particles' inlet and outlet)");
    sph = std::make_unique<SphCoupling>(scene, params, geo, *inlet->inlet, inlet->j0 * params.dx_m, inlet->width_m,
                                        p_ref_Pa);
  }

  // The LBM pressure [Pa] at (x, y), interpolated bilinearly over the fluid cells among the four around it.
  double pressure_at(double x, double y) const {
    const double fx = x / params.dx_m - 0.5, fy = y / params.dx_m - 0.5;
    const int i0 = int(std::floor(fx)), j0 = int(std::floor(fy));
    const double wx = fx - i0, wy = fy - j0;
    double sum = 0, weight = 0;
    for (int b = 0; b < 2; ++b)
      for (int a = 0; a < 2; ++a) {
        const int i = i0 + a, j = j0 + b;
        if (i < 0 || j < 0 || i >= params.nx || j >= params.ny || !geo.mask.fluid(i, j)) continue;
        const double w = (a ? wx : 1 - wx) * (b ? wy : 1 - wy) + 1e-12;
        sum += w * conv.pressure_to_si(double(solver.density(solver.lattice().index(i, j))));
        weight += w;
      }
    return p_ref_Pa + (weight > 0 ? sum / weight : 0.0);
  }

  void set_faces() {
    auto& lat = solver.lattice();
    for (int k = 0; k < 4; ++k) {
      const FaceSpec& f = scene.faces[k];
      lbm::Face& face = lat.face(k / 2, k % 2);
      switch (f.type) {
        case Type::Periodic: face.kind = lbm::FaceKind::Periodic; break;
        case Type::Wall: face.kind = lbm::FaceKind::Wall; break;
        case Type::MovingWall:
          face.kind = lbm::FaceKind::Wall;
          face.wall_velocity = {conv.velocity_to_lattice(f.wall_velocity_m_s[0]),
                                conv.velocity_to_lattice(f.wall_velocity_m_s[1]), 0};
          break;
        default: face.kind = lbm::FaceKind::Open; break;
      }
    }
  }

  // The fluid runs of the left and right faces become openings with Zou-He nodes.
  void build_openings() {
    const int nx = params.nx, ny = params.ny;
    for (int side = 0; side < 2; ++side) {
      const FaceSpec& f = scene.faces[side];
      if (f.type != Type::VelocityInlet && f.type != Type::PressureOutlet && f.type != Type::Windkessel) continue;
      const int x = side == 0 ? 0 : nx - 1;
      std::vector<std::pair<int, int>> runs;
      for (int j = 0; j < ny; ++j) {
        if (!geo.mask.fluid(x, j)) continue;
        if (runs.empty() || runs.back().second != j - 1) runs.push_back({j, j});
        else runs.back().second = j;
      }
      if (runs.empty()) throw io::CaseError(scene.case_file + ": /boundaries/" + face_names[side] + ": no fluid on this face");
      if (f.type == Type::Windkessel && f.windkessels.size() != 1 && f.windkessels.size() != runs.size())
        throw io::CaseError(scene.case_file + ": /boundaries/" + face_names[side] + "/outlets: the face has " +
                            std::to_string(runs.size()) + " openings but " + std::to_string(f.windkessels.size()) +
                            " Windkessels are given");
      for (std::size_t r = 0; r < runs.size(); ++r) {
        Opening o;
        o.face = side;
        o.j0 = runs[r].first;
        o.j1 = runs[r].second;
        o.width_m = (o.j1 - o.j0 + 1) * params.dx_m;
        for (int j = o.j0; j <= o.j1; ++j) {
          lbm::OpenNode<D2Q9, Real> node{};
          node.cell = solver.lattice().index(x, j);
          node.axis = 0;
          node.sign = side == 0 ? +1 : -1;
          node.kind = f.type == Type::VelocityInlet ? lbm::OpenKind::Velocity : lbm::OpenKind::Pressure;
          node.rho = Real(conv.pressure_to_lattice_density(f.pressure_Pa - p_ref_Pa));
          o.nodes.push_back(solver.add_open_node(node));
        }
        if (f.type == Type::VelocityInlet) {
          o.inlet.emplace(*f.waveform, f.profile, o.width_m, scene.fluid.kinematic_viscosity());
          std::vector<double> s;
          for (int j = o.j0; j <= o.j1; ++j) s.push_back((j - o.j0 + 0.5) * params.dx_m);
          o.inlet->bind_nodes(s);
        }
        o.depth_m = std::numbers::pi * o.width_m / 4.0;  // a round vessel of diameter D has the same flow
        if (f.type == Type::Windkessel) {
          const WindkesselSpec& spec = f.windkessels.size() == 1 ? f.windkessels[0] : f.windkessels[r];
          if (spec.depth_m > 0) o.depth_m = spec.depth_m;
          windkessel::RCRParameters p = spec.parameters;
          if (spec.calibration) p = calibrate(spec, o);
          o.windkessel.emplace(p, spec.initial_pressure_Pa);
          o.pressure_Pa = o.windkessel->pressure(0.0);
          set_outlet_pressure(o, o.pressure_Pa);
        } else if (f.type == Type::PressureOutlet) {
          o.pressure_Pa = f.pressure_Pa;
        }
        openings.push_back(std::move(o));
      }
    }
  }

  // The pulse-pressure calibration for this outlet, driven by the inlet waveform's shape scaled to its mean flow.
  windkessel::RCRParameters calibrate(const WindkesselSpec& spec, const Opening& outlet) const {
    const auto& cal = *spec.calibration;
    const FaceSpec& inlet = scene.faces[0].type == Type::VelocityInlet ? scene.faces[0] : scene.faces[1];
    double Q = cal.mean_flow_m3_s;
    if (Q <= 0) {
      if (inlet.type != Type::VelocityInlet)
        throw io::CaseError(scene.case_file + ": calibrate: mean_flow_m3_s is needed when there is no velocity inlet");
      double W = 0;
      for (const auto& o : openings)
        if (o.inlet) W = std::max(W, o.width_m);
      Q = std::abs(inlet.mean_velocity_m_s) * W * (std::numbers::pi * W / 4.0);
      if (scene.faces[outlet.face].windkessels.size() > 1) Q /= double(scene.faces[outlet.face].windkessels.size());
    }
    windkessel::RCRCalibrationTarget t{cal.mean_pressure_Pa, cal.pulse_pressure_Pa, Q,
                                       inlet.period_s > 0 ? inlet.period_s : 1.0, cal.R_p_fraction,
                                       spec.parameters.P_d_Pa};
    try {
      if (inlet.period_s > 0 && inlet.waveform)
        return windkessel::calibrate_rcr(t, [&](double ts) { return inlet.waveform->periodic_value(ts); });
      return windkessel::calibrate_rcr(t.mean_pressure_Pa, t.pulse_pressure_Pa, Q, t.heart_period_s,
                                       t.R_p_fraction, t.P_d_Pa);
    } catch (const std::exception& e) {
      throw io::CaseError(scene.case_file + ": /boundaries/" + face_names[outlet.face] + "/calibrate: " + e.what());
    }
  }

  void set_outlet_pressure(Opening& o, double p_Pa) {
    const Real rho = Real(conv.pressure_to_lattice_density(p_Pa - p_ref_Pa));
    for (int k : o.nodes) solver.open_nodes()[k].rho = rho;
  }

  void set_inlet_velocities(double t) {
    for (auto& o : openings) {
      if (!o.inlet) continue;
      node_u.resize(o.nodes.size());
      o.inlet->evaluate(t, node_u);
      const double sign = o.face == 0 ? 1.0 : -1.0;
      for (std::size_t k = 0; k < o.nodes.size(); ++k)
        solver.open_nodes()[o.nodes[k]].u = {Real(sign * conv.velocity_to_lattice(node_u[k])), Real(0)};
    }
  }

  // Flow out of the domain through an opening: Q = depth * sum rho_lb u.n_out dx, the 2D flux per unit depth
  // times the depth. The mass flux (over the reference density) is used, not u alone: it is what the lattice
  // conserves, so in a periodic state the mean inflow and outflow agree although the weakly compressible lattice
  // density differs between inlet and outlet by O(dp / (rho c_s^2)).
  double outflow(const Opening& o) const {
    double q = 0;
    const double sign = o.face == 1 ? 1.0 : -1.0;
    for (int k : o.nodes) {
      const auto n = solver.open_nodes()[k].cell;
      q += sign * double(solver.density(n)) * double(solver.velocity(n)[0]);
    }
    return conv.velocity_to_si(q) * params.dx_m * o.depth_m;
  }

  void step() override {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    step_lbm();
    if (!sph) {
      time_lbm_s += std::chrono::duration<double>(clock::now() - t0).count();
      return;
    }
    const auto t1 = clock::now();
    sph->relax([this](double x, double y) { return pressure_at(x, y); }, time_s());
    const auto t2 = clock::now();
    time_lbm_s += std::chrono::duration<double>(t1 - t0).count() - sph_last_s;
    time_sph_s += sph_last_s;
    time_coupling_s += std::chrono::duration<double>(t2 - t1).count();
  }
  double sph_last_s = 0;

  // Inlet -> collide-stream -> SPH substeps -> outlet flux and Windkessel (the relaxation follows in step()).
  void step_lbm() {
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

  // Implicit Windkessel coupling. Over the step the outlet pressure is p = a + R Q (the RCR block's exact step
  // response with Q held), and at a Zou-He pressure node the outgoing mass flux is rho u_out = A - rho with
  // A = S0 + 2 S- from the populations the node will receive (known now: the pull reads the current array).
  // With Q = s sum(A_k - rho), s = dx^2 depth / dt, and rho = 1 + kappa (p - p_ref), kappa = dt^2 / (c_s^2 rho dx^2):
  //   rho = (a - p_ref + R s sum(A) + 1 / kappa) / (1 / kappa + R s N).
  // Solving the resistive feedback implicitly keeps the coupling stable for any R_p (an explicit p = R_p Q(t_n)
  // oscillates and diverges once R_p is a fair fraction of the lattice's acoustic impedance), so no pressure clamp
  // is ever needed.
  void solve_outlet_pressures() {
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
  template <class Model>
  const rheology::RelaxationTable<Model>& relaxation_table(const Model& model) {
    if (!std::holds_alternative<rheology::RelaxationTable<Model>>(tables)) {
      const rheology::LatticeScales scales{params.dt_s, params.dx_m, scene.fluid.density_kg_m3};
      tables.template emplace<rheology::RelaxationTable<Model>>(
          rheology::LocalRelaxationSolver<Model>(model, scales, {scene.fluid.tau_min, scene.fluid.tau_max}));
    }
    return std::get<rheology::RelaxationTable<Model>>(tables);
  }

  // The layered table: the molecular tau at the fixed point of the Smagorinsky composition (C = 0: the plain
  // table's values), built on the first step of a rheology run with a sponge or a subgrid model.
  template <class Model>
  const rheology::RelaxationTable<Model>& layered_table(const Model& model) {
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
  template <class Model>
  void step_rheology(const Model& model) {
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
  template <class Base>
  void step_with_layers(const Base& base) {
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

  // Fluid cells with a solid neighbour or a wall face among their D2Q9 neighbours; normal from the signed distance.
  void build_wall_cells() {
    const int nx = params.nx, ny = params.ny;
    const double dx = params.dx_m;
    const auto& lat = solver.lattice();
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const auto n = lat.index(i, j);
        if (lat.is_solid(n)) continue;
        bool near = false;
        for (int q = 1; q < 9 && !near; ++q) {
          const int a = i + D2Q9::c[q][0], b = j + D2Q9::c[q][1];
          const bool out_x = a < 0 || a >= nx, out_y = b < 0 || b >= ny;
          if (out_y && lat.face(1, b < 0 ? 0 : 1).kind == lbm::FaceKind::Wall) near = true;
          else if (out_x && lat.face(0, a < 0 ? 0 : 1).kind == lbm::FaceKind::Wall) near = true;
          else if (!out_x && !out_y && lat.is_solid(lat.index(a, b))) near = true;
        }
        if (!near) continue;
        const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
        const auto nrm = geo.sdf.normal(x, y);
        WallCell w{n, nrm[0], nrm[1], std::max(geo.sdf.distance(x, y), 0.0), -1, 0};
        // The lattice direction closest to the normal gives the neighbour used to extrapolate to the wall.
        int best = 0;
        double best_dot = 0;
        for (int q = 1; q < 9; ++q) {
          const double len = std::hypot(D2Q9::c[q][0], D2Q9::c[q][1]);
          const double dot = (D2Q9::c[q][0] * nrm[0] + D2Q9::c[q][1] * nrm[1]) / len;
          if (dot > best_dot) best_dot = dot, best = q;
        }
        const int a = i + D2Q9::c[best][0], b = j + D2Q9::c[best][1];
        if (best > 0 && a >= 0 && a < nx && b >= 0 && b < ny && !lat.is_solid(lat.index(a, b))) {
          w.behind = lat.index(a, b);
          w.behind_m = dx * std::hypot(D2Q9::c[best][0], D2Q9::c[best][1]) * best_dot;
        }
        wall_cells.push_back(w);
      }
  }

  long steps() const override { return solver.steps(); }
  const lbm::UnitConverter& units() const override { return conv; }
  std::size_t bytes() const override {
    const std::size_t table = std::visit(
        [](const auto& t) -> std::size_t {
          if constexpr (std::is_same_v<std::decay_t<decltype(t)>, std::monostate>) return 0;
          else return t.bytes();
        },
        tables);
    return solver.bytes() + (tau_cell.capacity() + tau_total.capacity()) * sizeof(float) + clamped.capacity() + table;
  }
  lbm::Health health() const override { return solver.health(); }

  std::vector<double> velocity() const override {
    const std::size_t N = solver.lattice().cells();
    std::vector<double> v(2 * N, 0.0);
    for (std::size_t n = 0; n < N; ++n) {
      if (solver.lattice().is_solid(std::ptrdiff_t(n))) continue;
      const auto u = solver.velocity(std::ptrdiff_t(n));
      v[2 * n] = conv.velocity_to_si(double(u[0]));
      v[2 * n + 1] = conv.velocity_to_si(double(u[1]));
    }
    return v;
  }
  std::vector<double> density_lattice() const override {
    const std::size_t N = solver.lattice().cells();
    std::vector<double> r(N, 1.0);
    for (std::size_t n = 0; n < N; ++n)
      if (!solver.lattice().is_solid(std::ptrdiff_t(n))) r[n] = double(solver.density(std::ptrdiff_t(n)));
    return r;
  }
  double tau_at(std::size_t n) const { return tau_cell.empty() ? params.tau : double(tau_cell[n]); }
  std::vector<double> viscosity() const override {
    const std::size_t N = solver.lattice().cells();
    std::vector<double> mu(N, 0.0);
    const double scale = scene.fluid.density_kg_m3 * params.dx_m * params.dx_m / params.dt_s / 3.0;
    for (std::size_t n = 0; n < N; ++n)
      if (!solver.lattice().is_solid(std::ptrdiff_t(n))) mu[n] = (tau_at(n) - 0.5) * scale;
    return mu;
  }
  // sigma = -(1 - 1/(2 tau)) Pi^neq (Pi^neq with the Guo correction), from the pre-collision populations.
  // With the Smagorinsky model the cell relaxed with tau_total = tau + tau_eddy: the strain rate is
  // S = -Pi^neq / (2 rho c_s^2 tau_total), and the stress reported (and the WSS) is the molecular one,
  // 2 mu S = -((tau - 1/2) / tau_total) Pi^neq: at a wall the resolved viscous stress, not the model's.
  std::vector<double> stress() const override {
    const std::size_t N = solver.lattice().cells();
    std::vector<double> s(3 * N, 0.0);
    const auto F = solver.force();
#pragma omp parallel for schedule(static) if (N >= lbm::parallel_threshold_cells)
    for (std::ptrdiff_t n = 0; n < std::ptrdiff_t(N); ++n) {
      if (solver.lattice().is_solid(n)) continue;
      Real g[9], geq[9], pi[3];
      solver.pre_collision(n, g);
      const auto m = lbm::moments<D2Q9, Real>(g, F);
      lbm::equilibrium<D2Q9, Real>(m.delta_rho, m.rho, m.u, geq);
      lbm::nonequilibrium_flux<D2Q9, Real>(g, geq, m.u, F, pi);
      const double tau = tau_at(std::size_t(n));
      const double total = tau_total.empty() ? tau : double(tau_total[std::size_t(n)]);
      const double factor = -(tau - 0.5) / total;
      for (int k = 0; k < 3; ++k) s[3 * n + k] = conv.stress_to_si(factor * double(pi[k]));
    }
    return s;
  }
  std::array<double, 2> force_N_per_m() const override {
    const auto F = solver.momentum_exchange(links);
    // Per unit depth: a lattice momentum unit is rho dx^2 (dx / dt), so a force unit is rho dx^3 / dt^2.
    const double scale = scene.fluid.density_kg_m3 * std::pow(params.dx_m, 3) / (params.dt_s * params.dt_s);
    return {F[0] * scale, F[1] * scale};
  }
  long clamped_cells() const override {
    long c = 0;
    for (auto v : clamped) c += long(v);
    return c;
  }

  // Checkpoint (coupling/checkpoint.hpp): the current population array bit for bit in the lattice's precision,
  // the step counter, what the last step imposed (open nodes' rho and u, the body force: the outputs read them
  // before the next step sets them again), the per-cell rheology arrays, then the openings and bookkeeping.
  void save_state(io::CheckpointWriter& out) const override {
    const auto& lat = solver.lattice();
    out.write("/engine/populations", lat.current(), lat.cells() * D2Q9::Q);
    out.write_integer("/engine/steps", solver.steps());
    std::vector<Real> rho, u;
    for (const auto& node : solver.open_nodes()) rho.push_back(node.rho), u.push_back(node.u[0]), u.push_back(node.u[1]);
    out.write("/engine/open_node_rho", rho);
    out.write("/engine/open_node_u", u);
    out.write("/engine/force", solver.force().data(), 2);
    out.write("/engine/tau_cell", tau_cell);
    std::vector<std::uint8_t> flags(clamped.size());
    std::transform(clamped.begin(), clamped.end(), flags.begin(), [](ClampFlag f) { return std::uint8_t(f); });
    out.write("/engine/clamped", flags);
    save_engine_bookkeeping(*this, out);
    // SPH state: saved by SphCoupling (lead)
    if (sph) sph->save(out);
  }
  void load_state(const io::CheckpointReader& in) override {
    auto& lat = solver.lattice();
    const auto g = in.read<Real>("/engine/populations", lat.cells() * D2Q9::Q);
    const long s = in.integer("/engine/steps");
    // The arrays swap every step: restore into the array of the writer's parity, so that for a fresh engine even
    // the other array's solid-cell entries (never read) match.
    if (solver.steps() % 2 != s % 2) lat.swap();
    std::copy(g.begin(), g.end(), lat.current());
    solver.set_steps(s);
    auto& nodes = solver.open_nodes();
    const auto rho = in.read<Real>("/engine/open_node_rho", nodes.size());
    const auto u = in.read<Real>("/engine/open_node_u", 2 * nodes.size());
    for (std::size_t k = 0; k < nodes.size(); ++k) nodes[k].rho = rho[k], nodes[k].u = {u[2 * k], u[2 * k + 1]};
    const auto F = in.read<Real>("/engine/force", 2);
    solver.set_force({F[0], F[1]});
    tau_cell = in.read<float>("/engine/tau_cell", tau_cell.size());
    const auto flags = in.read<std::uint8_t>("/engine/clamped", clamped.size());
    std::transform(flags.begin(), flags.end(), clamped.begin(), [](std::uint8_t f) { return ClampFlag(f); });
    load_engine_bookkeeping(*this, in);
    // SPH state: restored by SphCoupling (lead)
    if (sph) sph->load(in);
  }
};

std::unique_ptr<EngineBase> make_engine(const Scene& scene, const DerivedParameters& params, geometry::Geometry geo) {
  if (scene.lbm.precision == "float") return std::make_unique<EngineT<float>>(scene, params, std::move(geo));
  return std::make_unique<EngineT<double>>(scene, params, std::move(geo));
}

}  // namespace hemo::detail
