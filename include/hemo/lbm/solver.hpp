#pragma once
// LbmSolver: a lattice with its collision operator, body force, openings and wall links, stepped by the fused
// kernel. The operator and forcing are chosen at run time, once per step, by a switch that instantiates the fully
// templated kernel; nothing inside the cell loop is dispatched at run time. The walls may move during a run
// (update_walls: new solid flags and links, paths and lists derived again).
//
// Stored populations are post-collision. Their moments give rho directly, and the physical velocity as
//   rho u = sum_i g*_i c_i - F / 2,
// because the collision adds exactly F to the momentum (Guo forcing, for BGK, TRT and the regularized operator).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "hemo/lbm/mrt.hpp"
#include "hemo/lbm/stream_collide.hpp"

namespace hemo::lbm {

struct Health {
  bool finite = true;
  double rho_min = std::numeric_limits<double>::infinity();
  double rho_max = -std::numeric_limits<double>::infinity();
  double u_max = 0;     // lattice units
  double mass = 0;      // sum of rho over fluid cells, lattice units
  std::ptrdiff_t worst_cell = -1;  // first non-finite cell, else the fastest cell
};

template <class L, class Real>
class LbmSolver {
 public:
  using Lat = Lattice<L, Real>;

  explicit LbmSolver(std::array<int, L::D> extent) : lat_(extent) {}

  Lat& lattice() { return lat_; }
  const Lat& lattice() const { return lat_; }

  void set_collision(CollisionKind kind, double Lambda = Lambda_midlink) {
    if (!(Lambda > 0)) throw std::invalid_argument("TRT Lambda must be > 0");
    kind_ = kind;
    in_.Lambda = Real(Lambda);
  }
  CollisionKind collision() const { return kind_; }
  void set_tau(double tau) {
    if (!(tau > 0.5)) throw std::invalid_argument("tau must be > 0.5");
    omega_ = Real(1.0 / tau);
  }
  double tau() const { return 1.0 / double(omega_); }
  void set_force(const Vec<L, Real>& F) { in_.force = F; }
  const Vec<L, Real>& force() const { return in_.force; }

  // Openings and interpolated walls; call finalize() after the mask, faces and these are set.
  int add_open_node(const OpenNode<L, Real>& node) {
    open_.push_back(node);
    return int(open_.size()) - 1;
  }
  std::vector<OpenNode<L, Real>>& open_nodes() { return open_; }
  const std::vector<OpenNode<L, Real>>& open_nodes() const { return open_; }
  void set_wall_links(std::vector<WallLink> links) { links_ = std::move(links); }
  const std::vector<WallLink>& wall_links() const { return links_; }

  void finalize() {
    lat_.classify();
    build_lists();
  }

  // The list pass finalize() built: one node per cell with an opening or interpolated links, ascending by cell.
  const std::vector<ListedNode>& listed_nodes() const { return listed_; }

  // A geometry update during a run: the cells of became_fluid lose their solid flag, those of became_solid gain
  // it, `links` replaces the interpolated wall links (every link of the new geometry, as for set_wall_links), and
  // the kernel paths (Lattice::classify: each cell's path and the rows' fluid spans) and the list pass are derived
  // again. The result is the solver finalize() builds from scratch for the new mask with the same faces, open nodes
  // and links. Cost per geometry update: the paths around the changed cells (O(C Q), Lattice::reclassify), the
  // list pass from the links and openings (O(L log L + O log O)) and the rows' runs (O(fluid cells)); no
  // whole-lattice classification. The step kernel is unchanged and allocates nothing.
  // Populations are not touched: a cell that became fluid keeps whatever its two arrays hold (the kernel never
  // writes solid cells, so that is what initialize() or an earlier fluid life left there); the caller refills it
  // before the next step. A cell that became solid is skipped by the kernel from the next step on, and its
  // neighbours bounce back from it (halfway, or by the caller's new links).
  // Throws std::invalid_argument, with nothing changed, for a cell outside the lattice, a cell in both lists, an
  // open boundary node on a cell that became solid, or a link on a solid cell or with a direction outside 1..Q-1.
  void update_walls(std::span<const std::ptrdiff_t> became_fluid, std::span<const std::ptrdiff_t> became_solid,
                    std::vector<WallLink> links) {
    update_walls_with(became_fluid, became_solid, std::move(links));
  }
  // The same with unsigned cell indices (geometry::LumenChange holds std::size_t).
  void update_walls(std::span<const std::size_t> became_fluid, std::span<const std::size_t> became_solid,
                    std::vector<WallLink> links) {
    update_walls_with(became_fluid, became_solid, std::move(links));
  }

