#pragma once
// Drawing helpers shared by the plot and field-picture writers (internal to src/io; defined in plot.cpp).
#include <string>

#include <opencv2/core.hpp>

namespace hemo::io::detail {

enum class Align { Begin, Centre, End };
cv::Size text_size(const std::string& s, double scale, int thickness);
// Text anchored at `at` by the two alignments; "^" followed by digits draws a superscript.
void draw_text(cv::Mat& img, const std::string& s, cv::Point at, Align ax, Align ay, double scale, int thickness,
               const cv::Scalar& colour);
// Writes an image as PNG atomically (io/output_files.hpp); throws std::runtime_error naming the path if it
// cannot be written.
void write_png(const std::string& path, const cv::Mat& img);

}  // namespace hemo::io::detail
