#pragma once
// Boundary treatments that act on single cells inside the fused kernel.
//
// gather(): the pull step of one cell, with periodic wrap, halfway bounce-back at solid cells and wall faces,
//   moving-wall correction, and a bounce-back placeholder for sources beyond an open face.
//
// Zou-He opening (Zou & He 1997, Phys. Fluids 9:1591), written for any descriptor on an axis-aligned face with
// inward normal n. With S0, S- the sums of the known f_i with c_i.n = 0 and c_i.n < 0:
//   rho (1 - u.n) = S0 + 2 S-                         (mass and normal momentum)
//   velocity inlet:  u given        ->  rho = (S0 + 2 S-) / (1 - u.n)
//   pressure outlet: rho given, u_t = 0 -> u.n = 1 - (S0 + 2 S-) / rho
//   unknown f_i (c_i.n > 0): f_i = f_opp(i) + (f_i^eq - f_opp^eq) = f_opp(i) + 2 w_i rho (c_i.u) / c_s^2
//   then the tangential momentum is restored: N_t = rho u_t - sum_i f_i c_it is shared among the unknowns,
//   f_i += c_it N_t / sum_unknown c_it^2 (for D2Q9 this is exactly Zou & He's +-(f_N - f_S)/2 term; for D3Q19 it is
//   Hecht & Harting 2010, J. Stat. Mech. P01018).
//
// Interpolated bounce-back (Bouzidi, Firdaouss, Lallemand 2001, Phys. Fluids 13:3452), pull form: the link from
// fluid cell x along c_j meets the wall at fraction q of the link; the population i = opp(j) entering x is
//   q <  1/2: g_i(x) = 2q g*_j(x) + (1 - 2q) g*_j(x + c_i)
//   q >= 1/2: g_i(x) = g*_j(x) / (2q) + (2q - 1) / (2q) g*_i(x)
// where g* are post-collision values of the previous step; q = 1/2 is the halfway rule. If x + c_i is not fluid
// the q < 1/2 branch falls back to halfway bounce-back (x + c_i wraps across a periodic face).
// A wall moving with velocity u_w at the link's wall point adds the momentum it gives the reflected population,
// delta_i = 2 w_i rho_0 (c_i . u_w) / c_s^2 (rho_0 = 1, as at the moving domain faces), in full where the
// population is reflected before the interpolation (q < 1/2 and the halfway fallback) and with the weight 1/(2q)
// of the reflected value where it is interpolated after it (q >= 1/2) (Bouzidi et al. 2001, eqs. 5-6;
// Lallemand & Luo 2003, J. Comput. Phys. 184:406, eq. 4.3 in the linear case).
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hemo/lbm/equilibrium.hpp"
#include "hemo/lbm/lattice.hpp"

