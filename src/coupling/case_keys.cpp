// The case-file keys as one table (case_keys.hpp): the rows in the README's order, their Markdown, and the map
// from a JSON path of a case to the table's path.
#include "hemo/coupling/case_keys.hpp"

#include <charconv>
#include <sstream>

#include "hemo/coupling/scene.hpp"
#include "hemo/rheology/presets.hpp"

namespace hemo::keys {

namespace {

using Kind = KeyRow::Default;

template <class T>
KeyRow base(const Key<T>& k, Kind kind) {
  KeyRow r;
  r.path = std::string(k.path);
  r.kind = kind;
  r.rule = std::string(k.rule);
  r.unit = std::string(k.unit);
  r.meaning = std::string(k.meaning);
  return r;
}

template <io::NamedEnum E>
std::vector<std::string> spellings() {
  std::vector<std::string> out;
  for (const auto& n : name_table(E{})) out.emplace_back(n.name);
  return out;
}

// One overload per kind of default; a choice's row also lists its spellings.
template <class T>
KeyRow row(const Key<T>& k) {
  KeyRow r = base(k, Kind::Value);
  if constexpr (io::NamedEnum<T>) {
    r.value = std::string(name(k.fallback));
    r.choices = spellings<T>();
  } else if constexpr (std::is_same_v<T, std::string_view>) {
    r.value = std::string(k.fallback);
  } else if constexpr (std::is_same_v<T, ZeroVector>) {
    r.value = std::vector<double>(2, 0.0);
    r.per_axis = true;
  } else if constexpr (std::is_same_v<T, Section>) {
    r.value = nlohmann::json::object();
  } else {
    r.value = k.fallback;
  }
  return r;
}
template <class E>
KeyRow row(const Key<ListOf<E>>& k) {
  KeyRow r = base(k, Kind::Value);
  r.value = nlohmann::json::array();
  r.choices = spellings<E>();
  r.list = true;
  return r;
}
template <class T>
KeyRow row(const Key<Required<T>>& k) {
  KeyRow r = base(k, Kind::Required);
  if constexpr (io::NamedEnum<T>) r.choices = spellings<T>();
  return r;
}
template <class T>
KeyRow row(const Key<Derived<T>>& k) {
  return base(k, Kind::Derived);
}

std::vector<KeyRow> make_rows() {
  namespace g = keys::geometry;
  namespace v = keys::viscosity;
  namespace f = keys::face;
  namespace w = keys::waveform;
  namespace wk = keys::windkessel;
  namespace c = keys::calibrate;
  namespace r = keys::run;
  namespace s = keys::sph;
  namespace cw = keys::compliant_wall;
  KeyRow preset = row(v::preset);
  preset.choices.assign(rheology::preset_names.begin(), rheology::preset_names.end());
  return {
      row(case_name), row(geometry_block), row(g::type), row(g::dx_m), row(g::length_m), row(g::width_m),
      row(g::height_m), row(g::depth_m), row(g::write_mask_png), row(image::file), row(image::threshold),
      row(image::invert), row(image::pockets), row(stenosis::lumen_diameter_m), row(stenosis::severity_percent),
      row(stenosis::centre_x_m), row(stenosis::sigma_m), row(stenosis::walls), row(cylinder::length_m),
      row(cylinder::height_m), row(cylinder::centre_x_m), row(cylinder::centre_y_m), row(cylinder::radius_m),
      row(bifurcation::parent_width_m), row(bifurcation::upper_daughter_width_m),
      row(bifurcation::lower_daughter_width_m), row(bifurcation::branch_angle_deg),
      row(bifurcation::bifurcation_x_m),
      row(fluid_block), row(fluid::density_kg_m3), row(fluid::viscosity_block), row(v::model), preset,
      row(v::mu_Pa_s), row(v::K_Pa_sn), row(v::n), row(v::mu_min_Pa_s), row(v::mu_max_Pa_s), row(v::mu0_Pa_s),
      row(v::mu_inf_Pa_s), row(v::lambda_s), row(v::a), row(v::tau_y_Pa), row(v::mu_p_Pa_s), row(v::m_s),
      row(v::reference_mu_Pa_s), row(v::tau_min), row(v::tau_max),
      row(lbm_block), row(lbm::collision), row(lbm::Lambda), row(lbm::tau), row(lbm::dt_s), row(lbm::mach_target),
      row(lbm::precision),
      row(lbm::walls), row(lbm::smagorinsky_constant), row(lbm::threads),
      row(body_force_block), row(body_force::acceleration_m_s2), row(body_force::oscillation_frequency_Hz),
      row(boundaries_block), row(f::block), row(f::type), row(f::velocity_m_s), row(f::mean_velocity_m_s),
      row(f::waveform), row(w::type), row(w::value_m_s), row(w::mean_m_s), row(w::peak_m_s), row(w::amplitude_m_s),
      row(w::frequency_Hz), row(w::phase_rad), row(w::period_s), row(w::table_period_s), row(w::systole_s),
      row(w::b_1_s), row(w::offset_m_s), row(w::file), row(f::ramp_s), row(f::profile), row(f::pressure_Pa),
      row(f::sponge_length_m), row(f::sponge_viscosity_factor), row(wk::outlets), row(wk::model), row(wk::P_d_Pa),
      row(wk::R_p_Pa_s_m3), row(wk::C_m3_Pa), row(wk::R_d_Pa_s_m3), row(wk::R_Pa_s_m3),
      row(wk::initial_pressure_Pa), row(wk::initial_pressure_mmHg), row(wk::depth_m), row(wk::calibrate),
      row(c::mean_pressure_mmHg), row(c::pulse_pressure_mmHg), row(c::mean_flow_m3_s), row(c::R_p_fraction_rcr),
      row(c::R_p_fraction_rc),
      row(run_block), row(r::steps), row(r::duration_s), row(r::cycles), row(r::output_interval_steps),
      row(r::timeseries_interval_steps), row(r::check_interval_steps), row(r::steady_tolerance),
      row(r::periodic_tolerance), row(r::mach_limit), row(r::density_band), row(r::initial),
      row(sph_block), row(s::particle_spacing_m), row(s::h_over_spacing), row(s::u_max_m_s), row(s::c0_m_s),
      row(s::alpha), row(s::wall_layers), row(s::wall_law), row(s::distensibility_1_Pa), row(s::stiffness_N_m2),
      row(s::stiffening_length_m), row(s::damping_ratio), row(s::depth_m), row(s::wall_reference_pressure_Pa),
      row(s::background_pressure_Pa), row(s::relaxation_steps), row(s::density), row(s::clamped_end_m),
      row(s::coupled), row(s::pressure_smoothing_interval_steps), row(s::omega_start), row(s::omega_end),
      row(s::omega_ramp_s), row(s::velocity_omega), row(s::follow_wall_displacement), row(s::threads),
      row(compliant_wall_block), row(cw::load), row(cw::distensibility_1_Pa), row(cw::stiffness_Pa_m),
      row(cw::reference_width_m),
      row(cw::wall_law), row(cw::stiffening_length_m), row(cw::areal_mass_kg_m2), row(cw::damping_ratio),
      row(cw::unloaded_pressure_Pa), row(cw::update_interval_steps), row(cw::band_m), row(cw::clamped_end_m),
      row(cw::hold_fixed), row(cw::refill), row(cw::reclassify),
      row(cw::plaque), row(keys::plaque::x_min_m), row(keys::plaque::x_max_m), row(keys::plaque::stiffness_factor),
      row(keys::plaque::side), row(keys::plaque::transition_m),
      row(output_block), row(output::directory), row(output::png), row(output::xdmf),
      row(validation_block), row(validation::reference),
      row(reference_block), row(reference::velocity_m_s), row(reference::length_m),
  };
}

// A number as a case file would write it: the shortest text that reads back to the same double (1060, 2e-05).
std::string json_number(double x) {
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof buf, x).ptr;
  return std::string(buf, end);
}

std::string json_text(const nlohmann::json& v) {
  if (v.is_number_float()) return json_number(v.get<double>());
  if (v.is_array() && !v.empty()) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + json_text(v[i]);
    return out + "]";
  }
  return v.dump();
}

