#pragma once
// WeaklyCompressibleSph<D, Real, Walls, PressureKernel>: weakly compressible SPH (WCSPH) with wall particles,
// a signed-distance wall policy, inlet/outlet buffers and compliant (spring-anchored) wall particles.
//
// Equations (fluid particle i, neighbours j within the support 2h; x_ij = x_i - x_j, v_ij = v_i - v_j, e = x_ij/r):
//   density (summation, default)  rho_i = m_i sum_j W(r_ij)             (number-density form, Adami et al. 2012)
//   density (continuity option)   drho_i/dt = rho_i sum_j (m_j/rho_j) v_ij . e W'(r_ij)
//   Tait EOS                      P = B ((rho/rho0)^7 - 1),  B = rho0 c0^2 / 7,  c0 = 10 U_max unless given
//   momentum  dv_i/dt = - sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2) W_p'(r_ij) e          (symmetric pressure force;
//                                                              P + p_b with a background pressure p_b)
//                       - sum_j m_j Pi_ij W'(r_ij) e                                   (Monaghan 1992 art. visc.)
//                       + sum_j m_j nu (rho_i + rho_j)/(rho_i rho_j) r W'(r)/(r^2 + 0.01 h^2) v_ij   (Morris 1997)
//                       + g + a_penalty
//   Pi_ij = (-alpha c0 mu_ij + beta mu_ij^2) / rho_bar_ij for v_ij . x_ij < 0 (else 0),
//   mu_ij = h v_ij . x_ij / (r^2 + epsilon h^2)  (Monaghan 1992, Annu. Rev. Astron. Astrophys. 30:543).
//   W is the cubic spline, W_p' the spiky gradient (PressureKernel; see kernels.hpp).
// Walls:
//   wall particles (type wall) take the pressure extrapolated from the fluid (Adami, Hu & Adams 2012,
//   J. Comput. Phys. 231:7057, eq. 27): P_w = [sum_f P_f W_wf + (g - a_w) . sum_f rho_f x_wf W_wf] / sum_f W_wf,
//   rho_w = rho(P_w) from the inverse EOS. In the viscous term a fluid particle sees the wall velocity
//   extrapolated as in Morris et al. 1997: v_ij = min(beta_max, 1 + d_w/d_f) (v_i - v_w), d = distances to the wall.
//   Walls policy (signed distance d(x) > 0 in fluid, unit normal n into the fluid): a penalty acceleration
//   a = (D/r0) (1 - d/r0)^2 n for 0 <= d < r0 (D = factor c0^2), and after every drift any fluid particle with
//   d < 0 is a leak candidate: it is projected to d = 1e-3 dx along n and its inward normal velocity reflected
//   (v_n -> -e v_n), up to 4 times; if still d < 0 it is counted as leaked and parked (removed from the flow).
//   With SphParameters::follow_wall_displacement the fluid particle's d is d_eff = d(x) + delta_i in the
//   penalty, the projection (moved along n by lift - d_eff) and the Morris term, delta_i = sum_w W_iw s_w /
//   sum_w W_iw the kernel average over its wall neighbours w of their outward displacement s_w = -(x_w -
//   anchor_w - rest_offset_w) . n(anchor_w) (0 for fixed walls; delta_i = 0 without wall neighbours): the fluid
//   is held at the displaced wall, so a distended lumen fills. delta_i is computed in the acceleration pass
//   (positions x^n) and used by that pass and by the next drift's projection.
//   Compliant (mobile) wall particles: m_w a_w = f_fluid->w + f_elastic + f_damping (wall_spring_law.hpp), the
//   fluid load being the reaction of the pressure force above (equal and opposite pair by pair).
// Inlet/outlet along x: inlet buffer particles move with u_in(y, t) and turn fluid at x >= x_in; each one that
//   turns fluid is replaced one buffer length upstream by a parked particle (or a new one). Fluid at x >= x_out
//   becomes an outlet-buffer particle, moved kinematically with the same profile u_in(y, t) (by mass
//   conservation the outlet profile of a channel whose outlet has the inlet's cross-section), and is parked
//   beyond x_out + L_b (counted recycled). Reversed flow (u_in < 0) is the mirror image (outlet buffer turns
//   fluid at x < x_out and is continued downstream, fluid at x < x_in turns inlet buffer, inlet buffer beyond
//   x_in - L_b is parked). L_b should be a whole number of lattice spacings.
// Time integration: kick-drift-kick leapfrog v^{n+1/2} = v^n + dt/2 a^n, x^{n+1} = x^n + dt v^{n+1/2},
//   a^{n+1} = a(x^{n+1}, v^{n+1/2}), v^{n+1} = v^{n+1/2} + dt/2 a^{n+1}; the continuity density is kicked the same
//   way, rho^{n+1/2} = rho^n + dt/2 R^n, rho^{n+1} = rho^{n+1/2} + dt/2 R(x^{n+1}, v^{n+1/2}), before the EOS.
//   dt = min(0.25 h/(c0 + |u|max), 0.125 h^2/nu, 0.25 sqrt(h/|a|max), 0.25 sqrt(m_w/k), 0.25 m_w/c).
//   R(x^{n+1}, v^{n+1/2}) uses the densities rho^{n+1/2} of every neighbour.
// Units: SI; in 2D masses [kg/m], forces [N/m] per unit depth.
// Step structure (cost): one cell list (cell side h, a 5^D-cell stencil for the support 2h) and one neighbour
//   list with the pair distances per step (neighbour_list.hpp), read by the density, wall-pressure and
//   acceleration passes, whose pair loops are SIMD-vectorised (weakly_compressible_sph_forces.hpp); the first
//   half kick and the drift are one pass; particles are re-sorted by cell every reorder_interval_steps steps.
//   Results do not depend on the OpenMP thread count (SphParameters::threads).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "hemo/sph/cell_linked_list.hpp"
#include "hemo/sph/kernels.hpp"
#include "hemo/sph/neighbour_list.hpp"
#include "hemo/sph/pair_geometry.hpp"
#include "hemo/sph/particle_set.hpp"
#include "hemo/sph/sph_parameters.hpp"
#include "hemo/sph/sph_summary.hpp"
#include "hemo/sph/tait_eos.hpp"

