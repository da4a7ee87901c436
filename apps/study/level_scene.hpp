#pragma once
// The scenes of a refinement study: the case at refinement k has dx_k = dx_0 2^-k (k < 0: coarser than the
// case), with the time step set by one of two scalings (Krueger et al. 2017, "The Lattice Boltzmann Method",
// sec. 7.3.2):
//   diffusive  tau fixed:      dt_k = dt_0 4^-k   (dt ~ dx^2; nu_lb fixed, Ma_k = Ma_0 2^-k -> compressibility
//                                                 error falls as dx^2 with the discretisation error)
//   acoustic   dt/dx fixed:    dt_k = dt_0 2^-k   (dt ~ dx; u_lb and Ma fixed, nu_lb = nu dt / dx^2 doubles per
//                                                 halving: tau_k - 1/2 = (tau_0 - 1/2) 2^k; the compressibility
//                                                 error O(Ma^2) does not fall with dx)
// where tau_0 = 1/2 + 3 nu dt_0 / dx_0^2 (c_s^2 = 1/3) and nu is the case's reference kinematic viscosity.
// Run length: run.duration_s and run.cycles are physical and kept; run.steps and every interval in steps
// (check, timeseries, output) are scaled by dt_0 / dt_k so that the same physical times are reached and the
// steady-state test compares the same physical interval; run.steady_tolerance is kept.
// Geometry: channel, box and the parametric shapes re-rasterise at dx_k (their lengths must be whole multiples of
// dx_k); image masks have one dx (their pixel size) and cannot be refined.
//
// Variants: "key=v1,v2;key2=w1" lists values of one setting at a time (the others keep the case's values).
// Keys: collision (bgk|trt|regularized|mrt), walls (halfway|bouzidi), precision (double|float),
// Lambda (> 0, the TRT magic parameter), initial (rest|inlet_profile).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hemo/coupling/scene.hpp"

namespace hemo::study {

enum class TimeScaling { diffusive, acoustic };

inline std::string format_number(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

inline TimeScaling parse_scaling(const std::string& s) {
  if (s == "diffusive") return TimeScaling::diffusive;
  if (s == "acoustic") return TimeScaling::acoustic;
  throw std::invalid_argument("--scaling: expected diffusive or acoustic, got \"" + s + "\"");
}
inline const char* scaling_name(TimeScaling s) { return s == TimeScaling::diffusive ? "diffusive" : "acoustic"; }

// What the case's own dx gives: tau_0 and dt_0 [s].
struct BaseLattice {
  double dx_m = 0, dt_s = 0, tau = 0, nu_m2_s = 0;
};

inline BaseLattice base_lattice(const Scene& s) {
  constexpr double cs2 = 1.0 / 3.0;
  BaseLattice b;
  b.dx_m = s.geometry.dx_m;
  b.nu_m2_s = s.fluid.kinematic_viscosity();
  if (!(b.dx_m > 0)) throw std::invalid_argument("geometry.dx_m must be > 0");
  if (!(b.nu_m2_s > 0)) throw std::invalid_argument("fluid: the reference viscosity must be > 0 for a study");
  if (s.lbm.tau) {
    b.tau = *s.lbm.tau;
    b.dt_s = (b.tau - 0.5) * cs2 * b.dx_m * b.dx_m / b.nu_m2_s;
  } else if (s.lbm.dt_s) {
    b.dt_s = *s.lbm.dt_s;
    b.tau = 0.5 + b.nu_m2_s * b.dt_s / (cs2 * b.dx_m * b.dx_m);
  } else {
    throw std::invalid_argument("lbm: a study refines tau or dt_s; give one of them instead of mach_target");
  }
  return b;
}

struct LevelLattice {
  int refinement = 0;     // k: dx = dx_0 2^-k
  double dx_m = 0, dt_s = 0, tau = 0;
  double dt_ratio = 1;    // dt_k / dt_0
};

inline LevelLattice level_lattice(const BaseLattice& b, int k, TimeScaling scaling) {
  LevelLattice l;
  l.refinement = k;
  l.dx_m = std::ldexp(b.dx_m, -k);
  l.dt_ratio = scaling == TimeScaling::diffusive ? std::ldexp(1.0, -2 * k) : std::ldexp(1.0, -k);
  l.dt_s = b.dt_s * l.dt_ratio;
  l.tau = scaling == TimeScaling::diffusive ? b.tau : 0.5 + (b.tau - 0.5) * std::ldexp(1.0, k);
  return l;
}

inline long scaled_steps(long steps, double dt_ratio) {
  return steps > 0 ? std::max(1L, std::lround(double(steps) / dt_ratio)) : steps;
}

// Checks that the case can be run at refinement k (throws std::invalid_argument with one line saying why not).
inline void check_refinable(const Scene& s, const LevelLattice& l) {
  const bool image = s.geometry.type == GeometryType::Image;
  if (image && l.refinement != 0)
    throw std::invalid_argument("geometry.type image: a mask has one pixel size (dx_m = " +
                                format_number(s.geometry.dx_m) +
                                " m) and cannot be refined; run --levels 1 --coarsen 0, or use a parametric geometry");
  if (!(l.tau > 0.5))
    throw std::invalid_argument("refinement " + std::to_string(l.refinement) + ": tau = " + format_number(l.tau) +
                                " <= 0.5 (unstable); use fewer coarse levels or a larger tau");
  if (!image) {
    const std::pair<const char*, double> sizes[] = {{"length", s.geometry.length_m},
                                                    {"width/height", s.geometry.width_m}};
    for (const auto& [name, len] : sizes) {
      const double n = len / l.dx_m;
      if (std::abs(n - std::round(n)) > 1e-6 || std::round(n) < 1)
        throw std::invalid_argument(std::string("geometry ") + name + " " + format_number(len) +
                                    " m is not a whole number of cells at dx = " + format_number(l.dx_m) +
                                    " m (refinement " + std::to_string(l.refinement) + "); use fewer coarse levels");
    }
  }
}

// The case at refinement k: dx, the time step (tau for diffusive scaling, dt_s for acoustic), and the step counts.
inline Scene scene_for_level(const Scene& base, int k, TimeScaling scaling) {
  const BaseLattice b = base_lattice(base);
  const LevelLattice l = level_lattice(b, k, scaling);
  check_refinable(base, l);
  Scene s = base;
  s.geometry.dx_m = l.dx_m;
  s.geometry.mask_png.clear();
  if (scaling == TimeScaling::diffusive) {
    s.lbm.tau = l.tau;
    s.lbm.dt_s.reset();
  } else {
    s.lbm.dt_s = l.dt_s;
    s.lbm.tau.reset();
  }
  if (s.run.steps) s.run.steps = scaled_steps(*s.run.steps, l.dt_ratio);
  s.run.check_interval_steps = scaled_steps(s.run.check_interval_steps, l.dt_ratio);
  s.run.timeseries_interval_steps = scaled_steps(s.run.timeseries_interval_steps, l.dt_ratio);
  s.run.output_interval_steps = scaled_steps(s.run.output_interval_steps, l.dt_ratio);
  return s;
}

struct Variant {
  std::string key, value;
  std::string label() const { return key.empty() ? "case" : key + "=" + value; }
};

// "collision=bgk,trt;walls=halfway,bouzidi" -> {collision=bgk, collision=trt, walls=halfway, walls=bouzidi}.
inline std::vector<Variant> parse_variants(const std::string& spec) {
  std::vector<Variant> out;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t end = std::min(spec.find(';', start), spec.size());
    const std::string group = spec.substr(start, end - start);
    start = end + 1;
    if (group.empty()) continue;
    const std::size_t eq = group.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 >= group.size())
      throw std::invalid_argument("--variants: \"" + group + "\" is not key=value[,value...]");
    const std::string key = group.substr(0, eq);
    std::size_t v0 = eq + 1;
    while (v0 <= group.size()) {
      const std::size_t v1 = std::min(group.find(',', v0), group.size());
      const std::string value = group.substr(v0, v1 - v0);
      v0 = v1 + 1;
      if (value.empty()) throw std::invalid_argument("--variants: empty value for " + key);
      out.push_back({key, value});
    }
  }
  if (out.empty()) throw std::invalid_argument("--variants: no key=value given");
  return out;
}

