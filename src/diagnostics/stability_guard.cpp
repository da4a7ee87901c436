// StabilityGuard: the divergence check and its diagnosis (stability_guard.hpp).
#include "hemo/diagnostics/stability_guard.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "../io/state_table.hpp"
#include "hemo/coupling/divergence_advice.hpp"
#include "hemo/io/json_section.hpp"
#include "hemo/lbm/units.hpp"

namespace hemo {

StabilityGuard::StabilityGuard(const Scene& scene, const DerivedParameters& params, const GridRecord& grid)
    : scene_(scene), params_(params), grid_(grid) {}

std::string StabilityGuard::cell_text(std::ptrdiff_t c, std::ptrdiff_t origin, const std::string& face_note) const {
  static constexpr const char* axis_names[3] = {"x", "y", "z"};
  const auto p = grid_.coordinates(std::size_t(c));
  std::ostringstream t;
  t << "cell (";
  for (int a = 0; a < grid_.dimension; ++a) t << (a ? ", " : "") << p[std::size_t(a)];
  t << ")";
  for (int a = 0; a < grid_.dimension; ++a)
    t << ", " << axis_names[a] << " = " << (double(p[std::size_t(a)]) + 0.5) * grid_.dx_m << " m";
  if (c == origin) t << face_note;
  return t.str();
}

namespace {
// The lattice Mach number u_max / c_s and the density deviation max |rho - 1| of a health record.
double mach_of(const HealthRecord& h) { return h.u_max / std::sqrt(lbm::UnitConverter::cs2); }
double band_of(const HealthRecord& h) { return std::max(std::abs(h.rho_max - 1.0), std::abs(h.rho_min - 1.0)); }
}  // namespace

bool StabilityGuard::trips(const HealthRecord& h) const {
  return !h.finite || band_of(h) > scene_.run.density_band || mach_of(h) > scene_.run.mach_limit;
}

std::string StabilityGuard::check(const HealthRecord& h, long step, double time_s, const std::string& sph_failure) {
  const auto& sc = scene_;
  const double mach = mach_of(h), band = band_of(h);
  if (h.finite) {
    mach_max_ = std::max(mach_max_, mach);
    density_deviation_max_ = std::max(density_deviation_max_, band);
  }
  if (!sph_failure.empty())
    return "diverged at step " + std::to_string(step) + " (t = " + io::show_number(time_s) + " s): " + sph_failure;
  if (!trips(h)) {
    ok_step_ = step, ok_cell_ = h.worst_cell, ok_mach_ = mach;
    return {};
  }
  // What tripped, in the order trips() tests it.
  const bool mach_alone = h.finite && !(band > sc.run.density_band);
  const std::string what =
      !h.finite ? "non-finite values (NaN or Inf)"
      : !mach_alone
          ? "lattice density left the band 1 +- " + std::to_string(sc.run.density_band) + " (rho in [" +
                std::to_string(h.rho_min) + ", " + std::to_string(h.rho_max) + "])"
          : "lattice Mach number " + std::to_string(mach) + " above the limit " + std::to_string(sc.run.mach_limit);
  const std::ptrdiff_t origin = !h.finite && ok_cell_ >= 0 ? ok_cell_ : h.worst_cell;
  DivergenceContext ctx{sc.lbm.collision, params_.tau, params_.mach_estimate, h.finite ? mach : 0.0, "", false};
  ctx.mach_limit_tripped = mach_alone;
  ctx.mach_limit = sc.run.mach_limit;
  ctx.dt_s = params_.dt_s;
  std::string face_note;
  if (origin >= 0) {
    const auto p = grid_.coordinates(std::size_t(origin));
    for (int f = 0; f < 2 * grid_.dimension; ++f) {
      const FaceSpec& face = sc.faces[std::size_t(f)];
      const int axis = f / 2, along = grid_.extent[std::size_t(axis)];
      const int away = f % 2 == 0 ? p[std::size_t(axis)] : along - 1 - p[std::size_t(axis)];  // cells from the face
      const bool open = face.type == FaceSpec::Type::VelocityInlet || face.type == FaceSpec::Type::PressureOutlet ||
                        face.type == FaceSpec::Type::Windkessel;
      const int near = std::max({8, along / 20, int(std::ceil(face.sponge_length_m / grid_.dx_m))});
      if (open && away < near) {
        ctx.open_face = face_names[std::size_t(f)];
        ctx.open_face_sponge = face.sponge_length_m > 0;
        face_note = away == 0 ? " (on the open " + ctx.open_face + " face)"
                              : " (" + std::to_string(away) + " cells from the open " + ctx.open_face + " face)";
        break;
      }
    }
  }
  std::ostringstream msg;
  msg << "diverged at step " << step << " (t = " << time_s << " s): " << what;
  if (h.worst_cell >= 0) msg << " at " << cell_text(h.worst_cell, origin, face_note);
  if (ok_cell_ >= 0)
    msg << "; at the last passing check (step " << ok_step_ << ") the fastest was "
        << cell_text(ok_cell_, origin, face_note) << ", Mach " << ok_mach_;
  msg << ". Likely cause: " << divergence_advice(ctx);
  return msg.str();
}

void StabilityGuard::state(io::StateTable& table) {
  table.scalar("mach_max", mach_max_);
  table.scalar("density_deviation_max", density_deviation_max_);
}

}  // namespace hemo