namespace hemo::sph {

// Inlet velocity used when none is given: zero.
struct ZeroInletVelocity {
    template <class Real>
    Real operator()(Real, Real) const { return Real(0); }
};

template <int D, class Real, class Walls, class PressureKernel = SpikyKernel<D, Real>>
class WeaklyCompressibleSph {
public:
    using Vec = std::array<Real, D>;
    using Particles = ParticleSet<D, Real>;
    using Params = SphParameters<D, Real>;

    WeaklyCompressibleSph(const Params& params, Walls walls, Particles particles)
        : prm_(validated(params)), walls_(std::move(walls)), ps_(std::move(particles)),
          eos_(prm_.rho0_kg_m3, prm_.sound_speed(), prm_.tait_gamma), kc_(prm_.h_m), kp_(prm_.h_m),
          cells_(prm_.domain_lo_m, prm_.domain_hi_m, prm_.h_m, prm_.periodic) {
        const std::size_t cap = ps_.capacity();
        include_.assign(cap, 0);
        wetted_.assign(cap, 0);
        order_.assign(cap, 0);
        rho_next_.assign(cap, Real(0));
        p_over_rho2_.assign(cap, Real(0));
        flowing_.assign(cap, Real(0));
        inv_rho_.assign(cap, Real(0));
        volume_.assign(cap, Real(0));
        smoothed_.assign(2 * cap, Real(0));
        wall_depth_.assign(cap, Real(-1));
        wall_offset_.assign(cap, Real(0));
        wall_shift_.assign(cap, Real(0));
        wall_flag_.assign(cap, Real(0));
        wall_ids_.reserve(cap);
        crossing_.reserve(cap);
        entering_.reserve(cap);
        pool_.reserve(cap);
        if (prm_.renormalise_pressure_gradient) pressure_gradient_scale_ = Real(1) / lattice_gradient_moment();
    }

