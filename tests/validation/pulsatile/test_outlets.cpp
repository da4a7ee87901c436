// Windkessel outlets in a run: reversing flow through an RCR outlet, the calibrated RCR reaching its target mean
// pressure, and a bifurcation with one Windkessel per daughter.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "hemo/coupling/simulation.hpp"
#include "hemo/physical_constants.hpp"
#include "pulsatile_channel.hpp"

using hemo::FaceSpec;

namespace {

constexpr double mmHg = hemo::units::mmHg_Pa;

struct CycleMeans {
  double q_in = 0, q_out = 0, p_out = 0, q_in_min = 1e300, q_out_min = 1e300;
};

CycleMeans last_cycle(hemo::Simulation& sim, int cycles, double period) {
  const long per = long(std::round(period / sim.parameters().dt_s));
  for (long k = 0; k < (cycles - 1) * per; ++k) sim.step();
  CycleMeans m;
  for (long k = 0; k < per; ++k) {
    sim.step();
    const auto o = sim.openings();
    m.q_in += -o[0].flow_m3_s / per;
    m.q_out += o[1].flow_m3_s / per;
    m.p_out += o[1].pressure_Pa / per;
    m.q_in_min = std::min(m.q_in_min, -o[0].flow_m3_s);
    m.q_out_min = std::min(m.q_out_min, o[1].flow_m3_s);
  }
  return m;
}

}  // namespace

TEST_CASE("Reversing inflow (A > U) passes backwards through an RCR outlet without breaking it",
          "[validation][pulsatile][windkessel]") {
  // u(t) = 0.05 + 0.1 sin(2 pi 2 t): the flow reverses for a third of each cycle, at the inlet and (after the
  // compliance) at the outlet. Mass conservation over the last cycle: mean in = mean out within 0.5% of the
  // flow amplitude (the mean itself is small).
  auto sc = channel_with_rcr(0.05, 0.1, 2.0);
  hemo::Simulation sim(sc);
  const auto m = last_cycle(sim, 4, 0.5);
  const double amplitude = 0.1 * 2e-3 * (M_PI * 2e-3 / 4);
  INFO("inflow mean " << m.q_in << ", outflow mean " << m.q_out << ", min in " << m.q_in_min << ", min out "
                      << m.q_out_min);
  CHECK(sim.check_health().empty());
  CHECK(m.q_in_min < 0);   // the inlet flow reverses
  CHECK(m.q_out_min < 0);  // backflow through the Windkessel outlet
  CHECK(std::abs(m.q_out - m.q_in) < 0.005 * amplitude);
}

TEST_CASE("A calibrated RCR outlet reaches its target mean pressure", "[validation][pulsatile][windkessel]") {
  // calibrate: R_total = (P_mean - P_d) / Q_mean with Q_mean the inlet's mean flow, so in the periodic state the
  // cycle-mean outlet pressure is P_d + R_total Q_mean = P_mean (the RCR's mean impedance is R_p + R_d).
  // Tolerance 1%: the remaining transient after 6 cycles (R_d C from the pulse-pressure fit) and the lattice's
  // compressibility. The pressure swing must stay small against rho c_s^2 = rho (dx/dt)^2 / 3: at dt = 1e-5 s that
  // is 265 mmHg, so the +-1.5 mmHg pulse is a 0.6% lattice density change (at dt = 4e-5 s it would be 9%, and the
  // mass flux would no longer measure the volume flow: the mean pressure came out 3% high there).
  auto sc = channel_with_rcr(0.1, 0.05, 2.0, 1e-5);
  hemo::WindkesselSpec::Calibration cal;
  cal.mean_pressure_Pa = 8 * mmHg;
  cal.pulse_pressure_Pa = 3 * mmHg;
  sc.faces[1].windkessels[0].calibration = cal;
  sc.faces[1].windkessels[0].initial_pressure_Pa = 8 * mmHg;
  hemo::Simulation sim(sc);
  const auto m = last_cycle(sim, 6, 0.5);
  INFO("mean outlet pressure " << m.p_out / mmHg << " mmHg");
  CHECK(m.p_out == Approx(8 * mmHg).epsilon(0.01));
}

TEST_CASE("A bifurcation has one Windkessel per daughter and conserves the flow", "[validation][pulsatile][windkessel]") {
  // Two openings on the right face, bottom to top, each with its own RCR (the upper one twice as resistive).
  // Steady inflow: the outflows must add up to the inflow within 0.5%, and the less resistive daughter carries more.
  hemo::Scene sc;
  sc.name = "bifurcation";
  sc.geometry.type = hemo::GeometryType::Bifurcation;
  sc.geometry.dx_m = 1e-4;
  sc.geometry.length_m = sc.geometry.bifurcation.length_m = 2e-2;
  sc.geometry.width_m = sc.geometry.bifurcation.height_m = 1.2e-2;
  sc.geometry.bifurcation.parent_width_m = 3e-3;
  sc.geometry.bifurcation.upper_daughter_width_m = 2e-3;
  sc.geometry.bifurcation.lower_daughter_width_m = 2e-3;
  sc.geometry.bifurcation.branch_angle_deg = 15;
  sc.geometry.bifurcation.bifurcation_x_m = 8e-3;
  sc.fluid.viscosity = hemo::rheology::Newtonian({0.0035});
  sc.fluid.reference_viscosity_Pa_s = 0.0035;
  sc.lbm.collision = hemo::lbm::CollisionKind::TRT;
  sc.lbm.dt_s = 4e-5;
  FaceSpec in;
  in.type = FaceSpec::Type::VelocityInlet;
  in.waveform = hemo::inflow::MeanVelocityWaveform(hemo::inflow::Constant{0.05}, hemo::inflow::CosineRamp{0.02});
  in.mean_velocity_m_s = in.peak_velocity_m_s = 0.05;
  FaceSpec out;
  out.type = FaceSpec::Type::Windkessel;
  hemo::WindkesselSpec lower, upper;
  lower.parameters = {2e8, 1e-11, 2e8, 0.0};
  upper.parameters = {4e8, 1e-11, 4e8, 0.0};
  // One depth for the planar model: the 1 mm the daughters' Windkessels give, or by default pi W / 4 of the
  // parent's inlet (W = 3 mm); every opening, the inlet's too, converts its flux with it.
  const bool given = GENERATE(true, false);
  const double depth = given ? 1e-3 : std::numbers::pi * 3e-3 / 4;
  INFO("depth " << (given ? "given" : "default") << " " << depth << " m");
  if (given) lower.depth_m = upper.depth_m = 1e-3;
  out.windkessels = {lower, upper};
  sc.faces[0] = in;
  sc.faces[1] = out;
  sc.faces[2].type = sc.faces[3].type = FaceSpec::Type::Wall;
  hemo::Simulation sim(sc);
  REQUIRE(sim.openings().size() == 3);
  for (int k = 0; k < 15000; ++k) sim.step();  // 0.6 s: many R_d C = 4 ms and viscous times of the daughters
  REQUIRE(sim.check_health().empty());
  const auto o = sim.openings();
  const double q_in = -o[0].flow_m3_s, q_low = o[1].flow_m3_s, q_up = o[2].flow_m3_s;
  INFO("inflow " << q_in << ", lower " << q_low << ", upper " << q_up);
  for (const auto& opening : o) CHECK(opening.depth_m == Approx(depth).epsilon(1e-12));
  CHECK(std::abs(q_low + q_up - q_in) / q_in < 0.005);
  CHECK(q_low > q_up);
}
