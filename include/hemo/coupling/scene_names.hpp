#pragma once
// The choices of a scene as enums, each with its one name table: the spelling used in the case file, in
// case.resolved.json, summary.json and messages (hemo/io/case_key.hpp: name(e), parse<E>(text), name_list<E>()).
// The CaseReader parses each choice once (JsonSection::choice, which lists the spellings in its error); nothing
// downstream compares strings. The modules' own enums (collision operator, pocket policy, stenosis walls, inlet
// profile, SPH wall law and density rule) are used as they are, with their tables here in their namespaces.
// scene.hpp includes this header: the enums come before the defaults table (case_keys.hpp), which names them.
#include <array>

#include "hemo/geometry/mask.hpp"          // geometry::PocketPolicy
#include "hemo/geometry/shapes.hpp"        // geometry::StenosisWalls
#include "hemo/inflow/inlet_velocity.hpp"  // inflow::InletProfileShape
#include "hemo/io/case_key.hpp"
#include "hemo/lbm/collision.hpp"          // lbm::CollisionKind
#include "hemo/lbm/refill_rule.hpp"        // lbm::RefillRule
#include "hemo/rheology/viscosity_model.hpp"
#include "hemo/sph/sph_parameters.hpp"     // sph::DensityMode
#include "hemo/sph/wall_spring_law.hpp"    // sph::WallLaw