    // M = sum_j dx^D (x_j . e_1)^2 / r_j (-W_p'(r_j)) over the square lattice of spacing dx around a site.
    Real lattice_gradient_moment() const {
        const Real dx = prm_.particle_spacing_m;
        const long reach = static_cast<long>(std::ceil(kp_.support() / dx)) + 1;
        const Real vol = std::pow(dx, Real(D));
        double m = 0;
        std::array<long, D> k;
        k.fill(-reach);
        while (true) {
            Real r2 = 0;
            for (int d = 0; d < D; ++d) r2 += Real(k[d] * k[d]) * dx * dx;
            if (r2 > 0) {
                const Real r = std::sqrt(r2);
                m += vol * Real(k[0] * k[0]) * dx * dx / r * (-kp_.derivative(r));
            }
            int d = 0;
            for (; d < D; ++d) {
                if (++k[d] <= reach) break;
                k[d] = -reach;
            }
            if (d == D) break;
        }
        return static_cast<Real>(m);
    }
    Real pressure_gradient_scale() const { return pressure_gradient_scale_; }

    // Write access may move particles: the neighbour list of the last force pass is then no longer trusted.
    Particles& particles() {
        neighbours_current_ = false;
        offsets_current_ = false;
        return ps_;
    }
    const Particles& particles() const { return ps_; }
    const Params& parameters() const { return prm_; }
    // The team size of the solver's parallel regions from the next call on (SphParameters::threads); results do
    // not depend on it.
    void set_threads(int threads) { prm_.threads = std::max(0, threads); }
    const TaitEquationOfState<Real>& eos() const { return eos_; }
    const CellLinkedList<D, Real>& cells() const { return cells_; }
    const Walls& walls() const { return walls_; }
    Real time_s() const { return t_; }
    std::size_t steps() const { return steps_; }
    Real last_dt_s() const { return last_dt_; }
    // follow_wall_displacement: the outward wall offset delta_i of fluid particle i of the last acceleration pass
    // [m] (0 for other particles, and for all when the option is off).
    Real wall_offset(std::size_t i) const { return wall_offset_[i]; }

    Real wall_distance_at(const Vec& p) const {
        if constexpr (D == 2) return static_cast<Real>(walls_.distance(p[0], p[1]));
        else return static_cast<Real>(walls_.distance(p[0], p[1], p[2]));
    }
    Vec wall_normal_at(const Vec& p) const {
        Vec n;
        if constexpr (D == 2) {
            const auto w = walls_.normal(p[0], p[1]);
            for (int d = 0; d < D; ++d) n[d] = static_cast<Real>(w[d]);
        } else {
            const auto w = walls_.normal(p[0], p[1], p[2]);
            for (int d = 0; d < D; ++d) n[d] = static_cast<Real>(w[d]);
        }
        return n;
    }

    // Densities, pressures and accelerations of the initial state; sets the compliance reference.
    void initialize() {
        const std::size_t n = ps_.size();
        for (std::size_t i = 0; i < n; ++i) ps_.wall_distance[i] = wall_distance_at(ps_.position(i));
        fluid_initial_ = ps_.count(ParticleType::fluid);
        rebuild_cells();
        density_half_dt_ = 0;
        compute_forces();
        initialized_ = true;
        mark_compliance_reference();
    }

