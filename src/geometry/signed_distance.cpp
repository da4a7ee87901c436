// Signed distance field from a mask by two Euclidean distance transforms (see signed_distance.hpp).
#include "hemo/geometry/signed_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace hemo::geometry {
namespace {
// Stand-in for "no interface anywhere" (a mask that is all fluid or all solid): finite so that bilinear
// weights of zero never produce 0 * inf = NaN.
constexpr double kNoInterface_m = 1e300;
}  // namespace

SignedDistanceField::SignedDistanceField(int nx, int ny, int nz, double dx_m) : nx_(nx), ny_(ny), nz_(nz), dx_(dx_m) {
    if (nx < 1 || ny < 1 || nz < 1) throw std::invalid_argument("SignedDistanceField: nx, ny and nz must be >= 1");
    if (!(dx_m > 0.0)) throw std::invalid_argument("SignedDistanceField: dx_m must be positive");
    const std::size_t n = static_cast<std::size_t>(nx + 2) * static_cast<std::size_t>(ny + 2) *
                          static_cast<std::size_t>(nz > 1 ? nz + 2 : 1);
    d_.assign(n, 0.0);
    nxv_.assign(n, 0.0);
    nyv_.assign(n, 0.0);
    if (nz > 1) nzv_.assign(n, 0.0);
}

