// The case-file table (coupling/case_keys.hpp) against the reader: the reader writes no key that is not in the
// table and reaches every key the table lists; a key left out takes the table's default (set explicitly to that
// default, the case reads the same); and the README's case-format table is the rendered one. Reference: the table
// itself, exact (defaults are compared as JSON values).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <unistd.h>

#include "hemo/coupling/case_keys.hpp"
#include "hemo/io/case_reader.hpp"

namespace {

namespace fs = std::filesystem;
using hemo::keys::KeyRow;
using nlohmann::json;

// A directory with the files the cases name: an image mask (not decoded by the reader) and a waveform table.
struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("hemo_case_keys_" + std::to_string(::getpid()));
  Scratch() {
    fs::create_directories(dir);
    std::ofstream(dir / "mask.png") << "decoded by the geometry builder, not by the reader";
    std::ofstream(dir / "q.csv") << "time_s, u\n0, 0.01\n0.5, 0.02\n0.9, 0.01\n";
  }
  ~Scratch() { fs::remove_all(dir); }
  std::string case_file() const { return (dir / "case.json").string(); }
};

// Cases that together reach every key of the reader, leaving out as many keys as they can (so that their defaults
// are checked). Keys that exclude each other (stiffness or distensibility, preset or model) are left out of all.
std::vector<json> reaching_cases() {
  std::vector<json> c;
  c.push_back(json::parse(R"({"name": "channel_2d", "fluid": {"viscosity": {"mu_Pa_s": 0.0035}},
    "geometry": {"type": "channel", "length_m": 1e-3, "width_m": 1e-3, "dx_m": 1e-4},
    "lbm": {"tau": 0.8}, "run": {"steps": 10}})"));
  c.push_back(json::parse(R"({"name": "channel_3d", "fluid": {"viscosity": {"model": "newtonian", "mu_Pa_s": 0.0035}},
    "geometry": {"type": "channel", "length_m": 1e-3, "width_m": 1e-3, "depth_m": 5e-4, "dx_m": 1e-4},
    "lbm": {"tau": 0.8}, "run": {"steps": 10}, "body_force": {"acceleration_m_s2": [0.2, 0, 0]},
    "validation": {"reference": "poiseuille"}})"));
  c.push_back(json::parse(R"({"name": "box_couette", "fluid": {"viscosity": {"mu_Pa_s": 0.0035}},
    "geometry": {"type": "box", "length_m": 1e-3, "width_m": 1e-3, "dx_m": 1e-4},
    "lbm": {"dt_s": 1e-4}, "run": {"duration_s": 0.01},
    "boundaries": {"left": {"type": "periodic"}, "right": {"type": "periodic"}, "bottom": {"type": "moving_wall"},
                   "top": {"type": "moving_wall", "velocity_m_s": [0.001, 0]}},
    "validation": {"reference": "couette"}})"));
  c.push_back(json::parse(R"({"name": "stenosis_mach_target",
    "geometry": {"type": "stenosis", "length_m": 4e-3, "height_m": 2e-3, "dx_m": 1e-4, "lumen_diameter_m": 1.6e-3,
                 "severity_percent": 50, "sigma_m": 3e-4},
    "fluid": {"viscosity": {"mu_Pa_s": 0.0035}}, "lbm": {"mach_target": 0.05}, "run": {"steps": 10},
    "boundaries": {"left": {"type": "velocity_inlet", "mean_velocity_m_s": 0.1}, "right": {"type": "pressure_outlet"}}})"));
  c.push_back(json::parse(R"({"name": "stenosis_sph",
    "geometry": {"type": "stenosis", "length_m": 4e-3, "height_m": 2e-3, "dx_m": 1e-4, "lumen_diameter_m": 1.6e-3,
                 "severity_percent": 50, "sigma_m": 3e-4},
    "fluid": {"viscosity": {"model": "carreau_yasuda", "mu0_Pa_s": 0.056, "mu_inf_Pa_s": 0.0035, "lambda_s": 3.313,
                            "n": 0.3568, "a": 2}},
    "lbm": {"tau": 0.8}, "run": {"cycles": 1},
    "boundaries": {"left": {"type": "velocity_inlet",
                            "waveform": {"type": "sinusoid", "mean_m_s": 0.01, "amplitude_m_s": 0.002, "frequency_Hz": 1}},
                   "right": {"type": "pressure_outlet", "sponge_length_m": 5e-4}},
    "sph": {}, "output": {"png": ["velocity", "wss"]}})"));
  c.push_back(json::parse(R"({"name": "stenosis_sph_walls",
    "geometry": {"type": "stenosis", "length_m": 4e-3, "height_m": 2e-3, "dx_m": 1e-4, "lumen_diameter_m": 1.6e-3,
                 "severity_percent": 50, "sigma_m": 3e-4},
    "fluid": {"viscosity": {"mu_Pa_s": 0.0035}}, "lbm": {"tau": 0.8, "walls": "bouzidi"}, "run": {"steps": 10},
    "boundaries": {"left": {"type": "velocity_inlet", "mean_velocity_m_s": 0.01}, "right": {"type": "pressure_outlet"}},
    "sph": {}, "compliant_wall": {"load": "sph_fluid"}})"));
  c.push_back(json::parse(R"({"name": "image_rcr",
    "geometry": {"type": "image", "file": "mask.png", "dx_m": 1e-4},
    "fluid": {"viscosity": {"model": "power_law", "K_Pa_sn": 0.0035, "n": 0.8}},
    "lbm": {"tau": 0.8}, "run": {"steps": 10},
    "boundaries": {"left": {"type": "velocity_inlet",
                            "waveform": {"type": "zhong", "mean_m_s": 0.005, "period_s": 0.9}},
                   "right": {"type": "windkessel", "R_p_Pa_s_m3": 1e8, "C_m3_Pa": 1e-10, "R_d_Pa_s_m3": 1e9}},
    "sph": {"wall_law": "exponential", "stiffening_length_m": 1e-4, "wall_reference_pressure_Pa": 100,
            "background_pressure_Pa": 500, "clamped_end_m": 2e-4}})"));
  c.push_back(json::parse(R"({"name": "cylinder_rc",
    "geometry": {"type": "cylinder", "dx_m": 0.01},
    "fluid": {"viscosity": {"model": "casson", "tau_y_Pa": 0.004, "mu_p_Pa_s": 0.0035}},
    "lbm": {"dt_s": 1e-3, "walls": "bouzidi"}, "run": {"duration_s": 0.1},
    "boundaries": {"left": {"type": "velocity_inlet",
                            "waveform": {"type": "zhong", "peak_m_s": 0.3, "period_s": 0.9}},
                   "right": {"type": "windkessel", "model": "rc", "initial_pressure_mmHg": 10,
                             "calibrate": {"mean_pressure_mmHg": 90, "pulse_pressure_mmHg": 40}}},
    "validation": {"reference": "dfg_2d1"}, "reference": {"velocity_m_s": 0.2}})"));
  c.push_back(json::parse(R"({"name": "bifurcation_outlets",
    "geometry": {"type": "bifurcation", "length_m": 4e-3, "height_m": 3e-3, "dx_m": 1e-4, "parent_width_m": 1e-3,
                 "upper_daughter_width_m": 7e-4, "lower_daughter_width_m": 7e-4, "branch_angle_deg": 60,
                 "bifurcation_x_m": 1.5e-3},
    "fluid": {"viscosity": {"model": "carreau", "mu0_Pa_s": 0.056, "mu_inf_Pa_s": 0.0035, "lambda_s": 3.313,
                            "n": 0.3568}},
    "lbm": {"tau": 0.8}, "run": {"steps": 10},
    "boundaries": {"left": {"type": "velocity_inlet", "waveform": {"type": "table", "file": "q.csv", "period_s": 1}},
                   "right": {"type": "windkessel", "outlets": [
                     {"calibrate": {"mean_pressure_mmHg": 90, "pulse_pressure_mmHg": 40}},
                     {"model": "rc", "R_Pa_s_m3": 1e9, "C_m3_Pa": 1e-10}]}}})"));
  c.push_back(json::parse(R"({"name": "channel_preset",
    "geometry": {"type": "channel", "length_m": 1e-3, "width_m": 1e-3, "dx_m": 1e-4},
    "fluid": {"viscosity": {"preset": "carreau_yasuda_boyd_2007"}},
    "lbm": {"tau": 0.8}, "run": {"steps": 10, "initial": "inlet_profile"},
    "body_force": {"oscillation_frequency_Hz": 2},
    "boundaries": {"left": {"type": "velocity_inlet", "mean_velocity_m_s": 0.01},
                   "right": {"type": "pressure_outlet", "pressure_Pa": 0}},
    "output": {"directory": "out/elsewhere"}})"));
  c.push_back(json::parse(R"({"name": "stenosis_compliant",
    "geometry": {"type": "stenosis", "length_m": 0.01, "height_m": 3e-3, "dx_m": 1e-4, "lumen_diameter_m": 2e-3,
                 "severity_percent": 50, "sigma_m": 1e-3},
    "fluid": {"viscosity": {"mu_Pa_s": 0.0035}}, "lbm": {"tau": 0.8, "walls": "bouzidi"}, "run": {"steps": 10},
    "boundaries": {"left": {"type": "velocity_inlet", "mean_velocity_m_s": 0.01},
                   "right": {"type": "pressure_outlet"}},
    "compliant_wall": {"stiffness_Pa_m": 1e7, "reference_width_m": 2e-3, "wall_law": "exponential",
                       "stiffening_length_m": 1e-4, "areal_mass_kg_m2": 0.5, "unloaded_pressure_Pa": 100,
                       "band_m": 5e-4, "clamped_end_m": 1e-3, "update_interval_steps": 2, "hold_fixed": true,
                       "refill": "extrapolation", "damping_ratio": 0.5, "reclassify": "band",
                       "plaque": {"x_min_m": 3e-3, "x_max_m": 7e-3, "stiffness_factor": 20, "side": "top",
                                  "transition_m": 5e-4}}})"));
  c.push_back(json::parse(R"({"name": "stenosis_compliant_defaults",
    "geometry": {"type": "stenosis", "length_m": 0.01, "height_m": 3e-3, "dx_m": 1e-4, "lumen_diameter_m": 2e-3,
                 "severity_percent": 50, "sigma_m": 1e-3},
    "fluid": {"viscosity": {"mu_Pa_s": 0.0035}}, "lbm": {"tau": 0.8, "walls": "bouzidi"}, "run": {"steps": 10},
    "boundaries": {"left": {"type": "velocity_inlet", "mean_velocity_m_s": 0.01},
                   "right": {"type": "pressure_outlet"}},
    "compliant_wall": {"plaque": {"x_min_m": 3e-3, "x_max_m": 7e-3, "stiffness_factor": 5}}})"));
  c.push_back(json::parse(R"({"name": "channel_constant", "fluid": {"viscosity": {"mu_Pa_s": 0.0035}},
    "geometry": {"type": "channel", "length_m": 1e-3, "width_m": 1e-3, "dx_m": 1e-4},
    "lbm": {"tau": 0.8}, "run": {"steps": 10},
    "boundaries": {"left": {"type": "velocity_inlet", "waveform": {"type": "constant", "value_m_s": 0.01}},
                   "right": {"type": "pressure_outlet"}}})"));
  return c;
}