    // Largest stable step for the current state [s]. One parallel pass: max |v|^2 and |a|^2 of the integrated
    // particles and the max wall displacement^2 (the stiffness of the exponential law).
    Real stable_dt() const {
        Real vmax2 = 0, amax2 = 0, dmax2 = 0;
        const std::size_t n = ps_.size();
#pragma omp parallel for schedule(static) reduction(max : vmax2, amax2, dmax2) num_threads(team())
        for (std::size_t i = 0; i < n; ++i) {
            if (!integrated(i)) continue;
            Real v2 = 0, a2 = 0;
            for (int d = 0; d < D; ++d) { v2 += ps_.v[d][i] * ps_.v[d][i]; a2 += ps_.a[d][i] * ps_.a[d][i]; }
            vmax2 = std::max(vmax2, v2);
            amax2 = std::max(amax2, a2);
            if (ps_.type[i] == ParticleType::wall) dmax2 = std::max(dmax2, displacement2(i));  // mobile walls
        }
        const auto b = stable_time_step<Real>(prm_.h_m, eos_.c0_m_s, std::sqrt(vmax2), prm_.nu_m2_s,
                                              std::sqrt(amax2), prm_.limits);
        Real dt = b.dt_s, dt_wall = std::numeric_limits<Real>::infinity();
        const auto& ws = prm_.wall_spring;
        if (has_mobile_walls_ && mobile_mass_min_ > 0) {
            const Real k = ws.stiffness(std::sqrt(dmax2));
            if (k > 0) dt_wall = std::min(dt_wall, Real(0.25) * std::sqrt(mobile_mass_min_ / k));
            if (ws.damping_N_s_m2 > 0) dt_wall = std::min(dt_wall, Real(0.25) * mobile_mass_min_ / ws.damping_N_s_m2);
            dt = std::min(dt, dt_wall);
        }
        // A collapsing step means the particles are diverging (an exploding acceleration or speed): stop and say
        // which limit fell, instead of stepping on ever more slowly.
        if (prm_.min_dt_s > 0 && !(dt >= prm_.min_dt_s)) {
            const char* limit = dt == b.dt_force_s ? "force, 0.25 sqrt(h / |a|max)"
                                : dt == b.dt_cfl_s ? "acoustic, 0.25 h / (c0 + |u|max)"
                                : dt == dt_wall    ? "compliant wall spring / damping"
                                                   : "viscous, 0.125 h^2 / nu";
            std::size_t worst = 0;  // the fastest particle, to say where
            Real worst_v2 = -1;
            for (std::size_t i = 0; i < n; ++i) {
                if (!integrated(i)) continue;
                Real v2 = 0;
                for (int d = 0; d < D; ++d) v2 += ps_.v[d][i] * ps_.v[d][i];
                if (v2 > worst_v2) worst_v2 = v2, worst = i;
            }
            std::ostringstream msg;
            msg << std::setprecision(3) << "SPH time step collapsed to " << dt << " s (below " << prm_.min_dt_s
                << " s; limit: " << limit << ") at t = " << t_ << " s: max |a| = " << std::sqrt(amax2)
                << " m/s^2, max |u| = " << std::sqrt(vmax2) << " m/s, fastest: "
                << (ps_.type[worst] == ParticleType::wall ? "wall" : "fluid") << " particle at x = (";
            for (int d = 0; d < D; ++d) msg << (d ? ", " : "") << ps_.x[d][worst];
            msg << ") m";
            throw std::runtime_error(msg.str());
        }
        if (prm_.max_dt_s > 0) dt = std::min(dt, prm_.max_dt_s);
        return dt;
    }

    // One kick-drift-kick step; u_in(y_m, t_s) -> inlet x-velocity [m/s]. Returns the dt used [s].
    template <class InletVelocity>
    Real step(const InletVelocity& u_in) {
        if (!initialized_) initialize();
        neighbours_current_ = false;
        const Real dt = stable_dt();
        kick_and_drift(Real(0.5) * dt, dt, u_in);
        t_ += dt;
        if (prm_.inlet_outlet) manage_inlet_outlet(u_in);
        ++steps_;
        if (prm_.reorder_interval_steps > 0 && steps_ % static_cast<std::size_t>(prm_.reorder_interval_steps) == 0)
            sort_by_cell();
        rebuild_cells();
        density_half_dt_ = Real(0.5) * dt;
        compute_forces();
        kick(Real(0.5) * dt);
        last_dt_ = dt;
        return dt;
    }
    Real step() { return step(ZeroInletVelocity{}); }

