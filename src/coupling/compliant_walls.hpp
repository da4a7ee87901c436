#pragma once
// CompliantWalls (internal): the compliant_wall block of a 2D scene, owned by the LatticeCoupler.
// Particles (sph::PressureLoadedWall) sit at the feet f = x_c - d0(x_c) n0(x_c) of the rest lumen's wall cells
// (fluid cells with a solid mask cell among their eight neighbours), one per cell, d0 and n0 the rest geometry's
// signed distance and normal into the fluid; each moves along -n0 (out of the lumen) with the clamp
// phi = min(1, max(0, s / c - 1)) of its distance s to the nearest open face (c = clamped_end_m; c = 0: phi = 1).
// Every LBM step they advance under the LBM pressure half a cell inside their displaced wall,
// p(x_k + (xi_k - dx / 2) n_k). Every update_interval_steps the lattice takes the displaced wall
//   d(x) = d0(x) + xi(f(x)),  f(x) = x - d0(x) n0(x),
// over the fixed band B = {cells : |d0(x_c)| <= band_m}, with the wall velocity u_w(x) = mean of xi'_k n_k,
// both Shepard means over the particles within R = 1.5 dx of f(x) with weights (1 - r / R)^2 (no particle
// within R: xi = 0, the wall rests). d is the displaced wall's distance to first order in xi / R_c for a wall of
// curvature radius R_c.
// The walls stop (failure(); the run ends as diverged at the guard's next check and the lattice takes no further
// update) when a particle moves farther than band_m - 2 sqrt(2) dx (beyond it an update no longer equals a
// rebuild, geometry/lumen_update.hpp) or inward by more than 0.9 of its distance h_k to the lumen's medial axis
// (the walls close the lumen); h_k is the largest d0 met marching from x_k along n0 in steps of dx / 2.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hemo/coupling/coupler.hpp"
#include "hemo/coupling/derived.hpp"
#include "hemo/coupling/records.hpp"
#include "hemo/coupling/scene.hpp"
#include "hemo/geometry/geometry.hpp"
#include "hemo/lbm/boundaries.hpp"
#include "hemo/sph/pressure_loaded_wall.hpp"

namespace hemo::detail {

class CompliantWalls {
 public:
  // open_face[2 a + s]: whether face (axis a, side s) carries an opening; throat_x_m: NaN without a stenosis.
  CompliantWalls(const Scene& scene, const DerivedParameters& d, const geometry::Geometry& rest,
                 double reference_width_m, double lattice_reference_Pa, const std::array<bool, 4>& open_face,
                 double throat_x_m);

  // One LBM step of dt [s] under the absolute LBM pressure p(x, y) [Pa].
  template <class Pressure>
  void advance(double dt_s, const Pressure& pressure_Pa) {
    if (!record_.failure.empty()) return;
    const double half = 0.5 * dx_;
    wall_.advance(dt_s, [&](std::size_t k) {
      const auto x = wall_.position(k, half);
      return pressure_Pa(x[0], x[1]);
    });
    observe();
  }
  // compliant_wall.load sph_fluid: the particles move with the SPH wall particles under the SPH fluid. Bound once
  // to the SPH wall particles' feet (SphCoupling::wall_feet) and their law; then every step follow() sets xi_k and
  // xi'_k to the Shepard means of the SPH walls' outward displacement and velocity (motion(s, v) fills them in the
  // feet's order) over the feet within R_s = 1.5 s of x_k, weights (1 - r / R_s)^2 (s the particle spacing). The
  // layers of a column share their foot, so each weighs the same: xi_k is the layers' mean, which is what the SPH
  // wall's spring law calibrates (sph_coupling.hpp). The load is the LBM pressure as for advance() less the SPH
  // walls' unloaded pressure.
  struct SphWallLaw {
    double spacing_m = 0, distensibility_1_Pa = 0, areal_mass_kg_m2 = 0, unloaded_pressure_Pa = 0;
  };
  void bind_sph_wall(const std::vector<std::array<double, 2>>& feet, const SphWallLaw& law);
  bool loaded_by_sph() const { return !sph_entry_start_.empty(); }
  template <class Motion, class Pressure>
  void follow(const Motion& motion, const Pressure& pressure_Pa) {
    if (!record_.failure.empty()) return;
    motion(sph_xi_, sph_v_);
    const double half = 0.5 * dx_, p_w = record_.unloaded_pressure_Pa;
    const std::ptrdiff_t n = std::ptrdiff_t(wall_.size());
#pragma omp parallel for schedule(static) if (n > 512)
    for (std::ptrdiff_t a = 0; a < n; ++a) {
      const std::size_t k = std::size_t(a);
      double xi = 0, v = 0;
      for (std::uint32_t e = sph_entry_start_[k]; e < sph_entry_start_[k + 1]; ++e) {
        xi += sph_entry_w_[e] * sph_xi_[sph_entry_k_[e]];
        v += sph_entry_w_[e] * sph_v_[sph_entry_k_[e]];
      }
      const auto& r = wall_.rest(k);
      const auto& n = wall_.normal(k);
      const double x = r[0] + (xi - half) * n[0], y = r[1] + (xi - half) * n[1];
      wall_.take(k, xi, v, pressure_Pa(x, y) - p_w);
    }
    observe();
  }
  // A held wall never moves, so the lattice keeps the geometry it was built with.
  bool update_due(long step) const {
    return record_.failure.empty() && !wall_.parameters().held && step % record_.update_interval_steps == 0;
  }

