// Mask <-> image conversion through OpenCV imgcodecs (see include/hemo/geometry/mask_image.hpp).
#include "hemo/geometry/mask_image.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace hemo::geometry {
namespace {

std::string quoted(const std::string& path) { return "mask image '" + path + "'"; }

// Gray value scale of an image depth: the value that means "fully bright".
double depth_maximum(int depth, const std::string& path) {
    switch (depth) {
        case CV_8U: return 255.0;
        case CV_16U: return 65535.0;
        case CV_32F:
        case CV_64F: return 1.0;
        default:
            throw std::runtime_error(quoted(path) + ": unsupported pixel depth (need 8/16-bit unsigned or float)");
    }
}

// A PNG cut short (an interrupted copy) decodes with a libpng warning and a partial image: refused before
// decoding, by its signature and the IEND chunk that ends every complete PNG.
void check_png_complete(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char head[8] = {};
    in.read(head, 8);
    if (in.gcount() != 8 || std::memcmp(head, "\x89PNG\r\n\x1a\n", 8) != 0) return;  // not a PNG
    in.seekg(-12, std::ios::end);
    char tail[12] = {};
    in.read(tail, 12);
    if (in.gcount() != 12 || std::memcmp(tail, "\0\0\0\0IEND\xae\x42\x60\x82", 12) != 0)
        throw std::runtime_error(quoted(path) + ": truncated PNG (it does not end with the IEND chunk)");
}

// An alpha channel: a transparent pixel has no wall or fluid meaning of its own (its colour is often white).
void check_opaque(const cv::Mat& raw, const std::string& path) {
    if (raw.channels() != 4) return;
    std::vector<cv::Mat> planes;
    cv::split(raw, planes);
    double lowest = 0, highest = 0;
    cv::minMaxLoc(planes[3], &lowest, &highest);
    if (lowest < depth_maximum(raw.depth(), path))
        throw std::runtime_error(quoted(path) + ": has transparent pixels (alpha channel); flatten it onto the "
                                                "wall or fluid colour first");
}

}  // namespace

Mask read_mask_image(const std::string& path, const MaskImageOptions& options) {
    if (!(options.dx_m > 0.0) || !std::isfinite(options.dx_m)) {
        throw std::invalid_argument(quoted(path) + ": dx_m must be a positive cell size in metres per pixel");
    }
    if (!(options.threshold > 0.0 && options.threshold <= 1.0)) {
        throw std::invalid_argument(quoted(path) + ": threshold must be in (0, 1], got " +
                                    std::to_string(options.threshold));
    }
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        throw std::runtime_error(quoted(path) + ": file does not exist or is not a regular file");
    }
    check_png_complete(path);
    cv::Mat image;
    try {
        image = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
        if (!image.empty() && image.channels() == 3) check_opaque(cv::imread(path, cv::IMREAD_UNCHANGED), path);
    } catch (const cv::Exception& e) {
        throw std::runtime_error(quoted(path) + ": OpenCV failed to decode it: " + e.what());
    }
    if (image.empty()) {
        throw std::runtime_error(quoted(path) + ": unreadable (not an image format OpenCV imgcodecs can decode)");
    }
    const double gray_max = depth_maximum(image.depth(), path);
    cv::Mat gray;
    if (image.channels() == 1) {
        gray = image;
    } else if (image.channels() == 3) {
        cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
    } else if (image.channels() == 4) {
        cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
    } else {
        throw std::runtime_error(quoted(path) + ": unsupported channel count " + std::to_string(image.channels()));
    }
    cv::Mat normalised;
    gray.convertTo(normalised, CV_64F, 1.0 / gray_max);

    Mask mask(normalised.cols, normalised.rows, options.dx_m, 0);
    for (int r = 0; r < normalised.rows; ++r) {
        const double* row = normalised.ptr<double>(r);
        const int j = mask.ny - 1 - r;
        for (int c = 0; c < normalised.cols; ++c) {
            const bool bright = row[c] >= options.threshold;
            mask.set(c, j, bright != options.invert);
        }
    }
    return mask;
}

void write_mask_png(const Mask& mask, const std::string& path) {
    mask.check_consistent(quoted(path));
    if (mask.nz > 1) throw std::invalid_argument(quoted(path) + ": a mask image holds a 2D mask (nz = 1)");
    cv::Mat image(mask.ny, mask.nx, CV_8UC1);
    for (int r = 0; r < mask.ny; ++r) {
        auto* row = image.ptr<std::uint8_t>(r);
        const int j = mask.ny - 1 - r;
        for (int i = 0; i < mask.nx; ++i) row[i] = mask.fluid(i, j) ? 255 : 0;
    }
    bool ok = false;
    try {
        ok = cv::imwrite(path, image, {cv::IMWRITE_PNG_COMPRESSION, 9});
    } catch (const cv::Exception& e) {
        throw std::runtime_error(quoted(path) + ": cannot be written: " + e.what());
    }
    if (!ok) throw std::runtime_error(quoted(path) + ": cannot be written (bad directory or extension?)");
}

}  // namespace hemo::geometry
