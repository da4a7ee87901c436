#include "hemo/io/plot.hpp"

#include "draw.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hemo/io/output_files.hpp"

namespace hemo::io {

// Text drawing shared with render.cpp (declared in draw.hpp): FONT_HERSHEY_SIMPLEX, anti-aliased; "a^b" draws b
// as a superscript (sign and digits), so "10^-3" reads as ten to the minus three.
namespace detail {

namespace {
struct Piece {
  std::string text;
  bool super;
};
// "^" followed by an optional sign and digits starts a superscript that ends with the digits ("10^-3",
// "m^2/s", "s^-1"); any other "^" is kept as text.
std::vector<Piece> split_superscripts(const std::string& s) {
  std::vector<Piece> out;
  std::string cur;
  for (std::size_t k = 0; k < s.size(); ++k) {
    std::size_t e = k + 1;
    if (s[k] == '^' && e < s.size() && (s[e] == '-' || s[e] == '+')) ++e;
    const std::size_t digits = e;
    while (e < s.size() && (std::isdigit(static_cast<unsigned char>(s[e])) || s[e] == '.')) ++e;
    if (s[k] != '^' || e == digits) {
      cur.push_back(s[k]);
      continue;
    }
    if (!cur.empty()) out.push_back({cur, false});
    cur.clear();
    out.push_back({s.substr(k + 1, e - k - 1), true});
    k = e - 1;
  }
  if (!cur.empty()) out.push_back({cur, false});
  return out;
}
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kSuperScale = 0.72;
}  // namespace

// Width and cap height of a label, with the superscript's extra height included in `height`.
cv::Size text_size(const std::string& s, double scale, int thickness) {
  int w = 0, base = 0;
  const int cap = cv::getTextSize("0", kFont, scale, thickness, &base).height;
  int h = cap;
  for (const auto& p : split_superscripts(s)) {
    const double sc = p.super ? scale * kSuperScale : scale;
    w += cv::getTextSize(p.text, kFont, sc, thickness, &base).width + (p.super ? 1 : 0);
    if (p.super) h = std::max(h, int(std::lround(cap * 0.55 + cap * kSuperScale)));
  }
  return {w, h};
}

// Draws s with its box aligned to `at` (x: Begin = left edge, y: Begin = top edge of the capital letters).
void draw_text(cv::Mat& img, const std::string& s, cv::Point at, Align ax, Align ay, double scale, int thickness,
               const cv::Scalar& colour) {
  const cv::Size sz = text_size(s, scale, thickness);
  int base = 0;
  const int cap = cv::getTextSize("0", kFont, scale, thickness, &base).height;
  int x = at.x - (ax == Align::Centre ? sz.width / 2 : ax == Align::End ? sz.width : 0);
  const int top = at.y - (ay == Align::Centre ? sz.height / 2 : ay == Align::End ? sz.height : 0);
  const int baseline = top + sz.height;  // putText's origin is the baseline
  (void)cap;
  for (const auto& p : split_superscripts(s)) {
    const double sc = p.super ? scale * kSuperScale : scale;
    const int y = p.super ? baseline - int(std::lround(cap * 0.55)) : baseline;
    cv::putText(img, p.text, {x, y}, kFont, sc, colour, thickness, cv::LINE_AA);
    x += cv::getTextSize(p.text, kFont, sc, thickness, &base).width + (p.super ? 1 : 0);
  }
}

// Text rotated by 90 degrees counter-clockwise (reading bottom to top), centred at `centre`; dark text on a
// white image only (the glyphs are merged with a per-pixel minimum).
void draw_text_vertical(cv::Mat& img, const std::string& s, cv::Point centre, double scale, int thickness,
                        const cv::Scalar& colour) {
  const cv::Size sz = text_size(s, scale, thickness);
  cv::Mat tmp(sz.height + 8, sz.width + 8, img.type(), cv::Scalar(255, 255, 255));
  draw_text(tmp, s, {4, 4}, Align::Begin, Align::Begin, scale, thickness, colour);
  cv::Mat rot;
  cv::rotate(tmp, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect r(centre.x - rot.cols / 2, centre.y - rot.rows / 2, rot.cols, rot.rows);
  const cv::Rect inside = r & cv::Rect(0, 0, img.cols, img.rows);
  if (inside.empty()) return;
  cv::Mat dst = img(inside);
  cv::Mat src = rot(cv::Rect(inside.x - r.x, inside.y - r.y, inside.width, inside.height));
  cv::min(dst, src, dst);
}

// Encoded in memory, then written like every other output (a ".part" file renamed when complete), so that a
// full disk is reported as such and never leaves a truncated picture.
void write_png(const std::string& path, const cv::Mat& img) {
  std::vector<unsigned char> png;
  bool ok = false;
  try {
    ok = cv::imencode(".png", img, png);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error(path + ": cannot encode the PNG");
  write_text_atomic(path, std::string(png.begin(), png.end()));
}

}  // namespace detail

namespace {

using detail::Align;

// The 1, 2, 5 x 10^k value nearest to `raw` (Heckbert, "Nice numbers for graph labels", Graphics Gems 1990).
double nice_step(double raw) {
  const double e = std::floor(std::log10(raw));
  const double f = raw / std::pow(10.0, e);
  const double m = f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0;
  return m * std::pow(10.0, e);
}

std::string fixed(double v, int decimals) {
  char buf[48];
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0;  // no "-0"
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// Liang-Barsky clipping of the segment a-b to the rectangle [x0, x1] x [y0, y1]; false if nothing is inside.
bool clip_segment(cv::Point2d& a, cv::Point2d& b, double x0, double y0, double x1, double y1) {
  double t0 = 0, t1 = 1;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0) {
      if (q[k] < 0) return false;
    } else {
      const double t = q[k] / p[k];
      if (p[k] < 0) t0 = std::max(t0, t);
      else t1 = std::min(t1, t);
    }
  }
  if (t0 > t1) return false;
  const cv::Point2d a0 = a;
  a = a0 + t0 * cv::Point2d(dx, dy);
  b = a0 + t1 * cv::Point2d(dx, dy);
  return true;
}

constexpr int kShift = 4;  // sub-pixel bits for anti-aliased lines
cv::Point fixed_point(cv::Point2d p) { return {int(std::lround(p.x * 16)), int(std::lround(p.y * 16))}; }

// Ten distinguishable colours (the "tab10" palette of matplotlib / Tableau), as BGR.
cv::Scalar palette(int k) {
  static const unsigned rgb[10] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                   0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};
  const unsigned c = rgb[((k % 10) + 10) % 10];
  return {double(c & 0xff), double((c >> 8) & 0xff), double((c >> 16) & 0xff)};
}

const cv::Scalar kBlack(0, 0, 0), kDark(40, 40, 40), kGrid(215, 215, 215), kMinorGrid(238, 238, 238);
constexpr double kTickScale = 0.55, kLabelScale = 0.62, kTitleScale = 0.75;

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  bool empty() const { return !(lo <= hi); }
};

AxisTicks axis_ticks(const PlotAxis& axis, Range data) {
  if (axis.range) {
    const double lo = (*axis.range)[0], hi = (*axis.range)[1];
    if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi))
      throw std::invalid_argument("plot: axis \"" + axis.label + "\" range must be finite with min < max");
    if (axis.log10 && !(lo > 0))
      throw std::invalid_argument("plot: log axis \"" + axis.label + "\" range must be positive");
    return axis.log10 ? log10_ticks(lo, hi, false) : linear_ticks(lo, hi, 6, false);
  }
  if (data.empty()) data = axis.log10 ? Range{1, 10} : Range{0, 1};
  return axis.log10 ? log10_ticks(data.lo, data.hi, true) : linear_ticks(data.lo, data.hi, 6, true);
}