  // The walls move within their links: every link keeps its cell and direction and takes the q (in (0, 1]) and
  // wall velocity that set(k, link) writes for link number k; the mask, the kernel paths and the list pass stay as
  // they are. O(L), on the team from 512 links (set must then be safe to call concurrently for different k).
  // Returns whether every call of set returned true.
  template <class Set>
  bool move_links(Set&& set) {
    bool moving = false, all = true;
    const std::ptrdiff_t count = std::ptrdiff_t(links_.size());
#pragma omp parallel for schedule(static) reduction(|| : moving) reduction(&& : all) if (count >= 512)
    for (std::ptrdiff_t k = 0; k < count; ++k) {
      WallLink& l = links_[std::size_t(k)];
      all = set(std::size_t(k), l) && all;
      moving = moving || l.wall_velocity[0] != 0 || l.wall_velocity[1] != 0 || l.wall_velocity[2] != 0;
    }
    in_.moving_links = moving;
    return all;
  }

  // Sets every fluid cell to the equilibrium of (rho, u) given by a functor of the cell index.
  template <class Init>
  void initialize(Init&& rho_u_of_cell) {
    Real* g = lat_.current();
    const std::size_t N = lat_.cells();
    for (std::size_t n = 0; n < N; ++n) {
      auto [rho, u] = rho_u_of_cell(std::ptrdiff_t(n));
      Real geq[L::Q];
      equilibrium<L, Real>(Real(rho - 1.0), Real(rho), u, geq);
      for (int i = 0; i < L::Q; ++i) g[i * N + n] = geq[i];
    }
  }

  // One step with the constant relaxation rate (a Newtonian fluid). Defined out of the class, so that the
  // library's explicit instantiations below serve every program (the kernels are hemo's heaviest code to compile).
  void step();

  template <class Relax>
  void step_with(Relax& relax) {
    const bool forced = std::any_of(in_.force.begin(), in_.force.end(), [](Real v) { return v != Real(0); });
    switch (kind_) {
      case CollisionKind::BGK: run<BGK>(forced, relax); break;
      case CollisionKind::TRT: run<TRT>(forced, relax); break;
      case CollisionKind::Regularized: run<Regularized>(forced, relax); break;
      case CollisionKind::MRT:
        if constexpr (mrt_supported<L>) run<MRT>(forced, relax);
        else throw std::invalid_argument("collision mrt is implemented for D2Q9 only");
        break;
    }
    ++steps_;
  }
  long steps() const { return steps_; }
  // With counting on, every step records what its openings and wall links exchanged (open_node_mass() and
  // wall_link_mass() of the state before it, summed by the list pass as it applies the rules): exchanged()[0]
  // and [1] of the last step (zero while counting is off).
  void count_exchange(bool on) {
    in_.exchange = on ? exchange_.data() : nullptr;
    exchange_ = {0.0, 0.0};
  }
  const std::array<double, 2>& exchanged() const { return exchange_; }
  void set_steps(long s) { steps_ = s; }

  Real density(std::ptrdiff_t n) const {
    Real s = 1;
    for (int i = 0; i < L::Q; ++i) s += lat_.g(i, n);
    return s;
  }
  Vec<L, Real> velocity(std::ptrdiff_t n) const {
    Vec<L, Real> j{};
    Real rho = 1;
    for (int i = 0; i < L::Q; ++i) {
      const Real gi = lat_.g(i, n);
      rho += gi;
      for (int a = 0; a < L::D; ++a) j[a] += gi * Real(L::c[i][a]);
    }
    for (int a = 0; a < L::D; ++a) j[a] = (j[a] - Real(0.5) * in_.force[a]) / rho;
    return j;
  }