// Every key of a resolved case: its JSON pointer and the table's path for it (sections too, and their keys).
void walk(const json& object, const std::string& at, std::vector<std::pair<std::string, std::string>>& out) {
  for (const auto& [key, value] : object.items()) {
    const std::string path = at + "/" + key;
    out.emplace_back(path, hemo::keys::key_pattern(path));
    if (value.is_object()) walk(value, path, out);
    if (value.is_array())
      for (std::size_t i = 0; i < value.size(); ++i)
        if (value[i].is_object()) walk(value[i], path + "/" + std::to_string(i), out);
  }
}

std::multimap<std::string, const KeyRow*> rows_by_path() {
  std::multimap<std::string, const KeyRow*> rows;
  for (const auto& r : hemo::keys::case_keys()) rows.emplace(r.path, &r);
  return rows;
}

// The default a row declares, as a case would give it (a vector has one zero per axis).
json declared(const KeyRow& r, const json& resolved_value) {
  if (r.per_axis) return std::vector<double>(resolved_value.size(), 0.0);
  return r.value;
}

// Whether a resolved value is what the row's default gives (a section left out: an object of its defaults).
bool defaulted_to(const KeyRow& r, const json& resolved_value) {
  if (r.value.is_object()) return resolved_value.is_object();
  return declared(r, resolved_value) == resolved_value;
}

}  // namespace

