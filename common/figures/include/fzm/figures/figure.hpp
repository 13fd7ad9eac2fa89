#pragma once
/// @file
/// What every figure of fzm::figures shares: world points and footprints,
/// the world -> pixel mapping, colours, file formats and the error. Scenes:
/// mobile.hpp (Fig. 9-like runs, and Fig. 10-like plans: the same scene with
/// the topological map's sectors and the planned routes), arm.hpp (Fig. 8-like
/// arm runs); from_msg.hpp builds them from the contract's messages. All of
/// them draw on one Cairo canvas (src/canvas.hpp); no DDS.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fzm::figures {

struct Point {
  double x = 0.0;
  double y = 0.0;
};

/// A footprint in world coordinates: a circle (radius_m > 0) or a polygon
/// (vertices in order).
struct Shape {
  Point centre;
  double radius_m = 0.0;
  std::vector<Point> polygon;
};
/// A box `size_x` × `size_y` centred on `centre`, turned by `theta_rad`.
Shape box(Point centre, double size_x, double size_y, double theta_rad = 0.0);
Shape circle(Point centre, double radius_m);

/// A world rectangle.
struct Bounds {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  bool valid = false;
  void add(Point p, double margin = 0.0);
  void add_shape(const Shape& s);
};
/// Parses "X0,Y0,X1,Y1" (metres, world frame); throws std::invalid_argument
/// naming `option` (e.g. "--region") unless X1 > X0 and Y1 > Y0.
Bounds parse_region(const std::string& text, const std::string& option);
/// Parses "WxH" (e.g. "1000x800"); throws std::invalid_argument naming
/// `option` unless 100 <= W, H <= 10000.
std::pair<int, int> parse_size(const std::string& text, const std::string& option);

/// World → pixel mapping: uniform scale, y up, the region centred below a
/// title band.
struct Viewport {
  double scale = 1.0;  ///< pixels per metre
  double ox = 0.0, oy = 0.0;
  int height_px = 0;
  Point to_pixel(Point world) const;
  /// Fits `region` into a width × height image with `margin_px` all round
  /// and `header_px` at the top.
  static Viewport fit(const Bounds& region, int width_px, int height_px, double margin_px = 24.0,
                      double header_px = 56.0);
};

struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;
};

/// Nothing to draw, an image too small, a file that cannot be written.
class FigureError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class FileFormat { kPng, kSvg, kPdf };
/// By extension (case-insensitive): .png, .svg, .pdf; throws FigureError
/// naming the file for anything else.
FileFormat format_of(const std::filesystem::path& file);

}  // namespace fzm::figures