  const std::vector<std::size_t>& band() const { return band_; }
  // d and u_w at the band nodes from the particles' present state (all, or the active ones near the wall);
  // distance() and velocity() then read them. Call refresh(true) before a lumen update.
  void refresh(bool all);
  double distance(const std::array<double, 3>& x) const;               // d(x) of the displaced wall [m]
  std::array<double, 3> velocity(const std::array<double, 3>& x) const;  // u_w(x) [m/s]
  // What the lattice must do to take the displaced wall (after refresh()). Since d at a node is d0 plus a convex
  // mean of the xi_k, it moved by at most drift = max_k |xi_k - xi_k(last band update)|; only the cells within
  // drift of the wall at the last band update can have changed class (fluid: d > 0 at the centre), and only those
  // are compared with the mask.
  //   Move:  no cell changed class: the links move in place (move_link);
  //   Cells: the cells flipped() changed class, and the particles are still within max_drift of the last band
  //          update: the lumen is updated over those cells only, then every link moves in place;
  //   Band:  the particles drifted farther: the lumen is updated over the whole band.
  // Cells and Move give the links a band update would give: the mask is the same (no other cell can have changed
  // class), the links' cells and directions follow from the mask, and their q and wall velocity come from the same
  // node values. What they leave is the signed distance field beyond the flipped cells (its normals serve the
  // refill and the wall cells), which keeps the last band update's values, within max_drift of the wall's.
  enum class Update { Move, Cells, Band };
  Update classify(const std::vector<std::uint8_t>& fluid);
  const std::vector<std::size_t>& flipped() const { return flipped_; }
  // The lattice's links (LbmSolver::wall_links), whose band nodes move_link reads: found once after each lumen
  // update (kept for a link whose cell and direction are unchanged).
  void index_links(const std::vector<lbm::WallLink>& links);
  // Link number k (along c, a lattice direction) in place: q from the node values d_f / (d_f - d_s), and the
  // wall velocity [lattice units] at the node of the wall point's cell; false where a node is not a band node
  // refreshed since the last update. Safe to call concurrently for different k (after index_links).
  bool move_link(std::size_t k, lbm::WallLink& link, const std::array<int, 2>& c, double to_lattice) const;
  lbm::RefillRule refill() const { return refill_; }
  // After a lumen update over the band (band = true) or over the flipped cells: the change it made (cells, masses).
  void updated(const LumenChange& change, bool band);
  // The mass [lattice units] the openings and the wall links exchanged in a collide-stream (the ledger).
  void add_exchange(double openings, double links) {
    record_.opening_mass += openings;
    record_.link_mass += links;
  }
  // After a lattice update that moved the links in place (move_link).
  void moved_in_place() {
    ++record_.link_moves;
    sample_area();
  }