// Markdown table cells: a '|' would end the cell.
std::string cell(const std::string& text) {
  std::string out;
  for (const char ch : text) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

std::string default_text(const KeyRow& r) {
  switch (r.kind) {
    case Kind::Required: return r.rule.empty() ? "required" : "required (" + r.rule + ")";
    case Kind::Derived: return r.rule;
    case Kind::Value: break;
  }
  std::string out = "`" + json_text(r.value) + "`";
  if (r.per_axis) out += " (3D: `[0, 0, 0]`)";
  if (!r.rule.empty()) out += " (" + r.rule + ")";
  return out;
}

std::string meaning_text(const KeyRow& r) {
  std::string out = r.meaning;
  if (!r.choices.empty()) {
    out += r.list ? ", any of " : ": ";
    for (std::size_t i = 0; i < r.choices.size(); ++i)
      out += (i == 0 ? "" : i + 1 == r.choices.size() ? (r.list ? " and " : " or ") : ", ") + ("`" + r.choices[i] + "`");
  }
  if (!r.unit.empty()) out += " [" + r.unit + "]";
  return out;
}

}  // namespace

const std::vector<KeyRow>& case_keys() {
  static const std::vector<KeyRow> rows = make_rows();
  return rows;
}

std::string case_keys_markdown() {
  std::ostringstream out;
  out << "| key | default | meaning |\n| --- | --- | --- |\n";
  for (const auto& r : case_keys())
    out << "| `" << r.path << "` | " << cell(default_text(r)) << " | " << cell(meaning_text(r)) << " |\n";
  return out.str();
}

std::string key_pattern(std::string_view json_path) {
  std::vector<std::string> parts;
  std::size_t start = 1;
  while (start <= json_path.size()) {
    const std::size_t end = std::min(json_path.find('/', start), json_path.size());
    parts.emplace_back(json_path.substr(start, end - start));
    start = end + 1;
  }
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i == 1 && parts[0] == "boundaries") {
      out += "/<face>";
    } else if (i >= 2 && parts[i - 1] == "outlets" && parts[0] == "boundaries" && !parts[i].empty() &&
               parts[i].find_first_not_of("0123456789") == std::string::npos) {
      out.erase(out.size() - std::string("/outlets").size());  // an outlet's keys are the face's
    } else {
      out += "/" + parts[i];
    }
  }
  return out;
}

}  // namespace hemo::keys
