#pragma once
// Reads a PNG back for tests: size and pixels as 0..255 RGB (Cairo).
#include <cairo.h>

#include <filesystem>
#include <memory>
#include <stdexcept>

namespace fzm::figures::testing {

struct Rgb8 {
  int r = 0, g = 0, b = 0;
  bool white() const { return r > 245 && g > 245 && b > 245; }
  // A saturated colour: the speed scale, markers (not grey walls/obstacles).
  bool coloured() const {
    const int hi = std::max(r, std::max(g, b)), lo = std::min(r, std::min(g, b));
    return hi - lo > 70;
  }
  bool grey() const {
    const int hi = std::max(r, std::max(g, b)), lo = std::min(r, std::min(g, b));
    return hi - lo < 12 && hi < 235;
  }
};

class Png {
 public:
  explicit Png(const std::filesystem::path& file)
      : surface_(cairo_image_surface_create_from_png(file.c_str()), cairo_surface_destroy) {
    if (cairo_surface_status(surface_.get()) != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error("not a readable PNG: " + file.string());
  }
  int width() const { return cairo_image_surface_get_width(surface_.get()); }
  int height() const { return cairo_image_surface_get_height(surface_.get()); }
  Rgb8 at(int x, int y) const {
    const unsigned char* d = cairo_image_surface_get_data(surface_.get());
    const int stride = cairo_image_surface_get_stride(surface_.get());
    const auto* px = d + y * stride + x * 4;  // ARGB32, little endian: B G R A, opaque here
    return {px[2], px[1], px[0]};
  }
  Rgb8 at(double x, double y) const { return at(static_cast<int>(x), static_cast<int>(y)); }
  template <typename Pred>
  long count(Pred pred) const {
    long n = 0;
    for (int y = 0; y < height(); ++y) {
      for (int x = 0; x < width(); ++x) n += pred(at(x, y)) ? 1 : 0;
    }
    return n;
  }

 private:
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface_;
};

}  // namespace fzm::figures::testing
