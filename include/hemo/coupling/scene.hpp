#pragma once
// Scene: a case after validation, in SI units, with every default filled in. The CaseReader builds it from
// JSON (or a program builds it in code); the Simulation builds only the modules it turns on. Every choice is an
// enum (scene_names.hpp: their spellings); every default is the one the case-file table declares
// (case_keys.hpp: keys::<block>::<key>.fallback), so a Scene built in code starts where a case file does.
// Sized by the dimension (2 or 3, set_dimension): faces (2 per axis), body_acceleration_m_s2 and each face's
// wall_velocity_m_s (one component per axis).
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hemo/coupling/case_keys.hpp"
#include "hemo/coupling/scene_names.hpp"
#include "hemo/geometry/shapes.hpp"
#include "hemo/inflow/inlet_velocity.hpp"
#include "hemo/rheology/viscosity_model.hpp"
#include "hemo/windkessel/windkessel.hpp"

namespace hemo {

// An outlet's Windkessel: RC (R_p = 0) or RCR, in SI, with the depth that turns the 2D flux into a flow.
struct WindkesselSpec {
  windkessel::RCRParameters parameters{};
  double initial_pressure_Pa = 0;  // of the capacitor, relative to the reference pressure (a case: P_d)
  double depth_m = keys::windkessel::depth_m.fallback;  // 0: pi D / 4 for an opening of width D (same flow as a
                                                        // round vessel of diameter D)
  // Optional calibration (done when the geometry is known): R_total = (P_mean - P_d) / Q_mean split by
  // R_p_fraction, C by the pulse-pressure method for the inlet waveform's shape.
  struct Calibration {
    double mean_pressure_Pa = 0, pulse_pressure_Pa = 0;
    double mean_flow_m3_s = keys::calibrate::mean_flow_m3_s.fallback;  // 0: the inlet's mean flow (mean velocity x
                                                                       // inlet width x inlet depth)
    double R_p_fraction = keys::calibrate::R_p_fraction_rcr.fallback;  // (an RC outlet: R_p_fraction_rc)
  };
  std::optional<Calibration> calibration;
};

// A domain face: left/right are the x faces, bottom/top the y faces, back/front the z faces (3D).
struct FaceSpec {
  using Type = FaceType;
  Type type = Type::Wall;
  std::vector<double> wall_velocity_m_s = std::vector<double>(2, 0.0);  // MovingWall, one component per axis
  // VelocityInlet: the cross-section mean velocity along the inward normal, as a waveform of time.
  std::optional<inflow::MeanVelocityWaveform> waveform;
  inflow::InletProfileShape profile = keys::face::profile.fallback;
  double mean_velocity_m_s = 0;  // the waveform's cycle mean (or its constant value), for scales and summaries
  double peak_velocity_m_s = 0;  // the waveform's peak, for the Mach estimate
  double period_s = 0;           // the waveform's period (0: steady)
  double pressure_Pa = keys::face::pressure_Pa.fallback;  // PressureOutlet, relative to the reference pressure
  std::vector<WindkesselSpec> windkessels;  // Windkessel: one per fluid opening of the face, bottom to top
  // Open faces: a viscous sponge over this length in front of the face (0: none), where the viscosity rises
  // smoothly to sponge_viscosity_factor x the reference viscosity (lbm/sponge.hpp).
  double sponge_length_m = keys::face::sponge_length_m.fallback;
  double sponge_viscosity_factor = keys::face::sponge_viscosity_factor.fallback;
};

enum class Face { Left = 0, Right = 1, Bottom = 2, Top = 3, Back = 4, Front = 5 };
inline constexpr std::array<const char*, 6> face_names = {"left", "right", "bottom", "top", "back", "front"};

struct Scene {
  std::string name;
  std::string case_file;  // where it came from ("" when built in code)

  int dimension = 2;  // 2 or 3 (a channel or box with depth_m); sizes the faces and the vectors below

  struct Geometry {
    GeometryType type = GeometryType::Channel;
    double length_m = 0;           // along x
    double width_m = 0;            // along y (the domain height)
    double depth_m = 0;            // along z (3D only)
    double dx_m = 0;
    std::string image_file;        // image: the mask file
    double threshold = keys::image::threshold.fallback;  // image: normalised grey level >= threshold is fluid
    bool invert = keys::image::invert.fallback;          // image: swap fluid and solid
    geometry::PocketPolicy pockets = keys::image::pockets.fallback;  // image: isolated fluid pockets
    geometry::GaussianStenosisParameters stenosis{};
    geometry::CylinderInChannelParameters cylinder{};
    geometry::BifurcationParameters bifurcation{};
    std::string mask_png{keys::geometry::write_mask_png.fallback};  // optional: write the generated mask as PNG here
  } geometry;