// The case's own value of a variant key (as text), to tell a variant that changes nothing.
inline bool variant_is_case_value(const Scene& s, const Variant& v) {
  if (v.key.empty()) return true;
  if (v.key == "collision") return parse<lbm::CollisionKind>(v.value) == s.lbm.collision;
  if (v.key == "walls") return parse<WallRule>(v.value) == s.lbm.walls;
  if (v.key == "precision") return parse<Precision>(v.value) == s.lbm.precision;
  if (v.key == "initial") return parse<InitialState>(v.value) == s.run.initial;
  if (v.key == "Lambda") {
    try {
      return std::stod(v.value) == s.lbm.Lambda;
    } catch (const std::exception&) {
      return false;
    }
  }
  return false;
}

// Sets the variant's value in the scene; throws std::invalid_argument naming an unknown key or a bad value.
// The choice a variant's value names (scene_names.hpp), or std::invalid_argument listing the spellings.
template <class E>
E variant_choice(const Variant& v) {
  if (const auto e = parse<E>(v.value)) return *e;
  throw std::invalid_argument("--variants: " + v.key + " must be one of " + name_list<E>("|") + ", got \"" + v.value +
                              "\"");
}

inline void apply_variant(Scene& s, const Variant& v) {
  if (v.key.empty()) return;
  if (v.key == "collision") {
    s.lbm.collision = variant_choice<lbm::CollisionKind>(v);
  } else if (v.key == "walls") {
    s.lbm.walls = variant_choice<WallRule>(v);
  } else if (v.key == "precision") {
    s.lbm.precision = variant_choice<Precision>(v);
  } else if (v.key == "initial") {
    s.run.initial = variant_choice<InitialState>(v);
  } else if (v.key == "Lambda") {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(v.value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != v.value.size() || !(x > 0))
      throw std::invalid_argument("--variants: Lambda must be a number > 0, got \"" + v.value + "\"");
    s.lbm.Lambda = x;
  } else {
    throw std::invalid_argument("--variants: unknown key \"" + v.key +
                                "\" (known: collision, walls, precision, Lambda, initial)");
  }
}

}  // namespace hemo::study
