// Two-way compliant walls (the compliant_wall block): the LBM pressure loads the wall particles and their
// displacement moves the lattice's walls every step.
//  - Steady flow through a compliant channel against lubrication theory (tests/support/compliant_channel.hpp:
//    the reference, the setup and the stations). Asserted: the end is steady (flux change < 1e-3 over the last
//    20% of the run), the load is in the range the reference is meant for (beta p1 in [0.1, 0.2]), the flux
//    matches the lubrication flux at the measured pressures within 2%, and it exceeds the rigid flux at those
//    pressures by the predicted amount within 10% of that amount. Measured (docs/compliance.md): -1.1% and
//    +24.3% against +25.7%.
//  - Rigid limit: as the distensibility falls tenfold twice, the pressure at x1 converges to the rigid run's (the
//    gap falls at least fivefold per decade), and with the walls held fixed (hold_fixed) the fields equal the rigid
//    run's bit for bit.
//  - Walls that would close the lumen, or leave the band, stop the run as diverged with a diagnosis naming where.
//  - A checkpoint of walls that moved (even only their links, in place) is refused in one line.
//  - Mass: the lattice's mass after the run is its initial mass plus what the openings, the uncovered and covered
//    cells and the wall links exchanged (tests/support/mass_ledger.hpp), to 1e-6 of the throughput.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

#include "compliant_channel.hpp"

namespace cc = compliant_channel;

TEST_CASE("a compliant channel carries the lubrication flux of its pressures", "[compliance]") {
  const double distensibility = 0.075;  // 1/Pa: beta p ~ 0.1 at the 1.5 Pa the flow needs at x1
  const auto r = cc::run(distensibility, 1);
  const double q = r.a.flux_m2_s, excess = q / r.rigid_flux - 1, predicted = r.lubrication_flux / r.rigid_flux - 1;
  std::printf("compliant channel: beta p1 = %.4f, q / q_lub - 1 = %.3e, q / q_rigid - 1 = %.4f (predicted %.4f), "
              "xi_max = %.4f mm, %ld lumen updates, %ld link moves, mass ledger %.1e of the throughput, %.2f s\n",
              distensibility * r.a.pressure_Pa, q / r.lubrication_flux - 1, excess, predicted, r.walls.xi_max_m * 1e3,
              r.walls.updates, r.walls.link_moves, r.ledger, r.seconds);
  CHECK(r.flux_change < 1e-3);
  CHECK(distensibility * r.a.pressure_Pa >= 0.1);
  CHECK(distensibility * r.a.pressure_Pa <= 0.2);
  CHECK(std::abs(q / r.lubrication_flux - 1) < 0.02);
  CHECK(excess == Approx(predicted).epsilon(0.10));
  CHECK(r.walls.updates > 0);
  CHECK(r.walls.failure.empty());
  CHECK(std::abs(r.ledger) < 1e-6);
}

TEST_CASE("stiffening walls converge to the rigid channel, and held walls are the rigid run bit for bit", "[compliance]") {
  const auto rigid = cc::run(0, 1);
  double gap_before = 0;
  for (double distensibility : {0.075, 0.0075, 0.00075}) {
    const auto r = cc::run(distensibility, 1);
    const double gap = std::abs(r.a.pressure_Pa - rigid.a.pressure_Pa) / rigid.a.pressure_Pa;
    std::printf("rigid limit: D_s = %g 1/Pa: p1 gap to the rigid run %.3e\n", distensibility, gap);
    if (gap_before > 0) CHECK(gap < gap_before / 5);
    gap_before = gap;
  }
  nlohmann::json held = cc::case_json(0.075, 1), plain = cc::case_json(0, 1);
  held["compliant_wall"]["hold_fixed"] = true;
  held["run"] = plain["run"] = {{"steps", 2000}};
  hemo::Simulation a(hemo::io::read_case(held, "held.json")), b(hemo::io::read_case(plain, "rigid.json"));
  for (int n = 0; n < 2000; ++n) a.step(), b.step();
  CHECK(a.velocity() == b.velocity());
  CHECK(a.pressure() == b.pressure());
  REQUIRE(a.coupler().compliant_wall() != nullptr);
  CHECK(a.coupler().compliant_wall()->xi_max_m == 0.0);
}

