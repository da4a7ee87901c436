#pragma once
// Drift and boundary handling of WeaklyCompressibleSph (equations in weakly_compressible_sph.hpp): the first
// half kick v += dt/2 a (fluid, compliant walls) and rho += dt/2 drho (continuity, flowing particles) fused with
// the drift x += dt v of fluid and compliant wall particles (one pass: every update is local to the particle),
// kinematic motion of the buffers, periodic wrapping, the wall projection/reflection with its leak accounting,
// the two-way inlet/outlet buffers and the initial particle relaxation.
#include "hemo/sph/weakly_compressible_sph.hpp"

namespace hemo::sph {

template <int D, class Real, class Walls, class PK>
template <class InletVelocity>
void WeaklyCompressibleSph<D, Real, Walls, PK>::kick_and_drift(Real half_dt, Real dt, const InletVelocity& u_in) {
    const std::size_t n = ps_.size();
    const bool continuity = prm_.density_mode == DensityMode::continuity;
    const Real t_mid = t_ + Real(0.5) * dt;
    const Real lift = Real(1e-3) * prm_.particle_spacing_m;  // projected particles land at d = lift
    const Real e = prm_.reflection_restitution;
    // follow_wall_displacement: a fluid particle is held at d_eff = d + delta_i >= 0 (delta_i of the last force
    // pass, at x^n), projected along n by lift - d_eff; ps_.wall_distance keeps the rigid d.
    const bool follow = prm_.follow_wall_displacement;
    if (follow && !offsets_current_) refresh_wall_offsets();
    neighbours_current_ = false;  // (the refresh's lists are for the positions before this drift)
    std::size_t candidates = 0, lost = 0, non_finite = 0;

#pragma omp parallel for schedule(static) reduction(+ : candidates, lost, non_finite) num_threads(team())
    for (std::size_t i = 0; i < n; ++i) {
        const ParticleType ti = ps_.type[i];
        if (ti == ParticleType::parked || (ti == ParticleType::wall && !ps_.mobile[i])) continue;
        if (ti == ParticleType::fluid || ti == ParticleType::wall)  // integrated: fluid and compliant walls
            for (int d = 0; d < D; ++d) ps_.v[d][i] += half_dt * ps_.a[d][i];
        if (continuity && ti != ParticleType::wall) ps_.rho[i] += half_dt * ps_.drho[i];
        if (ti == ParticleType::inlet_buffer || ti == ParticleType::outlet_buffer) {
            ps_.v[0][i] = static_cast<Real>(u_in(ps_.x[1][i], t_mid));
            for (int d = 1; d < D; ++d) ps_.v[d][i] = 0;
        }
        Vec x;
        for (int d = 0; d < D; ++d) {
            ps_.x[d][i] = cells_.wrap(d, ps_.x[d][i] + dt * ps_.v[d][i]);
            x[d] = ps_.x[d][i];
            if (!std::isfinite(x[d])) ++non_finite;
        }
        Real dist = wall_distance_at(x);
        const Real offset = follow && ti == ParticleType::fluid ? wall_offset_[i] : Real(0);
        if (ti == ParticleType::fluid && dist + offset < Real(0)) {
            ++candidates;
            for (int attempt = 0; attempt < 4 && dist + offset < Real(0); ++attempt) {
                const Vec nrm = wall_normal_at(x);
                Real n2 = 0, vn = 0;
                for (int d = 0; d < D; ++d) { n2 += nrm[d] * nrm[d]; vn += ps_.v[d][i] * nrm[d]; }
                if (n2 < Real(0.25)) break;  // no usable normal (e.g. on a medial axis)
                for (int d = 0; d < D; ++d) {
                    x[d] = cells_.wrap(d, x[d] + (lift - (dist + offset)) * nrm[d]);
                    ps_.x[d][i] = x[d];
                    if (vn < Real(0)) ps_.v[d][i] -= (Real(1) + e) * vn * nrm[d];
                }
                dist = wall_distance_at(x);
            }
            if (dist + offset < Real(0)) {
                ++lost;
                ps_.type[i] = ParticleType::parked;
            }
        }
        ps_.wall_distance[i] = dist;
    }
    if (non_finite > 0)
        throw std::runtime_error("WeaklyCompressibleSph: " + std::to_string(non_finite) +
                                 " non-finite particle coordinates at t = " + std::to_string(t_) +
                                 " s (unstable: reduce the time-step factors or raise c0)");
    leak_candidates_ += candidates;
    leaked_ += lost;
}

// Open boundaries in both directions (the carotid inflow reverses in diastole). Forward (u_in(y, t) >= 0 on the
// particle's row): an inlet-buffer particle at x >= x_in turns fluid and is continued one buffer length upstream;
// fluid at x >= x_out turns outlet buffer; an outlet-buffer particle at x >= x_out + L_b is parked (recycled).
// Reversed (u_in < 0), the mirror image: an outlet-buffer particle at x < x_out turns fluid and is continued one
// buffer length downstream; fluid at x < x_in turns inlet buffer (it left through the inlet); an inlet-buffer
// particle at x < x_in - L_b is parked. Each buffer thus keeps its particle count whichever way its rows move, and
// the fluid count changes only by what crosses x_in and x_out.
template <int D, class Real, class Walls, class PK>
template <class InletVelocity>
void WeaklyCompressibleSph<D, Real, Walls, PK>::manage_inlet_outlet(const InletVelocity& u_in) {
    const std::size_t n = ps_.size();
    const Real x_in = prm_.x_inlet_m, x_out = prm_.x_outlet_m, Lb = prm_.buffer_length_m;
    // A continued particle lands at x - L_b >= x_in - L_b up to round-off: park only clearly beyond the end.
    const Real slack = Real(1e-3) * prm_.particle_spacing_m;
    crossing_.clear();
    entering_.clear();
    pool_.clear();
    for (std::size_t i = 0; i < n; ++i) {
        const Real xi = ps_.x[0][i];
        const auto id = static_cast<std::uint32_t>(i);
        switch (ps_.type[i]) {
        case ParticleType::inlet_buffer:
            if (xi >= x_in) {
                ps_.type[i] = ParticleType::fluid;
                crossing_.push_back(id);
                ++injected_;
            } else if (xi < x_in - Lb - slack) {
                ps_.type[i] = ParticleType::parked;
                pool_.push_back(id);
            }
            break;
        case ParticleType::fluid:
            // A buffer takes fluid in only while its rows move away from the fluid; a particle pushed across
            // x_in against forward inflow (or across x_out against reversed flow) stays fluid, else it would
            // turn back at once and leave an extra particle in the buffer.
            if (xi >= x_out && !(u_in(ps_.x[1][i], t_) < Real(0))) {
                ps_.type[i] = ParticleType::outlet_buffer;  // kinematic from now on
            } else if (xi < x_in && u_in(ps_.x[1][i], t_) < Real(0)) {
                ps_.type[i] = ParticleType::inlet_buffer;
                ++left_through_inlet_;
            }
            break;
        case ParticleType::outlet_buffer:
            if (xi >= x_out + Lb) {
                ps_.type[i] = ParticleType::parked;
                pool_.push_back(id);
                ++recycled_;
            } else if (xi < x_out) {
                ps_.type[i] = ParticleType::fluid;
                entering_.push_back(id);
                ++entered_through_outlet_;
            }
            break;
        case ParticleType::parked:
            pool_.push_back(id);
            break;
        default:
            break;
        }
    }
    for (const std::uint32_t c : crossing_) continue_buffer(c, -Lb, ParticleType::inlet_buffer, u_in);
    for (const std::uint32_t c : entering_) continue_buffer(c, Lb, ParticleType::outlet_buffer, u_in);
}

// The buffer particle c turned fluid: a particle (parked if one is free, else new) continues its row shift
// further along x, with c's density, pressure and mass and the buffer's velocity.
template <int D, class Real, class Walls, class PK>
template <class InletVelocity>
void WeaklyCompressibleSph<D, Real, Walls, PK>::continue_buffer(std::uint32_t c, Real shift, ParticleType type,
                                                                const InletVelocity& u_in) {
    Vec pos = ps_.position(c);
    pos[0] += shift;
    std::size_t k;
    if (!pool_.empty()) {
        k = pool_.back();
        pool_.pop_back();
    } else {
        if (ps_.size() >= ps_.capacity())
            throw std::runtime_error("WeaklyCompressibleSph: particle capacity " + std::to_string(ps_.capacity()) +
                                     " exhausted by buffer injection; reserve more capacity");
        k = ps_.add(pos, ps_.mass[c], ps_.rho[c], type);
        ++created_;
    }
    for (int d = 0; d < D; ++d) {
        ps_.x[d][k] = pos[d];
        ps_.v[d][k] = ps_.a[d][k] = 0;
    }
    ps_.v[0][k] = static_cast<Real>(u_in(pos[1], t_));
    ps_.rho[k] = ps_.rho[c];
    ps_.p[k] = ps_.p[c];
    ps_.mass[k] = ps_.mass[c];
    ps_.drho[k] = 0;
    ps_.mobile[k] = 0;
    ps_.type[k] = type;
    ps_.wall_distance[k] = wall_distance_at(pos);
}

// Initial particle relaxation ("packing" before the flow starts; cf. Colagrossi et al. 2012, Comput. Phys.
// Commun. 183:1641). A lattice fill leaves fluid particles next to a curved wall inside the penalty layer
// (d < r0) or with a lopsided kernel sum; left as it is, the first steps turn that into speeds of several m/s
// and density excursions of 15-18% (measured at the carotid peak inflow). Here the fluid descends the potential
// of its own pressure and penalty forces without inertia: each step is the usual kick-drift from rest,
// x += dt^2/2 a, with every velocity reset to zero afterwards; buffers (zero inflow) and walls stay put.
// Afterwards the clock, the step and boundary counters and the velocities
// are reset, the forces recomputed and the compliance reference marked again: the run starts at t = 0 from
// the relaxed state. Mass is untouched (the particles move, none is added or removed).
template <int D, class Real, class Walls, class PK>
Real WeaklyCompressibleSph<D, Real, Walls, PK>::relax_initial_state(int steps) {
    if (!initialized_) initialize();
    const std::size_t n = ps_.size();
    Real last_move2 = 0;
    std::array<std::vector<Real>, D> x0;
    for (int d = 0; d < D; ++d) x0[d].resize(n);
    for (int s = 0; s < steps; ++s) {
        const Real dt = stable_dt();
        for (int d = 0; d < D; ++d) std::copy_n(ps_.x[d].begin(), n, x0[d].begin());
        kick_and_drift(Real(0.5) * dt, dt, ZeroInletVelocity{});
        last_move2 = 0;
        for (std::size_t i = 0; i < n; ++i) {
            Real move2 = 0;
            for (int d = 0; d < D; ++d) {
                ps_.v[d][i] = 0;
                if (ps_.type[i] == ParticleType::wall) ps_.x[d][i] = x0[d][i];  // walls hold their anchors
                move2 += (ps_.x[d][i] - x0[d][i]) * (ps_.x[d][i] - x0[d][i]);
            }
            if (ps_.type[i] == ParticleType::fluid) last_move2 = std::max(last_move2, move2);
        }
        rebuild_cells();
        density_half_dt_ = Real(0.5) * dt;
        compute_forces();
    }
    t_ = 0;
    last_dt_ = 0;
    steps_ = 0;
    leak_candidates_ = leaked_ = recycled_ = injected_ = created_ = 0;
    left_through_inlet_ = entered_through_outlet_ = 0;
    initialize();  // the relaxed state's forces, fluid count and compliance reference
    return std::sqrt(last_move2);
}

}  // namespace hemo::sph
