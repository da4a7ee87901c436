// The scene's geometry as a mask with its signed distance: channel and box (walls on the domain faces, analytic
// distance), image masks, and the parametric vessels (exact distance where the shape has one).
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include "hemo/coupling/coupler.hpp"
#include "hemo/geometry/geometry.hpp"
#include "hemo/geometry/mask_image.hpp"
#include "hemo/io/json_section.hpp"

namespace hemo {

namespace {

bool is_wall(const FaceSpec& f) {
  return f.type == FaceSpec::Type::Wall || f.type == FaceSpec::Type::MovingWall;
}

// Channel and box: every cell is fluid; the walls are the domain faces of wall type, and the signed distance is
// the distance to the nearest of them. A planar scene keeps its two-argument field (z is not an axis there).
geometry::Geometry rectangle(const Scene& sc) {
  const double dx = sc.geometry.dx_m;
  const int D = sc.dimension;
  const std::array<double, 3> span{sc.geometry.length_m, sc.geometry.width_m, sc.geometry.depth_m};
  std::array<int, 3> n{1, 1, 1};
  std::array<double, 3> extent{0, 0, 0};
  for (int a = 0; a < D; ++a) {
    n[std::size_t(a)] = int(std::lround(span[std::size_t(a)] / dx));
    extent[std::size_t(a)] = n[std::size_t(a)] * dx;
  }
  std::vector<bool> wall(std::size_t(2 * D));
  for (std::size_t f = 0; f < wall.size(); ++f) wall[f] = is_wall(sc.faces[f]);
  const auto distance = [&](const std::array<double, 3>& x) {
    double d = 1e30;
    for (int a = 0; a < D; ++a) {
      if (wall[std::size_t(2 * a)]) d = std::min(d, x[std::size_t(a)]);
      if (wall[std::size_t(2 * a + 1)]) d = std::min(d, extent[std::size_t(a)] - x[std::size_t(a)]);
    }
    return d;
  };
  geometry::Geometry g;
  if (n[2] == 1) {  // a planar grid
    g.mask = geometry::Mask(n[0], n[1], dx, 1);
    g.sdf = geometry::SignedDistanceField::from_function(n[0], n[1], dx,
                                                         [&](double x, double y) { return distance({x, y, 0.0}); });
  } else {
    g.mask = geometry::Mask(n[0], n[1], n[2], dx, 1);
    g.sdf = geometry::SignedDistanceField::from_function(
        n[0], n[1], n[2], dx, [&](double x, double y, double z) { return distance({x, y, z}); });
  }
  g.metadata.source = std::string(name(sc.geometry.type));
  g.metadata.distance_source = geometry::DistanceSource::exact_shape;
  g.metadata.validation.fluid_cells = g.mask.fluid_count();
  return g;
}

// The memory this machine has free for the run: MemAvailable of /proc/meminfo, else the free physical pages.
double available_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  while (meminfo >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024.0;
  return double(::sysconf(_SC_AVPHYS_PAGES)) * double(::sysconf(_SC_PAGESIZE));
}

// Refuses, before anything is allocated, a lattice this machine cannot hold (it was killed by the kernel after a
// minute, or failed with "std::bad_alloc"): its two population arrays alone, 2 Q sizeof(real) bytes a cell, plus
// the mask and the signed distance (9 bytes), against the memory available. A whole run takes more (150-350 B a
// cell in 2D double: summary.json's bytes_per_cell), so this bound errs on the side of running.
void check_lattice_fits(const Scene& sc, std::array<double, 3> cells) {
  const double total = cells[0] * cells[1] * cells[2];
  const double Q = sc.dimension == 3 ? 19 : 9, real = sc.lbm.precision == Precision::Float ? 4 : 8;
  const double per_cell = 2 * Q * real + 9, needed = total * per_cell, available = available_bytes();
  const double max_axis = *std::max_element(cells.begin(), cells.end());
  if (needed <= available && max_axis < 1e9) return;
  std::string grid = io::show_number(cells[0]) + " x " + io::show_number(cells[1]);
  if (sc.dimension == 3) grid += " x " + io::show_number(cells[2]);
  throw io::CaseError(io::one_line(sc.case_file + ": /geometry/dx_m: a lattice of " + grid + " cells needs at least " +
                                   io::show_number(needed / 1e9) + " GB (" + io::show_number(per_cell) +
                                   " B a cell), more than the " + io::show_number(available / 1e9) +
                                   " GB available: coarsen dx_m or shrink the domain"));
}

// Refuses sponge layers of the two faces of one axis that overlap: their added viscosities would add, and neither
// would be the layer the case describes.
void check_sponges_apart(const Scene& sc, std::array<double, 3> cells) {
  for (std::size_t k = 1; k < sc.faces.size(); k += 2) {
    const double dx = sc.geometry.dx_m;
    const double low = sc.faces[k - 1].sponge_length_m / dx, high = sc.faces[k].sponge_length_m / dx;
    const double along = std::round(cells[k / 2]);
    if (low > 0 && high > 0 && low + high > along)
      throw io::CaseError(io::one_line(sc.case_file + ": /boundaries/" + face_names[k] + "/sponge_length_m: " +
                                       io::show_number(high) + " cells, overlapping the " + face_names[k - 1] +
                                       " face's layer of " + io::show_number(low) + " cells (the domain is " +
                                       io::show_number(along) + " cells along that axis)"));
  }
}

// The cells of the scene's lattice along x, y, z, from its extents (an image's: from its pixels, once read).
std::optional<std::array<double, 3>> planned_cells(const Scene& sc) {
  const auto& G = sc.geometry;
  const double dx = G.dx_m;
  const auto planar = [dx](double length, double height) { return std::array<double, 3>{length / dx, height / dx, 1}; };
  switch (G.type) {
    case GeometryType::Channel:
    case GeometryType::Box:
      return std::array<double, 3>{G.length_m / dx, G.width_m / dx, sc.dimension == 3 ? G.depth_m / dx : 1};
    case GeometryType::Stenosis: {
      const geometry::GaussianStenosis s(G.stenosis);
      return planar(s.domain_length_m(), s.domain_height_m());
    }
    case GeometryType::Cylinder: {
      const geometry::CylinderInChannel s(G.cylinder);
      return planar(s.domain_length_m(), s.domain_height_m());
    }
    case GeometryType::Bifurcation: {
      const geometry::Bifurcation s(G.bifurcation);
      return planar(s.domain_length_m(), s.domain_height_m());
    }
    default:
      return std::nullopt;
  }
}

}  // namespace

geometry::Geometry build_geometry(const Scene& sc) {
  const auto& G = sc.geometry;
  geometry::Geometry g;
  try {
    if (const auto cells = planned_cells(sc)) {
      check_lattice_fits(sc, *cells);
      check_sponges_apart(sc, *cells);
    }
    if (G.type == GeometryType::Channel || G.type == GeometryType::Box) return rectangle(sc);
    if (G.type == GeometryType::Image) {
      geometry::ImageGeometryOptions opt;
      opt.image.dx_m = G.dx_m;
      opt.image.threshold = G.threshold;
      opt.image.invert = G.invert;
      opt.validation.require_walls = true;
      opt.validation.pockets = G.pockets;
      g = geometry::load_geometry_image(G.image_file, opt);
    } else if (G.type == GeometryType::Stenosis) {
      g = geometry::make_geometry(geometry::GaussianStenosis(G.stenosis), G.dx_m, "stenosis");
    } else if (G.type == GeometryType::Cylinder) {
      g = geometry::make_geometry(geometry::CylinderInChannel(G.cylinder), G.dx_m, "cylinder");
    } else {
      g = geometry::make_geometry(geometry::Bifurcation(G.bifurcation), G.dx_m, "bifurcation");
    }
    if (G.type != GeometryType::Image) {
      geometry::MaskValidationOptions opt;
      opt.require_walls = true;
      g.metadata.validation = geometry::validate_flow_mask(g.mask, opt, sc.name + " (" + std::string(name(G.type)) + ")");
    }
  } catch (const io::CaseError&) {
    throw;
  } catch (const std::exception& e) {
    // An image's errors (unreadable, all solid, no inlet-to-outlet path) are about the file the case names.
    throw io::CaseError(io::one_line(sc.case_file + (G.type == GeometryType::Image ? ": /geometry/file: " : ": /geometry: ") +
                                     e.what()));
  }
  if (G.type == GeometryType::Image) {
    check_lattice_fits(sc, {double(g.mask.nx), double(g.mask.ny), 1.0});
    check_sponges_apart(sc, {double(g.mask.nx), double(g.mask.ny), 1.0});
  }
  if (!G.mask_png.empty()) geometry::write_mask_png(g.mask, G.mask_png);
  return g;
}

}  // namespace hemo
