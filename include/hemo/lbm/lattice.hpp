#pragma once
// Lattice storage: two structure-of-arrays copies of the shifted populations (read one, write the other, swap),
// the solid mask, the per-cell kernel path and the kind of each domain face.
//
// Layout: population i of cell n lives at f[i * cells + n], n = x + nx (y + ny z) (x fastest). For D = 2, nz = 1.
// Memory: 2 Q sizeof(Real) + 2 bytes per cell (D2Q9 double: 146 B/cell; float: 74 B/cell).
//
// Streaming is "pull": the post-collision populations of step t are stored; step t+1 reads population i of cell x
// from cell x - c_i. A source outside a periodic face wraps; outside a wall face, or on a solid cell, the halfway
// bounce-back g_i(x) = g*_opp(i)(x) + 2 w_i rho_0 (c_i . u_w) / c_s^2 applies (Ladd 1994, J. Fluid Mech. 271:285,
// with rho_0 = 1), the wall lying half a cell beyond the last fluid node. Outside an open face the population is
// unknown; the open-boundary node fills it (Zou-He).
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "hemo/lbm/descriptors.hpp"

namespace hemo::lbm {

enum class FaceKind : std::uint8_t { Periodic, Wall, Open };

struct Face {
  FaceKind kind = FaceKind::Wall;
  std::array<double, 3> wall_velocity{0, 0, 0};  // lattice units, for a moving wall
};

// Kernel path of a cell, derived from the mask and the faces by Lattice::classify().
enum class CellPath : std::uint8_t {
  Bulk = 0,    // every source inside the domain (no wrap) and fluid: plain offset pull
  Near = 1,    // some source wraps or lies outside the domain: general pull with bounce-back (gather)
  Listed = 2,  // handled by a boundary-node list (Zou-He opening, interpolated walls)
  Solid = 3,
  NearSolid = 4,  // every source inside the domain, some solid: offset pull, halfway bounce-back where solid
};

// A stretch [begin, end) of one row whose cells share a kernel path (Lattice::build_runs). A Near run whose
// sources need no moving-wall term pulls through a source table: population i of its k-th cell is
// src[near_sources()[table + i (end - begin) + k]], a wrapped source or, where the source is solid, a resting wall
// face or an open face, the cell's own opposite population (one array per i, so that a vector of cells loads its
// sources contiguously); table = -1 sends the run through gather().
struct PathRun {
  std::ptrdiff_t begin, end;
  CellPath kind;
  std::ptrdiff_t table;
};

template <class L, class Real>
class Lattice {
 public:
  static constexpr int D = L::D, Q = L::Q;
  using Index = std::ptrdiff_t;

  explicit Lattice(std::array<int, D> extent) {
    for (int a = 0; a < 3; ++a) n_[a] = a < D ? extent[a] : 1;
    for (int a = 0; a < D; ++a)
      if (n_[a] < 1) throw std::invalid_argument("lattice extent must be positive along axis " + std::to_string(a));
    cells_ = std::size_t(n_[0]) * n_[1] * n_[2];
    for (auto& f : f_) f.assign(cells_ * Q, Real(0));  // shifted populations: 0 is rest at rho = 1
    solid_.assign(cells_, 0);
    path_.assign(cells_, CellPath::Near);
    for (int i = 0; i < Q; ++i) {
      Index off = 0;
      for (int a = D - 1; a >= 0; --a) off = off * n_[a] + L::c[i][a];
      offset_[i] = off;  // index(x) - index(x - c_i) for a cell whose sources do not wrap
    }
  }

  int nx() const { return n_[0]; }
  int ny() const { return n_[1]; }
  int nz() const { return n_[2]; }
  const std::array<int, 3>& extent() const { return n_; }
  std::size_t cells() const { return cells_; }
  Index index(int x, int y, int z = 0) const { return x + Index(n_[0]) * (y + Index(n_[1]) * z); }

  Face& face(int axis, int side) { return faces_[2 * axis + side]; }
  const Face& face(int axis, int side) const { return faces_[2 * axis + side]; }

  std::vector<std::uint8_t>& solid() { return solid_; }
  const std::vector<std::uint8_t>& solid() const { return solid_; }
  bool is_solid(Index n) const { return solid_[n] != 0; }

  const std::vector<CellPath>& path() const { return path_; }
  void mark_listed(Index n) { path_[n] = CellPath::Listed; }