TEST_CASE("a lattice that diverges beside compliant walls says what the walls had done", "[compliance]") {
  // A density band far narrower than the flow needs (its pressure drop is a lattice density change of ~5e-3) makes
  // the guard stop the run at its first check; the walls have moved by then.
  nlohmann::json c = cc::case_json(0.075, 1);
  c["run"] = {{"steps", 500}, {"density_band", 1e-5}, {"check_interval_steps", 500}};
  hemo::Simulation sim(hemo::io::read_case(c, "mach.json"));
  for (int n = 0; n < 500; ++n) sim.step();
  const std::string message = sim.check_health();
  INFO(message);
  CHECK(message.find("lattice density left the band") != std::string::npos);
  CHECK(message.find(". The compliant walls had moved by 0 to 0.") != std::string::npos);
  CHECK(message.find("compliant_wall.distensibility_1_Pa") != std::string::npos);
}

TEST_CASE("walls that close the lumen or leave their band stop the run with where", "[compliance]") {
  // An unloaded pressure 20 Pa above the flow's: the walls are pushed inward by up to 20 / K0 = 1.5 mm.
  const auto diagnosis = [](double band_m) {
    nlohmann::json c = cc::case_json(0.075, 1);
    c["compliant_wall"]["unloaded_pressure_Pa"] = 20.0;
    c["compliant_wall"]["band_m"] = band_m;
    c["run"] = {{"steps", 6000}};
    hemo::Simulation sim(hemo::io::read_case(c, "closing.json"));
    std::string message;
    while (message.empty() && sim.steps_done() < 6000) {
      sim.step();
      if (sim.steps_done() % 100 == 0) message = sim.check_health();
    }
    return message;
  };
  // A band of 1.5 mm holds the 0.9 h = 0.9 mm that closes the 2 mm lumen.
  const std::string closing = diagnosis(1.5e-3);
  INFO(closing);
  CHECK(closing.find("diverged at step") == 0);
  CHECK(closing.find("the walls close the lumen at (") != std::string::npos);
  // A band of 0.78 mm (W / 4 + 2 sqrt(2) dx) is left first.
  const std::string leaving = diagnosis(0.78e-3);
  INFO(leaving);
  CHECK(leaving.find("beyond the band") != std::string::npos);
  CHECK(leaving.find("compliant_wall.band_m") != std::string::npos);
}

TEST_CASE("a checkpoint of compliant walls that moved their links in place is refused, in one line", "[compliance]") {
  // The walls move from the first step, by less than a cell, so the lattice only moves its links in place (no lumen
  // update yet): a restart from the rest geometry would lose that motion.
  nlohmann::json c = cc::case_json(0.075, 1);
  c["run"] = {{"steps", 20}};
  hemo::Simulation moved(hemo::io::read_case(c, "moved.json"));
  for (int n = 0; n < 20; ++n) moved.step();
  REQUIRE(moved.coupler().compliant_wall()->link_moves > 0);
  REQUIRE(moved.coupler().compliant_wall()->updates == 0);
  const auto path = (std::filesystem::temp_directory_path() / "hemo_test_moved_links.h5").string();
  moved.write_checkpoint(path);
  hemo::Simulation fresh(hemo::io::read_case(c, "moved.json"));
  try {
    fresh.restore_checkpoint(path);
    FAIL("restored a checkpoint of walls that had moved");
  } catch (const hemo::io::CaseError& e) {
    const std::string what = e.what();
    CHECK(what.find("the walls moved") != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }
  CHECK(fresh.steps_done() == 0);
  std::filesystem::remove(path);
}