SignedDistanceField SignedDistanceField::from_mask(const Mask& mask, const SignedDistanceOptions& options) {
    mask.check_consistent("SignedDistanceField::from_mask");
    if (mask.nz > 1) {
        throw std::invalid_argument("SignedDistanceField::from_mask: the distance transform is 2D (nz = 1); build a 3D "
                                    "field with from_function");
    }
    SignedDistanceField f(mask.nx, mask.ny, 1, mask.dx_m);
    const int px = mask.nx + 2;
    const int py = mask.ny + 2;
    // Padded image, image row p = padded grid row j + 1 (no flip needed: the transform is isotropic).
    cv::Mat fluid(py, px, CV_8UC1);
    for (int p = 0; p < py; ++p) {
        const int j = p - 1;
        const bool ghost_row = (j < 0 || j >= mask.ny);
        auto* row = fluid.ptr<std::uint8_t>(p);
        for (int q = 0; q < px; ++q) {
            if (ghost_row && options.top_bottom_edges_are_walls) {
                row[q] = 0;
                continue;
            }
            const int i = std::clamp(q - 1, 0, mask.nx - 1);
            const int jj = std::clamp(j, 0, mask.ny - 1);
            row[q] = mask.fluid(i, jj) ? 1 : 0;
        }
    }
    const int fluid_nodes = cv::countNonZero(fluid);
    const bool has_fluid = fluid_nodes > 0;
    const bool has_solid = fluid_nodes < px * py;
    cv::Mat solid = 1 - fluid;
    cv::Mat dist_fluid;
    cv::Mat dist_solid;
    if (has_fluid && has_solid) {
        cv::distanceTransform(fluid, dist_fluid, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
        cv::distanceTransform(solid, dist_solid, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    }
    for (int p = 0; p < py; ++p) {
        const auto* is_fluid = fluid.ptr<std::uint8_t>(p);
        for (int q = 0; q < px; ++q) {
            double d;
            if (!(has_fluid && has_solid)) {
                d = is_fluid[q] ? kNoInterface_m : -kNoInterface_m;
            } else if (is_fluid[q]) {
                d = (static_cast<double>(dist_fluid.at<float>(p, q)) - 0.5) * mask.dx_m;  // half-cell correction
            } else {
                d = -(static_cast<double>(dist_solid.at<float>(p, q)) - 0.5) * mask.dx_m;
            }
            f.d_[f.node(q - 1, p - 1)] = d;
        }
    }
    if (!(options.normal_smoothing_sigma_cells >= 0.0) || !std::isfinite(options.normal_smoothing_sigma_cells)) {
        throw std::invalid_argument("SignedDistanceField::from_mask: normal_smoothing_sigma_cells must be >= 0");
    }
    f.sigma_ = options.normal_smoothing_sigma_cells;
    f.compute_normals(options.normal_smoothing_sigma_cells);
    return f;
}

template <class Value>
void SignedDistanceField::set_node_normal(const Value& value, int i, int j, int k) {
    // Central differences inside, one-sided on the ghost ring (in 2D the planar cases' results rest on this exact
    // arithmetic: keep its order).
    const int im = std::max(i - 1, -1);
    const int ip = std::min(i + 1, nx_);
    const int jm = std::max(j - 1, -1);
    const int jp = std::min(j + 1, ny_);
    const double gx = (value(ip, j, k) - value(im, j, k)) / ((ip - im) * dx_);
    const double gy = (value(i, jp, k) - value(i, jm, k)) / ((jp - jm) * dx_);
    const std::size_t n = node(i, j, k);
    if (nz_ == 1) {
        const double g = std::hypot(gx, gy);
        const bool ok = g > 0.0 && std::isfinite(g);
        nxv_[n] = ok ? gx / g : 0.0;
        nyv_[n] = ok ? gy / g : 0.0;
        return;
    }
    const int km = std::max(k - 1, -1);
    const int kp = std::min(k + 1, nz_);
    const double gz = (value(i, j, kp) - value(i, j, km)) / ((kp - km) * dx_);
    const double g = std::hypot(gx, gy, gz);
    const bool ok = g > 0.0 && std::isfinite(g);
    nxv_[n] = ok ? gx / g : 0.0;
    nyv_[n] = ok ? gy / g : 0.0;
    nzv_[n] = ok ? gz / g : 0.0;
}

void SignedDistanceField::compute_normals(double smoothing_sigma_cells) {
    // n = grad d / |grad d| of d filtered by a Gaussian of smoothing_sigma_cells (none if 0; 2D fields only).
    std::vector<double> filtered;
    const std::vector<double>* field = &d_;
    if (smoothing_sigma_cells > 0.0) {
        filtered.resize(d_.size());
        const cv::Mat src(ny_ + 2, nx_ + 2, CV_64F, d_.data());
        cv::Mat dst(ny_ + 2, nx_ + 2, CV_64F, filtered.data());
        cv::GaussianBlur(src, dst, cv::Size(0, 0), smoothing_sigma_cells, smoothing_sigma_cells, cv::BORDER_REPLICATE);
        field = &filtered;
    }
    const std::vector<double>& d = *field;
    const auto value = [&](int i, int j, int k) { return d[node(i, j, k)]; };
    const int k_lo = nz_ > 1 ? -1 : 0, k_hi = nz_ > 1 ? nz_ : 0;
    for (int k = k_lo; k <= k_hi; ++k) {
        for (int j = -1; j <= ny_; ++j) {
            for (int i = -1; i <= nx_; ++i) set_node_normal(value, i, j, k);
        }
    }
}

void SignedDistanceField::refresh_normals(std::span<const std::size_t> replaced_nodes) {
    if (replaced_nodes.empty()) return;
    const int px = nx_ + 2, py = ny_ + 2, pz = nz_ > 1 ? nz_ + 2 : 1;  // padded extents
    const auto padded = [&](std::size_t n) {
        return std::array<int, 3>{static_cast<int>(n % px), static_cast<int>((n / px) % py),
                                  static_cast<int>(n / (static_cast<std::size_t>(px) * py))};
    };
    const int k_shift = nz_ > 1 ? 1 : 0;  // padded z index of layer k is k + k_shift
    if (sigma_ == 0.0) {
        // The normal of node p reads the values at p +- e_a: refresh every replaced node and its axis neighbours
        // (a node reached twice is recomputed twice, with the same result: normals read only node values).
        const std::array<int, 3> extent{px, py, pz};
        const auto value = [&](int i, int j, int k) { return d_[node(i, j, k)]; };
        for (const std::size_t n : replaced_nodes) {
            const auto p = padded(n);
            set_node_normal(value, p[0] - 1, p[1] - 1, p[2] - k_shift);
            for (int a = 0; a < 3; ++a) {
                for (const int s : {-1, 1}) {
                    std::array<int, 3> q = p;
                    q[a] += s;
                    if (q[a] >= 0 && q[a] < extent[a]) set_node_normal(value, q[0] - 1, q[1] - 1, q[2] - k_shift);
                }
            }
        }
        return;
    }
    // Smoothed normals (2D mask fields): a replaced value moves the blurred values within the Gaussian's radius R
    // and, through the central difference, the normals within R + 1. OpenCV's kernel for a 64-bit image has
    // ksize = round(8 sigma + 1) | 1, radius ksize / 2 <= ceil(4 sigma) + 1 = R. The blur of a sub-window reads the
    // whole field's pixels beyond the window (BORDER_REPLICATE only at the field's own border), so its values equal
    // those of the whole-field blur bit for bit, and windows that overlap recompute the same normals.
    // The replaced nodes are taken by tiles of tile x tile nodes, one window per occupied tile, unless the windows
    // together would cover more than the bounding box of all of them (a band along the whole wall).
    const int R = static_cast<int>(std::ceil(4.0 * sigma_)) + 1;
    constexpr int tile = 32;
    const int tx = (px + tile - 1) / tile, ty = (py + tile - 1) / tile;
    std::vector<std::array<int, 4>> boxes(static_cast<std::size_t>(tx) * ty, {px, -1, py, -1});  // x0, x1, y0, y1
    std::array<int, 4> all{px, -1, py, -1};
    const auto grow = [](std::array<int, 4>& b, const std::array<int, 3>& p) {
        b[0] = std::min(b[0], p[0]), b[1] = std::max(b[1], p[0]);
        b[2] = std::min(b[2], p[1]), b[3] = std::max(b[3], p[1]);
    };
    for (const std::size_t n : replaced_nodes) {
        const auto p = padded(n);
        grow(boxes[static_cast<std::size_t>(p[1] / tile) * tx + static_cast<std::size_t>(p[0] / tile)], p);
        grow(all, p);
    }
    const auto area = [&](const std::array<int, 4>& b) {
        return double(std::min(b[1] + R + 2, px - 1) - std::max(b[0] - R - 2, 0) + 1) *
               double(std::min(b[3] + R + 2, py - 1) - std::max(b[2] - R - 2, 0) + 1);
    };
    double tiled = 0;
    for (const auto& b : boxes)
        if (b[1] >= 0) tiled += area(b);
    if (tiled >= area(all)) {
        refresh_smoothed_window(all[0], all[1], all[2], all[3], R);
        return;
    }
    for (const auto& b : boxes)
        if (b[1] >= 0) refresh_smoothed_window(b[0], b[1], b[2], b[3], R);
}

// The smoothed normals of the padded nodes [x0, x1] x [y0, y1] grown by R + 1, from the blur of that window grown
// by one more node (refresh_normals).
void SignedDistanceField::refresh_smoothed_window(int x0, int x1, int y0, int y1, int R) {
    const int px = nx_ + 2, py = ny_ + 2;
    const int wx0 = std::max(x0 - R - 1, 0), wx1 = std::min(x1 + R + 1, px - 1);
    const int wy0 = std::max(y0 - R - 1, 0), wy1 = std::min(y1 + R + 1, py - 1);
    const int bx0 = std::max(wx0 - 1, 0), bx1 = std::min(wx1 + 1, px - 1);
    const int by0 = std::max(wy0 - 1, 0), by1 = std::min(wy1 + 1, py - 1);
    const cv::Mat src(py, px, CV_64F, d_.data());
    cv::Mat blurred;
    cv::GaussianBlur(src(cv::Rect(bx0, by0, bx1 - bx0 + 1, by1 - by0 + 1)), blurred, cv::Size(0, 0), sigma_, sigma_,
                     cv::BORDER_REPLICATE);
    const auto value = [&](int i, int j, int) { return blurred.at<double>(j + 1 - by0, i + 1 - bx0); };
    for (int q = wy0; q <= wy1; ++q) {
        for (int p = wx0; p <= wx1; ++p) set_node_normal(value, p - 1, q - 1, 0);
    }
}

}  // namespace hemo::geometry
