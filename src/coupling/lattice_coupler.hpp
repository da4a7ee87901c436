#pragma once
// LatticeCoupler<L, Real> (internal): the Coupler (coupling/coupler.hpp) of descriptor L in precision Real. It owns
// the modules the scene turns on and runs the step in the documented order; its members are defined in
//   lattice_coupler.cpp        construction: lumen, lattice, openings, initial state, the SPH module
//   lattice_coupler_step.cpp   the step, and the LBM pressure and velocity at a point (what the SPH reads)
//   lattice_coupler_fields.cpp the state as records: fields, stress, wall shear stress, forces; set_equilibrium
//   lattice_coupler_state.cpp  the checkpoint table and the lumen update
// each instantiating the four descriptor x precision combinations.
#include <memory>
#include <optional>
#include <vector>

#include "hemo/coupling/coupler.hpp"
#include "hemo/coupling/team_size_tuner.hpp"
#include "hemo/lbm/units.hpp"
#include "compliant_walls.hpp"
#include "lbm_block.hpp"
#include "lumen.hpp"
#include "openings.hpp"
#include "sph_coupling.hpp"

namespace hemo::detail {

template <class L, class Real>
class LatticeCoupler final : public Coupler {
 public:
  LatticeCoupler(const Scene& scene, const DerivedParameters& params, geometry::Geometry geo);

  const Scene& scene() const override { return scene_; }
  const DerivedParameters& parameters() const override { return params_; }
  const GridRecord& grid() const override { return grid_; }
  std::string_view descriptor() const override { return L::name; }

  void step() override;
  long steps() const override { return lbm_.solver().steps(); }

  FieldViews fields() const override;
  std::vector<double> viscosity() const override;
  std::vector<double> stress() const override;
  WallShear wall_shear() const override;
  std::vector<OpeningState> openings() const override { return openings_.states(); }
  std::vector<double> wall_force() const override;
  bool has_wall_links() const override { return !lumen_.links().empty(); }
  std::vector<WallLinkRecord> wall_links() const override {
    std::vector<WallLinkRecord> out;
    for (const lbm::WallLink& l : lbm_.solver().wall_links())
      out.push_back({l.cell, l.dir, double(l.q), {double(l.wall_velocity[0]), double(l.wall_velocity[1]),
                                                   double(l.wall_velocity[2])}});
    return out;
  }
  HealthRecord health() const override;
  HealthRecord sampled_health(long phase) const override;
  long clamped_cells() const override { return lbm_.clamped_cells(); }
  double mass_initial() const override { return mass_initial_; }
  double reference_pressure_Pa() const override { return p_ref_Pa_; }
  std::size_t bytes() const override { return lbm_.bytes() + (walls_ ? walls_->bytes() : 0); }
  StepTimes step_times() const override { return times_; }
  TeamRecord lbm_team() const override;

  const geometry::Geometry& geometry() const override { return lumen_.geometry(); }
  const geometry::StenosisMetrics* stenosis() const override { return lumen_.stenosis(); }
  const SphCoupling* sph() const override { return sph_.get(); }
  const CompliantWallRecord* compliant_wall() const override { return walls_ ? &walls_->record() : nullptr; }

  void set_equilibrium(std::span<const double> density_kg_m3, std::span<const double> velocity_m_s) override;
  LumenChange update_lumen(std::span<const std::size_t> band,
                           const std::function<double(const std::array<double, 3>&)>& distance_m,
                           const LumenMotion& motion) override;
  void state(io::StateTable& table) override;

 private:
  void build_sph();
  void build_compliant_walls();
  void step_compliant_walls();  // the walls under the LBM pressure, and the lumen update when due
  bool move_links_in_place();
  void initialize_rest_or_inlet_profile();
  void build_wall_cells();
  void changed() { ++version_; }
  void collide_stream_on_team();  // 3. on lbm.threads, or on the size the tuner measures best
  // The LBM pressure [Pa] and velocity [m/s] at a point, interpolated bilinearly over the fluid cells among the
  // four cell centres around it (velocity: false where none is fluid).
  double pressure_at(double x, double y) const;
  bool velocity_at(double x, double y, double* u) const;

  Scene scene_;
  DerivedParameters params_;
  GridRecord grid_;
  lbm::UnitConverter units_;
  Lumen<L> lumen_;
  LbmBlock<L, Real> lbm_;
  Openings<L, Real> openings_;
  std::unique_ptr<SphCoupling> sph_;
  std::unique_ptr<CompliantWalls> walls_;
  double p_ref_Pa_ = 0;      // the lattice's pressure reference: the first Windkessel's initial pressure, else 0
  double mass_initial_ = 0;
  long lumen_updates_ = 0;   // update_lumen calls so far (a moved lumen is not part of the checkpoint yet)
  StepTimes times_;
  // The collide-stream's team: lbm.threads if set, else chosen by lbm_tuner_ between 1 and max_threads_ (the
  // run's OpenMP default, restored after the kernel for everything else).
  int max_threads_ = 1;
  std::optional<TeamSizeTuner> lbm_tuner_;
  // The SI fields of the current state, refreshed when the state has changed since they were taken.
  struct FieldCache {
    long version = -1;
    std::vector<double> velocity, pressure, density;
  };
  long version_ = 0;
  mutable FieldCache cache_;
};

}  // namespace hemo::detail
