#pragma once
// Force evaluation of WeaklyCompressibleSph (equations in weakly_compressible_sph.hpp): density (summation or
// continuity) and EOS, Adami wall pressure, then pressure + artificial viscosity + Morris viscosity + body force
// + wall penalty for fluid particles and the fluid load + spring + damping for compliant wall particles.
// Gather formulation: each particle sums over its own neighbours (every pair is visited twice), so the OpenMP
// loops write only to particle i and need no atomics, and the result does not depend on the thread count.
// The neighbours and pair distances come from the step's NeighbourList (one cell search per step instead of one
// per phase). The pair loops are written branch-free over structure-of-arrays data (types enter as the 0/1
// factor flowing_[j], the Morris wall distance as wall_depth_[j] < 0 for non-walls; per-particle 1/rho, P/rho^2
// and m/rho are computed once per step, not per pair) so that they vectorise (omp simd, padded lists): the
// terms of several neighbours are computed in SIMD lanes and the per-particle sums are reassociated, which
// changes results only by round-off. All phases run in one OpenMP parallel region, a barrier between phases.
// (Computing the density inside the list build, while the row is in cache, was measured 12% slower per step:
// its serial division and EOS chain then stalls the build.)
#include "hemo/sph/weakly_compressible_sph.hpp"

namespace hemo::sph {

template <int D, class Real, class Walls, class PK>
void WeaklyCompressibleSph<D, Real, Walls, PK>::compute_forces() {
    const std::size_t n = ps_.size();
    const int threads = team();
    neighbours_.prepare(cells_, n, kc_.support(), threads);
    const DensityRow density = density_row();
#pragma omp parallel num_threads(threads)
    {
        neighbours_.fill_share(cells_);
#pragma omp barrier
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i)
            density(static_cast<std::uint32_t>(i), neighbours_.begin(i), neighbours_.distances(i),
                    neighbours_.padded_count(i));  // padding entries add exact zeros
        compute_wall_pressure();
        compute_accelerations();
    }
    neighbours_current_ = true;
    offsets_current_ = true;
}

// follow_wall_displacement: delta_i = sum_w W_iw s_w / sum_w W_iw over the wall neighbours w of particle i (cubic
// spline W of the step's neighbour list; walls enter through the 0/1 factor wall_flag_, their outward
// displacement through wall_shift_, both 0 for the other particles and the padding W = 0), 0 without wall
// neighbours. One out-of-line function for the acceleration pass and refresh_wall_offsets(), so that both sum in
// the same order and lanes (a restart recomputes bit-identical offsets).
template <int D, class Real, class Walls, class PK>
#if defined(__GNUC__)
__attribute__((noinline))
#endif
Real WeaklyCompressibleSph<D, Real, Walls, PK>::wall_offset_of(std::size_t i) const {
    const std::uint32_t* nb = neighbours_.begin(i);
    const Real* dist = neighbours_.distances(i);
    const std::uint32_t count = neighbours_.padded_count(i);
    const Real *flag = wall_flag_.data(), *shift = wall_shift_.data();
    const auto kc = kc_;
    Real num = 0, den = 0;
#pragma omp simd reduction(+ : num, den)
    for (std::uint32_t k = 0; k < count; ++k) {
        const std::uint32_t j = nb[k];
        const Real w = flag[j] * kc.value(dist[k]);
        num += w * shift[j];
        den += w;
    }
    return den > Real(0) ? num / den : Real(0);
}

// The cell and neighbour lists of the current particles: those of the last force pass when nothing has moved
// since, else rebuilt as the force pass builds them (the rows do not depend on the thread count), e.g. after a
// restart or write access to particles().
template <int D, class Real, class Walls, class PK>
void WeaklyCompressibleSph<D, Real, Walls, PK>::ensure_neighbour_list() {
    if (neighbours_current_) return;
    rebuild_cells();
    neighbours_.build(cells_, ps_.size(), kc_.support(), team());
    neighbours_current_ = true;
}

// The wall offsets of the current particles without a force pass (after a restart or write access to
// particles(): the drift's projection needs them); they equal those of the force pass at the same positions.
template <int D, class Real, class Walls, class PK>
void WeaklyCompressibleSph<D, Real, Walls, PK>::refresh_wall_offsets() {
    ensure_neighbour_list();
    const std::size_t n = ps_.size();
#pragma omp parallel for schedule(static) num_threads(team())
    for (std::size_t i = 0; i < n; ++i)
        wall_offset_[i] = ps_.type[i] == ParticleType::fluid ? wall_offset_of(i) : Real(0);
    offsets_current_ = true;
}