    // Steps until time_s() >= t_end_s (the last step is shortened to land on t_end_s).
    template <class InletVelocity>
    void advance_to(Real t_end_s, const InletVelocity& u_in) {
        while (t_ < t_end_s * (Real(1) - Real(1e-12))) {
            const Real saved = prm_.max_dt_s;
            const Real remaining = t_end_s - t_;
            if (saved <= 0 || remaining < saved) prm_.max_dt_s = remaining;
            step(u_in);
            prm_.max_dt_s = saved;
        }
    }
    void advance_to(Real t_end_s) { advance_to(t_end_s, ZeroInletVelocity{}); }

    // Initial particle relaxation before t = 0 (weakly_compressible_sph_boundaries.hpp). Returns the largest
    // fluid displacement of the last relaxation step [m].
    Real relax_initial_state(int steps);

    // Coupler hook: P_i <- (1 - omega) P_i + omega p_ext(x_i, y_i), rho_i <- rho(P_i) for fluid particles.
    // With density summation the next step recomputes rho and P from the positions before any force reads them,
    // so the relaxation changes nothing but the pressures reported between steps; with the continuity option it
    // persists.
    template <class F>
    void relax_pressure_toward(const F& p_ext, Real omega) {
        if (!(omega >= 0 && omega <= 1)) throw std::invalid_argument("relax_pressure_toward: omega must be in [0, 1]");
        const std::size_t n = ps_.size();
#pragma omp parallel for schedule(static) num_threads(team())
        for (std::size_t i = 0; i < n; ++i) {
            if (ps_.type[i] != ParticleType::fluid) continue;
            Real pe;
            if constexpr (D == 2) pe = static_cast<Real>(p_ext(ps_.x[0][i], ps_.x[1][i]));
            else pe = static_cast<Real>(p_ext(ps_.x[0][i], ps_.x[1][i], ps_.x[2][i]));
            ps_.p[i] = (Real(1) - omega) * ps_.p[i] + omega * pe;
            ps_.rho[i] = eos_.density(ps_.p[i]);
        }
    }

    // Coupler hook: v_i <- (1 - omega) v_i + omega u_ext(x_i) for the fluid particles where u_ext is known;
    // u_ext(x, y[, z], u) writes u and returns false where it has no value (outside the LBM's fluid cells).
    template <class F>
    void relax_velocity_toward(const F& u_ext, Real omega) {
        if (!(omega >= 0 && omega <= 1)) throw std::invalid_argument("relax_velocity_toward: omega must be in [0, 1]");
        const std::size_t n = ps_.size();
#pragma omp parallel for schedule(static) num_threads(team())
        for (std::size_t i = 0; i < n; ++i) {
            if (ps_.type[i] != ParticleType::fluid) continue;
            double u[D];
            bool known;
            if constexpr (D == 2) known = u_ext(double(ps_.x[0][i]), double(ps_.x[1][i]), u);
            else known = u_ext(double(ps_.x[0][i]), double(ps_.x[1][i]), double(ps_.x[2][i]), u);
            if (!known) continue;
            for (int d = 0; d < D; ++d) ps_.v[d][i] = (Real(1) - omega) * ps_.v[d][i] + omega * Real(u[d]);
        }
    }

    // Coupler hook, before the relaxation: the Shepard filter of the fluid pressure (definition and references
    // in weakly_compressible_sph_forces.hpp). Returns the mean |P_i - P~_i| over fluid particles [Pa]. With
    // set_density false the densities are left for the caller to set (relax_pressure_toward() sets them from
    // the relaxed pressure, so the filter's own Tait inversion would be overwritten unread).
    Real smooth_pressure(bool set_density = true);

    // ---- diagnostics -------------------------------------------------------------------------------------
    std::size_t leak_candidates() const { return leak_candidates_; }
    std::size_t leaked() const { return leaked_; }
    std::size_t recycled() const { return recycled_; }
    std::size_t injected() const { return injected_; }
    std::size_t created() const { return created_; }
    std::size_t left_through_inlet() const { return left_through_inlet_; }
    std::size_t entered_through_outlet() const { return entered_through_outlet_; }