  struct Fluid {
    double density_kg_m3 = keys::fluid::density_kg_m3.fallback;
    // A case file must give the viscosity (keys::viscosity::mu_Pa_s is required); a Scene built in code starts from
    // Newtonian blood at its high-shear viscosity.
    static constexpr double code_default_mu_Pa_s = 0.0035;
    rheology::ViscosityModel viscosity = rheology::Newtonian({code_default_mu_Pa_s});
    std::string preset;                 // the preset's name (rheology::preset_names), if one was used
    // sets tau (or dt); the high-shear viscosity for blood models
    double reference_viscosity_Pa_s = code_default_mu_Pa_s;
    double tau_min = keys::viscosity::tau_min.fallback;  // local relaxation bounds (non-Newtonian models)
    double tau_max = keys::viscosity::tau_max.fallback;
    bool newtonian() const { return std::holds_alternative<rheology::Newtonian>(viscosity); }
    double kinematic_viscosity() const { return reference_viscosity_Pa_s / density_kg_m3; }
  } fluid;

  struct Lbm {
    lbm::CollisionKind collision = keys::lbm::collision.fallback;
    double Lambda = keys::lbm::Lambda.fallback;
    std::optional<double> tau;
    std::optional<double> dt_s;
    std::optional<double> mach_target;  // resolved into dt_s once the geometry is known (build_simulation)
    Precision precision = keys::lbm::precision.fallback;
    WallRule walls = keys::lbm::walls.fallback;
    // C of the Smagorinsky subgrid viscosity (0: off; lbm/smagorinsky.hpp)
    double smagorinsky_constant = keys::lbm::smagorinsky_constant.fallback;
    // OpenMP threads of the collide-stream; 0: chosen and re-checked by measurement between one thread and all of
    // the run's (coupling/team_size_tuner.hpp). Results do not depend on it.
    int threads = keys::lbm::threads.fallback;
  } lbm;

  std::vector<double> body_acceleration_m_s2 = std::vector<double>(2, 0.0);  // one component per axis
  // > 0: the body force oscillates as g cos(2 pi f t) (Womersley flow)
  double body_force_frequency_Hz = keys::body_force::oscillation_frequency_Hz.fallback;
  std::vector<FaceSpec> faces = std::vector<FaceSpec>(4);  // 2 per axis, in the order of face_names

  // Resizes faces (2 * d, new ones walls) and the vectors (d components, new ones 0) for a 2D or 3D scene.
  void set_dimension(int d) {
    if (d != 2 && d != 3) throw std::invalid_argument("Scene::set_dimension: 2 or 3 (got " + std::to_string(d) + ")");
    dimension = d;
    faces.resize(std::size_t(2 * d));
    for (auto& f : faces) f.wall_velocity_m_s.resize(std::size_t(d), 0.0);
    body_acceleration_m_s2.resize(std::size_t(d), 0.0);
  }

  struct Run {
    std::optional<long> steps;
    std::optional<double> duration_s;
    std::optional<int> cycles;        // run this many waveform periods
    long output_interval_steps = keys::run::output_interval_steps.fallback;  // 0: only the final state
    long timeseries_interval_steps = keys::run::timeseries_interval_steps.fallback;  // 0: about 1000 rows per run
    // 0: off; else stop when the relative velocity change per check is below
    double steady_tolerance = keys::run::steady_tolerance.fallback;
    long check_interval_steps = keys::run::check_interval_steps.fallback;  // 0: 1% of the run, at least 50 steps
    double mach_limit = keys::run::mach_limit.fallback;      // stability guard: diverged above this lattice Mach
    double density_band = keys::run::density_band.fallback;  // stability guard: diverged if |rho_lb - 1| exceeds it
    // > 0: stop once the outlet pressure is periodic to this, cycle to cycle
    double periodic_tolerance = keys::run::periodic_tolerance.fallback;
    InitialState initial = keys::run::initial.fallback;
  } run;