TEST_CASE("Case keys: the reader writes only keys of the table and reaches every one", "[unit][io]") {
  const Scratch scratch;
  const auto rows = rows_by_path();
  std::set<std::string> reached;
  for (const json& c : reaching_cases()) {
    INFO("case " << c["name"]);
    const hemo::Scene sc = hemo::io::read_case(c, scratch.case_file());
    std::vector<std::pair<std::string, std::string>> keys;
    walk(sc.resolved, "", keys);
    for (const auto& [path, pattern] : keys) {
      INFO(path << " -> " << pattern);
      CHECK(rows.count(pattern) > 0);
      reached.insert(pattern);
    }
  }
  for (const auto& r : hemo::keys::case_keys()) {
    INFO("table key " << r.path);
    CHECK(reached.count(r.path) == 1);
  }
}

TEST_CASE("Case keys: a key left out takes the table's default, and given that default the case reads the same",
          "[unit][io]") {
  const Scratch scratch;
  const auto rows = rows_by_path();
  // A preset writes the model it sets (a preset and a model exclude each other, so it cannot be given beside it).
  const std::set<std::string> written_for_another_key = {"/fluid/viscosity/model"};
  std::set<const KeyRow*> verified;
  for (const json& c : reaching_cases()) {
    const hemo::Scene sc = hemo::io::read_case(c, scratch.case_file());
    std::vector<std::pair<std::string, std::string>> keys;
    walk(sc.resolved, "", keys);
    for (const auto& [path, pattern] : keys) {
      const json::json_pointer at(path);
      if (c.contains(at)) continue;  // given, not defaulted
      INFO("case " << c["name"] << ": " << path << " = " << sc.resolved.at(at).dump());
      const auto [first, last] = rows.equal_range(pattern);
      const KeyRow* match = nullptr;
      bool by_rule = false;  // a Required or Derived row: the value comes from a rule the table states
      for (auto it = first; it != last; ++it) {
        if (it->second->kind != KeyRow::Default::Value) by_rule = true;
        else if (defaulted_to(*it->second, sc.resolved.at(at))) match = it->second;
      }
      if (!match) {
        CHECK((by_rule || written_for_another_key.count(pattern) == 1));
        continue;
      }
      if (written_for_another_key.count(pattern) == 1 && c["fluid"]["viscosity"].contains("preset")) continue;
      json given = c;
      given[at] = declared(*match, sc.resolved.at(at));
      const hemo::Scene again = hemo::io::read_case(given, scratch.case_file());
      CHECK(again.resolved == sc.resolved);
      verified.insert(match);
    }
  }
  for (const auto& r : hemo::keys::case_keys()) {
    if (r.kind != KeyRow::Default::Value) continue;
    INFO("table default " << r.path << " = " << r.value.dump() << " was not checked by any case");
    CHECK(verified.count(&r) == 1);
  }
}