    // Mean Adami pressure of wetted mobile wall particles (all wetted wall particles if none is mobile) [Pa].
    Real mean_wall_pressure_Pa() const;
    Real max_displacement_m() const;
    // Lumen area change dA = -sum_w l (delta_w . n_w) over mobile walls [m^2] (per unit depth in 2D).
    Real lumen_area_change_m2() const;
    Real near_wall_density_kg_m3() const;
    Real fluid_volume_m3() const;
    // Reference (unloaded) state of the compliance estimates: mean wall pressure [Pa], lumen area change [m^2],
    // near-wall fluid density [kg/m^3].
    void set_compliance_reference(Real pressure_Pa, Real area_change_m2, Real near_wall_density_kg_m3) {
        ref_pressure_ = pressure_Pa;
        ref_area_ = area_change_m2;
        ref_density_ = near_wall_density_kg_m3;
    }
    void mark_compliance_reference() {
        ref_pressure_ = mean_wall_pressure_Pa();
        ref_area_ = lumen_area_change_m2();
        ref_density_ = near_wall_density_kg_m3();
    }
    SphSummary summary() const;

    // ---- checkpoint --------------------------------------------------------------------------------------
    // What the solver's future depends on besides the particle arrays (particles(), in their current order) and
    // the parameters (rebuilt from the case): the clock, the counters, the last step's mobile-wall bookkeeping
    // (stable_dt() reads it before the next rebuild), the compliance reference and the wetted flags of the last
    // wall-pressure pass (read by mean_wall_pressure_Pa() between steps). The cell and neighbour lists and the
    // other per-step arrays are rebuilt from the particles at the start of the next step's force pass before any
    // read, in particle-index order, so restoring the particles in their order restores every summation order.
    struct State {
        Real time_s = 0, last_dt_s = 0, density_half_dt_s = 0, mobile_mass_min = 0;
        std::size_t steps = 0, fluid_initial = 0;
        std::size_t leak_candidates = 0, leaked = 0, recycled = 0, injected = 0, created = 0;
        std::size_t left_through_inlet = 0, entered_through_outlet = 0;
        bool initialized = false, has_mobile_walls = false;
        double ref_pressure = 0, ref_area = 0, ref_density = 1;
        std::vector<std::uint8_t> wetted;  // particles 0..size()-1
    };
    State state() const {
        State s{t_, last_dt_, density_half_dt_, mobile_mass_min_, steps_, fluid_initial_, leak_candidates_,
                leaked_, recycled_, injected_, created_, left_through_inlet_, entered_through_outlet_,
                initialized_, has_mobile_walls_, ref_pressure_, ref_area_, ref_density_, {}};
        s.wetted.assign(wetted_.begin(), wetted_.begin() + static_cast<std::ptrdiff_t>(ps_.size()));
        return s;
    }
    // Call after the particles were restored (particles() of the same capacity, resized to the saved count).
    void restore_state(const State& s) {
        if (s.wetted.size() != ps_.size())
            throw std::invalid_argument("restore_state: " + std::to_string(s.wetted.size()) +
                                        " wetted flags for " + std::to_string(ps_.size()) + " particles");
        t_ = s.time_s, last_dt_ = s.last_dt_s, density_half_dt_ = s.density_half_dt_s;
        mobile_mass_min_ = s.mobile_mass_min;
        steps_ = s.steps, fluid_initial_ = s.fluid_initial;
        leak_candidates_ = s.leak_candidates, leaked_ = s.leaked, recycled_ = s.recycled;
        injected_ = s.injected, created_ = s.created;
        left_through_inlet_ = s.left_through_inlet, entered_through_outlet_ = s.entered_through_outlet;
        initialized_ = s.initialized, has_mobile_walls_ = s.has_mobile_walls;
        ref_pressure_ = s.ref_pressure, ref_area_ = s.ref_area, ref_density_ = s.ref_density;
        std::copy(s.wetted.begin(), s.wetted.end(), wetted_.begin());
        neighbours_current_ = false;
        offsets_current_ = false;  // the next drift recomputes the wall offsets from the restored particles
    }

private:
    Params prm_;
    Walls walls_;
    Particles ps_;
    TaitEquationOfState<Real> eos_;
    CubicSplineKernel<D, Real> kc_;
    PressureKernel kp_;
    CellLinkedList<D, Real> cells_;
    NeighbourList<D, Real> neighbours_;
    std::vector<std::uint8_t> include_, wetted_;
    std::vector<std::uint32_t> order_, crossing_, entering_, pool_, wall_ids_;
    // Per-particle inputs of the pair loops, refreshed every step: continuity rho^{n+1} before it replaces rho,
    // P / rho^2, 1 / rho, continuity volume m / rho^{n+1/2}, 1 for fluid and buffer particles (else 0), Morris
    // wall depth max(-d, 0) of wall particles (-1 for the others, or for all when morris_wall_velocity is off).
    std::vector<Real> rho_next_, p_over_rho2_, inv_rho_, volume_, flowing_, wall_depth_;
    // follow_wall_displacement: per particle the outward wall offset delta_i (fluid; else 0), and the pair-loop
    // inputs, refreshed every step: outward displacement s_w of mobile walls (else 0), 1 for walls (else 0).
    std::vector<Real> wall_offset_, wall_shift_, wall_flag_;
    std::vector<Real> smoothed_;  // smooth_pressure(): V_j of the flowing particles, then the filtered P_i
    Real t_ = 0, last_dt_ = 0, density_half_dt_ = 0;
    std::size_t steps_ = 0, fluid_initial_ = 0;
    std::size_t leak_candidates_ = 0, leaked_ = 0, recycled_ = 0, injected_ = 0, created_ = 0;
    std::size_t left_through_inlet_ = 0, entered_through_outlet_ = 0;  // reversed flow
    bool initialized_ = false, has_mobile_walls_ = false;
    bool neighbours_current_ = false;  // the cell and neighbour lists (and flowing_) match the particles
    bool offsets_current_ = false;     // wall_offset_ belongs to the particles (their order and positions x^n)
    Real mobile_mass_min_ = 0;
    Real pressure_gradient_scale_ = 1;
    double ref_pressure_ = 0, ref_area_ = 0, ref_density_ = 1;

