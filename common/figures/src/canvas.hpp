#pragma once
// The one Cairo canvas every figure of fzm::figures draws on (mobile, plan
// and arm scenes): a PNG image or an SVG/PDF vector surface of width x height,
// world -> pixel through a Viewport, and the few drawing helpers the scenes
// share. Private to the package: its users see scenes and write functions.

#include <cairo.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fzm/figures/figure.hpp"

namespace fzm::figures::detail {

inline constexpr double kPi = 3.14159265358979323846;

class Canvas {
 public:
  // Throws FigureError for an image under 100 x 100 pixels or a surface
  // Cairo cannot create (a vector file that cannot be opened). The file's
  // folder is created.
  Canvas(const std::filesystem::path& file, FileFormat format, int width_px, int height_px);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() const { return cr_; }
  int width_px() const { return width_; }
  int height_px() const { return height_; }
  // Writes the PNG, or finishes the vector file; throws FigureError naming
  // the file when it cannot.
  void write();

 private:
  std::filesystem::path file_;
  FileFormat format_;
  int width_, height_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

// The scenes check the size before their own work.
void check_size(int width_px, int height_px);

// The outline of a footprint as a path (not stroked).
void shape_path(cairo_t* cr, const Viewport& v, const Shape& s);
void set(cairo_t* cr, Rgb c, double alpha = 1.0);
Rgb mix(Rgb a, Rgb b, double t);
// An x of half-size `half` pixels at pixel `p` (not stroked).
void cross(cairo_t* cr, Point p, double half);
// A dashed line through n world points (point(i) gives the i-th), stroked
// in the current colour; the dash is reset afterwards.
template <class PointAt>
void dashed_polyline(cairo_t* cr, const Viewport& v, std::size_t n, PointAt point, double width, double on,
                     double off) {
  const double dash[] = {on, off};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_set_line_width(cr, width);
  for (std::size_t i = 0; i < n; ++i) {
    const Point p = v.to_pixel(point(i));
    if (i == 0) {
      cairo_move_to(cr, p.x, p.y);
    } else {
      cairo_line_to(cr, p.x, p.y);
    }
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
}
void text(cairo_t* cr, double x, double y, const std::string& s, double size, bool bold = false);
std::string fixed(double v, int digits);

// `count` indices of n samples in step order (step(i) gives the i-th step),
// evenly spaced in step, first and last included, no index twice.
template <class StepAt>
std::vector<std::size_t> evenly_spaced(std::size_t n, StepAt step, std::size_t count) {
  std::vector<std::size_t> out;
  if (n == 0 || count == 0) return out;
  const double first = static_cast<double>(step(0));
  const double last = static_cast<double>(step(n - 1));
  std::size_t i = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double want =
        count == 1 ? last : first + (last - first) * static_cast<double>(k) / static_cast<double>(count - 1);
    while (i + 1 < n && static_cast<double>(step(i)) < want) ++i;
    if (out.empty() || out.back() != i) out.push_back(i);
  }
  return out;
}

}  // namespace fzm::figures::detail