// The density of a flowing particle from its neighbour row (constants and array pointers gathered once per step).
// Summation: rho_i = m_i sum_j W_ij. Continuity: the second half of the density kick,
// rho^{n+1} = rho^{n+1/2} + dt/2 R(x^{n+1}, v^{n+1/2}), R_i = rho_i sum_j V_j v_ij . e W'(r_ij) + delta-SPH
// diffusion, V_j = m_j / rho_j^{n+1/2} (the first half, rho^{n+1/2} = rho^n + dt/2 R^n, is in kick_and_drift());
// every R_i sees the densities rho^{n+1/2}: the new ones go to rho_next and replace rho in
// compute_accelerations(). Then the EOS, 1/rho and P/rho^2 of the momentum equation.
template <int D, class Real, class Walls, class PK>
struct WeaklyCompressibleSph<D, Real, Walls, PK>::DensityRow {
    CubicSplineKernel<D, Real> kc;
    TaitEquationOfState<Real> eos;
    PairGeometry<D, Real> geo;
    PairVec gh;  // rho0 g / c0^2: rho^H_ij = rho_H,i - rho_H,j = (P_H,i - P_H,j) / c0^2 = g_hydro . x_ij
    bool summation;
    Real tiny_r2, safe_r, diffusion, half_dt, background;
    const Real *mass, *flowing, *vol;
    Real *rho, *rho_next, *drho, *p, *inv_rho, *pr;

    void operator()(std::uint32_t i, const std::uint32_t* nb, const Real* dist, std::uint32_t count) const {
        if (flowing[i] == Real(0)) return;
        Real rho_new;
        if (summation) {
            Real s = 0;
#pragma omp simd reduction(+ : s)
            for (std::uint32_t k = 0; k < count; ++k) s += kc.value(dist[k]);
            rho_new = mass[i] * s;
            rho[i] = rho_new;
        } else {
            const PairVec xi = geo.position(i), vi = geo.velocity(i);
            const Real rho_i = rho[i];
            Real div = 0, diff = 0;
#pragma omp simd reduction(+ : div, diff)
            for (std::uint32_t k = 0; k < count; ++k) {
                const std::uint32_t j = nb[k];
                const PairVec dx = geo.separation(xi, j);
                const Real r2 = dx.dot(dx), vr = geo.relative_velocity(vi, j).dot(dx), rho_h = gh.dot(dx);
                const bool pair = r2 >= tiny_r2;  // not self (nor a coincident particle: no direction)
                const Real r = pair ? dist[k] : safe_r;
                const Real vol_dW_r = pair ? vol[j] * kc.derivative(r) / r : Real(0);
                div += vol_dW_r * vr;
                diff += flowing[j] * vol_dW_r * (rho_i - rho[j] - rho_h);
            }
            drho[i] = rho_i * div + diffusion * diff;
            rho_new = rho_i + half_dt * drho[i];
            rho_next[i] = rho_new;
        }
        p[i] = eos.pressure(rho_new);
        inv_rho[i] = Real(1) / rho_new;
        pr[i] = (p[i] + background) * inv_rho[i] * inv_rho[i];
    }
};

template <int D, class Real, class Walls, class PK>
typename WeaklyCompressibleSph<D, Real, Walls, PK>::DensityRow WeaklyCompressibleSph<D, Real, Walls, PK>::density_row() {
    Vec g_hydro{};
    if (prm_.body_force_balanced_by_pressure)
        for (int d = 0; d < D; ++d) g_hydro[d] = prm_.rho0_kg_m3 * prm_.body_force_m_s2[d] / (eos_.c0_m_s * eos_.c0_m_s);
    return DensityRow{kc_,
                      eos_,
                      pair_geometry(),
                      PairVec{g_hydro[0], g_hydro[1], g_hydro[D - 1]},
                      prm_.density_mode == DensityMode::summation,
                      Real(1e-12) * prm_.h_m * prm_.h_m,
                      prm_.h_m,
                      Real(2) * prm_.delta_sph * prm_.h_m * eos_.c0_m_s,
                      density_half_dt_,
                      prm_.background_pressure_Pa,
                      ps_.mass.data(),
                      flowing_.data(),
                      volume_.data(),
                      ps_.rho.data(),
                      rho_next_.data(),
                      ps_.drho.data(),
                      ps_.p.data(),
                      inv_rho_.data(),
                      p_over_rho2_.data()};
}

