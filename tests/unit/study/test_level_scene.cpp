// The scenes of a refinement study (apps/study/level_scene.hpp): dx halved per level with diffusive (tau fixed,
// dt ~ dx^2) or acoustic (dt / dx fixed) scaling (Krueger T. et al. 2017, "The Lattice Boltzmann Method",
// Springer, sec. 7.3.2), run lengths scaled by the time-step ratio, image masks refused, variants parsed.
// The end-to-end check uses the body-force Poiseuille flow u(y) = g y (W - y) / (2 nu), for which BGK with halfway
// bounce-back at fixed tau is second order in dx (He X., Zou Q., Luo L.-S., Dembo M. 1997, J. Stat. Phys.
// 87:115-136: the slip error is c(tau) dx^2).
#include <catch2/catch.hpp>

#include <cmath>

#include "../../../apps/study/convergence.hpp"
#include "../../../apps/study/level_scene.hpp"
#include "hemo/coupling/simulation.hpp"
#include "hemo/lbm/units.hpp"

using namespace hemo::study;
using Catch::Matchers::Contains;

namespace {

// cases/poiseuille.json built in code: 32 cells across a 1 mm channel, tau = 0.8, g = 0.2642 m/s^2.
hemo::Scene poiseuille(hemo::lbm::CollisionKind collision) {
  hemo::Scene s;
  s.name = "poiseuille";
  s.geometry.type = hemo::GeometryType::Channel;
  s.geometry.length_m = 2.5e-4;
  s.geometry.width_m = 1e-3;
  s.geometry.dx_m = 3.125e-5;
  s.fluid.density_kg_m3 = 1060;
  s.fluid.viscosity = hemo::rheology::Newtonian({0.0035});
  s.fluid.reference_viscosity_Pa_s = 0.0035;
  s.lbm.collision = collision;
  s.lbm.tau = 0.8;
  s.body_acceleration_m_s2 = {0.2642, 0.0};
  s.faces[int(hemo::Face::Left)].type = s.faces[int(hemo::Face::Right)].type = hemo::FaceSpec::Type::Periodic;
  s.run.duration_s = 1.5;
  s.run.steady_tolerance = 1e-12;
  s.run.check_interval_steps = 500;
  s.validation.reference = hemo::ValidationReference::Poiseuille;
  return s;
}

}  // namespace

TEST_CASE("Diffusive scaling keeps tau and divides dt by 4 per level, and steps and intervals follow dt",
          "[unit][study]") {
  hemo::Scene s = poiseuille(hemo::lbm::CollisionKind::TRT);
  s.run.duration_s.reset();
  s.run.steps = 1000;
  const BaseLattice b = base_lattice(s);
  const double nu = 0.0035 / 1060;
  CHECK(b.dt_s == Approx(0.3 / 3.0 * 3.125e-5 * 3.125e-5 / nu).epsilon(1e-14));  // (tau - 1/2) c_s^2 dx^2 / nu
  const hemo::Scene f = scene_for_level(s, 1, TimeScaling::diffusive);
  CHECK(f.geometry.dx_m == 3.125e-5 / 2);
  REQUIRE(f.lbm.tau);
  CHECK(*f.lbm.tau == 0.8);
  CHECK_FALSE(f.lbm.dt_s);
  CHECK(*f.run.steps == 4000);                // the same physical duration: 4x the steps of dt / 4
  CHECK(f.run.check_interval_steps == 2000);  // the steady check over the same physical interval
  CHECK(level_lattice(b, 1, TimeScaling::diffusive).dt_s == Approx(b.dt_s / 4).epsilon(1e-15));
  const hemo::Scene c = scene_for_level(s, -2, TimeScaling::diffusive);  // 8 cells across
  CHECK(c.geometry.dx_m == 1.25e-4);
  CHECK(*c.run.steps == 63);  // 1000 / 16 rounded
}

TEST_CASE("Acoustic scaling keeps dt/dx: tau - 1/2 doubles per halving, as the unit converter says",
          "[unit][study]") {
  const hemo::Scene s = poiseuille(hemo::lbm::CollisionKind::TRT);
  const BaseLattice b = base_lattice(s);
  for (int k : {-2, -1, 1, 2}) {
    const hemo::Scene l = scene_for_level(s, k, TimeScaling::acoustic);
    REQUIRE(l.lbm.dt_s);
    CHECK_FALSE(l.lbm.tau);
    CHECK(*l.lbm.dt_s / l.geometry.dx_m == Approx(b.dt_s / b.dx_m).epsilon(1e-14));
    // Cross-check with the library's converter: tau = 1/2 + nu dt / (c_s^2 dx^2).
    const auto u = hemo::lbm::UnitConverter::from_dt(l.geometry.dx_m, *l.lbm.dt_s, 1060, 0.0035 / 1060);
    CHECK(u.tau() - 0.5 == Approx(0.3 * std::ldexp(1.0, k)).epsilon(1e-12));
    CHECK(level_lattice(b, k, TimeScaling::acoustic).tau == Approx(u.tau()).epsilon(1e-12));
  }
}