namespace hemo::lbm {

enum class OpenKind : std::uint8_t { Velocity, Pressure };

template <class L, class Real>
struct OpenNode {
  std::ptrdiff_t cell;
  int axis;  // axis of the face normal
  int sign;  // +1 if the inward normal points along +axis (low face), -1 on the high face
  OpenKind kind;
  Vec<L, Real> u{};  // imposed velocity (Velocity), lattice units
  Real rho = 1;      // imposed density (Pressure)
};

inline constexpr std::int32_t unresolved_behind = -2;

struct WallLink {
  std::ptrdiff_t cell;  // fluid cell
  int dir;              // direction j pointing from the fluid cell into the wall
  double q;             // wall position along the link, in (0, 1]
  std::array<double, 3> wall_velocity{0, 0, 0};  // u_w at the wall point, lattice units (a moving wall)
  // The fluid cell x + c_opp(j) that the rule for q < 1/2 reads, or -1 (none: the halfway rule). LbmSolver::
  // finalize() resolves it for its links; unresolved_behind: apply_bouzidi finds it from the cell's coordinates.
  std::int32_t behind = unresolved_behind;
};

// A cell handled by the list pass: optionally an opening, and a range of interpolated wall links.
struct ListedNode {
  std::ptrdiff_t cell;
  int open = -1;                 // index into the open nodes, or -1
  int link_begin = 0, link_end = 0;  // range in the links vector
};

// Pull of one cell through the general path.
template <class L, class Real>
inline void gather(const Lattice<L, Real>& lat, const Real* src, int x, int y, int z, Real (&g)[L::Q]) {
  using T = Traits<L, Real>;
  const auto& n = lat.extent();
  const std::size_t N = lat.cells();
  const auto here = lat.index(x, y, z);
  const std::array<int, 3> p{x, y, z};
  for (int i = 0; i < L::Q; ++i) {
    std::array<int, 3> s = p;
    int wall_face = -1, open_face = -1;
    for (int a = 0; a < L::D; ++a) {
      s[a] -= L::c[i][a];
      if (s[a] < 0 || s[a] >= n[a]) {
        const int side = s[a] < 0 ? 0 : 1;
        const Face& f = lat.face(a, side);
        if (f.kind == FaceKind::Periodic) s[a] = (s[a] + n[a]) % n[a];
        else if (f.kind == FaceKind::Wall) wall_face = 2 * a + side;
        else open_face = 2 * a + side;
      }
    }
    const int o = L::opp[i];
    if (wall_face >= 0) {
      const Face& f = lat.face(wall_face / 2, wall_face % 2);
      Real cu = 0;
      for (int a = 0; a < L::D; ++a) cu += Real(L::c[i][a]) * Real(f.wall_velocity[a]);
      g[i] = src[o * N + here] + Real(2) * T::w[i] * cu * T::inv_cs2;
    } else if (open_face >= 0) {
      g[i] = src[o * N + here];  // placeholder, replaced by the opening's rule
    } else {
      const auto sn = lat.index(s[0], s[1], s[2]);
      g[i] = lat.is_solid(sn) ? src[o * N + here] : src[i * N + sn];
    }
  }
}

// S0 + 2 S- of an opening node: the known populations fix rho (1 - u.n) = S0 + 2 S-, so that at a pressure node
// the normal velocity is u.n = 1 - (S0 + 2 S-) / rho (used for implicit outlet coupling).
template <class L, class Real>
inline double zou_he_known_sum(const OpenNode<L, Real>& node, const Real (&g)[L::Q]) {
  using T = Traits<L, Real>;
  double s = 0;
  for (int i = 0; i < L::Q; ++i) {
    const int cn = L::c[i][node.axis] * node.sign;
    if (cn == 0) s += double(g[i]) + double(T::w[i]);
    else if (cn < 0) s += 2.0 * (double(g[i]) + double(T::w[i]));
  }
  return s;
}

template <class L, class Real>
inline void apply_zou_he(const OpenNode<L, Real>& node, Real (&g)[L::Q]) {
  using T = Traits<L, Real>;
  Real s0 = 0, sm = 0;  // un-shifted sums: f = g + w
  for (int i = 0; i < L::Q; ++i) {
    const int cn = L::c[i][node.axis] * node.sign;
    if (cn == 0) s0 += g[i] + T::w[i];
    else if (cn < 0) sm += g[i] + T::w[i];
  }
  Real rho;
  Vec<L, Real> u{};
  if (node.kind == OpenKind::Velocity) {
    u = node.u;
    rho = (s0 + Real(2) * sm) / (Real(1) - u[node.axis] * Real(node.sign));
  } else {
    rho = node.rho;
    u[node.axis] = Real(node.sign) * (Real(1) - (s0 + Real(2) * sm) / rho);
  }
  for (int i = 0; i < L::Q; ++i)
    if (L::c[i][node.axis] * node.sign > 0)
      g[i] = g[L::opp[i]] + Real(2) * T::w[i] * rho * c_dot<L, Real>(i, u) * T::inv_cs2;
  for (int t = 0; t < L::D; ++t) {
    if (t == node.axis) continue;
    Real j_t = 0, den = 0;
    for (int i = 0; i < L::Q; ++i) {
      j_t += g[i] * Real(L::c[i][t]);
      if (L::c[i][node.axis] * node.sign > 0) den += Real(L::c[i][t] * L::c[i][t]);
    }
    const Real N_t = rho * u[t] - j_t;
    for (int i = 0; i < L::Q; ++i)
      if (L::c[i][node.axis] * node.sign > 0) g[i] += Real(L::c[i][t]) * N_t / den;
  }
}

// The fluid neighbour x + c_i behind a link's cell, across a periodic face if need be, or -1 if it lies beyond
// another face or is solid.
template <class L, class Real>
std::ptrdiff_t bouzidi_behind(const Lattice<L, Real>& lat, std::ptrdiff_t cell, int i) {
  std::array<int, 3> p{};
  auto rem = cell;
  p[0] = int(rem % lat.nx());
  rem /= lat.nx();
  p[1] = int(rem % lat.ny());
  p[2] = int(rem / lat.ny());
  for (int a = 0; a < L::D; ++a) {
    p[a] += L::c[i][a];
    const int n = lat.extent()[a];
    if (p[a] >= 0 && p[a] < n) continue;
    if (lat.face(a, p[a] < 0 ? 0 : 1).kind != FaceKind::Periodic) return -1;
    p[a] = (p[a] + n) % n;
  }
  const auto behind = lat.index(p[0], p[1], p[2]);
  return lat.is_solid(behind) ? -1 : behind;
}

template <class L, class Real>
inline void apply_bouzidi(const Lattice<L, Real>& lat, const Real* src, std::ptrdiff_t cell, const WallLink& link,
                          Real (&g)[L::Q]) {
  const std::size_t N = lat.cells();
  const int j = link.dir, i = L::opp[j];
  const Real q = Real(link.q);
  if (q >= Real(0.5)) {
    g[i] = src[j * N + cell] / (Real(2) * q) + (Real(2) * q - Real(1)) / (Real(2) * q) * src[i * N + cell];
    return;
  }
  const std::ptrdiff_t behind = link.behind != unresolved_behind ? link.behind : bouzidi_behind(lat, cell, i);
  g[i] = behind >= 0 ? Real(2) * q * src[j * N + cell] + (Real(1) - Real(2) * q) * src[j * N + behind]
                     : src[j * N + cell];
}

// The moving wall's share of the population apply_bouzidi set: + delta_i (q < 1/2, halfway fallback included) or
// + delta_i / (2q) (q >= 1/2), delta_i = 2 w_i (c_i . u_w) / c_s^2 with i = opp(dir).
template <class L, class Real>
inline void add_wall_momentum(const WallLink& link, Real (&g)[L::Q]) {
  using T = Traits<L, Real>;
  const int i = L::opp[link.dir];
  Real cu = 0;
  for (int a = 0; a < L::D; ++a) cu += Real(L::c[i][a]) * Real(link.wall_velocity[a]);
  const Real delta = Real(2) * T::w[i] * cu * T::inv_cs2;
  const Real q = Real(link.q);
  g[i] += q >= Real(0.5) ? delta / (Real(2) * q) : delta;
}

}  // namespace hemo::lbm