  // Derives each cell's kernel path from the mask and the faces; call after setting both, before marking lists.
  void classify() {
    for (int a = 0; a < D; ++a)
      if ((face(a, 0).kind == FaceKind::Periodic) != (face(a, 1).kind == FaceKind::Periodic))
        throw std::invalid_argument("periodic faces must come in pairs (axis " + std::to_string(a) + ")");
    for (int z = 0; z < n_[2]; ++z)
      for (int y = 0; y < n_[1]; ++y)
        for (int x = 0; x < n_[0]; ++x) path_[index(x, y, z)] = path_of({x, y, z});
    // The fluid span of each row: the kernel skips the solid cells before the first and after the last fluid
    // cell of a row (two thirds of the carotid image is vessel wall and tissue).
    row_span_.assign(std::size_t(n_[1]) * n_[2], {0, 0});
    for (int z = 0; z < n_[2]; ++z)
      for (int y = 0; y < n_[1]; ++y) measure_row_span(y, z);
    build_runs();
  }

  // After the solid flags of the cells `changed` flipped: their paths, the paths of the cells that pull from one
  // of them (x + c_i inside the domain; a cell that pulls through a face is Near whatever its sources hold) and
  // the fluid spans of their rows, as classify() derives them, in O(|changed| Q + rows nx) rather than O(N Q).
  // Listed marks of the cells it touches are cleared: mark the lists again, then build_runs().
  void reclassify(std::span<const Index> changed) {
    std::vector<std::size_t> rows;
    rows.reserve(changed.size());
    for (const Index n : changed) {
      const std::array<int, 3> p = coordinates(n);
      for (int i = 0; i < Q; ++i) {
        std::array<int, 3> s = p;
        bool inside = true;
        for (int a = 0; a < D; ++a) {
          s[a] += L::c[i][a];
          inside = inside && s[a] >= 0 && s[a] < n_[a];
        }
        if (inside) path_[index(s[0], s[1], s[2])] = path_of(s);
      }
      rows.push_back(std::size_t(p[2]) * n_[1] + std::size_t(p[1]));
    }
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    for (const std::size_t r : rows) measure_row_span(int(r % std::size_t(n_[1])), int(r / std::size_t(n_[1])));
  }
  // Clears a Listed mark: the path classify() gives cell n.
  void unmark_listed(Index n) { path_[n] = path_of(coordinates(n)); }

  // Splits every row's fluid span into runs of one path and tabulates the Near cells' sources. classify() calls
  // it; call it again after mark_listed() (the solver's finalize() does), before the next step.
  void build_runs() {
    runs_.clear();
    near_sources_.clear();
    row_runs_.assign(std::size_t(n_[1]) * n_[2] + 1, 0);
    for (int z = 0; z < n_[2]; ++z)
      for (int y = 0; y < n_[1]; ++y) {
        const auto [first, last] = row_span(y, z);
        for (int x = first; x < last;) {
          const CellPath kind = path_[index(x, y, z)];
          int end = x + 1;
          while (end < last && path_[index(end, y, z)] == kind) ++end;
          if (kind != CellPath::Solid && kind != CellPath::Listed)
            add_run({index(x, y, z), index(end, y, z), kind, kind == CellPath::Near ? tabulate(x, end, y, z) : -1},
                    row_runs_[std::size_t(z) * n_[1] + y]);
          x = end;
        }
        row_runs_[std::size_t(z) * n_[1] + y + 1] = runs_.size();
      }
  }
  // The runs of row (y, z), valid after build_runs().
  std::span<const PathRun> row_runs(int y, int z) const {
    const std::size_t r = std::size_t(z) * n_[1] + y;
    return {runs_.data() + row_runs_[r], runs_.data() + row_runs_[r + 1]};
  }
  const Index* near_sources() const { return near_sources_.data(); }

  // [first, last) fluid cells of row (y, z), valid after classify(); empty for an all-solid row.
  std::array<int, 2> row_span(int y, int z) const { return row_span_[std::size_t(z) * n_[1] + y]; }

  // Current (post-collision, to be streamed) and next population arrays.
  Real* current() { return f_[cur_].data(); }
  const Real* current() const { return f_[cur_].data(); }
  Real* next() { return f_[1 - cur_].data(); }
  void swap() { cur_ = 1 - cur_; }
  Index offset(int i) const { return offset_[i]; }

  // Shifted population i of cell n in the current array.
  Real& g(int i, Index n) { return f_[cur_][std::size_t(i) * cells_ + n]; }
  Real g(int i, Index n) const { return f_[cur_][std::size_t(i) * cells_ + n]; }

  std::size_t bytes() const {
    return (f_[0].capacity() + f_[1].capacity()) * sizeof(Real) + solid_.capacity() + path_.capacity() +
           runs_.capacity() * sizeof(PathRun) + near_sources_.capacity() * sizeof(Index);
  }