// Adami wall pressure of every wall particle (list wall_ids_), from the flowing neighbours only (the value of a
// wall neighbour, being written by another thread, is not read). Called inside a parallel region.
template <int D, class Real, class Walls, class PK>
void WeaklyCompressibleSph<D, Real, Walls, PK>::compute_wall_pressure() {
    const std::size_t nw = wall_ids_.size();
    Vec g{};
    if (prm_.body_force_balanced_by_pressure) g = prm_.body_force_m_s2;
    const auto kc = kc_;
    const auto geo = pair_geometry();
    const bool summation = prm_.density_mode == DensityMode::summation;
    const Real *p = ps_.p.data(), *rho = summation ? ps_.rho.data() : rho_next_.data(), *flowing = flowing_.data();
#pragma omp for schedule(static)
    for (std::size_t w = 0; w < nw; ++w) {
        const std::size_t i = wall_ids_[w];
        const std::uint32_t* nb = neighbours_.begin(i);
        const Real* dist = neighbours_.distances(i);
        const std::uint32_t count = neighbours_.padded_count(i);  // padding entries add exact zeros
        Vec gav;
        for (int d = 0; d < D; ++d) gav[d] = g[d] - (ps_.mobile[i] ? ps_.a[d][i] : Real(0));
        const PairVec xi = geo.position(i), ga = {gav[0], gav[1], gav[D - 1]};
        Real num = 0, den = 0;
#pragma omp simd reduction(+ : num, den)
        for (std::uint32_t k = 0; k < count; ++k) {
            const std::uint32_t j = nb[k];
            const bool flows = flowing[j] != Real(0);  // fluid and buffers only
            const Real gdx = ga.dot(geo.separation(xi, j));
            const Real w_ij = flows ? kc.value(dist[k]) : Real(0);
            num += flows ? (p[j] + rho[j] * gdx) * w_ij : Real(0);
            den += w_ij;
        }
        if (den > Real(0)) {
            ps_.p[i] = num / den;
            wetted_[i] = 1;
        } else {
            ps_.p[i] = 0;
            wetted_[i] = 0;
        }
        ps_.rho[i] = eos_.density(ps_.p[i]);
        inv_rho_[i] = Real(1) / ps_.rho[i];
        p_over_rho2_[i] = (ps_.p[i] + prm_.background_pressure_Pa) * inv_rho_[i] * inv_rho_[i];
    }
}