namespace hemo {

using io::name;
using io::name_list;
using io::parse;

enum class GeometryType { Channel, Box, Image, Stenosis, Cylinder, Bifurcation };
// A domain face's condition (FaceSpec::Type).
enum class FaceType { Periodic, Wall, MovingWall, VelocityInlet, PressureOutlet, Windkessel };
enum class Precision { Double, Float };       // the lattice's floating type
enum class WallRule { Halfway, Bouzidi };     // bounce-back at the wall links: mid-link, or interpolated with q
enum class InitialState { Rest, InletProfile };  // the inlet profile carried along x into the fluid
enum class ValidationReference {
  None, Poiseuille, Couette, PoiseuilleInletOutlet, GeneralizedPoiseuille, Womersley, Dfg2d1
};
enum class PictureField { Velocity, Pressure, Wss, Viscosity };  // PNG pictures at each output time
// What loads the compliant walls: the LBM pressure directly, or the SPH fluid (whose wall particles move them).
enum class WallLoad { LbmPressure, SphFluid };
// How the lattice takes a wall that moved a cell across its centre: over those cells (then every link in place),
// or over the whole band (the reference; both give the same mask and links, coupling/compliant_walls.hpp).
enum class LumenReclassify { FlippedCells, Band };
// Which walls a plaque stiffens: those below the lumen's axis, above it, or both (their outward normal's y sign).
enum class PlaqueSide { Both, Bottom, Top };
// Choices the reader branches on; the Scene holds what they built (the parameters, the waveform, the model).
enum class WindkesselModel { RCR, RC };
enum class WaveformType { Constant, Sinusoid, Zhong, Table };
enum class ViscosityModelType { Newtonian, PowerLaw, Carreau, CarreauYasuda, Casson };

constexpr auto name_table(GeometryType) {
  using enum GeometryType;
  return std::to_array<io::Named<GeometryType>>({{Channel, "channel"}, {Box, "box"}, {Image, "image"},
                                                 {Stenosis, "stenosis"}, {Cylinder, "cylinder"},
                                                 {Bifurcation, "bifurcation"}});
}
constexpr auto name_table(FaceType) {
  using enum FaceType;
  return std::to_array<io::Named<FaceType>>({{Periodic, "periodic"}, {Wall, "wall"}, {MovingWall, "moving_wall"},
                                             {VelocityInlet, "velocity_inlet"}, {PressureOutlet, "pressure_outlet"},
                                             {Windkessel, "windkessel"}});
}
constexpr auto name_table(Precision) {
  return std::to_array<io::Named<Precision>>({{Precision::Double, "double"}, {Precision::Float, "float"}});
}
constexpr auto name_table(WallRule) {
  return std::to_array<io::Named<WallRule>>({{WallRule::Halfway, "halfway"}, {WallRule::Bouzidi, "bouzidi"}});
}
constexpr auto name_table(InitialState) {
  return std::to_array<io::Named<InitialState>>(
      {{InitialState::Rest, "rest"}, {InitialState::InletProfile, "inlet_profile"}});
}
constexpr auto name_table(ValidationReference) {
  using enum ValidationReference;
  return std::to_array<io::Named<ValidationReference>>(
      {{None, "none"}, {Poiseuille, "poiseuille"}, {Couette, "couette"},
       {PoiseuilleInletOutlet, "poiseuille_inlet_outlet"}, {GeneralizedPoiseuille, "generalized_poiseuille"},
       {Womersley, "womersley"}, {Dfg2d1, "dfg_2d1"}});
}
constexpr auto name_table(PictureField) {
  using enum PictureField;
  return std::to_array<io::Named<PictureField>>(
      {{Velocity, "velocity"}, {Pressure, "pressure"}, {Wss, "wss"}, {Viscosity, "viscosity"}});
}
constexpr auto name_table(PlaqueSide) {
  return std::to_array<io::Named<PlaqueSide>>(
      {{PlaqueSide::Both, "both"}, {PlaqueSide::Bottom, "bottom"}, {PlaqueSide::Top, "top"}});
}
constexpr auto name_table(LumenReclassify) {
  return std::to_array<io::Named<LumenReclassify>>(
      {{LumenReclassify::FlippedCells, "flipped_cells"}, {LumenReclassify::Band, "band"}});
}
constexpr auto name_table(WallLoad) {
  return std::to_array<io::Named<WallLoad>>(
      {{WallLoad::LbmPressure, "lbm_pressure"}, {WallLoad::SphFluid, "sph_fluid"}});
}
constexpr auto name_table(WindkesselModel) {
  return std::to_array<io::Named<WindkesselModel>>({{WindkesselModel::RCR, "rcr"}, {WindkesselModel::RC, "rc"}});
}
constexpr auto name_table(WaveformType) {
  using enum WaveformType;
  return std::to_array<io::Named<WaveformType>>(
      {{Constant, "constant"}, {Sinusoid, "sinusoid"}, {Zhong, "zhong"}, {Table, "table"}});
}
// The spellings are the models' own (rheology::Newtonian::name, ...), which summary.json prints.
constexpr auto name_table(ViscosityModelType) {
  using enum ViscosityModelType;
  return std::to_array<io::Named<ViscosityModelType>>(
      {{Newtonian, rheology::Newtonian::name}, {PowerLaw, rheology::PowerLaw::name},
       {Carreau, rheology::Carreau::name}, {CarreauYasuda, rheology::CarreauYasuda::name},
       {Casson, rheology::Casson::name}});
}

namespace lbm {
// The spellings are lbm::collision_name's; the order is the one messages have always listed.
constexpr auto name_table(CollisionKind) {
  using enum CollisionKind;
  return std::to_array<io::Named<CollisionKind>>({{BGK, collision_name(BGK)}, {TRT, collision_name(TRT)},
                                                  {Regularized, collision_name(Regularized)},
                                                  {MRT, collision_name(MRT)}});
}
constexpr auto name_table(RefillRule) {
  using enum RefillRule;
  return std::to_array<io::Named<RefillRule>>({{Equilibrium, "equilibrium"},
                                               {EquilibriumNonEquilibrium, "equilibrium_non_equilibrium"},
                                               {Extrapolation, "extrapolation"}});
}
}  // namespace lbm

namespace geometry {
constexpr auto name_table(PocketPolicy) {
  using enum PocketPolicy;
  return std::to_array<io::Named<PocketPolicy>>({{remove, "remove"}, {keep, "keep"}, {refuse, "refuse"}});
}
constexpr auto name_table(StenosisWalls) {
  using enum StenosisWalls;
  return std::to_array<io::Named<StenosisWalls>>({{both, "both"}, {lower, "lower"}, {upper, "upper"}});
}
}  // namespace geometry

namespace inflow {
constexpr auto name_table(InletProfileShape) {
  using enum InletProfileShape;
  return std::to_array<io::Named<InletProfileShape>>(
      {{Parabolic, "parabolic"}, {Uniform, "uniform"}, {Womersley, "womersley"}});
}
}  // namespace inflow

namespace sph {
constexpr auto name_table(WallLaw) {
  return std::to_array<io::Named<WallLaw>>({{WallLaw::linear, "linear"}, {WallLaw::exponential, "exponential"}});
}
constexpr auto name_table(DensityMode) {
  return std::to_array<io::Named<DensityMode>>(
      {{DensityMode::continuity, "continuity"}, {DensityMode::summation, "summation"}});
}
}  // namespace sph

}  // namespace hemo
