#include "canvas.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

namespace fzm::figures {

Shape box(Point centre, double size_x, double size_y, double theta_rad) {
  const double c = std::cos(theta_rad), s = std::sin(theta_rad);
  const double hx = size_x / 2, hy = size_y / 2;
  Shape out;
  out.centre = centre;
  for (const auto& [x, y] : {std::pair{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}})
    out.polygon.push_back({centre.x + c * x - s * y, centre.y + s * x + c * y});
  return out;
}

Shape circle(Point centre, double radius_m) {
  return {centre, radius_m, {}};
}

void Bounds::add(Point p, double margin) {
  if (!valid) {
    x0 = p.x - margin, y0 = p.y - margin, x1 = p.x + margin, y1 = p.y + margin;
    valid = true;
    return;
  }
  x0 = std::min(x0, p.x - margin);
  y0 = std::min(y0, p.y - margin);
  x1 = std::max(x1, p.x + margin);
  y1 = std::max(y1, p.y + margin);
}

void Bounds::add_shape(const Shape& s) {
  if (s.radius_m > 0.0) add(s.centre, s.radius_m);
  for (const Point& p : s.polygon) add(p);
}

Bounds parse_region(const std::string& text, const std::string& option) {
  std::istringstream in(text);
  std::vector<double> v;
  for (std::string part; std::getline(in, part, ',');) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw std::invalid_argument(option + ": '" + part + "' is not a number");
    }
  }
  if (v.size() != 4 || !(v[2] > v[0]) || !(v[3] > v[1])) {
    throw std::invalid_argument(option + ": '" + text + "' is not X0,Y0,X1,Y1 with X1 > X0 and Y1 > Y0");
  }
  Bounds b;
  b.add({v[0], v[1]});
  b.add({v[2], v[3]});
  return b;
}

std::pair<int, int> parse_size(const std::string& text, const std::string& option) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 100 ||
      h < 100 || w > 10000 || h > 10000) {
    throw std::invalid_argument(option + ": '" + text + "' is not WxH with 100 <= W, H <= 10000");
  }
  return {w, h};
}

Point Viewport::to_pixel(Point world) const {
  return {ox + world.x * scale, static_cast<double>(height_px) - (oy + world.y * scale)};
}

Viewport Viewport::fit(const Bounds& r, int width_px, int height_px, double margin_px, double header_px) {
  if (!r.valid || !(r.x1 > r.x0) || !(r.y1 > r.y0)) throw FigureError("figure: the region has no area");
  const double w = width_px - 2 * margin_px, h = height_px - 2 * margin_px - header_px;
  if (w <= 0 || h <= 0) throw FigureError("figure: the image is too small for its margins");
  const double scale = std::min(w / (r.x1 - r.x0), h / (r.y1 - r.y0));
  Viewport v;
  v.scale = scale;
  v.ox = margin_px + (w - scale * (r.x1 - r.x0)) / 2 - r.x0 * scale;
  v.oy = margin_px + (h - scale * (r.y1 - r.y0)) / 2 - r.y0 * scale;
  v.height_px = height_px;
  return v;
}

FileFormat format_of(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png") return FileFormat::kPng;
  if (ext == ".svg") return FileFormat::kSvg;
  if (ext == ".pdf") return FileFormat::kPdf;
  throw FigureError("figure: " + file.string() + ": the name must end in .png, .svg or .pdf");
}

namespace detail {

namespace {

void check_status(cairo_status_t st, const std::filesystem::path& file) {
  if (st != CAIRO_STATUS_SUCCESS) {
    throw FigureError("figure: cannot write " + file.string() + ": " + cairo_status_to_string(st));
  }
}

}  // namespace

void check_size(int width_px, int height_px) {
  if (width_px < 100 || height_px < 100) throw FigureError("figure: at least 100 x 100 pixels");
}

Canvas::Canvas(const std::filesystem::path& file, FileFormat format, int width_px, int height_px)
    : file_(file), format_(format), width_(width_px), height_(height_px) {
  check_size(width_px, height_px);
  if (file.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
  }
  const double w = width_px, h = height_px;
  switch (format) {
    case FileFormat::kPng:
      surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px);
      break;
    case FileFormat::kSvg:
      surface_ = cairo_svg_surface_create(file.c_str(), w, h);
      break;
    case FileFormat::kPdf:
      surface_ = cairo_pdf_surface_create(file.c_str(), w, h);
      break;
  }
  const cairo_status_t st = cairo_surface_status(surface_);
  if (st != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface_);
    check_status(st, file);
  }
  cr_ = cairo_create(surface_);
}

Canvas::~Canvas() {
  if (cr_ != nullptr) cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

void Canvas::write() {
  cairo_destroy(cr_);
  cr_ = nullptr;
  if (format_ == FileFormat::kPng) {
    cairo_surface_flush(surface_);
    check_status(cairo_surface_write_to_png(surface_, file_.c_str()), file_);
    return;
  }
  cairo_surface_finish(surface_);
  check_status(cairo_surface_status(surface_), file_);
}

void shape_path(cairo_t* cr, const Viewport& v, const Shape& s) {
  if (s.radius_m > 0.0) {
    const Point c = v.to_pixel(s.centre);
    cairo_new_sub_path(cr);
    cairo_arc(cr, c.x, c.y, s.radius_m * v.scale, 0, 2 * kPi);
  } else if (!s.polygon.empty()) {
    const Point p0 = v.to_pixel(s.polygon[0]);
    cairo_move_to(cr, p0.x, p0.y);
    for (std::size_t i = 1; i < s.polygon.size(); ++i) {
      const Point p = v.to_pixel(s.polygon[i]);
      cairo_line_to(cr, p.x, p.y);
    }
    cairo_close_path(cr);
  }
}

void set(cairo_t* cr, Rgb c, double alpha) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

Rgb mix(Rgb a, Rgb b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

void cross(cairo_t* cr, Point p, double half) {
  cairo_move_to(cr, p.x - half, p.y - half);
  cairo_line_to(cr, p.x + half, p.y + half);
  cairo_move_to(cr, p.x - half, p.y + half);
  cairo_line_to(cr, p.x + half, p.y - half);
}

void text(cairo_t* cr, double x, double y, const std::string& s, double size, bool bold) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace detail
}  // namespace fzm::figures
