#pragma once
// Compliant wall particles loaded directly by a pressure field, with no fluid particles: the SPH module's
// compliant wall (wall_boundary.hpp, wall_spring_law.hpp) reduced to what a transmural pressure moves. Particle k
// sits at the rest wall point x_k with the unit normal n_k out of the lumen and moves along it by xi_k (> 0: the
// lumen widens), per unit wall area:
//   m xi_k'' = phi_k (p(x_k + xi_k n_k) - p_w) - K(|xi_k|) xi_k - c xi_k'
//   m  [kg/m^2] areal mass of the wall,  p_w [Pa] the pressure at which the wall is unloaded,
//   K  [Pa/m]   stiffness per unit area: s_k K0 (linear law) or s_k K0 exp(|xi| / d0) (exponential, Fung 1967),
//               s_k the particle's stiffness factor (1, or a plaque's),
//   c  [Pa s/m] damping 2 zeta sqrt(s_k K0 m) (zeta of the particle's own spring),
//   phi_k in [0, 1] the clamp: 0 at a fixed end, rising to 1 away from it, so that the moving wall meets the
//               fixed openings continuously.
// Each spring is anchored at its own rest point (the independent-ring or Winkler law of the SPH wall particles,
// whose anchors do not couple neighbours either), so a 2D straight channel of width W with walls of stiffness K0
// has dA / dp = 2 L / K0 over its length L, i.e. the distensibility D_s = dA / (A dp) = 2 / (K0 W): K0 = 2 / (D_s W).
// Time step (advance): backward Euler with spring and damping implicit at the stiffness of xi^n,
//   v^{n+1} (1 + dt c / m + dt^2 K / m) = v^n + dt (F - K xi^n) / m,   xi^{n+1} = xi^n + dt v^{n+1},
// stable at any dt, and at rest exactly the static answer xi = phi F / K.
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "hemo/sph/wall_spring_law.hpp"

namespace hemo::sph {

template <int D>
class PressureLoadedWall {
 public:
  using Point = std::array<double, D>;

  struct Parameters {
    WallLaw law = WallLaw::linear;
    double stiffness_Pa_m = 0;       // K0 > 0
    double stiffening_length_m = 0;  // d0 of the exponential law
    double areal_mass_kg_m2 = 0;     // m > 0
    double damping_ratio = 1;        // zeta >= 0
    double unloaded_pressure_Pa = 0; // p_w
    bool held = false;               // loads measured, xi and v stay 0 (the rigid limit)
  };

  explicit PressureLoadedWall(const Parameters& p) : p_(p) {
    if (!(p.stiffness_Pa_m > 0)) throw std::invalid_argument("PressureLoadedWall: stiffness must be > 0");
    if (!(p.areal_mass_kg_m2 > 0)) throw std::invalid_argument("PressureLoadedWall: areal mass must be > 0");
    if (!(p.damping_ratio >= 0)) throw std::invalid_argument("PressureLoadedWall: damping ratio must be >= 0");
    if (p.law == WallLaw::exponential && !(p.stiffening_length_m > 0))
      throw std::invalid_argument("PressureLoadedWall: the exponential law needs a stiffening length > 0");
  }

  // A particle at rest point x with the outward unit normal n, clamp phi and stiffness factor s_k; returns its
  // index.
  std::size_t add(const Point& x, const Point& n, double phi, double stiffness_factor = 1) {
    if (!(stiffness_factor > 0)) throw std::invalid_argument("PressureLoadedWall: stiffness factor must be > 0");
    rest_.push_back(x);
    normal_.push_back(n);
    clamp_.push_back(phi);
    factor_.push_back(stiffness_factor);
    damping_.push_back(2 * p_.damping_ratio * std::sqrt(stiffness_factor * p_.stiffness_Pa_m * p_.areal_mass_kg_m2));
    xi_.push_back(0);
    v_.push_back(0);
    load_.push_back(0);
    return rest_.size() - 1;
  }

  std::size_t size() const { return rest_.size(); }
  const Parameters& parameters() const { return p_; }
  const Point& rest(std::size_t k) const { return rest_[k]; }
  const Point& normal(std::size_t k) const { return normal_[k]; }
  double clamp(std::size_t k) const { return clamp_[k]; }
  double displacement(std::size_t k) const { return xi_[k]; }   // xi [m], outward
  double velocity(std::size_t k) const { return v_[k]; }        // xi' [m/s], outward
  double load(std::size_t k) const { return load_[k]; }         // the last transmural pressure p - p_w [Pa]
  // The displaced wall point x_k + xi_k n_k, moved by `inward` [m] back into the lumen.
  Point position(std::size_t k, double inward = 0) const {
    Point x = rest_[k];
    for (int a = 0; a < D; ++a) x[a] += (xi_[k] - inward) * normal_[k][a];
    return x;
  }
  double stiffness_factor(std::size_t k) const { return factor_[k]; }
  double stiffness(std::size_t k, double xi) const {  // K of particle k at displacement xi [Pa/m]
    const double K0 = factor_[k] * p_.stiffness_Pa_m;
    return p_.law == WallLaw::exponential ? K0 * std::exp(std::abs(xi) / p_.stiffening_length_m) : K0;
  }

  // One step of dt [s]; pressure_Pa(k) is the absolute pressure on particle k's displaced wall. A held wall
  // only takes its loads.
  template <class Pressure>
  void advance(double dt, const Pressure& pressure_Pa) {
    const double m = p_.areal_mass_kg_m2;
    const std::ptrdiff_t n = std::ptrdiff_t(rest_.size());
#pragma omp parallel for schedule(static) if (n > 512)
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      load_[k] = pressure_Pa(k) - p_.unloaded_pressure_Pa;
      if (p_.held) continue;
      const double K = stiffness(std::size_t(k), xi_[k]), c = damping_[k];
      const double F = clamp_[k] * load_[k];
      v_[k] = (v_[k] + dt * (F - K * xi_[k]) / m) / (1 + dt * c / m + dt * dt * K / m);
      xi_[k] += dt * v_[k];
    }
  }

  // Particle k moved by another model (the SPH wall particles): its displacement and velocity taken as they are,
  // with the transmural pressure it carries. A held wall only takes its load.
  void take(std::size_t k, double xi, double v, double load) {
    load_[k] = load;
    if (p_.held) return;
    xi_[k] = xi;
    v_[k] = v;
  }

  // Checkpoint access: the state is (xi, v) per particle.
  std::vector<double>& displacements() { return xi_; }
  std::vector<double>& velocities() { return v_; }

 private:
  Parameters p_;
  std::vector<Point> rest_, normal_;
  std::vector<double> clamp_, factor_, damping_, xi_, v_, load_;
};

}  // namespace hemo::sph