// Called inside a parallel region.
template <int D, class Real, class Walls, class PK>
void WeaklyCompressibleSph<D, Real, Walls, PK>::compute_accelerations() {
    const std::size_t n = ps_.size();
    const Real h = prm_.h_m, h2 = h * h;
    const Real eps_h2 = prm_.epsilon * h2, visc_h2 = Real(0.01) * h2;
    const Real alpha = prm_.alpha, beta = prm_.beta, c0 = eos_.c0_m_s, nu = prm_.nu_m2_s;
    const Real alpha_c0 = alpha * c0;
    const bool art_visc = alpha > 0 || beta > 0;
    const Real beta_max = prm_.morris_beta_max, d_min = Real(1e-3) * prm_.particle_spacing_m;
    const Real r0 = prm_.wall_penalty_thickness_m;
    const Real pen_D = prm_.wall_penalty_strength_over_c0sq * c0 * c0;
    const Vec g = prm_.body_force_m_s2;
    const auto& ws = prm_.wall_spring;
    const Real tiny_r2 = Real(1e-12) * h2;
    const Real pg = pressure_gradient_scale_, p_b = prm_.background_pressure_Pa;
    const auto kc = kc_;
    const auto kp = kp_;
    const auto geo = pair_geometry();
    const Real *pr = p_over_rho2_.data(), *mass = ps_.mass.data(), *inv_rho = inv_rho_.data();
    const Real *flowing = flowing_.data(), *wall_depth = wall_depth_.data();
    const bool continuity = prm_.density_mode == DensityMode::continuity;
    const bool follow = prm_.follow_wall_displacement;

#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        const ParticleType ti = ps_.type[i];
        if (continuity && flowing[i] != Real(0)) ps_.rho[i] = rho_next_[i];  // no pair loop reads rho any more
        if (follow) wall_offset_[i] = 0;  // fluid particles: set below
        // parked, fixed walls and the kinematic buffers carry no acceleration
        if (ti == ParticleType::parked || ti == ParticleType::inlet_buffer || ti == ParticleType::outlet_buffer ||
            (ti == ParticleType::wall && !ps_.mobile[i])) {
            for (int d = 0; d < D; ++d) ps_.a[d][i] = 0;
            continue;
        }
        const std::uint32_t* nb = neighbours_.begin(i);
        const Real* dist = neighbours_.distances(i);
        const std::uint32_t count = neighbours_.padded_count(i);  // padding entries add exact zeros
        const Real pr_i = pr[i];
        const PairVec xi = geo.position(i), vi = geo.velocity(i);
        Real s0 = 0, s1 = 0, s2 = 0;  // acceleration sums (components x, y, z)

        if (ti == ParticleType::wall) {  // compliant wall: fluid pressure load, spring, damping
            // The background pressure acts on both faces of the wall: the wall carries the transmural load, its
            // pair terms with P instead of P + p_b (the fluid still feels the walls at P + p_b). (Subtracting
            // instead the background's force on the rest configuration from the full pair force was tried: a
            // wall particle that loses fluid neighbours is then pulled into the lumen by that constant, measured
            // 4.5 mm in the carotid case.)
            const Real pr_w = pr_i - p_b * inv_rho[i] * inv_rho[i];
#pragma omp simd reduction(+ : s0, s1, s2)
            for (std::uint32_t k = 0; k < count; ++k) {
                const std::uint32_t j = nb[k];
                const PairVec dx = geo.separation(xi, j);
                const bool pair = dx.dot(dx) >= tiny_r2;
                const Real r = pair ? dist[k] : h;
                const Real pr_j = pr[j] - p_b * inv_rho[j] * inv_rho[j];
                const Real pterm = pair ? flowing[j] * mass[j] * (pr_w + pr_j) * pg * kp.derivative(r) / r : Real(0);
                s0 -= pterm * dx.x;
                s1 -= pterm * dx.y;
                s2 -= pterm * dx.z;
            }
            const Vec ai = PairVec{s0, s1, s2}.vec();
            const Real m = ps_.mass[i];
            const Real k = ws.stiffness(std::sqrt(displacement2(i)));
            for (int d = 0; d < D; ++d) {
                const Real f_fluid = m * ai[d];
                const Real delta = ps_.x[d][i] - ps_.anchor[d][i] - ps_.rest_offset[d][i];
                ps_.wall_force[d][i] = f_fluid;
                ps_.a[d][i] = (f_fluid - k * delta - ws.damping_N_s_m2 * ps_.v[d][i]) / m;
            }
            continue;
        }

        // fluid: pressure (spiky gradient) and artificial viscosity (cubic gradient) along e = dx / r, Morris
        // viscosity along v_ij with the wall-velocity extrapolation factor for wall neighbours. The wall
        // distance: rigid, or d_eff = d + delta_i to the displaced wall (follow_wall_displacement)
        Real d_wall = ps_.wall_distance[i];
        if (follow) {
            const Real offset = wall_offset_of(i);
            wall_offset_[i] = offset;
            d_wall += offset;
        }
        const Real d_i = std::max(d_wall, d_min), inv_d_i = Real(1) / d_i;
        const Real inv_rho_i = inv_rho[i];
#pragma omp simd reduction(+ : s0, s1, s2)
        for (std::uint32_t k = 0; k < count; ++k) {
            const std::uint32_t j = nb[k];
            const PairVec dx = geo.separation(xi, j), vij = geo.relative_velocity(vi, j);
            const Real r2 = dx.dot(dx), vr = vij.dot(dx);
            const bool pair = r2 >= tiny_r2;  // not self (nor a coincident particle: no direction)
            const Real r = pair ? dist[k] : h;
            const Real m_j = mass[j], inv_rho_j = inv_rho[j];
            const Real dWc = kc.derivative(r);
            // One division for the four reciprocals 1/r, 1/A, 1/B, 1/S of the pair, A = r^2 + eps h^2,
            // B = r^2 + 0.01 h^2, S = 1/rho_i + 1/rho_j (the product r A B S ~ 2 r^5 / rho is ~1e-23 at
            // r = 0.1 mm: far from under/overflow in double)
            const Real A = r2 + eps_h2, B = r2 + visc_h2, S = inv_rho_i + inv_rho_j;
            const Real rA = r * A, BS = B * S;
            const Real q = Real(1) / (rA * BS);
            const Real inv_r = q * A * BS, inv_A = q * r * BS, inv_B = q * rA * S, inv_S = q * rA * B;
            Real radial = m_j * (pr_i + pr[j]) * pg * kp.derivative(r);
            // Pi_ij = (-alpha c0 mu + beta mu^2) / rho_bar, mu = h v.x / A, 1 / rho_bar = 2 / (rho_i + rho_j)
            // = 2 / (rho_i rho_j S), for approaching pairs
            const Real mu = h * vr * inv_A;
            const Real pi_ij = (-alpha_c0 * mu + beta * mu * mu) * Real(2) * inv_rho_i * inv_rho_j * inv_S;
            radial += art_visc && vr < Real(0) ? m_j * pi_ij * dWc : Real(0);
            const Real dw = wall_depth[j];  // Morris: beta = min(beta_max, 1 + d_w / d_i) for wall neighbours
            const Real scale = dw >= Real(0) ? std::min(beta_max, Real(1) + dw * inv_d_i) : Real(1);
            // m_j nu (rho_i + rho_j)/(rho_i rho_j) r W'/B, with (rho_i + rho_j)/(rho_i rho_j) = S
            const Real visc = scale * m_j * nu * S * r * dWc * inv_B;
            const Real along = pair ? radial * inv_r : Real(0), across = pair ? visc : Real(0);
            s0 += across * vij.x - along * dx.x;
            s1 += across * vij.y - along * dx.y;
            s2 += across * vij.z - along * dx.z;
        }
        Vec ai = PairVec{s0, s1, s2}.vec();
        for (int d = 0; d < D; ++d) ai[d] += g[d];
        if (r0 > Real(0) && d_wall < r0) {
            const Real s = Real(1) - std::max(d_wall, Real(0)) / r0;
            const Vec nrm = wall_normal_at(ps_.position(i));
            for (int d = 0; d < D; ++d) ai[d] += pen_D / r0 * s * s * nrm[d];
        }
        for (int d = 0; d < D; ++d) ps_.a[d][i] = ai[d];
    }
}

