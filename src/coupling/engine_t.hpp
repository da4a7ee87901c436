#pragma once
// EngineT<Real> (internal to the engine_*.cpp files): the EngineBase of one lattice precision, Real = float or
// double, chosen by make_engine from /lbm/precision. Its members are defined in three files, each instantiating
// EngineT<float> and EngineT<double> explicitly:
//   engine.cpp        construction: faces, openings (Zou-He nodes, Windkessels and their calibration), wall links
//                     and wall cells, sponge layers and the Smagorinsky constant, the SPH module; make_engine
//   engine_step.cpp   the step and its relaxation policies, the implicit Windkessel outlet density, outlet flux
//   engine_state.cpp  the fields in SI units (velocity, viscosity, stress, force) and checkpoint save/load
#include <array>
#include <variant>
#include <vector>

#include "engine.hpp"
#include "hemo/coupling/rheology_relaxation.hpp"

namespace hemo::detail {

using lbm::D2Q9;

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
  double sph_last_s = 0;            // wall time of the last step's SPH substeps (step_lbm), for the timing split

  // engine.cpp: construction.
  EngineT(const Scene& sc, const DerivedParameters& d, geometry::Geometry g);
  void build_stability_layers();
  void build_sph();
  void set_faces();
  void build_openings();
  double inlet_mean_flow_m3_s() const;
  windkessel::RCRParameters calibrate(const WindkesselSpec& spec, const Opening& outlet) const;
  void build_wall_cells();

  // engine_step.cpp: the step.
  double pressure_at(double x, double y) const;
  bool velocity_at(double x, double y, double* u) const;
  void set_outlet_pressure(Opening& o, double p_Pa);
  void set_inlet_velocities(double t);
  double outflow(const Opening& o) const;
  void step() override;
  void step_lbm();
  void solve_outlet_pressures();
  template <class Model>
  const rheology::RelaxationTable<Model>& relaxation_table(const Model& model);
  template <class Model>
  const rheology::RelaxationTable<Model>& layered_table(const Model& model);
  template <class Model>
  void step_rheology(const Model& model);
  template <class Base>
  void step_with_layers(const Base& base);

  // engine_state.cpp: fields and checkpoint.
  std::size_t bytes() const override;
  std::vector<double> velocity() const override;
  std::vector<double> density_lattice() const override;
  std::vector<double> viscosity() const override;
  std::vector<double> stress() const override;
  std::array<double, 3> stress_at(std::ptrdiff_t cell) const override;
  std::array<double, 2> force_N_per_m() const override;
  void save_state(io::CheckpointWriter& out) const override;
  void load_state(const io::CheckpointReader& in) override;

  long steps() const override { return solver.steps(); }
  const lbm::UnitConverter& units() const override { return conv; }
  lbm::Health health() const override { return solver.health(); }
  double tau_at(std::size_t n) const { return tau_cell.empty() ? params.tau : double(tau_cell[n]); }
  long clamped_cells() const override {
    long c = 0;
    for (auto v : clamped) c += long(v);
    return c;
  }
};

}  // namespace hemo::detail