TEST_CASE("Case keys: the Markdown table has one row per key (hemo-solve --case-keys)", "[unit][io]") {
  const std::string md = hemo::keys::case_keys_markdown();
  std::istringstream in(md);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  REQUIRE(lines.size() == hemo::keys::case_keys().size() + 2);
  CHECK(lines[0] == "| key | default | meaning |");
  CHECK(lines[2].rfind("| `/name` | required | ", 0) == 0);
  CHECK_THAT(md, Catch::Contains("| `/lbm/collision` | `\"trt\"` | the collision operator: `bgk`, `trt`, "
                                 "`regularized` or `mrt` |"));
  CHECK_THAT(md, Catch::Contains("| `/sph/particle_spacing_m` | `0` (4 dx) |"));
  CHECK_THAT(md, Catch::Contains("| `/fluid/density_kg_m3` | `1060` | density [kg/m^3] |"));
}

// Registered by tests/CMakeLists.txt only once README.md carries the markers (hidden until then).
TEST_CASE("Case keys: the README's case-format table is the rendered table", "[.][readme]") {
  std::ifstream in(std::string(HEMO_SOURCE_DIR) + "/README.md");
  REQUIRE(in);
  std::string line, table;
  bool inside = false, begun = false, ended = false;
  while (std::getline(in, line)) {
    if (line.find("<!-- case-format:begin -->") != std::string::npos) {
      inside = begun = true;
      continue;
    }
    if (line.find("<!-- case-format:end -->") != std::string::npos) {
      ended = inside;
      break;
    }
    if (inside) table += line + "\n";
  }
  REQUIRE(begun);
  REQUIRE(ended);
  // Blank lines around the table inside the markers are allowed.
  while (table.starts_with("\n")) table.erase(0, 1);
  while (table.ends_with("\n\n")) table.pop_back();
  INFO("regenerate with: hemo-solve --case-keys");
  CHECK(table == hemo::keys::case_keys_markdown());
}