 private:
  // Below this length a Bulk run beside a NearSolid one joins it: the NearSolid pull is exact for a cell with no
  // solid source (every select keeps the pulled value), and one long vector loop beats short ones whose cells
  // mostly fall into the scalar remainder (rows along a curved wall alternate between the two paths).
  static constexpr Index short_bulk_run = 32;

  static bool joinable(const PathRun& r) {
    return r.kind == CellPath::NearSolid || (r.kind == CellPath::Bulk && r.end - r.begin < short_bulk_run);
  }
  // Appends a run to the row whose runs start at runs_[row_first], joining it to the previous one where both are.
  void add_run(const PathRun& run, std::size_t row_first) {
    if (runs_.size() > row_first && runs_.back().end == run.begin && joinable(run) && joinable(runs_.back())) {
      runs_.back().end = run.end;
      runs_.back().kind = CellPath::NearSolid;
      return;
    }
    runs_.push_back(run);
  }

  std::array<int, 3> coordinates(Index n) const {
    return {int(n % n_[0]), int((n / n_[0]) % n_[1]), int(n / (Index(n_[0]) * n_[1]))};
  }
  // Bulk: every source inside the domain and fluid; NearSolid: inside, some solid; Near: some source beyond a face.
  CellPath path_of(const std::array<int, 3>& p) const {
    if (solid_[index(p[0], p[1], p[2])]) return CellPath::Solid;
    bool solid_source = false;
    for (int i = 1; i < Q; ++i) {
      std::array<int, 3> s = p;
      for (int a = 0; a < D; ++a) {
        s[a] -= L::c[i][a];
        if (s[a] < 0 || s[a] >= n_[a]) return CellPath::Near;
      }
      solid_source = solid_source || solid_[index(s[0], s[1], s[2])];
    }
    return solid_source ? CellPath::NearSolid : CellPath::Bulk;
  }
  void measure_row_span(int y, int z) {
    int first = n_[0], last = 0;
    for (int x = 0; x < n_[0]; ++x)
      if (!solid_[index(x, y, z)]) first = std::min(first, x), last = x + 1;
    row_span_[std::size_t(z) * n_[1] + y] = {first < last ? first : 0, first < last ? last : 0};
  }

  // Source table of the Near cells x0..x1-1 of row (y, z) (as gather() pulls them); -1 if one of them has a source
  // beyond a moving wall face (its momentum term is gather()'s).
  Index tabulate(int x0, int x1, int y, int z) {
    const Index table = Index(near_sources_.size()), m = x1 - x0;
    near_sources_.resize(std::size_t(table + Q * m));
    for (int x = x0; x < x1; ++x) {
      const Index here = index(x, y, z);
      for (int i = 0; i < Q; ++i) {
        std::array<int, 3> s{x, y, z};
        bool reflected = false;
        for (int a = 0; a < D; ++a) {
          s[a] -= L::c[i][a];
          if (s[a] >= 0 && s[a] < n_[a]) continue;
          const Face& f = face(a, s[a] < 0 ? 0 : 1);
          if (f.kind == FaceKind::Periodic) {
            s[a] = (s[a] + n_[a]) % n_[a];
            continue;
          }
          if (f.kind == FaceKind::Wall && (f.wall_velocity[0] != 0 || f.wall_velocity[1] != 0 || f.wall_velocity[2] != 0)) {
            near_sources_.resize(std::size_t(table));
            return -1;
          }
          reflected = true;
        }
        const Index source = reflected ? here : index(s[0], s[1], s[2]);
        near_sources_[std::size_t(table + i * m + (x - x0))] =
            reflected || solid_[source] ? Index(L::opp[i]) * Index(cells_) + here : Index(i) * Index(cells_) + source;
      }
    }
    return table;
  }

  std::array<int, 3> n_{1, 1, 1};
  std::size_t cells_ = 0;
  std::array<std::vector<Real>, 2> f_;
  int cur_ = 0;
  std::vector<std::uint8_t> solid_;
  std::vector<CellPath> path_;
  std::vector<std::array<int, 2>> row_span_;
  std::vector<PathRun> runs_;
  std::vector<std::size_t> row_runs_;  // runs of row r: runs_[row_runs_[r], row_runs_[r + 1])
  std::vector<Index> near_sources_;   // Q per tabulated Near cell, by population within a run (PathRun::table)
  std::array<Face, 2 * D> faces_{};
  std::array<Index, Q> offset_{};
};

}  // namespace hemo::lbm
