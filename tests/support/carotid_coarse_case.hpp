#pragma once
// The shipped carotid cases (cases/carotid_stenosis*.json, 0.1 mm image mask) rebuilt at 0.2 mm for ctest: the same
// vessel from the parametric generator (4 mm lumen, Gaussian plaque of 1.5 mm on each wall at x = 23.5 mm,
// sigma 2.5 mm: a 1 mm throat, 75% NASCET; cases/carotid_stenosis_parametric.json at dx 0.1 mm), dt doubled
// (acoustic scaling: the same lattice Mach number), no pictures; everything else as shipped.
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