  const CompliantWallRecord& record() const { return record_; }
  const sph::PressureLoadedWall<2>& wall() const { return wall_; }
  std::size_t bytes() const;

 private:
  void observe();  // extremes, stations and the failure checks after a wall step
  std::string failure_at(std::size_t k, double limit) const;  // why particle k stopped the walls
  void place_particles(const geometry::Geometry& rest, const std::array<bool, 4>& open_face);
  double plaque_factor(const std::array<double, 2>& f, const std::array<double, 2>& n0);
  void activate(std::size_t slot);
  void refresh_slot(std::size_t slot);  // d and u_w at one band node
  void build_buckets();
  void weigh_band_nodes(const geometry::SignedDistanceField& rest);
  void sample_area();
  void choose_active();  // one sample of the area against the mean load (the compliance fit)
  std::int32_t slot_of(int i, int j) const;  // the band slot of node (i, j), i, j in [-1, n], or -1

  double dx_;
  int nx_, ny_;
  CompliantWallRecord record_;  // first: the wall's parameters are resolved into it
  sph::PressureLoadedWall<2> wall_;
  std::vector<double> medial_;                 // h_k
  std::vector<std::uint32_t> bucket_start_;    // particles per cell (CSR over the cells, by rest point)
  std::vector<std::uint32_t> bucket_;
  std::vector<std::size_t> band_;
  std::vector<std::int32_t> node_slot_;        // per SDF node: its slot among the band nodes, or -1
  std::vector<double> node_d0_;                // per band node: d0
  std::vector<std::uint32_t> entry_start_, entry_k_;  // per band node: its particles (CSR) ...
  std::vector<double> entry_w_;                // ... and their normalised weights
  std::vector<double> node_d_, node_u_;        // per band node: d and u_w (2 components) at the last refresh()
  std::vector<std::uint32_t> active_slots_;    // the nodes near the wall, refreshed every step (choose_active)
  std::vector<std::uint8_t> slot_active_;      // per band node: among them
  struct WatchedCell {
    std::size_t cell, slot;
    double d_ref;  // d at the last update; 0 for a cell whose mask class already differed then
  };
  std::vector<WatchedCell> watched_;           // the band cells among them (after flips(): those within the drift)
  bool watched_ready_ = false;
  std::vector<std::size_t> flipped_;           // the watched cells whose class changed (classify(): Cells)
  std::vector<double> xi_ref_;                 // xi_k at the last update
  struct LinkNodes {
    std::ptrdiff_t cell;
    int dir, i, j;
    std::int32_t f, s;  // slots of the link's fluid and solid end nodes
    std::int32_t across, along;  // slots of the cells (i + c_x, j) and (i, j + c_y), where the wall point may lie
    bool reachable;     // both refreshed every step (active)
  };
  std::vector<LinkNodes> link_nodes_;          // per solver link, in its order (move_link)
  bool links_indexed_ = false;
  std::vector<std::size_t> throat_, outlet_;   // particles at the two stations
  lbm::RefillRule refill_;
  std::optional<Scene::CompliantWall::Plaque> plaque_;
  std::string case_file_;
  std::vector<std::uint32_t> sph_entry_start_, sph_entry_k_;  // per particle: its SPH feet (CSR) ...
  std::vector<double> sph_entry_w_;                           // ... and their normalised weights
  std::vector<double> sph_xi_, sph_v_;                        // the SPH walls' motion, in the feet's order
  double fit_n_ = 0, fit_p_ = 0, fit_a_ = 0, fit_pp_ = 0, fit_pa_ = 0, fit_aa_ = 0;
};

// What the walls had done, for the guard's diagnosis when the lattice diverged beside them (a wall moved inward
// narrows the lumen and speeds the flow there): the walls' range, the throat's and the area change, one sentence.
std::string compliant_wall_context(const CompliantWallRecord& walls);

}  // namespace hemo::detail
