// Start-up warnings (coupling/derived.cpp) that carry a measured limit of an operator.
// Reference: the carotid vessel at 0.1 mm with blood (README, "The operator changes the jet"): at tau = 0.501-0.504
// the regularized operator's jet moved with dt (3.36, 2.91, 2.83 m/s at 4, 2, 1 us; TRT 2.38, 2.35, 2.34) and its
// velocity inlet grew spurious speeds under reversing inflow; at tau = 0.528 (laminar) it agreed with TRT.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "hemo/coupling/simulation.hpp"
#include "hemo/io/case_reader.hpp"

namespace {

std::vector<std::string> warnings_for(const std::string& collision, double tau) {
  const auto j = nlohmann::json::parse(R"({
    "name": "w",
    "geometry": {"type": "channel", "length_m": 2e-3, "width_m": 1e-3, "dx_m": 1e-4},
    "fluid": {"density_kg_m3": 1060, "viscosity": {"model": "newtonian", "mu_Pa_s": 0.0035}},
    "run": {"steps": 10}
  })");
  auto c = j;
  c["lbm"] = {{"collision", collision}, {"tau", tau}};
  hemo::Simulation sim(hemo::io::read_case(c, "w.json"));
  return sim.parameters().warnings;
}

bool mentions_regularized_limit(const std::vector<std::string>& w) {
  return std::any_of(w.begin(), w.end(), [](const std::string& s) {
    return s.find("collision \"regularized\"") != std::string::npos && s.find("prefer \"trt\"") != std::string::npos;
  });
}

}  // namespace

TEST_CASE("Start-up warning: the regularized operator at tau below 0.51 points to TRT", "[unit][coupling]") {
  CHECK(mentions_regularized_limit(warnings_for("regularized", 0.504)));
  CHECK_FALSE(mentions_regularized_limit(warnings_for("regularized", 0.528)));
  CHECK_FALSE(mentions_regularized_limit(warnings_for("trt", 0.504)));
}
