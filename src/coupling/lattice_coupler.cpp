// LatticeCoupler<L, Real> construction (lattice_coupler.hpp): the lumen, the lattice with its faces, openings and
// wall links, the initial state, the SPH module; make_coupler picks the descriptor and the precision.
#include "lattice_coupler.hpp"

#include <omp.h>

#include <cmath>
#include <string>

#include "hemo/io/json_section.hpp"

namespace hemo::detail {

using Type = FaceSpec::Type;

namespace {

GridRecord grid_of(const DerivedParameters& d) {
  GridRecord g;
  g.dimension = d.dimension;
  g.extent = {d.nx, d.ny, d.nz};
  g.dx_m = d.dx_m;
  return g;
}

// The lattice carries pressure relative to p_ref: the first Windkessel's initial pressure (so that its tens of
// mmHg do not become a large lattice density), else 0.
double reference_pressure(const Scene& sc) {
  for (const auto& f : sc.faces)
    if (f.type == Type::Windkessel) return f.windkessels.front().initial_pressure_Pa;
  return 0.0;
}

}  // namespace

template <class L, class Real>
LatticeCoupler<L, Real>::LatticeCoupler(const Scene& sc, const DerivedParameters& d, geometry::Geometry g)
    : scene_(sc),
      params_(d),
      grid_(grid_of(d)),
      units_(lbm::UnitConverter::from_dt(d.dx_m, d.dt_s, sc.fluid.density_kg_m3, sc.fluid.kinematic_viscosity())),
      lumen_(scene_, std::move(g)),
      lbm_(scene_, params_, units_, lumen_.geometry().mask.cells),
      openings_(scene_, params_, units_) {
  if (scene_.faces.size() != std::size_t(2 * L::D))
    throw io::CaseError(scene_.case_file + ": the scene has " + std::to_string(scene_.faces.size()) +
                        " faces, a " + std::string(L::name) + " lattice needs " + std::to_string(2 * L::D));
  p_ref_Pa_ = reference_pressure(scene_);
  max_threads_ = omp_get_max_threads();
  if (scene_.lbm.threads == 0 && max_threads_ > 1) lbm_tuner_.emplace(max_threads_);
  auto& solver = lbm_.solver();
  if (scene_.lbm.walls == WallRule::Bouzidi) solver.set_wall_links(lumen_.links());
  openings_.build(lumen_.geometry().mask, solver, p_ref_Pa_);
  lbm_.finalize(scene_.body_acceleration_m_s2);
  initialize_rest_or_inlet_profile();
  build_wall_cells();
  mass_initial_ = solver.health().mass;
  if (scene_.sph) build_sph();
  if (scene_.compliant_wall) build_compliant_walls();
}

// Rest at the outlet's density where there is one, or the inlet's profile carried along its axis into every fluid
// cell of its lines (a fast start for steady benchmarks such as the DFG cylinder).
template <class L, class Real>
void LatticeCoupler<L, Real>::initialize_rest_or_inlet_profile() {
  auto& solver = lbm_.solver();
  const auto& lat = solver.lattice();
  double rho0 = 1;
  for (const auto& node : solver.open_nodes())
    if (node.kind == lbm::OpenKind::Pressure) rho0 = double(node.rho);
  openings_.set_inlet_velocities(solver, params_.dt_s);
  std::vector<lbm::Vec<L, Real>> u0(lat.cells(), lbm::Vec<L, Real>{});
  if (scene_.run.initial == InitialState::InletProfile)
    for (const auto& o : openings_.list()) {
      if (!o.inlet) continue;
      const std::size_t stride = o.axis == 0 ? 1 : std::size_t(lat.nx());
      const int along = lat.extent()[std::size_t(o.axis)];
      for (int k : o.nodes) {
        const auto& node = solver.open_nodes()[std::size_t(k)];
        // The line through the node along the opening's axis.
        const std::size_t base = std::size_t(node.cell) - stride * std::size_t(o.side == 0 ? 0 : along - 1);
        for (int i = 0; i < along; ++i) {
          const std::size_t n = base + stride * std::size_t(i);
          if (lumen_.fluid(n)) u0[n] = node.u;
        }
      }
    }
  solver.initialize([&](std::ptrdiff_t n) { return std::pair{rho0, u0[std::size_t(n)]}; });
}

template <class L, class Real>
void LatticeCoupler<L, Real>::build_wall_cells() {
  const auto& lat = lbm_.solver().lattice();
  lumen_.build_wall_cells([&lat](int axis, int side) { return lat.face(axis, side).kind == lbm::FaceKind::Wall; });
}

// The compliant walls on the rest lumen: W from the first velocity inlet (else the first opening), the clamps at
// the faces that carry an opening; bound to the SPH wall particles when those move them.
template <class L, class Real>
void LatticeCoupler<L, Real>::build_compliant_walls() {
  if constexpr (L::D == 2) {
    double width = 0, inlet_width = 0;
    std::array<bool, 4> open{false, false, false, false};
    for (const auto& o : openings_.list()) {
      open[std::size_t(o.face)] = true;
      if (width == 0) width = o.width_m;
      if (o.inlet && inlet_width == 0) inlet_width = o.width_m;
    }
    if (inlet_width > 0) width = inlet_width;
    const auto* st = lumen_.stenosis();
    walls_ = std::make_unique<CompliantWalls>(scene_, params_, lumen_.geometry(), width, p_ref_Pa_, open,
                                              st ? st->throat_x_m : std::nan(""));
    lbm_.solver().count_exchange(true);  // the walls' mass ledger, summed by the kernel's list pass
    if (scene_.compliant_wall->load == WallLoad::SphFluid)  // the reader asks for the sph block, built first
      walls_->bind_sph_wall(sph_->wall_feet(), {sph_->particle_spacing_m(), sph_->distensibility_1_Pa(),
                                                sph_->areal_mass_kg_m2(), sph_->wall_reference_pressure_Pa()});
  } else {
    throw io::CaseError(scene_.case_file + ": /compliant_wall: not in 3D yet (the wall particles are planar)");
  }
}

// The SPH module on the same geometry, fed by the left face's velocity inlet (sph_coupling.hpp).
template <class L, class Real>
void LatticeCoupler<L, Real>::build_sph() {
  const auto& list = openings_.list();
  const Opening* inlet = nullptr;
  for (const auto& o : list)
    if (o.inlet && o.face == 0) inlet = &o;
  const bool outlet = scene_.faces[1].type == Type::PressureOutlet || scene_.faces[1].type == Type::Windkessel;
  if (L::D != SphCoupling::dimension || !inlet || !outlet || list.size() != 2)
    throw io::CaseError(scene_.case_file + ": /sph: needs a planar lattice with one velocity_inlet opening on the "
                        "left face and one pressure_outlet or windkessel opening on the right (the particles' inlet "
                        "and outlet)");
  sph_ = std::make_unique<SphCoupling>(scene_, params_, lumen_.geometry(), *inlet->inlet, inlet->first * params_.dx_m,
                                       inlet->width_m, p_ref_Pa_);
  // The walls are unloaded at the wall reference pressure; a Windkessel outlet that settles well below it sucks
  // them into the lumen (docs/sph-coupling.md, "Collapse"). The outlet's cycle-mean pressure is P_d + Q R_total,
  // with Q the inlet's mean flow.
  const Opening& out = list.back();
  if (out.windkessel) {
    const auto& rcr = out.windkessel->parameters();
    const double p_mean = rcr.P_d_Pa + openings_.inlet_mean_flow_m3_s() * rcr.total_resistance_Pa_s_m3();
    const double p_wall = scene_.sph->wall_reference_pressure_Pa.value_or(p_ref_Pa_);
    const std::string which = scene_.sph->wall_reference_pressure_Pa ? "" : "(default) ";
    if (p_wall > p_mean + 0.1 * std::abs(p_mean) + 1000.0)
      params_.warnings.push_back("sph.wall_reference_pressure_Pa " + which + "= " + std::to_string(std::lround(p_wall)) +
                                 " Pa is above the outlet's expected mean pressure " +
                                 std::to_string(std::lround(p_mean)) +
                                 " Pa (P_d + Q_mean R_total): the compliant walls will be sucked into the lumen as the "
                                 "outlet drains; unload them below it (docs/sph-coupling.md)");
  }
}

template class LatticeCoupler<lbm::D2Q9, float>;
template class LatticeCoupler<lbm::D2Q9, double>;
template class LatticeCoupler<lbm::D3Q19, float>;
template class LatticeCoupler<lbm::D3Q19, double>;

}  // namespace hemo::detail

namespace hemo {

std::unique_ptr<Coupler> make_coupler(const Scene& scene, const DerivedParameters& params, geometry::Geometry geo) {
  using detail::LatticeCoupler;
  const bool single = scene.lbm.precision == Precision::Float;
  if (scene.dimension == lbm::D3Q19::D) {
    if (single) return std::make_unique<LatticeCoupler<lbm::D3Q19, float>>(scene, params, std::move(geo));
    return std::make_unique<LatticeCoupler<lbm::D3Q19, double>>(scene, params, std::move(geo));
  }
  if (single) return std::make_unique<LatticeCoupler<lbm::D2Q9, float>>(scene, params, std::move(geo));
  return std::make_unique<LatticeCoupler<lbm::D2Q9, double>>(scene, params, std::move(geo));
}

}  // namespace hemo