// Draws the plot into canvas (white, plot.width x plot.height); the layout is in canvas coordinates.
PlotLayout draw_plot(cv::Mat& canvas, const Plot& plot) {
  PlotLayout L;
  L.log_x = plot.x.log10;
  L.log_y = plot.y.log10;
  Range rx, ry;
  for (const auto& s : plot.series) {
    if (s.x.size() != s.y.size())
      throw std::invalid_argument("plot: series \"" + s.label + "\" has x and y of different lengths");
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      const double x = s.x[k], y = s.y[k];
      if (!std::isfinite(x) || !std::isfinite(y) || (L.log_x && !(x > 0)) || (L.log_y && !(y > 0))) continue;
      rx.lo = std::min(rx.lo, x), rx.hi = std::max(rx.hi, x);
      ry.lo = std::min(ry.lo, y), ry.hi = std::max(ry.hi, y);
    }
  }
  const AxisTicks tx = axis_ticks(plot.x, rx), ty = axis_ticks(plot.y, ry);
  auto tr_x = [&](double v) { return L.log_x ? std::log10(v) : v; };
  auto tr_y = [&](double v) { return L.log_y ? std::log10(v) : v; };
  L.x0 = tr_x(tx.lo), L.x1 = tr_x(tx.hi), L.y0 = tr_y(ty.lo), L.y1 = tr_y(ty.hi);

  // Margins from the text they hold.
  int tick_w = 0;
  for (const auto& s : ty.labels) tick_w = std::max(tick_w, detail::text_size(s, kTickScale, 1).width);
  const int tick_h = detail::text_size("10^0", kTickScale, 1).height;
  const int label_h = detail::text_size("Ag", kLabelScale, 1).height;
  const int title_h = plot.title.empty() ? 0 : detail::text_size(plot.title, kTitleScale, 2).height;
  L.box_left = 18 + (plot.y.label.empty() ? 0 : label_h + 16) + tick_w + 10;
  L.box_top = 18 + (plot.title.empty() ? 0 : title_h + 18) + (ty.multiplier.empty() ? 0 : tick_h + 10);
  L.box_right = plot.width - 30 - (tx.multiplier.empty() ? 0 : detail::text_size("x" + tx.multiplier, kTickScale,
      1).width);
  L.box_bottom = plot.height - 18 - (plot.x.label.empty() ? 0 : label_h + 14) - tick_h - 12;
  if (L.box_right - L.box_left < 50 || L.box_bottom - L.box_top < 50)
    throw std::invalid_argument("plot: width/height too small for the labels");
  const double bw = L.box_right - L.box_left, bh = L.box_bottom - L.box_top;
  auto px = [&](double X) { return L.box_left + (X - L.x0) / (L.x1 - L.x0) * bw; };
  auto py = [&](double Y) { return L.box_bottom - (Y - L.y0) / (L.y1 - L.y0) * bh; };

  // Grid: minor, then major lines.
  auto vertical = [&](double v, const cv::Scalar& c) {
    const int x = int(std::lround(px(tr_x(v))));
    cv::line(canvas, {x, L.box_top}, {x, L.box_bottom}, c, 1);
  };
  auto horizontal = [&](double v, const cv::Scalar& c) {
    const int y = int(std::lround(py(tr_y(v))));
    cv::line(canvas, {L.box_left, y}, {L.box_right, y}, c, 1);
  };
  for (double v : tx.minor) vertical(v, kMinorGrid);
  for (double v : ty.minor) horizontal(v, kMinorGrid);
  for (double v : tx.major) vertical(v, kGrid);
  for (double v : ty.major) horizontal(v, kGrid);

  // Series, clipped to the box.
  std::vector<std::vector<cv::Point2d>> pixels(plot.series.size());
  for (std::size_t s = 0; s < plot.series.size(); ++s) {
    const auto& S = plot.series[s];
    const cv::Scalar colour = palette(S.colour_index >= 0 ? S.colour_index : int(s));
    bool have_prev = false;
    cv::Point2d prev;
    for (std::size_t k = 0; k < S.x.size(); ++k) {
      const double x = S.x[k], y = S.y[k];
      if (!std::isfinite(x) || !std::isfinite(y) || (L.log_x && !(x > 0)) || (L.log_y && !(y > 0))) {
        ++L.skipped_points;
        have_prev = false;
        continue;
      }
      const cv::Point2d p(px(tr_x(x)), py(tr_y(y)));
      pixels[s].push_back(p);
      if (S.line && have_prev) {
        cv::Point2d a = prev, b = p;
        if (clip_segment(a, b, L.box_left, L.box_top, L.box_right, L.box_bottom))
          cv::line(canvas, fixed_point(a), fixed_point(b), colour, 2, cv::LINE_AA, kShift);
      }
      prev = p;
      have_prev = true;
    }
    if (S.markers)
      for (const auto& p : pixels[s])
        if (p.x >= L.box_left && p.x <= L.box_right && p.y >= L.box_top && p.y <= L.box_bottom)
          cv::circle(canvas, fixed_point(p), 4 << kShift, colour, cv::FILLED, cv::LINE_AA, kShift);
  }

  // Frame, ticks and tick labels.
  cv::rectangle(canvas, {L.box_left, L.box_top}, {L.box_right, L.box_bottom}, kBlack, 1);
  for (std::size_t k = 0; k < tx.major.size(); ++k) {
    const int x = int(std::lround(px(tr_x(tx.major[k]))));
    cv::line(canvas, {x, L.box_bottom}, {x, L.box_bottom + 5}, kBlack, 1);
    if (!tx.labels[k].empty())
      detail::draw_text(canvas, tx.labels[k], {x, L.box_bottom + 10}, Align::Centre, Align::Begin, kTickScale, 1,
          kDark);
  }
  for (std::size_t k = 0; k < ty.major.size(); ++k) {
    const int y = int(std::lround(py(tr_y(ty.major[k]))));
    cv::line(canvas, {L.box_left - 5, y}, {L.box_left, y}, kBlack, 1);
    if (!ty.labels[k].empty())
      detail::draw_text(canvas, ty.labels[k], {L.box_left - 9, y}, Align::End, Align::Centre, kTickScale, 1, kDark);
  }
  if (!tx.multiplier.empty())
    detail::draw_text(canvas, "x" + tx.multiplier, {L.box_right + 6, L.box_bottom + 10}, Align::Begin,
        Align::Begin, kTickScale, 1, kDark);
  if (!ty.multiplier.empty())
    detail::draw_text(canvas, "x" + ty.multiplier, {L.box_left, L.box_top - 8}, Align::Begin, Align::End,
        kTickScale, 1, kDark);

  // Axis labels and title.
  if (!plot.x.label.empty())
    detail::draw_text(canvas, plot.x.label, {(L.box_left + L.box_right) / 2, plot.height - 16}, Align::Centre,
        Align::End, kLabelScale, 1, kBlack);
  if (!plot.y.label.empty())
    detail::draw_text_vertical(canvas, plot.y.label, {18 + label_h / 2 + 2, (L.box_top + L.box_bottom) / 2},
        kLabelScale, 1, kBlack);
  if (!plot.title.empty())
    detail::draw_text(canvas, plot.title, {(L.box_left + L.box_right) / 2, 18}, Align::Centre, Align::Begin,
        kTitleScale, 2, kBlack);

  // Legend in the corner of the box covering the fewest data points.
  std::vector<std::size_t> entries;
  for (std::size_t s = 0; s < plot.series.size(); ++s)
    if (!plot.series[s].label.empty()) entries.push_back(s);
  if (!entries.empty()) {
    int lw = 0;
    for (auto s : entries) lw = std::max(lw, detail::text_size(plot.series[s].label, kTickScale, 1).width);
    const int row = tick_h + 12, w = lw + 56, h = int(entries.size()) * row + 10, pad = 10;
    const cv::Rect corners[4] = {{L.box_right - pad - w, L.box_top + pad, w, h},
                                 {L.box_left + pad, L.box_top + pad, w, h},
                                 {L.box_right - pad - w, L.box_bottom - pad - h, w, h},
                                 {L.box_left + pad, L.box_bottom - pad - h, w, h}};
    int best = 0;
    std::size_t best_count = std::numeric_limits<std::size_t>::max();
    for (int c = 0; c < 4; ++c) {
      std::size_t count = 0;
      for (const auto& pts : pixels)
        for (const auto& p : pts) count += corners[c].contains(cv::Point(int(p.x), int(p.y)));
      if (count < best_count) best = c, best_count = count;
    }
    const cv::Rect r = corners[best];
    cv::rectangle(canvas, r, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(canvas, r, cv::Scalar(150, 150, 150), 1);
    for (std::size_t e = 0; e < entries.size(); ++e) {
      const auto& S = plot.series[entries[e]];
      const cv::Scalar colour = palette(S.colour_index >= 0 ? S.colour_index : int(entries[e]));
      const int yc = r.y + 5 + int(e) * row + row / 2;
      if (S.line) cv::line(canvas, {r.x + 10, yc}, {r.x + 40, yc}, colour, 2, cv::LINE_AA);
      if (S.markers) cv::circle(canvas, {r.x + 25, yc}, 4, colour, cv::FILLED, cv::LINE_AA);
      detail::draw_text(canvas, S.label, {r.x + 48, yc}, Align::Begin, Align::Centre, kTickScale, 1, kDark);
    }
  }
  return L;
}

}  // namespace

