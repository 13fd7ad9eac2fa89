// `fzm fuzzy plot`: one panel per variable, like the chapter's Figs. 2, 4, 5.
#include <cairo.h>

#include <cmath>
#include <memory>
#include <ostream>

#include "fzm/fuzzy/cli.hpp"
#include "fzm/fuzzy/io.hpp"

namespace fzm::fuzzy {
namespace {

constexpr double kColors[][3] = {
    {0.12, 0.47, 0.71}, {1.0, 0.5, 0.05},   {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16}, {0.58, 0.4, 0.74},
    {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.5, 0.5, 0.5},    {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};

struct Panel {
  cairo_t* cr;
  double x0, y0, w, h, lo, hi;
  double px(double x) const { return x0 + (x - lo) / (hi - lo) * w; }
  double py(double m) const { return y0 + h - m * h; }
};

void text(cairo_t* cr, double x, double y, const std::string& s, double size) {
  cairo_set_font_size(cr, size);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

void frame(const Panel& p, const std::string& title) {
  cairo_t* cr = p.cr;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, p.x0, p.y0, p.w, p.h);
  cairo_stroke(cr);
  text(cr, p.x0, p.y0 - 28, title, 14);
  char buf[32];
  for (int k = 0; k <= 4; ++k) {
    const double x = p.lo + (p.hi - p.lo) * k / 4;
    std::snprintf(buf, sizeof buf, "%.3g", x);
    text(cr, p.px(x) - 10, p.y0 + p.h + 14, buf, 10);
  }
  text(cr, p.x0 - 18, p.py(1) + 4, "1", 10);
  text(cr, p.x0 - 18, p.py(0) + 4, "0", 10);
}

void draw_terms(const Panel& p, const std::vector<Term>& terms) {
  cairo_t* cr = p.cr;
  for (std::size_t t = 0; t < terms.size(); ++t) {
    const auto& c = kColors[t % 10];
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_set_line_width(cr, 2);
    const Shape& s = terms[t].shape;
    double label_x = 0, label_m = -1;
    if (const auto* k = std::get_if<Constant>(&s)) {
      cairo_move_to(cr, p.px(k->value), p.py(0));
      cairo_line_to(cr, p.px(k->value), p.py(1));
      cairo_stroke(cr);
      label_x = k->value;
      label_m = 1;
    } else if (std::holds_alternative<Linear>(s)) {
      text(cr, p.x0 + 6, p.y0 + 14 + 12 * static_cast<double>(t), terms[t].name + ": linear (not drawn)", 10);
      continue;
    } else {
      const int n = static_cast<int>(p.w);
      for (int i = 0; i <= n; ++i) {
        const double x = p.lo + (p.hi - p.lo) * i / n;
        const double m = membership(s, x);
        if (i == 0) {
          cairo_move_to(cr, p.px(x), p.py(m));
        } else {
          cairo_line_to(cr, p.px(x), p.py(m));
        }
        if (m > label_m + 1e-12) label_x = x, label_m = m;
      }
      cairo_stroke(cr);
    }
    // Stagger labels in two rows above the panel so neighbours do not collide.
    text(cr, p.px(label_x) - 12, p.y0 - 4 - 12 * static_cast<double>(t % 2), terms[t].name, 10);
  }
}

}  // namespace

int plot_command(const std::string& file, const std::string& png, int width, std::ostream& err) {
  Model m;
  try {
    m = load_model(file);
    validate(m);
  } catch (const std::exception& e) {
    err << "fzm fuzzy plot: " << e.what() << '\n';
    return 1;
  }
  const int panel_h = 230;
  const int panels = static_cast<int>(m.inputs.size() + m.outputs.size());
  const int height = panels * panel_h + 20;
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height), cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()), cairo_destroy);
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());
  cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  int k = 0;
  auto units = [](const std::string& u) { return u.empty() ? std::string() : " [" + u + "]"; };
  for (const InputVariable& v : m.inputs) {
    const Panel p{cr.get(), 40, 60.0 + k++ * panel_h, width - 70.0, panel_h - 110.0, v.min, v.max};
    frame(p, m.name + " input: " + v.name + units(v.units));
    draw_terms(p, v.terms);
  }
  for (const OutputVariable& v : m.outputs) {
    const Panel p{cr.get(), 40, 60.0 + k++ * panel_h, width - 70.0, panel_h - 110.0, v.min, v.max};
    frame(p, m.name + " output: " + v.name + units(v.units) +
                 (m.kind == EngineKind::Sugeno ? " (crisp rule values)" : ""));
    draw_terms(p, v.terms);
  }
  if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) {
    err << "fzm fuzzy plot: drawing failed: " << cairo_status_to_string(cairo_status(cr.get())) << '\n';
    return 3;
  }
  const cairo_status_t st = cairo_surface_write_to_png(surface.get(), png.c_str());
  if (st != CAIRO_STATUS_SUCCESS) {
    err << "fzm fuzzy plot: cannot write " << png << ": " << cairo_status_to_string(st) << '\n';
    return 3;
  }
  return 0;
}

}  // namespace fzm::fuzzy
