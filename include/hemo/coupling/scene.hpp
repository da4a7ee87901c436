#pragma once
// Scene: a case after validation, in SI units, with every default filled in. The CaseReader builds it from
// JSON (or a program builds it in code); the Simulation builds only the modules it turns on.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hemo/geometry/shapes.hpp"
#include "hemo/inflow/inlet_velocity.hpp"
#include "hemo/rheology/viscosity_model.hpp"
#include "hemo/windkessel/windkessel.hpp"

namespace hemo {

// An outlet's Windkessel: RC (R_p = 0) or RCR, in SI, with the depth that turns the 2D flux into a flow.
struct WindkesselSpec {
  windkessel::RCRParameters parameters{};
  double initial_pressure_Pa = 0;  // of the capacitor, relative to the reference pressure
  double depth_m = 0;              // 0: pi D / 4 for an opening of width D (same flow as a round vessel of diameter D)
  // Optional calibration (done when the geometry is known): R_total = (P_mean - P_d) / Q_mean split by
  // R_p_fraction, C by the pulse-pressure method for the inlet waveform's shape.
  struct Calibration {
    double mean_pressure_Pa = 0, pulse_pressure_Pa = 0;
    double mean_flow_m3_s = 0;  // 0: the inlet's mean flow (mean velocity x inlet width x inlet depth)
    double R_p_fraction = 0.09;
  };
  std::optional<Calibration> calibration;
};

// A domain face: left/right are the x faces, bottom/top the y faces.
struct FaceSpec {
  enum class Type { Periodic, Wall, MovingWall, VelocityInlet, PressureOutlet, Windkessel };
  Type type = Type::Wall;
  std::array<double, 2> wall_velocity_m_s{0, 0};  // MovingWall
  // VelocityInlet: the cross-section mean velocity along the inward normal, as a waveform of time.
  std::optional<inflow::MeanVelocityWaveform> waveform;
  inflow::InletProfileShape profile = inflow::InletProfileShape::Parabolic;
  double mean_velocity_m_s = 0;  // the waveform's cycle mean (or its constant value), for scales and summaries
  double peak_velocity_m_s = 0;  // the waveform's peak, for the Mach estimate
  double period_s = 0;           // the waveform's period (0: steady)
  double pressure_Pa = 0;        // PressureOutlet, relative to the reference pressure
  std::vector<WindkesselSpec> windkessels;  // Windkessel: one per fluid opening of the face, bottom to top
  // Open faces: a viscous sponge over this length in front of the face (0: none), where the viscosity rises
  // smoothly to sponge_viscosity_factor x the reference viscosity (lbm/sponge.hpp).
  double sponge_length_m = 0;
  double sponge_viscosity_factor = 1;
};

enum class Face { Left = 0, Right = 1, Bottom = 2, Top = 3 };
inline constexpr std::array<const char*, 4> face_names = {"left", "right", "bottom", "top"};

struct Scene {
  std::string name;
  std::string case_file;  // where it came from ("" when built in code)

  struct Geometry {
    std::string type = "channel";  // channel | box | image | stenosis | cylinder | bifurcation
    double length_m = 0;           // along x
    double width_m = 0;            // along y (the domain height)
    double dx_m = 0;
    std::string image_file;        // image: the mask file
    double threshold = 0.5;        // image: normalised grey level >= threshold is fluid
    bool invert = false;           // image: swap fluid and solid
    std::string pockets = "remove";  // image: isolated fluid pockets: remove | keep | refuse
    geometry::GaussianStenosisParameters stenosis{};
    geometry::CylinderInChannelParameters cylinder{};
    geometry::BifurcationParameters bifurcation{};
    std::string mask_png;          // optional: write the generated mask as PNG here
  } geometry;

  struct Fluid {
    double density_kg_m3 = 1060;
    rheology::ViscosityModel viscosity = rheology::Newtonian({0.0035});
    std::string preset;                 // the preset's name, if one was used
    double reference_viscosity_Pa_s = 0.0035;  // sets tau (or dt); the high-shear viscosity for blood models
    double tau_min = 0.501, tau_max = 10.0;    // local relaxation bounds (non-Newtonian models)
    bool newtonian() const { return std::holds_alternative<rheology::Newtonian>(viscosity); }
    double kinematic_viscosity() const { return reference_viscosity_Pa_s / density_kg_m3; }
  } fluid;

  struct Lbm {
    std::string collision = "trt";  // bgk | trt | regularized | mrt
    double Lambda = 3.0 / 16.0;
    std::optional<double> tau;
    std::optional<double> dt_s;
    std::string precision = "double";  // double | float
    std::string walls = "halfway";     // halfway | bouzidi
    double smagorinsky_constant = 0;   // C of the Smagorinsky subgrid viscosity (0: off; lbm/smagorinsky.hpp)
  } lbm;