double PlotLayout::pixel_x(double x) const {
  const double X = log_x ? std::log10(x) : x;
  return box_left + (X - x0) / (x1 - x0) * (box_right - box_left);
}
double PlotLayout::pixel_y(double y) const {
  const double Y = log_y ? std::log10(y) : y;
  return box_bottom - (Y - y0) / (y1 - y0) * (box_bottom - box_top);
}

AxisTicks linear_ticks(double lo, double hi, int target_count, bool widen) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
    throw std::invalid_argument("linear_ticks: lo and hi must be finite with lo <= hi");
  if (target_count < 2) throw std::invalid_argument("linear_ticks: target_count must be at least 2");
  if (lo == hi) {
    const double d = lo == 0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= d, hi += d;
  }
  const double step = nice_step((hi - lo) / (target_count - 1));
  AxisTicks t;
  t.lo = widen ? std::floor(lo / step + 1e-9) * step : lo;
  t.hi = widen ? std::ceil(hi / step - 1e-9) * step : hi;
  const double first = std::ceil(t.lo / step - 1e-9) * step;
  const double maxabs = std::max(std::abs(t.lo), std::abs(t.hi));
  int exponent = 0;
  if (maxabs >= 1e5 || maxabs < 1e-3) exponent = int(std::floor(std::log10(maxabs)));
  const double scale = std::pow(10.0, -exponent);
  const int decimals = std::max(0, -int(std::floor(std::log10(step * scale) + 1e-9)));
  for (int k = 0;; ++k) {
    const double v = first + k * step;
    if (v > t.hi + 1e-9 * step) break;
    t.major.push_back(v);
    t.labels.push_back(fixed(v * scale, decimals));
  }
  if (exponent != 0) t.multiplier = "10^" + std::to_string(exponent);
  return t;
}