  // SPH on the same domain (sph block; absent: no particles are allocated or stepped). SI units.
  // Particles fill the lumen of the shared signed distance on a square lattice of spacing `particle_spacing_m`,
  // with `wall_layers` layers of compliant wall particles behind every wall (linear or exponential springs,
  // sph/wall_spring_law.hpp), an inlet buffer fed by the LBM inlet's profile and an outlet buffer that recycles.
  // After each LBM step the SPH pressure (the transmural pressure p - wall_reference_pressure) is relaxed toward
  // the LBM pressure with omega falling linearly from omega_start to omega_end over omega_ramp_s.
  struct Sph {
    double particle_spacing_m = keys::sph::particle_spacing_m.fallback;  // 0: 4 dx
    double h_over_spacing = keys::sph::h_over_spacing.fallback;          // smoothing length h / spacing
    double u_max_m_s = keys::sph::u_max_m_s.fallback;  // 0: the derived peak velocity (inlet peak x profile x narrowing)
    double c0_m_s = keys::sph::c0_m_s.fallback;        // 0: 10 u_max
    double alpha = keys::sph::alpha.fallback;          // Monaghan artificial viscosity
    int wall_layers = keys::sph::wall_layers.fallback;
    sph::WallLaw wall_law = keys::sph::wall_law.fallback;
    // dA / (A dP) of the wall, sets the spring stiffness (unless stiffness given)
    double distensibility_1_Pa = keys::sph::distensibility_1_Pa.fallback;
    // > 0: the spring stiffness per wall particle per unit depth, directly
    double stiffness_N_m2 = keys::sph::stiffness_N_m2.fallback;
    double stiffening_length_m = 0;  // exponential law: k = k0 exp(|delta| / d0) (a case must give it)
    double damping_ratio = keys::sph::damping_ratio.fallback;  // c = 2 zeta sqrt(k m_w) (1: critically damped)
    double depth_m = keys::sph::depth_m.fallback;  // 0: pi D / 4 of the inlet opening (as a Windkessel's depth)
    std::optional<double> wall_reference_pressure_Pa;  // the unloaded wall's pressure (default: the LBM reference)
    // Background pressure of the SPH momentum equation (default: wall reference + rho0 u_max^2, see sph_coupling.hpp)
    std::optional<double> background_pressure_Pa;
    // overdamped steps that relax the particle lattice before t = 0
    int relaxation_steps = keys::sph::relaxation_steps.fallback;
    sph::DensityMode density = keys::sph::density.fallback;  // sph/weakly_compressible_sph.hpp
    std::optional<double> clamped_end_m;  // wall length held fixed at each open end (default: the support 2 h)
    bool coupled = keys::sph::coupled.fallback;  // relax the SPH pressure toward the LBM's
    // Shepard filter of the SPH pressure before the relaxation, every this many LBM steps (0: off)
    int pressure_smoothing_interval_steps = keys::sph::pressure_smoothing_interval_steps.fallback;
    double omega_start = keys::sph::omega_start.fallback;
    double omega_end = keys::sph::omega_end.fallback;
    double omega_ramp_s = keys::sph::omega_ramp_s.fallback;
    // The SPH velocity relaxed toward the LBM's after the pressure, v_i <- (1 - w) v_i + w u_LBM(x_i) (0: off)
    double velocity_omega = keys::sph::velocity_omega.fallback;
    // Hold the fluid at the displaced compliant wall instead of the rigid lumen (SphParameters::
    // follow_wall_displacement), so that a distended lumen fills with fluid
    bool follow_wall_displacement = keys::sph::follow_wall_displacement.fallback;
    // OpenMP threads of the SPH substeps; 0: chosen and re-checked by measurement between one thread and all of
    // the run's (coupling/team_size_tuner.hpp). Results do not depend on it.
    int threads = keys::sph::threads.fallback;
  };
  std::optional<Sph> sph;

  // Two-way compliant walls (compliant_wall block; absent: the lumen is rigid). Wall particles on the rest wall
  // (sph/pressure_loaded_wall.hpp), loaded by the LBM pressure or (load SphFluid) moved with the sph block's wall
  // particles under its fluid; their displacement moves the lattice's walls (Coupler::update_lumen) every
  // update_interval_steps. Unset optionals take the rule of their key. SI units.
  struct CompliantWall {
    WallLoad load = keys::compliant_wall::load.fallback;  // SphFluid: the sph block's wall particles move the lattice
    double distensibility_1_Pa = keys::compliant_wall::distensibility_1_Pa.fallback;
    std::optional<double> stiffness_Pa_m, reference_width_m, areal_mass_kg_m2, unloaded_pressure_Pa, band_m,
        clamped_end_m;
    sph::WallLaw wall_law = keys::compliant_wall::wall_law.fallback;
    double stiffening_length_m = 0;
    double damping_ratio = keys::compliant_wall::damping_ratio.fallback;
    int update_interval_steps = keys::compliant_wall::update_interval_steps.fallback;
    lbm::RefillRule refill = keys::compliant_wall::refill.fallback;
    bool hold_fixed = keys::compliant_wall::hold_fixed.fallback;  // the rigid limit: loads measured, no motion
    LumenReclassify reclassify = keys::compliant_wall::reclassify.fallback;
    struct Plaque {
      double x_min_m = 0, x_max_m = 0, stiffness_factor = 1;
      PlaqueSide side = keys::plaque::side.fallback;
      std::optional<double> transition_m;  // default W / 4 (CompliantWalls)
    };
    std::optional<Plaque> plaque;
  };
  std::optional<CompliantWall> compliant_wall;

  struct Output {
    std::string directory;                // a case: out/<name> unless given
    std::vector<PictureField> png_fields;  // drawn at each output time
    bool xdmf = keys::output::xdmf.fallback;  // fields.xdmf beside fields.h5 for ParaView
  } output;

  struct Validation {
    ValidationReference reference = keys::validation::reference.fallback;
  } validation;

  struct Reference {
    double velocity_m_s = keys::reference::velocity_m_s.fallback;  // 0: derived from the boundaries and body force
    double length_m = keys::reference::length_m.fallback;          // 0: the channel width or the inlet opening
  } reference;

  nlohmann::json resolved;  // the case as read, with every default filled in
};

}  // namespace hemo