  std::array<double, 2> body_acceleration_m_s2{0, 0};
  double body_force_frequency_Hz = 0;  // > 0: the body force oscillates as g cos(2 pi f t) (Womersley flow)
  std::array<FaceSpec, 4> faces;

  struct Run {
    std::optional<long> steps;
    std::optional<double> duration_s;
    std::optional<int> cycles;        // run this many waveform periods
    long output_interval_steps = 0;   // 0: only the final state
    long timeseries_interval_steps = 0;  // 0: derived (about 1000 rows per run)
    double steady_tolerance = 0;      // 0: off; else stop when the relative velocity change per check is below
    long check_interval_steps = 0;    // 0: derived (1% of the run, at least 50 steps)
    double mach_limit = 0.3;          // stability guard: stop as diverged above this lattice Mach number
    double density_band = 0.2;        // stability guard: stop as diverged if |rho_lb - 1| exceeds this
    double periodic_tolerance = 0;    // > 0: stop once the outlet pressure is periodic to this, cycle to cycle
    std::string initial = "rest";     // rest | inlet_profile (the inlet profile carried along x into the fluid)
  } run;

  // SPH on the same domain (sph block; absent: no particles are allocated or stepped). SI units.
  // Particles fill the lumen of the shared signed distance on a square lattice of spacing `particle_spacing_m`,
  // with `wall_layers` layers of compliant wall particles behind every wall (linear or exponential springs,
  // sph/wall_spring_law.hpp), an inlet buffer fed by the LBM inlet's profile and an outlet buffer that recycles.
  // After each LBM step the SPH pressure (the transmural pressure p - wall_reference_pressure) is relaxed toward
  // the LBM pressure with omega falling linearly from omega_start to omega_end over omega_ramp_s.
  struct Sph {
    double particle_spacing_m = 0;     // 0: 4 dx
    double h_over_spacing = 1.3;       // smoothing length h / spacing
    double u_max_m_s = 0;              // 0: the derived peak velocity estimate (inlet peak x profile x narrowing)
    double c0_m_s = 0;                 // 0: 10 u_max
    double alpha = 0.05;               // Monaghan artificial viscosity
    int wall_layers = 3;
    std::string wall_law = "linear";   // linear | exponential
    double distensibility_1_Pa = 2e-5; // dA / (A dP) of the wall, sets the spring stiffness (unless stiffness given)
    double stiffness_N_m2 = 0;         // > 0: the spring stiffness per wall particle per unit depth, directly
    double stiffening_length_m = 0;    // exponential law: k = k0 exp(|delta| / d0)
    double damping_ratio = 1;          // c = 2 zeta sqrt(k m_w) (1: critically damped wall particles)
    double depth_m = 0;                // 0: pi D / 4 of the inlet opening (as a Windkessel's depth)
    std::optional<double> wall_reference_pressure_Pa;  // the unloaded wall's pressure (default: the LBM reference)
    // Background pressure of the SPH momentum equation (default: wall reference + rho0 u_max^2, see sph_coupling.hpp)
    std::optional<double> background_pressure_Pa;
    int relaxation_steps = 200;        // overdamped steps that relax the particle lattice before t = 0
    std::string density = "continuity";  // continuity | summation (sph/weakly_compressible_sph.hpp)
    std::optional<double> clamped_end_m;  // wall length held fixed at each open end (default: the support 2 h)
    bool coupled = true;               // relax the SPH pressure toward the LBM's
    // Shepard filter of the SPH pressure before the relaxation, every this many LBM steps (0: off)
    int pressure_smoothing_interval_steps = 1;
    double omega_start = 0.5, omega_end = 0.1, omega_ramp_s = 0.05;
    // The SPH velocity relaxed toward the LBM's after the pressure, v_i <- (1 - w) v_i + w u_LBM(x_i) (0: off)
    double velocity_omega = 0;
    // Hold the fluid at the displaced compliant wall instead of the rigid lumen (SphParameters::
    // follow_wall_displacement), so that a distended lumen fills with fluid
    bool follow_wall_displacement = false;
    // OpenMP threads of the SPH substeps; 0: chosen and re-checked by measurement between one thread and all of
    // the run's (coupling/team_size_tuner.hpp). Results do not depend on it.
    int threads = 0;
  };
  std::optional<Sph> sph;

  struct Output {
    std::string directory;
    std::vector<std::string> png_fields;  // velocity | pressure | wss | viscosity, drawn at each output time
    bool xdmf = true;                     // fields.xdmf beside fields.h5 for ParaView
  } output;

  struct Validation {
    std::string reference;  // "" | poiseuille | couette | poiseuille_inlet_outlet | power_law_poiseuille | ...
  } validation;

  struct Reference {
    double velocity_m_s = 0;  // 0: derived from the boundaries and body force
    double length_m = 0;      // 0: the channel width or the inlet opening
  } reference;

  nlohmann::json resolved;  // the case as read, with every default filled in
};

}  // namespace hemo