TEST_CASE("Refusals: image masks cannot be refined, lengths must stay whole cells", "[unit][study]") {
  hemo::Scene s = poiseuille(hemo::lbm::CollisionKind::TRT);
  s.geometry.type = hemo::GeometryType::Image;
  CHECK_NOTHROW(scene_for_level(s, 0, TimeScaling::diffusive));
  CHECK_THROWS_WITH(scene_for_level(s, 1, TimeScaling::diffusive), Contains("cannot be refined"));
  s.geometry.type = hemo::GeometryType::Channel;
  // length 2.5e-4 m = 8 cells at the case's dx: 4 coarsenings give half a cell.
  CHECK_NOTHROW(scene_for_level(s, -3, TimeScaling::diffusive));
  CHECK_THROWS_WITH(scene_for_level(s, -4, TimeScaling::diffusive), Contains("not a whole number of cells"));
  CHECK_THROWS_WITH(parse_scaling("viscous"), Contains("diffusive or acoustic"));
}

TEST_CASE("Variants: one key at a time, values checked", "[unit][study]") {
  const auto v = parse_variants("collision=bgk,trt;walls=halfway,bouzidi;precision=float");
  REQUIRE(v.size() == 5);
  CHECK(v[0].label() == "collision=bgk");
  CHECK(v[3].label() == "walls=bouzidi");
  CHECK(v[4].label() == "precision=float");
  hemo::Scene s = poiseuille(hemo::lbm::CollisionKind::TRT);
  CHECK(variant_is_case_value(s, v[1]));
  CHECK_FALSE(variant_is_case_value(s, v[0]));
  apply_variant(s, v[0]);
  CHECK(s.lbm.collision == hemo::lbm::CollisionKind::BGK);
  apply_variant(s, {"Lambda", "0.25"});
  CHECK(s.lbm.Lambda == 0.25);
  CHECK_THROWS_WITH(apply_variant(s, {"collision", "lbgk"}), Contains("bgk|trt|regularized|mrt"));
  CHECK_THROWS_WITH(apply_variant(s, {"tau_wall", "1"}), Contains("unknown key \"tau_wall\""));
  CHECK_THROWS_WITH(apply_variant(s, {"Lambda", "x"}), Contains("Lambda must be a number"));
  CHECK_THROWS_WITH(parse_variants("collision"), Contains("key=value"));
  CHECK_THROWS_WITH(parse_variants("collision=bgk,,trt"), Contains("empty value"));
}

TEST_CASE("Refined Poiseuille scenes: BGK second order with diffusive scaling, TRT exact", "[unit][study]") {
  // 8, 16, 32 cells across (refinements -2, -1, 0), each run to steady state (1.5 s = 5 diffusive times W^2 / nu).
  std::vector<double> bgk, trt;
  for (int k : {-2, -1, 0}) {
    hemo::RunOptions opt;
    opt.quiet = true;
    opt.write_outputs = false;
    opt.threads = 1;
    for (auto [errors, collision] : {std::pair{&bgk, hemo::lbm::CollisionKind::BGK}, std::pair{&trt, hemo::lbm::CollisionKind::TRT}}) {
      const auto r = hemo::run(scene_for_level(poiseuille(collision), k, TimeScaling::diffusive), opt);
      REQUIRE(r.status == "completed");
      errors->push_back(r.summary["validation"]["l2_error"].get<double>());
    }
  }
  // He et al. 1997: the BGK error is c(tau) dx^2 exactly at fixed tau; 1.9 is the suite's criterion for "second
  // order" (the discrete L2 norm of the parabola adds an O(dx^2) relative change to the ratio).
  CHECK(order_from_errors(bgk[0], bgk[1]) > 1.9);
  CHECK(order_from_errors(bgk[1], bgk[2]) > 1.9);
  CHECK(order_from_errors(bgk[1], bgk[2]) < 2.1);
  // TRT with Lambda = 3/16 is exact for Poiseuille flow: round-off on every grid, no order.
  for (double e : trt) CHECK(e < 1e-10);
  CHECK(std::isnan(order_from_errors(trt[1], trt[2], 2.0, 1e-9)));
}
