#pragma once
// Openings<L, Real> (internal to the Coupler): the connected runs of fluid cells on the open faces of the domain,
// each a set of Zou-He nodes (lbm/boundaries.hpp) with what drives it:
//   velocity inlet     u(s, t) = the waveform's cross-section mean at t times the profile across the opening
//                      (inflow/inlet_velocity.hpp), along the inward normal
//   pressure outlet    a fixed density rho = 1 + (p - p_ref) / (rho c_s^2 (dx/dt)^2)
//   Windkessel outlet  the pressure of an RC/RCR block (windkessel/windkessel.hpp) fed by the opening's flow,
//                      coupled implicitly (solve_outlet_pressures)
// Flow through an opening, positive out of the domain: the mass flux over the reference density,
//   Q = sum_nodes rho_lb u_n (dx / dt) dx^(D-1) depth,
// with depth the out-of-plane depth of the planar model, one for all its openings so that their flows add up as
// the lattice's fluxes do: pi W / 4 for the first velocity inlet of width W (a round vessel of diameter W has the
// flow of a channel of width W and that depth), or the depth_m the Windkessels give; 1 in 3D. The mass flux, not u alone, is what the
// lattice conserves, so in a periodic state mean inflow and outflow agree although the weakly compressible lattice
// density differs between inlet and outlet by O(dp / (rho c_s^2)).
//
// Implicit Windkessel coupling. Over a step the outlet pressure is p = a + R Q (the RCR block's exact step
// response with Q held), and at a Zou-He pressure node the outgoing mass flux is rho u_out = A - rho with
// A = S0 + 2 S- from the populations the node will receive (known before the step: the pull reads the current
// array). With Q = s sum(A_k - rho), s = dx^D depth / dt, and rho = 1 + kappa (p - p_ref),
// kappa = dt^2 / (c_s^2 rho dx^2):
//   rho = (a - p_ref + R s sum(A) + 1 / kappa) / (1 / kappa + R s N).
// Solving the resistive feedback implicitly keeps the coupling stable for any R_p (an explicit p = R_p Q(t_n)
// oscillates and diverges once R_p is a fair fraction of the lattice's acoustic impedance), so no pressure clamp
// is ever needed.
//
// The cross-section model (width, depth, the profile's coordinate across the opening) is that of a planar
// lattice; a face with more than one tangential axis (a 3D lattice) is refused when an opening is built on it.
#include <optional>
#include <vector>

#include "hemo/coupling/derived.hpp"
#include "hemo/coupling/records.hpp"
#include "hemo/coupling/scene.hpp"
#include "hemo/geometry/mask.hpp"
#include "hemo/inflow/inlet_velocity.hpp"
#include "hemo/lbm/solver.hpp"
#include "hemo/lbm/units.hpp"
#include "hemo/windkessel/windkessel.hpp"

namespace hemo::io {
class StateTable;
}

namespace hemo::detail {

struct Opening {
  int face = 0;                  // face index 2 axis + side (scene.faces, face_names)
  int axis = 0, side = 0;        // normal axis; 0: low face (inward normal +axis), 1: high face
  int first = 0, last = 0;       // first and last fluid cell along the face (its tangential axis)
  std::vector<int> nodes;        // indices into the solver's open nodes, in cell order
  double width_m = 0, depth_m = 0;
  std::optional<inflow::InletVelocity> inlet;        // a velocity inlet
  std::optional<windkessel::Windkessel> windkessel;  // a Windkessel outlet
  double flow_m3_s = 0;          // last measured flow, positive out of the domain
  double pressure_Pa = 0;        // last imposed pressure (outlets)
  double flow_sum = 0, pressure_min = 1e300, pressure_max = -1e300;  // statistics since the start
  long samples = 0;
};

template <class L, class Real>
class Openings {
 public:
  using Solver = lbm::LbmSolver<L, Real>;

  Openings(const Scene& scene, const DerivedParameters& params, const lbm::UnitConverter& units);

  // The runs of fluid cells on every open face become openings with Zou-He nodes on `solver` (before its
  // finalize()); Windkessels are calibrated against the inlet's waveform when the scene asks for it.
  void build(const geometry::Mask& mask, Solver& solver, double p_ref_Pa);
  double model_depth_m(const geometry::Mask& mask) const;  // the depth of every opening (openings.cpp)

  const std::vector<Opening>& list() const { return openings_; }
  bool empty() const { return openings_.empty(); }
  const Opening* first_inlet() const;

  // The inlet's cycle-mean flow: the mean velocity through the widest inlet opening W, of depth pi W / 4.
  double inlet_mean_flow_m3_s() const;

  // Step parts, in the Coupler's order: inlet velocities at t, the Windkessel densities, and after the
  // collide-stream each opening's flow with its Windkessel advanced over dt.
  void set_inlet_velocities(Solver& solver, double t_s);
  void solve_outlet_pressures(Solver& solver) const;
  void measure_and_advance(const Solver& solver, double dt_s);

  std::vector<OpeningState> states() const;
  void state(io::StateTable& table);

 private:
  void set_outlet_pressure(Solver& solver, const Opening& o, double p_Pa) const;
  double outflow(const Solver& solver, const Opening& o) const;
  windkessel::RCRParameters calibrate(const WindkesselSpec& spec, const Opening& outlet) const;
  const FaceSpec* inlet_face() const;

  const Scene& scene_;
  const DerivedParameters& params_;
  const lbm::UnitConverter& units_;
  double p_ref_Pa_ = 0;
  std::vector<Opening> openings_;
  std::vector<double> node_u_;  // scratch for the inlet profile
};

}  // namespace hemo::detail