AxisTicks log10_ticks(double lo, double hi, bool widen) {
  if (!(lo > 0) || !(hi >= lo) || !std::isfinite(hi))
    throw std::invalid_argument("log10_ticks: lo and hi must be positive and finite with lo <= hi");
  double a = std::log10(lo), b = std::log10(hi);
  if (widen) {
    a = std::floor(a + 1e-9), b = std::ceil(b - 1e-9);
    if (b <= a) b = a + 1;
  }
  AxisTicks t;
  t.lo = std::pow(10.0, a), t.hi = std::pow(10.0, b);
  const int d0 = int(std::ceil(a - 1e-9)), d1 = int(std::floor(b + 1e-9));
  const int every = std::max(1, (d1 - d0 + 7) / 8);  // at most ~8 labelled decades
  for (int d = d0; d <= d1; ++d) {
    t.major.push_back(std::pow(10.0, d));
    t.labels.push_back((d - d0) % every == 0 ? "10^" + std::to_string(d) : "");
  }
  for (int d = int(std::floor(a)); d <= int(std::ceil(b)); ++d)
    for (int m = 2; m <= 9; ++m) {
      const double v = m * std::pow(10.0, d);
      if (v > t.lo * (1 + 1e-12) && v < t.hi * (1 - 1e-12)) t.minor.push_back(v);
    }
  return t;
}

