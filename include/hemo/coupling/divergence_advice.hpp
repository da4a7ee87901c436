#pragma once
// The "Likely cause ... Advice ..." part of the stability guard's message (Simulation::check_health()), from what
// the guard knows when a run fails: the collision operator, the reference tau, the lattice Mach numbers, and
// where the trouble started (the fastest cell of the last check that passed, or the failing cell). The causes, in
// the order they are tested:
//   - next to an open face: backflow or a reflected wave at an inlet/outlet (e.g. the 0.2 mm carotid case at its
//     Windkessel outlet without an outlet sponge; docs/stability.md, Outlet sponge);
//   - the Mach limit tripped (the fields finite, the density in its band, the lattice Mach number above
//     run.mach_limit) away from the open faces: the time step is too long for the jet. Ma = |u| dt / (dx c_s)
//     with c_s = 1/sqrt(3), so the advice is the dt_s that brings the measured Mach number to 0.8 of the limit
//     (tau - 1/2 falls in proportion, hence the reminder); a more dissipative operator does not lower a Mach
//     number (an 85% eccentric stenosis diverged sooner with "regularized", and completed at half the dt_s);
//   - tau close to 1/2 (the viscosity too low for the grid; Krueger et al. 2017, "The Lattice Boltzmann Method",
//     Springer, on the stability of BGK as tau -> 1/2);
//   - the lattice velocity too high (Mach);
//   - otherwise an under-resolved flow feature.
// The advice names an operator more stable than the one in use (bgk -> trt, regularized; trt, mrt ->
// regularized), never the one that failed. MRT is not offered for TRT: on the 0.2 mm carotid vessel without its
// outlet sponge it diverges in the jet, earlier than TRT at the outlet, while regularized completes the cycle
// (docs/stability.md, Stability guard).
#include <sstream>
#include <string>

#include "hemo/lbm/collision.hpp"

namespace hemo {

struct DivergenceContext {
  lbm::CollisionKind collision = lbm::CollisionKind::TRT;
  double tau = 1;             // reference relaxation time (lattice units)
  double mach_estimate = 0;   // derived at the start from the peak velocity
  double mach = 0;            // measured at the failing check (0 when non-finite)
  std::string open_face;      // the open face next to which the trouble started ("" if none)
  bool open_face_sponge = false;  // that face already has a viscous sponge
  bool mach_limit_tripped = false;  // the guard stopped the run for mach > mach_limit alone
  double mach_limit = 0;            // run.mach_limit
  double dt_s = 0;                  // the run's time step
};

inline std::string more_stable_collision(lbm::CollisionKind collision) {
  switch (collision) {
    case lbm::CollisionKind::BGK: return "collision \"trt\" or \"regularized\"";
    case lbm::CollisionKind::TRT:
    case lbm::CollisionKind::MRT: return "collision \"regularized\"";
    case lbm::CollisionKind::Regularized: break;  // the most dissipative operator already
  }
  return "";
}

inline std::string divergence_advice(const DivergenceContext& c) {
  const std::string other = more_stable_collision(c.collision);
  const std::string op = other.empty() ? "" : ", or use " + other;
  const std::string low_tau = c.tau < 0.55 ? " (tau = " + std::to_string(c.tau) + " is close to 1/2)" : "";
  if (!c.open_face.empty()) {
    const std::string key = "boundaries." + c.open_face + ".sponge_length_m";
    return "backflow or a reflected wave at the open " + c.open_face + " face, next to which the trouble started" +
           low_tau + ". Advice: " +
           (c.open_face_sponge ? "lengthen " + key + " or raise its sponge_viscosity_factor"
                               : "add a viscous sponge in front of the face (" + key + ", e.g. 10% of the length)") +
           op + ", or refine dx_m.";
  }
  if (c.mach_limit_tripped && c.mach > 0 && c.dt_s > 0) {
    const double dt = c.dt_s * 0.8 * c.mach_limit / c.mach;
    std::string tau_note;
    if (c.tau > 0.5) {
      const double tau_new = 0.5 + (c.tau - 0.5) * dt / c.dt_s;
      tau_note = " (tau falls to " + std::to_string(tau_new) + (tau_new < 0.505 ? "; refine dx_m as well" : "") + ")";
    }
    return "the time step is too long for the jet (lattice Mach " + std::to_string(c.mach) + ", limit " +
           std::to_string(c.mach_limit) + "; Ma = |u| dt / (dx c_s)). Advice: lower lbm.dt_s to at most " +
           (std::ostringstream() << dt).str() + " s" + tau_note + ", or refine dx_m with dt_s in proportion.";
  }
  if (c.tau < 0.55)
    return "tau = " + std::to_string(c.tau) + " is close to 1/2 (viscosity too low for this grid). Advice: " +
           (other.empty() ? std::string("refine dx_m or raise tau.") : "use " + other + ", refine dx_m, or raise tau.");
  if (c.mach_estimate > 0.1 || c.mach > 0.3) {
    const double mach = c.mach > c.mach_estimate ? c.mach : c.mach_estimate;
    return "the lattice velocity is too high (Mach " + std::to_string(mach) +
           "). Advice: lower dt_s or refine dx_m, or lower the velocity.";
  }
  return "an under-resolved flow feature. Advice: refine dx_m, lower the time step" + op + ".";
}

}  // namespace hemo