    static const Params& validated(const Params& p) {
        p.validate();
        return p;
    }

    // Threads of the solver's parallel regions (SphParameters::threads, 0: the OpenMP default).
    int team() const {
#ifdef _OPENMP
        return prm_.threads > 0 ? prm_.threads : omp_get_max_threads();
#else
        return 1;
#endif
    }
    bool integrated(std::size_t i) const {
        return ps_.type[i] == ParticleType::fluid || (ps_.type[i] == ParticleType::wall && ps_.mobile[i]);
    }
    // Outward displacement s_w = -(x_w - anchor_w - rest_offset_w) . n(anchor_w) of wall particle i (n into the
    // fluid): what the lumen gains there (lumen_area_change_m2(), follow_wall_displacement's wall_shift_).
    Real outward_displacement(std::size_t i) const {
        Vec anc;
        for (int d = 0; d < D; ++d) anc[d] = ps_.anchor[d][i];
        const Vec nrm = wall_normal_at(anc);
        Real s = 0;
        for (int d = 0; d < D; ++d) s -= (ps_.x[d][i] - ps_.anchor[d][i] - ps_.rest_offset[d][i]) * nrm[d];
        return s;
    }
    Real displacement2(std::size_t i) const {
        Real s = 0;
        for (int d = 0; d < D; ++d) {
            const Real e = ps_.x[d][i] - ps_.anchor[d][i] - ps_.rest_offset[d][i];
            s += e * e;
        }
        return s;
    }

