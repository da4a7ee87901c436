// The stability guard's advice (coupling/divergence_advice.hpp): the cause it names follows what the guard saw,
// and the operator it suggests is never the one that failed.
#include <catch2/catch.hpp>

#include <string>

#include "hemo/coupling/divergence_advice.hpp"

using hemo::DivergenceContext;
using hemo::divergence_advice;
using Catch::Contains;

TEST_CASE("Divergence advice: tau near 1/2 suggests a more stable operator than the one in use", "[unit][coupling]") {
  DivergenceContext c;
  c.tau = 0.502;
  c.collision = hemo::lbm::CollisionKind::BGK;
  CHECK_THAT(divergence_advice(c), Contains("close to 1/2") && Contains("\"trt\" or \"regularized\""));
  c.collision = hemo::lbm::CollisionKind::TRT;
  const std::string trt = divergence_advice(c);
  CHECK_THAT(trt, Contains("collision \"regularized\""));
  CHECK_THAT(trt, !Contains("\"trt\""));
  c.collision = hemo::lbm::CollisionKind::MRT;
  CHECK_THAT(divergence_advice(c), Contains("\"regularized\"") && !Contains("\"mrt\""));
  c.collision = hemo::lbm::CollisionKind::Regularized;
  const std::string reg = divergence_advice(c);
  CHECK_THAT(reg, Contains("refine dx_m") && !Contains("collision \""));
}

TEST_CASE("Divergence advice: trouble next to an open face points at the face and its sponge", "[unit][coupling]") {
  // The carotid case's outlet failure: TRT at tau = 0.502, the last passing check's fastest cell at the
  // Windkessel outlet.
  DivergenceContext c;
  c.collision = hemo::lbm::CollisionKind::TRT;
  c.tau = 0.502;
  c.open_face = "right";
  const std::string none = divergence_advice(c);
  CHECK_THAT(none, Contains("open right face") && Contains("add a viscous sponge") &&
                       Contains("boundaries.right.sponge_length_m") && Contains("collision \"regularized\""));
  c.open_face_sponge = true;
  CHECK_THAT(divergence_advice(c), Contains("lengthen boundaries.right.sponge_length_m") &&
                                       Contains("sponge_viscosity_factor"));
}

TEST_CASE("Divergence advice: Mach, else an under-resolved feature", "[unit][coupling]") {
  DivergenceContext c;
  c.collision = hemo::lbm::CollisionKind::TRT;
  c.tau = 0.8;
  c.mach = 0.35;
  CHECK_THAT(divergence_advice(c), Contains("lattice velocity is too high") && Contains("lower dt_s"));
  c.mach = 0.05;
  CHECK_THAT(divergence_advice(c), Contains("under-resolved") && Contains("collision \"regularized\""));
}

TEST_CASE("Divergence advice: a tripped Mach limit names the time step and the dt_s that fixes it", "[unit][coupling]") {
  // An 85% eccentric stenosis at the carotid's settings (TRT + Smagorinsky, dt 4 us, tau 0.504) stopped at lattice
  // Mach 0.307 above the limit 0.3: a more dissipative operator diverged sooner there, halving dt_s completed the
  // systole (jet 4.29 m/s, Mach 0.148). The advice is the dt_s that gives 0.8 of the limit: 4e-6 * 0.24 / 0.307.
  DivergenceContext c;
  c.collision = hemo::lbm::CollisionKind::TRT;
  c.tau = 0.504;
  c.mach = 0.307;
  c.mach_limit = 0.3;
  c.dt_s = 4e-6;
  c.mach_limit_tripped = true;
  const std::string advice = divergence_advice(c);
  CHECK_THAT(advice, Contains("time step is too long") && Contains("lower lbm.dt_s to at most 3.12704e-06 s"));
  CHECK_THAT(advice, !Contains("regularized") && !Contains("sponge"));
  CHECK_THAT(advice, Contains("tau falls to 0.503127"));  // 0.5 + 0.004 * 0.24 / 0.307
  c.mach_limit_tripped = false;  // the same numbers, the density band tripped: tau near 1/2 is the cause named
  CHECK_THAT(divergence_advice(c), Contains("close to 1/2") && Contains("regularized"));
  // Beside an open face a reflected wave speeds the flow there (the 0.2 mm carotid without its outlet sponge
  // tripped the Mach limit on the outlet column, and a sponge cured it: docs/stability.md): the face comes first.
  c.mach_limit_tripped = true;
  c.open_face = "right";
  CHECK_THAT(divergence_advice(c), Contains("open right face") && Contains("sponge") && !Contains("lbm.dt_s"));
}
