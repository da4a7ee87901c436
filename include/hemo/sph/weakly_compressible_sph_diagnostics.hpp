#pragma once
// Diagnostics of WeaklyCompressibleSph (declared in weakly_compressible_sph.hpp): wall pressure, wall displacement,
// lumen area change, near-wall density and fluid volume, and the run summary with the compliance estimates
// (equations in sph_summary.hpp). O(N) scans, called per report, not per step.
#include "hemo/sph/weakly_compressible_sph.hpp"

namespace hemo::sph {

template <int D, class Real, class Walls, class PK>
Real WeaklyCompressibleSph<D, Real, Walls, PK>::mean_wall_pressure_Pa() const {
    double sum = 0;
    std::size_t cnt = 0;
    for (std::size_t i = 0; i < ps_.size(); ++i)
        if (ps_.type[i] == ParticleType::wall && wetted_[i] && (!has_mobile_walls_ || ps_.mobile[i])) {
            sum += ps_.p[i];
            ++cnt;
        }
    return cnt ? static_cast<Real>(sum / double(cnt)) : Real(0);
}

template <int D, class Real, class Walls, class PK>
Real WeaklyCompressibleSph<D, Real, Walls, PK>::max_displacement_m() const {
    Real m2 = 0;
    for (std::size_t i = 0; i < ps_.size(); ++i)
        if (ps_.type[i] == ParticleType::wall && ps_.mobile[i]) m2 = std::max(m2, displacement2(i));
    return std::sqrt(m2);
}

template <int D, class Real, class Walls, class PK>
Real WeaklyCompressibleSph<D, Real, Walls, PK>::lumen_area_change_m2() const {
    const Real l = prm_.wall_spring.surface_length_m > 0 ? prm_.wall_spring.surface_length_m : prm_.particle_spacing_m;
    double dA = 0;
    for (std::size_t i = 0; i < ps_.size(); ++i)
        if (ps_.type[i] == ParticleType::wall && ps_.mobile[i]) dA += l * outward_displacement(i);
    return static_cast<Real>(dA);
}

template <int D, class Real, class Walls, class PK>
Real WeaklyCompressibleSph<D, Real, Walls, PK>::near_wall_density_kg_m3() const {
    double sum = 0;
    std::size_t cnt = 0;
    for (std::size_t i = 0; i < ps_.size(); ++i)
        if (ps_.type[i] == ParticleType::fluid && ps_.wall_distance[i] < Real(2) * prm_.h_m) {
            sum += ps_.rho[i];
            ++cnt;
        }
    return cnt ? static_cast<Real>(sum / double(cnt)) : prm_.rho0_kg_m3;
}

template <int D, class Real, class Walls, class PK>
Real WeaklyCompressibleSph<D, Real, Walls, PK>::fluid_volume_m3() const {
    double v = 0;
    for (std::size_t i = 0; i < ps_.size(); ++i)
        if (ps_.type[i] == ParticleType::fluid) v += ps_.mass[i] / ps_.rho[i];
    return static_cast<Real>(v * prm_.wall_spring.depth_m);
}

template <int D, class Real, class Walls, class PK>
SphSummary WeaklyCompressibleSph<D, Real, Walls, PK>::summary() const {
    SphSummary s;
    s.particles_initial = fluid_initial_;
    s.particles_final = ps_.count(ParticleType::fluid);
    s.particles_leaked = leaked_;
    s.leak_candidates = leak_candidates_;
    s.particles_recycled = recycled_;
    s.particles_injected = injected_;
    s.particles_left_inlet = left_through_inlet_;
    s.particles_entered_outlet = entered_through_outlet_;
    s.particles_created = created_;
    const double pw = mean_wall_pressure_Pa();
    const double dP = pw - ref_pressure_;
    s.wall_pressure_Pa = pw;
    s.max_wall_displacement_m = max_displacement_m();
    if (dP != 0) {
        s.compliance_m3_Pa = prm_.wall_spring.depth_m * (lumen_area_change_m2() - ref_area_) / dP;
        s.compliance_strain_m3_Pa = fluid_volume_m3() * (near_wall_density_kg_m3() / ref_density_ - 1.0) / dP;
    }
    s.time_s = t_;
    s.steps = steps_;
    return s;
}

}  // namespace hemo::sph