    // Per-step particle flags of the pair loops and the cell list. The flags are one parallel pass; the wall list
    // is a serial scan of the type bytes.
    void rebuild_cells() {
        const std::size_t n = ps_.size();
        const bool morris = prm_.morris_wall_velocity, continuity = prm_.density_mode == DensityMode::continuity;
        const bool follow = prm_.follow_wall_displacement;
        int mobile = 0;
        Real mass_min = std::numeric_limits<Real>::max();
#pragma omp parallel for schedule(static) reduction(max : mobile) reduction(min : mass_min) num_threads(team())
        for (std::size_t i = 0; i < n; ++i) {
            const ParticleType ti = ps_.type[i];
            include_[i] = ti != ParticleType::parked;
            flowing_[i] = ti == ParticleType::fluid || ti == ParticleType::inlet_buffer || ti == ParticleType::outlet_buffer;
            wall_depth_[i] = morris && ti == ParticleType::wall ? std::max(-ps_.wall_distance[i], Real(0)) : Real(-1);
            if (continuity) volume_[i] = ps_.mass[i] / ps_.rho[i];  // V = m / rho^{n+1/2}
            if (ti == ParticleType::wall && ps_.mobile[i]) {
                mobile = 1;
                mass_min = std::min(mass_min, ps_.mass[i]);
            }
            if (follow) {  // outward displacement s_w along the anchor's normal; the Morris depth below it
                const Real s = ti == ParticleType::wall && ps_.mobile[i] ? outward_displacement(i) : Real(0);
                wall_shift_[i] = s;
                wall_flag_[i] = ti == ParticleType::wall ? Real(1) : Real(0);
                if (morris && ti == ParticleType::wall) wall_depth_[i] = std::max(-(ps_.wall_distance[i] + s), Real(0));
            }
        }
        has_mobile_walls_ = mobile != 0;
        mobile_mass_min_ = mass_min;
        wall_ids_.clear();
        for (std::size_t i = 0; i < n; ++i)
            if (ps_.type[i] == ParticleType::wall) wall_ids_.push_back(static_cast<std::uint32_t>(i));
        std::array<const Real*, D> pos;
        for (int d = 0; d < D; ++d) pos[d] = ps_.x[d].data();
        cells_.rebuild(pos, n, include_.data(), team());
    }

    using PairVec = Triple<D, Real>;
    PairGeometry<D, Real> pair_geometry() const {
        std::array<const Real*, D> x, v;
        for (int d = 0; d < D; ++d) {
            x[d] = ps_.x[d].data();
            v[d] = ps_.v[d].data();
        }
        return PairGeometry<D, Real>(x, v, cells_);
    }

    void sort_by_cell() {
        rebuild_cells();
        const std::size_t nb = cells_.binned_count(), n = ps_.size();
        std::copy_n(cells_.sorted_indices(), nb, order_.begin());
        std::size_t k = nb;
        for (std::size_t i = 0; i < n; ++i)
            if (!include_[i]) order_[k++] = static_cast<std::uint32_t>(i);
        ps_.reorder(order_.data());
    }

    void kick(Real half_dt) {
        const std::size_t n = ps_.size();
#pragma omp parallel for schedule(static) num_threads(team())
        for (std::size_t i = 0; i < n; ++i) {
            if (!integrated(i)) continue;
            for (int d = 0; d < D; ++d) ps_.v[d][i] += half_dt * ps_.a[d][i];
        }
    }

    // Defined in weakly_compressible_sph_boundaries.hpp and weakly_compressible_sph_forces.hpp.
    template <class InletVelocity>
    void kick_and_drift(Real half_dt, Real dt, const InletVelocity& u_in);
    template <class InletVelocity>
    void manage_inlet_outlet(const InletVelocity& u_in);
    template <class InletVelocity>
    void continue_buffer(std::uint32_t c, Real shift, ParticleType type, const InletVelocity& u_in);
    void compute_forces();
    Real wall_offset_of(std::size_t i) const;
    void ensure_neighbour_list();
    void refresh_wall_offsets();
    struct DensityRow;
    DensityRow density_row();
    void compute_wall_pressure();
    void compute_accelerations();
};

}  // namespace hemo::sph

#include "hemo/sph/weakly_compressible_sph_boundaries.hpp"
#include "hemo/sph/weakly_compressible_sph_diagnostics.hpp"
#include "hemo/sph/weakly_compressible_sph_forces.hpp"