  // The populations cell n collides in the next step: the pull of the current array with the cell's boundary
  // rules (bounce-back, Bouzidi links, Zou-He). Used by diagnostics (stress, wall shear stress, forces).
  void pre_collision(std::ptrdiff_t n, Real (&g)[L::Q]) const {
    const int nx = lat_.nx(), ny = lat_.ny();
    const int x = int(n % nx), y = int((n / nx) % ny), z = int(n / (std::ptrdiff_t(nx) * ny));
    gather<L, Real>(lat_, lat_.current(), x, y, z, g);
    if (lat_.path()[n] != CellPath::Listed) return;
    const auto it = std::lower_bound(listed_.begin(), listed_.end(), n,
                                     [](const ListedNode& a, std::ptrdiff_t c) { return a.cell < c; });
    if (it == listed_.end() || it->cell != n) return;
    for (int l = it->link_begin; l < it->link_end; ++l) {
      apply_bouzidi<L, Real>(lat_, lat_.current(), n, links_[l], g);
      if (in_.moving_links) add_wall_momentum<L, Real>(links_[l], g);
    }
    if (it->open >= 0) apply_zou_he<L, Real>(open_[it->open], g);
  }

  // The mass the wall links will add to their cells in the next collide-stream (lattice units): per link the
  // population the interpolated bounce-back returns (with the moving-wall term) less the one that left toward the
  // wall, g_opp(j)(x) - f*_j(x). Zero for halfway links of a resting wall; Bouzidi's interpolation and a moving
  // wall make it nonzero (the moving walls' mass ledger sums it).
  double wall_link_mass() const {
    const Real* src = lat_.current();
    const std::size_t N = lat_.cells();
    double m = 0;
    for (const WallLink& link : links_) {
      Real g[L::Q];
      apply_bouzidi<L, Real>(lat_, src, link.cell, link, g);
      if (in_.moving_links) add_wall_momentum<L, Real>(link, g);
      m += double(g[L::opp[link.dir]]) - double(src[std::size_t(link.dir) * N + std::size_t(link.cell)]);
    }
    return m;
  }

  // The mass the opening nodes will exchange in the next collide-stream (lattice units): per node the populations
  // Zou-He sets (those arriving from outside, c_i . n_in > 0) less the ones that leave through the face,
  // sum_i g_i(x) - f*_opp(i)(x). With wall_link_mass() and the cells a lumen update adds or removes, it accounts
  // for every change of the lattice's mass (streaming and collision conserve it).
  double open_node_mass() const {
    const Real* src = lat_.current();
    const std::size_t N = lat_.cells();
    double m = 0;
    for (const auto& node : open_) {
      Real g[L::Q];
      pre_collision(node.cell, g);
      for (int i = 0; i < L::Q; ++i)
        if (L::c[i][node.axis] * node.sign > 0)
          m += double(g[i]) - double(src[std::size_t(L::opp[i]) * N + std::size_t(node.cell)]);
    }
    return m;
  }

  // Force on the walls of the given links by momentum exchange (Ladd 1994; Mei et al. 2002 for curved walls):
  // F = sum_links c_j (f*_j(x) + f_opp(j)(x, t + 1)), lattice units (per unit depth in 2D). On a moving link the
  // Galilean-invariant form (Wen et al. 2014, J. Comput. Phys. 266:161) subtracts u_w (f*_j - f_opp(j)).
  Vec<L, double> momentum_exchange(const std::vector<WallLink>& links) const {
    using T = Traits<L, Real>;
    Vec<L, double> F{};
    for (const WallLink& link : links) {
      Real g[L::Q];
      pre_collision(link.cell, g);
      const int j = link.dir, i = L::opp[j];
      const double out = double(lat_.g(j, link.cell)) + double(T::w[j]);
      const double in = double(g[i]) + double(T::w[i]);
      for (int a = 0; a < L::D; ++a) F[a] += double(L::c[j][a]) * (out + in);
      if (in_.moving_links)
        for (int a = 0; a < L::D; ++a) F[a] -= link.wall_velocity[a] * (out - in);
    }
    return F;
  }

