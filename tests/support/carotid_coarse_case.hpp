#pragma once
// The shipped carotid cases (cases/carotid_stenosis*.json, 0.1 mm image mask) rebuilt at 0.2 mm for ctest: the same
// vessel from the parametric generator (4 mm lumen, Gaussian plaque of 1.5 mm on each wall at x = 23.5 mm,
// sigma 2.5 mm: a 1 mm throat, 75% NASCET; cases/carotid_stenosis_parametric.json at dx 0.1 mm), dt doubled
// (acoustic scaling: the same lattice Mach number), no pictures; everything else as shipped, including the
// viscous sponge in front of the outlet.
//
// The sponge (lbm/sponge.hpp, shipped with the carotid cases): 5 mm (25 cells here) in front of the Windkessel
// face, the viscosity rising smoothly to 10 x the reference there. At 0.2 mm with dt doubled, nu_lb = nu dt / dx^2
// halves, so tau = 1/2 + 3 nu_lb = 0.50198 (0.50396 at 0.1 mm), and the jet's vortices reach the
// Zou-He/Windkessel nodes with backflow (u_x down to -2.8 m/s at an outlet node before a blow-up). Without the
// layer the coarse case is marginal: a last-digit change of the input (inlet amplitude 0.35 -> 0.3499999,
// Smagorinsky C 0.1 -> 0.0999999) or of the kernel's rounding makes it diverge at the outlet column a third into
// the cycle (Mach > 0.3 or NaN), and the round-off difference of two builds grows there by ~1e5 per 2500 steps
// from t = 0.06 s. With the layer the outlet nodes relax at tau ~ 0.52 (0.2 mm) and that growth is gone (the
// difference stays ~1e-13 at the outlet; what remains is the jet's own unsteadiness). The layer starts 21.5 mm
// downstream of the throat (x = 45 mm), beyond everything the checks read (the jet and the pressure drop up to
// 4 diameters downstream, x = 39.5 mm); its flow is not meant to be read.
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace hemo::test {

inline nlohmann::json coarse_carotid_case(const std::string& file) {
  std::ifstream in(std::string(HEMO_SOURCE_DIR) + "/cases/" + file);
  nlohmann::json c = nlohmann::json::parse(in);
  c["geometry"] = {{"type", "stenosis"},   {"length_m", 0.05},          {"height_m", 0.012},
                   {"dx_m", 2e-4},         {"lumen_diameter_m", 0.004}, {"severity_percent", 75},
                   {"centre_x_m", 0.0235}, {"sigma_m", 0.0025}};
  c["lbm"]["dt_s"] = 8e-6;
  c["output"] = {{"png", nlohmann::json::array()}, {"xdmf", false}};
  return c;
}

// The hybrid case's `sph` block (cases/carotid_stenosis_calibrated.json; the study-RCR case runs without SPH).
inline nlohmann::json shipped_sph_block() {
  std::ifstream in(std::string(HEMO_SOURCE_DIR) + "/cases/carotid_stenosis_calibrated.json");
  return nlohmann::json::parse(in).at("sph");
}

}  // namespace hemo::test
