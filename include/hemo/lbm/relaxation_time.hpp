#pragma once
// The local relaxation time tau a relaxation policy gives, for the kernel (stream_collide.hpp).
//
// A policy's interface is omega = 1 / tau (stream_collide.hpp). A rheology or subgrid policy computes tau and
// inverts it; a wrapper that works on tau (the sponge: tau = tau_inner + dtau, sponge.hpp) inverts omega back, and
// TRT inverts omega+ once more for tau- = 1/2 + Lambda / (tau+ - 1/2). Those round trips cost three of the
// per-cell divisions and change nothing but the last bit (1 / (1 / tau) is tau to within an ulp), so a policy may
// also give tau directly:
//   Real tau(Real flux_norm, Real rho, std::ptrdiff_t n)    // the local relaxation time
// and the kernel then takes omega = 1 / tau once and hands TRT tau itself. Policies without tau() (the constant
// Newtonian omega, which the kernel hoists, or a sponge around it) keep the omega path bit for bit.
#include <concepts>
#include <type_traits>
#include <cstddef>

#include "hemo/lbm/sponge.hpp"

namespace hemo::lbm {

template <class Relax, class Real>
concept GivesTau = requires(const Relax& r, Real x, std::ptrdiff_t n) {
  { r.tau(x, x, n) } -> std::convertible_to<Real>;
};

// Whether the kernel takes the tau path for a policy: it gives tau, or it is a sponge around one that does.
template <class Relax, class Real>
struct TauNative : std::bool_constant<GivesTau<Relax, Real>> {};
template <class Inner, class Real, class Dtau>
struct TauNative<SpongeRelaxation<Inner, Real, Dtau>, Real> : TauNative<Inner, Real> {};
template <class Relax, class Real>
inline constexpr bool tau_native = TauNative<Relax, Real>::value;

template <class Real, class Relax>
HEMO_INLINE Real relaxation_time(const Relax& r, Real flux_norm, Real rho, std::ptrdiff_t n) {
  if constexpr (GivesTau<Relax, Real>) return r.tau(flux_norm, rho, n);
  else return Real(1) / r.omega(flux_norm, rho, n);
}

// The sponge's definition (sponge.hpp), tau = tau_inner + dtau, without its omega round trip.
template <class Real, class Inner, class Dtau>
HEMO_INLINE Real relaxation_time(const SpongeRelaxation<Inner, Real, Dtau>& r, Real flux_norm, Real rho,
                                 std::ptrdiff_t n) {
  return relaxation_time<Real>(r.inner, flux_norm, rho, n) + Real(r.dtau[n - r.base]);
}

}  // namespace hemo::lbm