  // One pass over the fluid cells: finiteness, density band, fastest cell and total mass.
  Health health() const {
    Health h;
    const std::ptrdiff_t N = std::ptrdiff_t(lat_.cells());
    double rmin = h.rho_min, rmax = h.rho_max, umax = 0, mass = 0;
    std::ptrdiff_t bad = N;
#pragma omp parallel for reduction(min : rmin, bad) reduction(max : rmax, umax) reduction(+ : mass) \
    if (lat_.cells() >= parallel_threshold_cells)
    for (std::ptrdiff_t n = 0; n < N; ++n) {
      if (lat_.is_solid(n)) continue;
      const double rho = double(density(n));
      const auto u = velocity(n);
      double uu = 0;
      for (int a = 0; a < L::D; ++a) uu += double(u[a]) * double(u[a]);
      if (!std::isfinite(rho) || !std::isfinite(uu)) { bad = std::min(bad, n); continue; }
      rmin = std::min(rmin, rho);
      rmax = std::max(rmax, rho);
      umax = std::max(umax, std::sqrt(uu));
      mass += rho;
    }
    h.rho_min = rmin;
    h.rho_max = rmax;
    h.u_max = umax;
    h.mass = mass;
    if (bad < N) {
      h.finite = false;
      h.worst_cell = bad;
    } else {
      for (std::ptrdiff_t n = 0; n < N && h.worst_cell < 0; ++n) {
        if (lat_.is_solid(n)) continue;
        const auto u = velocity(n);
        double uu = 0;
        for (int a = 0; a < L::D; ++a) uu += double(u[a]) * double(u[a]);
        if (std::sqrt(uu) >= umax) h.worst_cell = n;
      }
    }
    return h;
  }

  std::size_t bytes() const {
    return lat_.bytes() + open_.capacity() * sizeof(OpenNode<L, Real>) + links_.capacity() * sizeof(WallLink) +
           listed_.capacity() * sizeof(ListedNode);
  }

 private:
  template <class Index>
  void update_walls_with(std::span<const Index> became_fluid, std::span<const Index> became_solid,
                         std::vector<WallLink> links) {
    const std::size_t N = lat_.cells();
    const auto where = [&](std::ptrdiff_t n) {
      const int nx = lat_.nx(), ny = lat_.ny();
      return "cell " + std::to_string(n) + " (" + std::to_string(n % nx) + ", " + std::to_string((n / nx) % ny) +
             ", " + std::to_string(n / (std::ptrdiff_t(nx) * ny)) + ")";
    };
    const auto checked = [&](Index n) {
      bool negative = false;
      if constexpr (std::is_signed_v<Index>) negative = n < 0;
      if (negative || std::size_t(n) >= N)
        throw std::invalid_argument("update_walls: cell " + std::to_string(n) + " is outside the lattice of " +
                                    std::to_string(N) + " cells");
      return std::size_t(n);
    };
    // Every check before anything changes, so that an error leaves the solver as it was.
    std::vector<std::ptrdiff_t> fluid, solid;
    fluid.reserve(became_fluid.size());
    solid.reserve(became_solid.size());
    for (const Index n : became_fluid) fluid.push_back(std::ptrdiff_t(checked(n)));
    for (const Index n : became_solid) solid.push_back(std::ptrdiff_t(checked(n)));
    std::sort(fluid.begin(), fluid.end());
    std::sort(solid.begin(), solid.end());
    for (const std::ptrdiff_t n : solid)
      if (std::binary_search(fluid.begin(), fluid.end(), n))
        throw std::invalid_argument("update_walls: " + where(n) + " is in both lists");
    const auto solid_after = [&](std::ptrdiff_t n) {
      if (std::binary_search(solid.begin(), solid.end(), n)) return true;
      return lat_.is_solid(n) && !std::binary_search(fluid.begin(), fluid.end(), n);
    };
    for (const OpenNode<L, Real>& node : open_)
      if (solid_after(node.cell))
        throw std::invalid_argument("update_walls: the open boundary node at " + where(node.cell) +
                                    " lies on a cell that became solid; move or remove the opening first");
    for (const WallLink& link : links) {
      if (link.cell < 0 || std::size_t(link.cell) >= N || solid_after(link.cell))
        throw std::invalid_argument("update_walls: a wall link starts at " + where(link.cell) +
                                    ", which is not a fluid cell of the new geometry");
      if (link.dir < 1 || link.dir >= L::Q)
        throw std::invalid_argument("update_walls: a wall link at " + where(link.cell) + " has direction " +
                                    std::to_string(link.dir) + ", outside 1.." + std::to_string(L::Q - 1));
    }
    for (const std::ptrdiff_t n : fluid) lat_.solid()[std::size_t(n)] = 0;
    for (const std::ptrdiff_t n : solid) lat_.solid()[std::size_t(n)] = 1;
    for (const ListedNode& node : listed_) lat_.unmark_listed(node.cell);
    fluid.insert(fluid.end(), solid.begin(), solid.end());
    lat_.reclassify(fluid);
    links_ = std::move(links);
    build_lists();
  }

