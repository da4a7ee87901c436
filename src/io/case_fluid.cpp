// The fluid block: density and the viscosity model (Newtonian, power law, Carreau, Carreau-Yasuda, Casson, or a
// published blood preset), its reference (high-shear) viscosity that sets tau, and the local-tau bounds.
#include <limits>

#include "case_sections.hpp"
#include "hemo/rheology/presets.hpp"

namespace hemo::io {

namespace {

double high_shear_viscosity(const rheology::ViscosityModel& m) {
  return std::visit(
      [](const auto& model) -> double {
        using M = std::decay_t<decltype(model)>;
        const auto& p = model.parameters();
        if constexpr (std::is_same_v<M, rheology::Newtonian>) return p.mu_Pa_s;
        else if constexpr (std::is_same_v<M, rheology::PowerLaw>) return p.K_Pa_sn;  // mu at 1/s
        else if constexpr (std::is_same_v<M, rheology::Casson>) return p.mu_p_Pa_s;
        else return p.mu_inf_Pa_s;  // Carreau, Carreau-Yasuda
      },
      m);
}

// The key whose value high_shear_viscosity() returns.
std::string_view high_shear_key(const rheology::ViscosityModel& m) {
  namespace k = keys::viscosity;
  return std::visit(
      [](const auto& model) -> std::string_view {
        using M = std::decay_t<decltype(model)>;
        if constexpr (std::is_same_v<M, rheology::Newtonian>) return k::mu_Pa_s.name();
        else if constexpr (std::is_same_v<M, rheology::PowerLaw>) return k::K_Pa_sn.name();
        else if constexpr (std::is_same_v<M, rheology::Casson>) return k::mu_p_Pa_s.name();
        else return k::mu_inf_Pa_s.name();
      },
      m);
}

// The ranges of real fluids, wide on purpose: a value outside them is a unit slip or a typo, never a fluid, and
// would give the lattice a time step or a viscosity it cannot represent (a viscosity of 1e300 Pa s: dt = 7e-308 s).
constexpr double min_density_kg_m3 = 1e-2, max_density_kg_m3 = 3e4;
constexpr double min_viscosity_Pa_s = 1e-7, max_viscosity_Pa_s = 1e6;

// "<key>: 1e-300 kg/m^3 is outside the range of any fluid (0.01 to 30000 kg/m^3; air 1.2, ...)".
void check_fluid_range(const JsonSection& s, std::string_view key, double v, double lo, double hi,
                       const std::string& unit, const std::string& examples) {
  if (v < lo || v > hi)
    s.fail(std::string(key), show_number(v) + " " + unit + " is outside the range of any fluid (" + show_number(lo) +
                                 " to " + show_number(hi) + " " + unit + "; " + examples + ")");
}

void check_density(const JsonSection& f, double rho) {
  check_fluid_range(f, keys::fluid::density_kg_m3.name(), rho, min_density_kg_m3, max_density_kg_m3, "kg/m^3",
                    "air 1.2, blood 1060, mercury 13534");
}

void check_viscosity(const JsonSection& v, std::string_view key, double mu) {
  check_fluid_range(v, key, mu, min_viscosity_Pa_s, max_viscosity_Pa_s, "Pa s",
                    "water 1e-3, blood 3.5e-3, honey about 10");
}

template <class Make>
auto construct(JsonSection& v, Make&& make) {
  try {
    return make();
  } catch (const std::invalid_argument& e) {
    v.fail(keys::viscosity::model, std::string("invalid parameters: ") + e.what());
  }
}

}  // namespace

void read_fluid(JsonSection& f, Scene& sc) {
  sc.fluid.density_kg_m3 = f.positive(keys::fluid::density_kg_m3);
  check_density(f, sc.fluid.density_kg_m3);
  read_block(f, keys::fluid::viscosity_block, [&](JsonSection& v) {
    namespace k = keys::viscosity;
    if (v.has(k::preset)) {
      // Otherwise "model" would only be reported as an unknown key, which reads as a typo rather than a conflict.
      if (v.has(k::model)) v.fail(k::model, "give either preset or model, not both (a preset sets the model)");
      std::vector<std::string> names(rheology::preset_names.begin(), rheology::preset_names.end());
      sc.fluid.preset = v.choice(std::string(k::preset.name()), names, "");
      sc.fluid.viscosity = rheology::preset(sc.fluid.preset);
      v.attach(std::string(k::model.name()), std::string(rheology::model_name(sc.fluid.viscosity)));
    } else {
      switch (v.choice(k::model)) {
        case ViscosityModelType::Newtonian:
          sc.fluid.viscosity = rheology::Newtonian({v.positive(k::mu_Pa_s)});
          break;
        case ViscosityModelType::PowerLaw: {
          rheology::PowerLawParameters p{v.number(k::K_Pa_sn), v.number(k::n), v.number(k::mu_min_Pa_s),
                                         v.number(k::mu_max_Pa_s)};
          sc.fluid.viscosity = construct(v, [&] { return rheology::PowerLaw(p); });
          break;
        }
        case ViscosityModelType::Carreau: {
          rheology::CarreauParameters p{v.number(k::mu0_Pa_s), v.number(k::mu_inf_Pa_s), v.number(k::lambda_s),
                                        v.number(k::n)};
          sc.fluid.viscosity = construct(v, [&] { return rheology::Carreau(p); });
          break;
        }
        case ViscosityModelType::CarreauYasuda: {
          rheology::CarreauYasudaParameters p{v.number(k::mu0_Pa_s), v.number(k::mu_inf_Pa_s), v.number(k::lambda_s),
                                              v.number(k::n), v.number(k::a)};
          sc.fluid.viscosity = construct(v, [&] { return rheology::CarreauYasuda(p); });
          break;
        }
        case ViscosityModelType::Casson: {
          rheology::CassonParameters p{v.number(k::tau_y_Pa), v.number(k::mu_p_Pa_s), v.number(k::m_s)};
          sc.fluid.viscosity = construct(v, [&] { return rheology::Casson(p); });
          break;
        }
      }
    }
    sc.fluid.reference_viscosity_Pa_s =
        v.positive(k::reference_mu_Pa_s, v.number(k::reference_mu_Pa_s, high_shear_viscosity(sc.fluid.viscosity)));
    // The lattice's viscosity (and so dt or tau) comes from this one; a Carreau fluid's zero-shear value bounds
    // the per-cell viscosity from above.
    check_viscosity(v, v.has(k::reference_mu_Pa_s) ? k::reference_mu_Pa_s.name() : high_shear_key(sc.fluid.viscosity),
                    sc.fluid.reference_viscosity_Pa_s);
    if (v.has(k::mu0_Pa_s)) check_viscosity(v, k::mu0_Pa_s.name(), v.number(k::mu0_Pa_s));
    sc.fluid.tau_min = v.number(k::tau_min);
    sc.fluid.tau_max = v.number(k::tau_max);
    if (!(sc.fluid.tau_min > 0.5)) v.fail(k::tau_min, "must be > 0.5");
    if (!(sc.fluid.tau_max > sc.fluid.tau_min)) v.fail(k::tau_max, "must be > tau_min");
  });
}

}  // namespace hemo::io
