#pragma once
// Every key of the case file, declared once (hemo/io/case_key.hpp): its JSON path, its default, its unit and its
// meaning. The CaseReader reads each key through its declaration here, so the default it fills in (and writes to
// case.resolved.json) is the one written below; the Scene's member initialisers take the same values; and
// case_keys_markdown() renders the README's case-format table (hemo-solve --case-keys prints it). A default that
// is not one value is given as a rule in words: Required (the case must give the key, or one of a group),
// Derived (the reader derives it, e.g. "length_m / 2"), or a value with what it stands for ("0: 4 dx").
// tests/unit/io/test_case_keys.cpp checks that the reader accepts every key listed here and no other, each at its
// listed default.
//
// Paths: <face> stands for each face (left, right: x; bottom, top: y; back, front: z, 3D only); an object of
// /boundaries/<face>/outlets takes the keys of /boundaries/<face> that belong to a Windkessel.
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "hemo/coupling/scene_names.hpp"
#include "hemo/io/case_key.hpp"
#include "hemo/lbm/collision.hpp"

namespace hemo::keys {

using io::Derived;
using io::Key;
using io::ListOf;
using io::Required;
using io::Section;
using io::ZeroVector;
using Number = Key<double>;
using Count = Key<long>;
using Flag = Key<bool>;
using Text = Key<std::string_view>;
using CollisionKind = lbm::CollisionKind;
using PocketPolicy = geometry::PocketPolicy;
using StenosisWalls = geometry::StenosisWalls;
using InletProfileShape = inflow::InletProfileShape;
using WallLaw = sph::WallLaw;
using DensityMode = sph::DensityMode;
using RefillRule = lbm::RefillRule;

// The case's root.
inline constexpr Key<Required<std::string>> case_name{
    .path = "/name", .meaning = "the case name (no '/', '\\' or control characters)"};
inline constexpr Key<Required<Section>> geometry_block{
    .path = "/geometry", .meaning = "the domain: a channel or box, an image mask, or a parametric vessel"};
inline constexpr Key<Required<Section>> fluid_block{.path = "/fluid", .meaning = "density and viscosity"};
inline constexpr Key<Required<Section>> lbm_block{.path = "/lbm", .meaning = "the lattice Boltzmann method"};
inline constexpr Key<Section> body_force_block{.path = "/body_force", .meaning = "a uniform body force"};
inline constexpr Key<Derived<Section>> boundaries_block{
    .path = "/boundaries",
    .meaning = "the domain faces",
    .rule = "required for an image or parametric geometry (its inlet and outlet); else every face at its default"};
inline constexpr Key<Required<Section>> run_block{.path = "/run", .meaning = "run length, intervals, stability guard"};
inline constexpr Key<Derived<Section>> sph_block{
    .path = "/sph",
    .meaning = "SPH particles on the same geometry, with compliant walls; needs a velocity inlet on the left and "
               "an outlet on the right",
    .rule = "absent: no particles are allocated or stepped"};
inline constexpr Key<Derived<Section>> compliant_wall_block{
    .path = "/compliant_wall",
    .meaning = "two-way compliant walls: the LBM pressure loads wall particles whose displacement moves the "
               "lattice's walls (2D, Bouzidi walls)",
    .rule = "absent: the lumen is rigid"};
inline constexpr Key<Section> output_block{.path = "/output", .meaning = "where and what to write"};
inline constexpr Key<Section> validation_block{.path = "/validation", .meaning = "comparison with a reference"};
inline constexpr Key<Section> reference_block{.path = "/reference", .meaning = "scales of the Reynolds number"};

namespace geometry {
inline constexpr Key<Required<GeometryType>> type{
    .path = "/geometry/type",
    .meaning = "the domain (a channel: periodic in x, walls at y = 0 and y = W by default; a box: walls on every "
               "face)"};
inline constexpr Key<Required<double>> dx_m{
    .path = "/geometry/dx_m", .unit = "m", .meaning = "lattice spacing (for an image: metres per pixel)"};
inline constexpr Text write_mask_png{
    .path = "/geometry/write_mask_png", .fallback = "", .meaning = "also write the mask as PNG to this file"};
inline constexpr Key<Required<double>> length_m{
    .path = "/geometry/length_m", .unit = "m",
    .meaning = "channel, box, stenosis, bifurcation: the domain along x, a whole number of cells"};
inline constexpr Key<Required<double>> width_m{
    .path = "/geometry/width_m", .unit = "m", .meaning = "channel, box: the domain along y, a whole number of cells"};
inline constexpr Key<Required<double>> height_m{
    .path = "/geometry/height_m", .unit = "m",
    .meaning = "stenosis, bifurcation: the domain along y, a whole number of cells"};
inline constexpr Key<Derived<double>> depth_m{
    .path = "/geometry/depth_m", .unit = "m",
    .meaning = "channel, box: the domain along z, a whole number of cells; makes the case 3D (faces back, front)",
    .rule = "absent: a 2D case"};
}  // namespace geometry

namespace image {
inline constexpr Key<Required<std::string>> file{
    .path = "/geometry/file", .meaning = "image: the mask (a relative path is taken from the case file's directory)"};
inline constexpr Number threshold{.path = "/geometry/threshold", .fallback = 0.5,
                                  .meaning = "image: a normalised grey level >= threshold is fluid, in (0, 1]"};
inline constexpr Flag invert{.path = "/geometry/invert", .fallback = false, .meaning = "image: swap fluid and solid"};
inline constexpr Key<PocketPolicy> pockets{.path = "/geometry/pockets", .fallback = PocketPolicy::remove,
                                           .meaning = "image: fluid pockets not connected to the inlet"};
}  // namespace image

namespace stenosis {
inline constexpr Key<Required<double>> lumen_diameter_m{
    .path = "/geometry/lumen_diameter_m", .unit = "m", .meaning = "stenosis: the unobstructed lumen D, centred"};
inline constexpr Key<Required<double>> severity_percent{
    .path = "/geometry/severity_percent", .unit = "%",
    .meaning = "stenosis: the diameter reduction at the throat, in [0, 100)"};
inline constexpr Key<Derived<double>> centre_x_m{
    .path = "/geometry/centre_x_m", .unit = "m", .meaning = "stenosis: x of the throat, x0",
    .rule = "length_m / 2"};
inline constexpr Key<Required<double>> sigma_m{
    .path = "/geometry/sigma_m", .unit = "m",
    .meaning = "stenosis: width of the Gaussian intrusion delta(x) = delta_max exp(-(x - x0)^2 / (2 sigma^2))"};
inline constexpr Key<StenosisWalls> walls{.path = "/geometry/walls", .fallback = StenosisWalls::both,
                                          .meaning = "stenosis: the walls that narrow (one: an eccentric plaque)"};
}  // namespace stenosis

namespace cylinder {  // defaults: the DFG 2D-1 benchmark geometry (Schaefer & Turek 1996)
inline constexpr Number length_m{.path = "/geometry/length_m", .fallback = 2.2, .unit = "m",
                                 .meaning = "cylinder: the domain along x"};
inline constexpr Number height_m{.path = "/geometry/height_m", .fallback = 0.41, .unit = "m",
                                 .meaning = "cylinder: the domain along y"};
inline constexpr Number centre_x_m{.path = "/geometry/centre_x_m", .fallback = 0.2, .unit = "m",
                                   .meaning = "cylinder: x of the centre"};
inline constexpr Number centre_y_m{.path = "/geometry/centre_y_m", .fallback = 0.2, .unit = "m",
                                   .meaning = "cylinder: y of the centre"};
inline constexpr Number radius_m{.path = "/geometry/radius_m", .fallback = 0.05, .unit = "m",
                                 .meaning = "cylinder: the radius"};
}  // namespace cylinder

namespace bifurcation {
inline constexpr Key<Required<double>> parent_width_m{
    .path = "/geometry/parent_width_m", .unit = "m", .meaning = "bifurcation: width of the parent vessel"};
inline constexpr Key<Required<double>> upper_daughter_width_m{
    .path = "/geometry/upper_daughter_width_m", .unit = "m", .meaning = "bifurcation: width of the upper daughter"};
inline constexpr Key<Required<double>> lower_daughter_width_m{
    .path = "/geometry/lower_daughter_width_m", .unit = "m", .meaning = "bifurcation: width of the lower daughter"};
inline constexpr Key<Required<double>> branch_angle_deg{
    .path = "/geometry/branch_angle_deg", .unit = "deg", .meaning = "bifurcation: angle between the daughters"};
inline constexpr Key<Required<double>> bifurcation_x_m{
    .path = "/geometry/bifurcation_x_m", .unit = "m", .meaning = "bifurcation: x of the branch point"};
}  // namespace bifurcation

namespace fluid {
inline constexpr Number density_kg_m3{
    .path = "/fluid/density_kg_m3", .fallback = 1060.0, .unit = "kg/m^3", .meaning = "density"};
inline constexpr Key<Required<Section>> viscosity_block{
    .path = "/fluid/viscosity", .meaning = "the viscosity model and its parameters, or a preset"};
}  // namespace fluid

namespace viscosity {
inline constexpr Key<Derived<std::string>> preset{
    .path = "/fluid/viscosity/preset", .meaning = "instead of model: a published blood model",
    .rule = "absent: the model given"};
inline constexpr Key<ViscosityModelType> model{
    .path = "/fluid/viscosity/model", .fallback = ViscosityModelType::Newtonian, .meaning = "the viscosity model"};
inline constexpr Key<Required<double>> mu_Pa_s{
    .path = "/fluid/viscosity/mu_Pa_s", .unit = "Pa s", .meaning = "newtonian: the viscosity"};
inline constexpr Key<Required<double>> K_Pa_sn{
    .path = "/fluid/viscosity/K_Pa_sn", .unit = "Pa s^n",
    .meaning = "power_law: the consistency K of mu = K gamma_dot^(n - 1)"};
inline constexpr Key<Required<double>> n{
    .path = "/fluid/viscosity/n", .meaning = "power_law, carreau, carreau_yasuda: the power-law index n"};
inline constexpr Number mu_min_Pa_s{.path = "/fluid/viscosity/mu_min_Pa_s", .fallback = 0.0, .unit = "Pa s",
                                    .meaning = "power_law: lower bound of the viscosity"};
inline constexpr Number mu_max_Pa_s{.path = "/fluid/viscosity/mu_max_Pa_s", .fallback = 1e3, .unit = "Pa s",
                                    .meaning = "power_law: upper bound of the viscosity"};
inline constexpr Key<Required<double>> mu0_Pa_s{
    .path = "/fluid/viscosity/mu0_Pa_s", .unit = "Pa s", .meaning = "carreau, carreau_yasuda: zero-shear viscosity"};
inline constexpr Key<Required<double>> mu_inf_Pa_s{
    .path = "/fluid/viscosity/mu_inf_Pa_s", .unit = "Pa s",
    .meaning = "carreau, carreau_yasuda: high-shear viscosity"};
inline constexpr Key<Required<double>> lambda_s{
    .path = "/fluid/viscosity/lambda_s", .unit = "s", .meaning = "carreau, carreau_yasuda: relaxation time"};
inline constexpr Key<Required<double>> a{
    .path = "/fluid/viscosity/a", .meaning = "carreau_yasuda: the transition exponent a"};
inline constexpr Key<Required<double>> tau_y_Pa{
    .path = "/fluid/viscosity/tau_y_Pa", .unit = "Pa", .meaning = "casson: the yield stress"};
inline constexpr Key<Required<double>> mu_p_Pa_s{
    .path = "/fluid/viscosity/mu_p_Pa_s", .unit = "Pa s", .meaning = "casson: the plastic viscosity"};
inline constexpr Number m_s{.path = "/fluid/viscosity/m_s", .fallback = 100.0, .unit = "s",
                            .meaning = "casson: the regularisation time m (larger: closer to the ideal law)"};
inline constexpr Key<Derived<double>> reference_mu_Pa_s{
    .path = "/fluid/viscosity/reference_mu_Pa_s", .unit = "Pa s",
    .meaning = "the viscosity that sets tau (or is set by dt_s)",
    .rule = "the high-shear viscosity: mu, mu_inf, mu_p, or K for the power law"};
inline constexpr Number tau_min{.path = "/fluid/viscosity/tau_min", .fallback = 0.501,
                                .meaning = "lower bound of the local relaxation time (> 0.5); clamped cells are "
                                           "counted in the summary"};
inline constexpr Number tau_max{.path = "/fluid/viscosity/tau_max", .fallback = 10.0,
                                .meaning = "upper bound of the local relaxation time"};
}  // namespace viscosity

namespace lbm {
inline constexpr Key<CollisionKind> collision{
    .path = "/lbm/collision", .fallback = CollisionKind::TRT, .meaning = "the collision operator"};
inline constexpr Number Lambda{
    .path = "/lbm/Lambda", .fallback = hemo::lbm::Lambda_midlink,
    .meaning = "TRT magic parameter (3/16: the halfway wall exactly mid-link for Poiseuille flow)"};
inline constexpr Key<Required<double>> tau{
    .path = "/lbm/tau", .meaning = "the relaxation time; then dt = (tau - 1/2) dx^2 / (3 nu)",
    .rule = "one of tau, dt_s and mach_target"};
inline constexpr Key<Required<double>> dt_s{
    .path = "/lbm/dt_s", .unit = "s", .meaning = "the time step; then tau = 1/2 + 3 nu dt / dx^2",
    .rule = "one of tau, dt_s and mach_target"};
inline constexpr Key<Required<double>> mach_target{
    .path = "/lbm/mach_target",
    .meaning = "the lattice Mach number of the fastest flow the geometry implies (the inlet peak x its profile "
               "factor x the 2D continuity ratio D / d_min): then dt = Ma dx / (sqrt(3) u), below run.mach_limit",
    .rule = "one of tau, dt_s and mach_target"};
inline constexpr Key<Precision> precision{
    .path = "/lbm/precision", .fallback = Precision::Double,
    .meaning = "the lattice's floating type (populations are stored shifted by their weights)"};
inline constexpr Key<WallRule> walls{
    .path = "/lbm/walls", .fallback = WallRule::Halfway,
    .meaning = "bounce-back at the walls: mid-link, or interpolated with the exact q (images: from the signed "
               "distance)"};
inline constexpr Number smagorinsky_constant{
    .path = "/lbm/smagorinsky_constant", .fallback = 0.0,
    .meaning = "C of the Smagorinsky subgrid viscosity nu_t = (C dx)^2 |S|, below 1 (0: off; 0.1 to 0.2 usual)"};
inline constexpr Count threads{
    .path = "/lbm/threads", .fallback = 0,
    .meaning = "OpenMP threads of the collide-stream (results do not depend on it)",
    .rule = "measured, one thread against all of --threads"};
}  // namespace lbm

namespace body_force {
inline constexpr Key<ZeroVector> acceleration_m_s2{
    .path = "/body_force/acceleration_m_s2", .unit = "m/s^2",
    .meaning = "uniform body force per unit mass (Guo forcing), [x, y] (3D: [x, y, z])"};
inline constexpr Number oscillation_frequency_Hz{
    .path = "/body_force/oscillation_frequency_Hz", .fallback = 0.0, .unit = "Hz",
    .meaning = "> 0: the force is g cos(2 pi f t) (Womersley flow)"};
}  // namespace body_force

namespace face {
inline constexpr Key<Derived<Section>> block{
    .path = "/boundaries/<face>",
    .meaning = "one face: left, right (x), bottom, top (y), back, front (z, 3D only)",
    .rule = "`{\"type\": \"periodic\"}` for a channel's left, right, back and front, else `{\"type\": \"wall\"}`; "
            "left and right required for an image or parametric geometry"};
inline constexpr Key<Required<FaceType>> type{
    .path = "/boundaries/<face>/type",
    .meaning = "the face's condition (velocity_inlet, pressure_outlet, windkessel: left and right only; 3D: "
               "periodic and wall only)",
    .rule = "in a face given; a face left out: see /boundaries/<face>"};
inline constexpr Key<ZeroVector> velocity_m_s{
    .path = "/boundaries/<face>/velocity_m_s", .unit = "m/s",
    .meaning = "moving_wall: the wall's velocity [x, y] (3D: [x, y, z]), along the wall"};
inline constexpr Key<Required<double>> mean_velocity_m_s{
    .path = "/boundaries/<face>/mean_velocity_m_s", .unit = "m/s",
    .meaning = "velocity_inlet: a constant cross-section mean velocity along the inward normal",
    .rule = "one of mean_velocity_m_s and waveform"};
inline constexpr Key<Required<Section>> waveform{
    .path = "/boundaries/<face>/waveform",
    .meaning = "velocity_inlet: the cross-section mean velocity as a waveform of time",
    .rule = "one of mean_velocity_m_s and waveform"};
inline constexpr Number ramp_s{.path = "/boundaries/<face>/ramp_s", .fallback = 0.0, .unit = "s",
                               .meaning = "velocity_inlet: a smooth (cosine) start-up ramp"};
inline constexpr Key<InletProfileShape> profile{
    .path = "/boundaries/<face>/profile", .fallback = InletProfileShape::Parabolic,
    .meaning = "velocity_inlet: the profile across the opening (womersley: analytic, from the waveform's "
               "harmonics)"};
inline constexpr Number pressure_Pa{.path = "/boundaries/<face>/pressure_Pa", .fallback = 0.0, .unit = "Pa",
                                    .meaning = "pressure_outlet: the imposed pressure"};
inline constexpr Number sponge_length_m{
    .path = "/boundaries/<face>/sponge_length_m", .fallback = 0.0, .unit = "m",
    .meaning = "open faces: a viscous sponge over this length in front of the face (0: none); the flow inside is "
               "not physical"};
inline constexpr Number sponge_viscosity_factor{
    .path = "/boundaries/<face>/sponge_viscosity_factor", .fallback = 10.0,
    .meaning = "open faces with a sponge: the viscosity rises smoothly (xi^2 (3 - 2 xi)) to this factor times the "
               "reference viscosity at the face"};
}  // namespace face

namespace waveform {
inline constexpr Key<Required<WaveformType>> type{
    .path = "/boundaries/<face>/waveform/type", .meaning = "the waveform of the inlet's mean velocity"};
inline constexpr Key<Required<double>> value_m_s{
    .path = "/boundaries/<face>/waveform/value_m_s", .unit = "m/s", .meaning = "constant: the value"};
inline constexpr Key<Required<double>> mean_m_s{
    .path = "/boundaries/<face>/waveform/mean_m_s", .unit = "m/s", .meaning = "sinusoid, zhong: the cycle mean",
    .rule = "zhong: one of mean_m_s and peak_m_s"};
inline constexpr Key<Required<double>> peak_m_s{
    .path = "/boundaries/<face>/waveform/peak_m_s", .unit = "m/s", .meaning = "zhong: the peak",
    .rule = "one of mean_m_s and peak_m_s"};
inline constexpr Key<Required<double>> amplitude_m_s{
    .path = "/boundaries/<face>/waveform/amplitude_m_s", .unit = "m/s", .meaning = "sinusoid: the amplitude"};
inline constexpr Key<Required<double>> frequency_Hz{
    .path = "/boundaries/<face>/waveform/frequency_Hz", .unit = "Hz", .meaning = "sinusoid: the frequency"};
inline constexpr Number phase_rad{.path = "/boundaries/<face>/waveform/phase_rad", .fallback = 0.0, .unit = "rad",
                                  .meaning = "sinusoid: the phase"};
inline constexpr Key<Required<double>> period_s{
    .path = "/boundaries/<face>/waveform/period_s", .unit = "s", .meaning = "zhong: the cardiac period"};
inline constexpr Key<Derived<double>> table_period_s{
    .path = "/boundaries/<face>/waveform/period_s", .unit = "s",
    .meaning = "table: the period (>= the table's time span; the first value closes the cycle)",
    .rule = "the table's time span"};
inline constexpr Key<Derived<double>> systole_s{
    .path = "/boundaries/<face>/waveform/systole_s", .unit = "s", .meaning = "zhong: the systole, <= period_s",
    .rule = "0.3 period_s"};
inline constexpr Number b_1_s{.path = "/boundaries/<face>/waveform/b_1_s", .fallback = 0.0, .unit = "1/s",
                              .meaning = "zhong: the decay rate b of the systolic pulse"};
inline constexpr Number offset_m_s{.path = "/boundaries/<face>/waveform/offset_m_s", .fallback = 0.0,
                                   .unit = "m/s", .meaning = "zhong: added to the waveform"};
inline constexpr Key<Required<std::string>> file{
    .path = "/boundaries/<face>/waveform/file",
    .meaning = "table: CSV rows of time_s, value (a relative path is taken from the case file's directory)"};
}  // namespace waveform

namespace windkessel {
inline constexpr Key<Derived<Section>> outlets{
    .path = "/boundaries/<face>/outlets",
    .meaning = "windkessel: a list of objects, one per fluid opening of the face (bottom to top), each with the "
               "Windkessel keys below",
    .rule = "absent: one Windkessel for the face, its keys on the face"};
inline constexpr Key<WindkesselModel> model{
    .path = "/boundaries/<face>/model", .fallback = WindkesselModel::RCR,
    .meaning = "windkessel: the lumped outlet (rc: R_p = 0)"};
inline constexpr Number P_d_Pa{.path = "/boundaries/<face>/P_d_Pa", .fallback = 0.0, .unit = "Pa",
                               .meaning = "windkessel: the distal pressure"};
inline constexpr Key<Required<double>> R_p_Pa_s_m3{
    .path = "/boundaries/<face>/R_p_Pa_s_m3", .unit = "Pa s/m^3",
    .meaning = "windkessel rcr: the proximal resistance", .rule = "unless calibrate"};
inline constexpr Key<Required<double>> C_m3_Pa{
    .path = "/boundaries/<face>/C_m3_Pa", .unit = "m^3/Pa", .meaning = "windkessel: the compliance",
    .rule = "unless calibrate"};
inline constexpr Key<Required<double>> R_d_Pa_s_m3{
    .path = "/boundaries/<face>/R_d_Pa_s_m3", .unit = "Pa s/m^3",
    .meaning = "windkessel rcr: the distal resistance", .rule = "unless calibrate"};
inline constexpr Key<Required<double>> R_Pa_s_m3{
    .path = "/boundaries/<face>/R_Pa_s_m3", .unit = "Pa s/m^3", .meaning = "windkessel rc: the resistance",
    .rule = "unless calibrate"};
inline constexpr Key<Derived<double>> initial_pressure_Pa{
    .path = "/boundaries/<face>/initial_pressure_Pa", .unit = "Pa",
    .meaning = "windkessel: the capacitor's initial pressure (the first one is also the lattice's pressure "
               "reference)",
    .rule = "P_d_Pa"};
inline constexpr Key<Derived<double>> initial_pressure_mmHg{
    .path = "/boundaries/<face>/initial_pressure_mmHg", .unit = "mmHg",
    .meaning = "windkessel: instead of initial_pressure_Pa", .rule = "absent: initial_pressure_Pa"};
inline constexpr Number depth_m{
    .path = "/boundaries/<face>/depth_m", .fallback = 0.0, .unit = "m",
    .meaning = "windkessel: the planar model's depth, which turns every opening's 2D flux (per unit depth) into "
               "a flow (one for all openings, so that the flows add up: Windkessels that give it must agree)",
    .rule = "pi D / 4 for the first velocity inlet of width D (else the first opening): the flow of a round "
            "vessel of diameter D"};
inline constexpr Key<Derived<Section>> calibrate{
    .path = "/boundaries/<face>/calibrate",
    .meaning = "windkessel: R and C from target pressures (pulse-pressure method for the inlet waveform's shape)",
    .rule = "absent: R and C given"};
}  // namespace windkessel

namespace calibrate {
inline constexpr Key<Required<double>> mean_pressure_mmHg{
    .path = "/boundaries/<face>/calibrate/mean_pressure_mmHg", .unit = "mmHg",
    .meaning = "the target mean pressure, above P_d_Pa"};
inline constexpr Key<Required<double>> pulse_pressure_mmHg{
    .path = "/boundaries/<face>/calibrate/pulse_pressure_mmHg", .unit = "mmHg",
    .meaning = "the target pulse pressure (max - min)"};
inline constexpr Number mean_flow_m3_s{
    .path = "/boundaries/<face>/calibrate/mean_flow_m3_s", .fallback = 0.0, .unit = "m^3/s",
    .meaning = "the mean flow through the outlet", .rule = "the inlet's mean flow, shared by the outlets"};
inline constexpr Number R_p_fraction_rcr{
    .path = "/boundaries/<face>/calibrate/R_p_fraction", .fallback = 0.09,
    .meaning = "rcr: the share R_p / (R_p + R_d) of the total resistance, in [0, 1)"};
inline constexpr Number R_p_fraction_rc{
    .path = "/boundaries/<face>/calibrate/R_p_fraction", .fallback = 0.0,
    .meaning = "rc: the share of R_p (the model has none)"};
}  // namespace calibrate

namespace run {
inline constexpr Key<Required<long>> steps{
    .path = "/run/steps", .meaning = "the run length in steps", .rule = "one of steps, duration_s and cycles"};
inline constexpr Key<Required<double>> duration_s{
    .path = "/run/duration_s", .unit = "s", .meaning = "the run length in time",
    .rule = "one of steps, duration_s and cycles"};
inline constexpr Key<Required<long>> cycles{
    .path = "/run/cycles", .meaning = "the run length in periods of the inlet waveform",
    .rule = "one of steps, duration_s and cycles"};
inline constexpr Count output_interval_steps{
    .path = "/run/output_interval_steps", .fallback = 0, .unit = "steps",
    .meaning = "snapshot interval of fields.h5", .rule = "the final state only"};
inline constexpr Count timeseries_interval_steps{
    .path = "/run/timeseries_interval_steps", .fallback = 0, .unit = "steps",
    .meaning = "interval of the timeseries.csv rows", .rule = "about 1000 rows per run"};
inline constexpr Count check_interval_steps{
    .path = "/run/check_interval_steps", .fallback = 0, .unit = "steps",
    .meaning = "interval of the stability guard and the steady-state check", .rule = "1% of the run, >= 50 steps"};
inline constexpr Number steady_tolerance{
    .path = "/run/steady_tolerance", .fallback = 0.0,
    .meaning = "stop when the relative change of the velocity field between checks is below this",
    .rule = "off"};
inline constexpr Number mach_limit{.path = "/run/mach_limit", .fallback = 0.3,
                                   .meaning = "stability guard: above this lattice Mach number the run stops as "
                                              "diverged (and a case whose boundary velocity exceeds it is refused)"};
inline constexpr Key<InitialState> initial{
    .path = "/run/initial", .fallback = InitialState::Rest,
    .meaning = "the initial velocity: at rest, or the inlet profile carried along x into the fluid (a fast start "
               "for steady benchmarks)"};
inline constexpr Number periodic_tolerance{
    .path = "/run/periodic_tolerance", .fallback = 0.0,
    .meaning = "periodic inlet, Windkessel outlet: stop once the outlet pressure changes by less than this from one "
               "cycle to the next (max over phase / cycle range)",
    .rule = "off"};
inline constexpr Number density_band{
    .path = "/run/density_band", .fallback = 0.2,
    .meaning = "stability guard: the run stops as diverged if |rho_lattice - 1| exceeds this"};
}  // namespace run

namespace output {
inline constexpr Key<Derived<std::string>> directory{
    .path = "/output/directory", .meaning = "where the outputs go (--out overrides)", .rule = "`out/<name>`"};
inline constexpr Key<ListOf<PictureField>> png{
    .path = "/output/png",
    .meaning = "fields drawn as PNG at each output time and at the end (with openings also timeseries.png)"};
inline constexpr Flag xdmf{.path = "/output/xdmf", .fallback = true,
                           .meaning = "write fields.xdmf beside fields.h5 (for ParaView)"};
}  // namespace output

namespace validation {
inline constexpr Key<ValidationReference> reference{
    .path = "/validation/reference", .fallback = ValidationReference::None,
    .meaning = "compare with an analytic solution or a published benchmark (in summary.json)"};
}  // namespace validation

namespace reference {
inline constexpr Number velocity_m_s{
    .path = "/reference/velocity_m_s", .fallback = 0.0, .unit = "m/s", .meaning = "velocity scale of Re",
    .rule = "the inlet mean, wall speed or body-force Poiseuille mean"};
inline constexpr Number length_m{.path = "/reference/length_m", .fallback = 0.0, .unit = "m",
                                 .meaning = "length scale of Re", .rule = "the channel width or the inlet opening"};
}  // namespace reference

// One row of the table, for rendering and for checking the reader against it.
struct KeyRow {
  enum class Default { Value, Required, Derived };
  std::string path;         // as in the declaration (<face> for each face)
  Default kind = Default::Value;
  nlohmann::json value;     // Value: the default as case.resolved.json shows it (2D for a vector)
  std::string rule;         // what the value stands for, or the rule of a Required or Derived default
  std::string unit, meaning;
  std::vector<std::string> choices;  // the spellings of a choice key
  bool list = false;                 // a list of choices
  bool per_axis = false;             // a vector of `dimension` numbers
};

// Every key, in the order of the README's table.
const std::vector<KeyRow>& case_keys();

// The case-format table in Markdown: | key | default | meaning |, one row per key.
std::string case_keys_markdown();

// The table's path of a key of a case: "/boundaries/left/outlets/1/C_m3_Pa" -> "/boundaries/<face>/C_m3_Pa".
std::string key_pattern(std::string_view json_path);

}  // namespace hemo::keys

// The particle modules' keys (sph, compliant_wall), in their own header for length.
#include "hemo/coupling/case_keys_particles.hpp"