  // The wall links' order and Bouzidi neighbours, and the list pass: one node per cell with an opening or links,
  // ascending by cell (an opening's cell listed twice keeps the last), each marked Listed; then the rows' runs.
  void build_lists() {
    std::sort(links_.begin(), links_.end(), [](const WallLink& a, const WallLink& b) { return a.cell < b.cell; });
    // The neighbour each q < 1/2 link reads, found once per geometry rather than from divisions in every step.
    const bool indexable = lat_.cells() <= std::size_t(std::numeric_limits<std::int32_t>::max());
    for (WallLink& l : links_)
      l.behind = indexable ? std::int32_t(bouzidi_behind(lat_, l.cell, L::opp[l.dir])) : unresolved_behind;
    in_.moving_links = std::any_of(links_.begin(), links_.end(), [](const WallLink& l) {
      return l.wall_velocity[0] != 0 || l.wall_velocity[1] != 0 || l.wall_velocity[2] != 0;
    });
    std::vector<int> opens(open_.size());
    for (std::size_t k = 0; k < open_.size(); ++k) {
      if (lat_.is_solid(open_[k].cell)) throw std::invalid_argument("an open boundary node lies on a solid cell");
      opens[k] = int(k);
    }
    std::stable_sort(opens.begin(), opens.end(), [&](int a, int b) { return open_[a].cell < open_[b].cell; });
    listed_.clear();
    std::size_t l = 0, o = 0;
    while (l < links_.size() || o < opens.size()) {
      const std::ptrdiff_t n = std::min(l < links_.size() ? links_[l].cell : std::numeric_limits<std::ptrdiff_t>::max(),
                                        o < opens.size() ? open_[opens[o]].cell : std::numeric_limits<std::ptrdiff_t>::max());
      int open = -1;
      while (o < opens.size() && open_[opens[o]].cell == n) open = opens[o++];
      const int b = int(l);
      while (l < links_.size() && links_[l].cell == n) ++l;
      listed_.push_back(ListedNode{n, open, b, int(l)});
      lat_.mark_listed(n);
    }
    lat_.build_runs();  // the kernel's runs without the listed cells
  }

  template <class Op, class Relax>
  void run(bool forced, Relax& relax) {
    in_.listed = &listed_;  // set per step so that a moved solver never points at its old lists
    in_.open = &open_;
    in_.links = &links_;
    if (in_.exchange) in_.exchange = exchange_.data(), exchange_ = {0.0, 0.0};
    if (forced) stream_collide<Op, true>(lat_, in_, relax);
    else stream_collide<Op, false>(lat_, in_, relax);
  }

  Lat lat_;
  CollisionKind kind_ = CollisionKind::TRT;
  Real omega_ = Real(1);
  StepInputs<L, Real> in_;
  std::array<double, 2> exchange_{0.0, 0.0};
  std::vector<OpenNode<L, Real>> open_;
  std::vector<WallLink> links_;
  std::vector<ListedNode> listed_;
  long steps_ = 0;
};

template <class L, class Real>
void LbmSolver<L, Real>::step() {
  ConstantRelaxation<Real> relax{omega_};
  step_with(relax);
}

// Compiled once, in the library (src/coupling/lbm_block_*.cpp); a program that steps these lattices links them.
extern template class LbmSolver<D2Q9, float>;
extern template class LbmSolver<D2Q9, double>;
extern template class LbmSolver<D3Q19, float>;
extern template class LbmSolver<D3Q19, double>;

}  // namespace hemo::lbm