// Shepard filter of the fluid pressure (the zeroth-order kernel interpolation used to damp the particle-scale
// pressure noise of WCSPH, e.g. the Shepard density filter of SPHysics: Gomez-Gesteira et al. 2012, Comput.
// Geosci. 48:289, sec. 2.6):
//   P~_i = sum_j P_j V_j W_ij / sum_j V_j W_ij,  V_j = m_j / rho_j,  j over the flowing particles (fluid and
//   buffers, i itself included) within 2h; then rho_i = rho(P~_i) by the Tait EOS (unless the caller sets the
//   densities itself), for fluid particles only.
// A uniform field is kept exactly and a linear one wherever the neighbourhood is symmetric (the normalisation
// removes the kernel deficiency next to walls and open ends); wall particles take no part (their pressure is
// the fluid's extrapolation, recomputed every step). The neighbour list is the last force pass's when nothing has
// moved since (the Coupler's case: the filter follows the substeps; ensure_neighbour_list()). Under summation
// density the next step recomputes rho and P from the positions, so the filter changes only the pressures
// reported between steps.
template <int D, class Real, class Walls, class PK>
Real WeaklyCompressibleSph<D, Real, Walls, PK>::smooth_pressure(bool set_density) {
    if (!initialized_) initialize();
    ensure_neighbour_list();
    const std::size_t n = ps_.size();
    Real* vol = smoothed_.data();
    Real* filtered = smoothed_.data() + ps_.capacity();
    const CubicSplineKernel<D, Real> kc = kc_;
    const Real* p = ps_.p.data();
#pragma omp parallel num_threads(team())
    {
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) vol[i] = flowing_[i] * ps_.mass[i] / ps_.rho[i];
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            if (ps_.type[i] != ParticleType::fluid) continue;
            const std::uint32_t* nb = neighbours_.begin(i);
            const Real* dist = neighbours_.distances(i);
            const std::uint32_t count = neighbours_.padded_count(i);
            Real num = 0, den = 0;
#pragma omp simd reduction(+ : num, den)
            for (std::uint32_t k = 0; k < count; ++k) {
                const Real w = vol[nb[k]] * kc.value(dist[k]);  // padding entries: W(2 radius) = 0
                num += w * p[nb[k]];
                den += w;
            }
            filtered[i] = den > Real(0) ? num / den : p[i];
        }
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            if (ps_.type[i] != ParticleType::fluid) continue;
            const Real change = std::abs(filtered[i] - ps_.p[i]);
            ps_.p[i] = filtered[i];
            if (set_density) ps_.rho[i] = eos_.density(filtered[i]);
            filtered[i] = change;
        }
    }
    // The mean change, summed in particle order so that it does not depend on the team size.
    std::size_t fluid = 0;
    Real change = 0;
    for (std::size_t i = 0; i < n; ++i)
        if (ps_.type[i] == ParticleType::fluid) change += filtered[i], ++fluid;
    return fluid > 0 ? change / Real(fluid) : Real(0);
}

}  // namespace hemo::sph