PlotLayout plot_png(const std::string& path, const Plot& plot) {
  if (plot.width < 200 || plot.height < 150) throw std::invalid_argument("plot: width/height below 200 x 150 px");
  cv::Mat img(plot.height, plot.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const PlotLayout L = draw_plot(img, plot);
  detail::write_png(path, img);
  return L;
}

std::vector<PlotLayout> plot_panels_png(const std::string& path, const std::vector<Plot>& plots, int columns) {
  if (plots.empty()) throw std::invalid_argument("plot_panels_png: no plots");
  if (columns < 1) throw std::invalid_argument("plot_panels_png: columns must be at least 1");
  const int w = plots.front().width, h = plots.front().height;
  if (w < 200 || h < 150) throw std::invalid_argument("plot_panels_png: width/height below 200 x 150 px");
  const int cols = std::min<int>(columns, int(plots.size()));
  const int rows = (int(plots.size()) + cols - 1) / cols;
  cv::Mat img(rows * h, cols * w, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<PlotLayout> layouts;
  for (std::size_t k = 0; k < plots.size(); ++k) {
    Plot p = plots[k];
    p.width = w, p.height = h;
    const int ox = int(k) % cols * w, oy = int(k) / cols * h;
    cv::Mat panel = img(cv::Rect(ox, oy, w, h));
    PlotLayout L = draw_plot(panel, p);
    L.box_left += ox, L.box_right += ox, L.box_top += oy, L.box_bottom += oy;
    layouts.push_back(L);
  }
  detail::write_png(path, img);
  return layouts;
}

}  // namespace hemo::io
