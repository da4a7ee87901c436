// The boundaries block: each face periodic, a wall (moving or not), a velocity inlet with a waveform and a
// profile, a pressure outlet, or Windkessel outlets (one per fluid opening of the face).
#include <cmath>

#include "case_sections.hpp"
#include "hemo/physical_constants.hpp"

namespace hemo::io {

namespace {

using Type = FaceSpec::Type;
using units::mmHg_Pa;

inflow::MeanVelocityWaveform read_waveform(JsonSection& w, const Scene& sc, double ramp_s) {
  namespace k = keys::waveform;
  inflow::MeanVelocityWaveform::Periodic periodic;
  switch (w.choice(k::type)) {
    case WaveformType::Constant:
      periodic = inflow::Constant{w.number(k::value_m_s)};
      break;
    case WaveformType::Sinusoid:
      periodic = inflow::Sinusoid{w.number(k::mean_m_s), w.number(k::amplitude_m_s), w.positive(k::frequency_Hz),
                                  w.number(k::phase_rad)};
      break;
    case WaveformType::Zhong: {
      const double period = w.positive(k::period_s);
      const double systole = w.positive(k::systole_s, w.number(k::systole_s, 0.3 * period));
      const double b = w.at_least(k::b_1_s, 0.0), offset = w.number(k::offset_m_s);
      if (systole > period) w.fail(k::systole_s, "must not exceed period_s");
      if (w.has(k::peak_m_s) == w.has(k::mean_m_s)) w.fail(k::mean_m_s, "give exactly one of mean_m_s and peak_m_s");
      periodic = w.has(k::peak_m_s)
                     ? inflow::ZhongSystolic::with_peak(w.number(k::peak_m_s), b, systole, period, offset)
                     : inflow::ZhongSystolic::with_mean(w.number(k::mean_m_s), b, systole, period, offset);
      break;
    }
    case WaveformType::Table: {
      const std::string file = input_file(w, k::file, sc);
      std::optional<double> period;
      if (w.has(k::table_period_s)) period = w.positive(k::table_period_s);
      try {
        periodic = inflow::TableWaveform::from_csv(file, period);
      } catch (const std::exception& e) {
        w.fail(k::file, e.what());
      }
      break;
    }
  }
  try {
    return inflow::MeanVelocityWaveform(std::move(periodic), inflow::CosineRamp{ramp_s});
  } catch (const std::invalid_argument& e) {
    w.fail(k::type, std::string("invalid waveform: ") + e.what());
  }
}

// Cycle mean, peak |value| and period of a waveform, sampled over one period (or its first second if steady).
void waveform_scales(FaceSpec& f) {
  const auto h = f.waveform->harmonics(0);
  f.period_s = std::isfinite(h.period_s) ? h.period_s : 0.0;
  const double T = f.period_s > 0 ? f.period_s : 1.0;
  double sum = 0, peak = 0;
  const int M = 4096;
  for (int k = 0; k < M; ++k) {
    const double v = f.waveform->periodic_value(T * (k + 0.5) / M);
    sum += v;
    peak = std::max(peak, std::abs(v));
  }
  f.mean_velocity_m_s = sum / M;
  f.peak_velocity_m_s = peak;
}

WindkesselSpec read_windkessel(JsonSection& w) {
  namespace k = keys::windkessel;
  namespace c = keys::calibrate;
  WindkesselSpec spec;
  const WindkesselModel model = w.choice(k::model);
  auto& p = spec.parameters;
  p.P_d_Pa = w.number(k::P_d_Pa);
  if (w.has(k::calibrate)) {
    JsonSection cs = w.child(k::calibrate);
    WindkesselSpec::Calibration cal;
    cal.mean_pressure_Pa = cs.positive(c::mean_pressure_mmHg) * mmHg_Pa;
    cal.pulse_pressure_Pa = cs.positive(c::pulse_pressure_mmHg) * mmHg_Pa;
    cal.mean_flow_m3_s = cs.at_least(c::mean_flow_m3_s, 0.0);
    cal.R_p_fraction = cs.number(model == WindkesselModel::RC ? c::R_p_fraction_rc : c::R_p_fraction_rcr);
    if (!(cal.R_p_fraction >= 0 && cal.R_p_fraction < 1)) cs.fail(c::R_p_fraction_rcr, "must be in [0, 1)");
    if (model == WindkesselModel::RC && cal.R_p_fraction != 0)
      cs.fail(c::R_p_fraction_rc, "the rc model has no proximal resistance: remove it, or use model rcr");
    // The flow drains towards P_d, so the mean pressure must lie above it (P_d_Pa is in Pa, the targets in mmHg).
    if (!(cal.mean_pressure_Pa > p.P_d_Pa))
      cs.fail(c::mean_pressure_mmHg, "must be above P_d_Pa = " + show_number(p.P_d_Pa) + " Pa (" +
                                         show_number(p.P_d_Pa / mmHg_Pa) + " mmHg)");
    cs.finish();
    w.attach(std::string(k::calibrate.name()), cs.resolved());
    spec.calibration = cal;
  } else if (model == WindkesselModel::RCR) {
    p.R_p_Pa_s_m3 = w.at_least(k::R_p_Pa_s_m3, 0.0);
    p.C_m3_Pa = w.positive(k::C_m3_Pa);
    p.R_d_Pa_s_m3 = w.at_least(k::R_d_Pa_s_m3, 0.0);
  } else {
    p.R_p_Pa_s_m3 = 0;
    p.C_m3_Pa = w.positive(k::C_m3_Pa);
    p.R_d_Pa_s_m3 = w.at_least(k::R_Pa_s_m3, 0.0);
  }
  if (w.has(k::initial_pressure_mmHg) && w.has(k::initial_pressure_Pa))
    w.fail(k::initial_pressure_mmHg, "give one of initial_pressure_Pa and initial_pressure_mmHg, not both");
  if (w.has(k::initial_pressure_mmHg)) spec.initial_pressure_Pa = w.number(k::initial_pressure_mmHg) * mmHg_Pa;
  else spec.initial_pressure_Pa = w.number(k::initial_pressure_Pa, p.P_d_Pa);
  spec.depth_m = w.at_least(k::depth_m, 0.0);
  return spec;
}

// An open face's optional viscous sponge (lbm/sponge.hpp): off unless sponge_length_m > 0.
void read_sponge(JsonSection& s, FaceSpec& f, const Scene& sc) {
  namespace k = keys::face;
  f.sponge_length_m = s.at_least(k::sponge_length_m, 0.0);
  if (f.sponge_length_m == 0) {
    if (s.has(k::sponge_viscosity_factor)) s.fail(k::sponge_viscosity_factor, "needs sponge_length_m > 0");
    return;
  }
  if (sc.geometry.length_m > 0 && !(f.sponge_length_m < sc.geometry.length_m))
    s.fail(k::sponge_length_m,
           "must be shorter than the domain (length_m = " + show_number(sc.geometry.length_m) + ")");
  f.sponge_viscosity_factor = s.number(k::sponge_viscosity_factor);
  if (!(f.sponge_viscosity_factor >= 1)) s.fail(k::sponge_viscosity_factor, "must be >= 1 (1: no added viscosity)");
}

// Face `index` of face_names: left, right (x), bottom, top (y), back, front (z).
FaceSpec read_face(JsonSection& s, int index, const Scene& sc) {
  namespace k = keys::face;
  FaceSpec f;
  f.wall_velocity_m_s.assign(std::size_t(sc.dimension), 0.0);
  f.type = s.choice(k::type);
  const bool open = f.type == Type::VelocityInlet || f.type == Type::PressureOutlet || f.type == Type::Windkessel;
  if (open && sc.dimension == 3) s.fail(k::type, std::string(name(f.type)) + ": " + three_d_faces);
  const bool x_face = index < 2;
  if (!x_face && open) s.fail(k::type, std::string(name(f.type)) + " is supported on the left and right faces only");
  if (open) read_sponge(s, f, sc);
  switch (f.type) {
    case Type::Periodic:
    case Type::Wall:
      break;
    case Type::MovingWall:
      f.wall_velocity_m_s = s.numbers(k::velocity_m_s, sc.dimension);
      if (f.wall_velocity_m_s[std::size_t(index / 2)] != 0)
        s.fail(k::velocity_m_s, "a moving wall may only slide along itself (normal component must be 0)");
      break;
    case Type::VelocityInlet: {
      const double ramp = s.at_least(k::ramp_s, 0.0);
      if (s.has(k::waveform) == s.has(k::mean_velocity_m_s))
        s.fail(k::mean_velocity_m_s, "give exactly one of mean_velocity_m_s and waveform");
      if (s.has(k::waveform)) {
        JsonSection w = s.child(k::waveform);
        f.waveform = read_waveform(w, sc, ramp);
        w.finish();
        s.attach(std::string(k::waveform.name()), w.resolved());
      } else {
        f.waveform =
            inflow::MeanVelocityWaveform(inflow::Constant{s.number(k::mean_velocity_m_s)}, inflow::CosineRamp{ramp});
      }
      waveform_scales(f);
      f.profile = s.choice(k::profile);
      if (f.profile == inflow::InletProfileShape::Womersley && f.period_s == 0)
        s.fail(k::profile, "womersley needs a periodic waveform");
      break;
    }
    case Type::PressureOutlet:
      f.pressure_Pa = s.number(k::pressure_Pa);
      break;
    case Type::Windkessel:
      if (s.has(keys::windkessel::outlets)) {  // one Windkessel per opening, bottom to top
        nlohmann::json list = nlohmann::json::array();
        for (JsonSection& o : s.object_list(keys::windkessel::outlets)) {
          f.windkessels.push_back(read_windkessel(o));
          o.finish();
          list.push_back(o.resolved());
        }
        s.attach(std::string(keys::windkessel::outlets.name()), list);
        break;
      }
      f.windkessels.push_back(read_windkessel(s));
      break;
  }
  return f;
}

}  // namespace

void read_boundaries(JsonSection& b, Scene& sc) {
  const bool box = sc.geometry.type == GeometryType::Box;
  const bool open_geometry = sc.geometry.type != GeometryType::Channel && !box;
  const int faces = 2 * sc.dimension;
  std::vector<bool> defaulted(std::size_t(faces), false);
  if (sc.dimension == 2)
    for (const int k : {int(Face::Back), int(Face::Front)})
      if (b.has(face_names[k]))
        b.fail(face_names[k], "a face of a 3D case only (a channel or box with /geometry/depth_m)");
  for (int k = 0; k < faces; ++k) {
    const std::string face = face_names[k];
    const bool x_face = k < 2;
    if (!b.has(face)) {
      defaulted[k] = true;
      if (x_face && open_geometry)
        b.fail(face, "required for a " + std::string(name(sc.geometry.type)) + " geometry (an inlet or outlet)");
      FaceSpec f;
      f.wall_velocity_m_s.assign(std::size_t(sc.dimension), 0.0);
      f.type = (k != int(Face::Bottom) && k != int(Face::Top) && !box) ? Type::Periodic : Type::Wall;
      sc.faces[k] = f;
      b.attach(face, nlohmann::json{{std::string(keys::face::type.name()), name(f.type)}});
      b.child_or_empty(face);
      continue;
    }
    JsonSection s = b.child(face);
    sc.faces[k] = read_face(s, k, sc);
    s.finish();
    b.attach(face, s.resolved());
  }
  for (int axis = 0; axis < sc.dimension; ++axis) {
    const int k0 = 2 * axis, k1 = 2 * axis + 1;
    const bool p0 = sc.faces[k0].type == Type::Periodic, p1 = sc.faces[k1].type == Type::Periodic;
    if (p0 == p1) continue;
    // A face left out takes a default that may not pair with the face given opposite: name the missing one.
    if (defaulted[k0] != defaulted[k1]) {
      const int missing = defaulted[k0] ? k0 : k1, given = defaulted[k0] ? k1 : k0;
      b.fail(face_names[missing], std::string("missing: a face left out is ") +
                                      std::string(name(sc.faces[missing].type)) + ", which does not pair with " +
                                      face_names[given] + " (" + std::string(name(sc.faces[given].type)) +
                                      "): periodic faces come in pairs; give " + face_names[missing] + " a type");
    }
    b.fail(face_names[k0 + (p0 ? 1 : 0)], "periodic faces must come in pairs");
  }
  // Mass comes in through a velocity inlet; with a wall opposite it has nowhere to go and the density climbs
  // until the run diverges. Two velocity inlets are allowed when one prescribes the outflow (a negative mean
  // along its inward normal); both pushing fluid in grew the mass by 6.7% in 10 steps.
  if (sc.faces[0].type == Type::VelocityInlet && sc.faces[1].type == Type::VelocityInlet &&
      sc.faces[0].mean_velocity_m_s > 0 && sc.faces[1].mean_velocity_m_s > 0)
    b.fail(face_names[1], "a velocity inlet whose mean (" + show_number(sc.faces[1].mean_velocity_m_s) +
                              " m/s inward) pushes fluid in like the one on left: the inflow has no way out; make "
                              "right a pressure_outlet or windkessel, or give it an outward (negative) mean");
  for (int side = 0; side < 2; ++side) {
    const Type opposite = sc.faces[1 - side].type;
    if (sc.faces[side].type == Type::VelocityInlet && (opposite == Type::Wall || opposite == Type::MovingWall))
      b.fail(face_names[1 - side], "a " + std::string(name(opposite)) + " opposite the velocity inlet on " +
                                       face_names[side] + " leaves the inflow no way out: make " +
                                       face_names[1 - side] + " a pressure_outlet or windkessel");
  }
}

}  // namespace hemo::io
