#include "fzm/fuzzy/term.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "mf.hpp"

namespace fzm::fuzzy {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

template <class... F>
struct Overload : F... {
  using F::operator()...;
};
template <class... F>
Overload(F...) -> Overload<F...>;

bool finite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

namespace detail {

Mf flatten(const Shape& shape) noexcept {
  return std::visit(Overload{
                        [](const Trapezoid& t) {
                          return Mf{MfKind::Trapezoid, t.ml, t.mcl, t.mcr, t.mr};
                        },
                        [](const Triangle& t) {
                          return Mf{MfKind::Triangle, t.a, t.b, t.c, 0};
                        },
                        [](const LeftShoulder& t) {
                          return Mf{MfKind::LeftShoulder, t.mcr, t.mr, 0, 0};
                        },
                        [](const RightShoulder& t) {
                          return Mf{MfKind::RightShoulder, t.ml, t.mcl, 0, 0};
                        },
                        [](const Rectangle& t) {
                          return Mf{MfKind::Rectangle, t.start, t.end, 0, 0};
                        },
                        [](const Gaussian& t) {
                          return Mf{MfKind::Gaussian, t.mean, t.sigma, 0, 0};
                        },
                        [](const Bell& t) {
                          return Mf{MfKind::Bell, t.center, t.width, t.slope, 0};
                        },
                        [](const Sigmoid& t) {
                          return Mf{MfKind::Sigmoid, t.inflection, t.slope, 0, 0};
                        },
                        [](const ZShape& t) {
                          return Mf{MfKind::ZShape, t.start, t.end, 0, 0};
                        },
                        [](const SShape& t) {
                          return Mf{MfKind::SShape, t.start, t.end, 0, 0};
                        },
                        [](const PiShape& t) {
                          return Mf{MfKind::PiShape, t.bottom_left, t.top_left, t.top_right, t.bottom_right};
                        },
                        [](const Cosine& t) {
                          return Mf{MfKind::Cosine, t.center, t.width, 0, 0};
                        },
                        [](const Concave& t) {
                          return Mf{MfKind::Concave, t.inflection, t.end, 0, 0};
                        },
                        [](const Spike& t) {
                          return Mf{MfKind::Spike, t.center, t.width, 0, 0};
                        },
                        [](const Binary& t) {
                          return Mf{MfKind::Binary, t.start, t.direction, 0, 0};
                        },
                        [](const SigmoidDifference& t) {
                          return Mf{MfKind::SigmoidDifference, t.left, t.rising, t.falling, t.right};
                        },
                        [](const SigmoidProduct& t) {
                          return Mf{MfKind::SigmoidProduct, t.left, t.rising, t.falling, t.right};
                        },
                        [](const GaussianProduct& t) {
                          return Mf{MfKind::GaussianProduct, t.mean_a, t.sigma_a, t.mean_b, t.sigma_b};
                        },
                        [](const auto&) { return Mf{}; },  // Constant, Linear, Discrete, Function
                    },
                    shape);
}

}  // namespace detail

bool is_membership(const Shape& shape) noexcept {
  return !std::holds_alternative<Constant>(shape) && !std::holds_alternative<Linear>(shape) &&
         !std::holds_alternative<Function>(shape);
}

double discrete_membership(const Discrete& d, double x) noexcept {
  // fuzzylite's Discrete: constant beyond the ends, linear in between.
  if (std::isnan(x) || d.x.empty()) return 0.0;
  if (x <= d.x.front()) return d.y.front();
  if (x >= d.x.back()) return d.y.back();
  const auto lo = std::lower_bound(d.x.begin(), d.x.end(), x);
  const std::size_t i = static_cast<std::size_t>(lo - d.x.begin());
  if (x == d.x[i]) return d.y[i];
  const std::size_t hi = static_cast<std::size_t>(std::upper_bound(d.x.begin(), d.x.end(), x) - d.x.begin());
  const double x0 = d.x[i - 1], y0 = d.y[i - 1], x1 = d.x[hi], y1 = d.y[hi];
  return (y1 - y0) / (x1 - x0) * (x - x0) + y0;
}

double membership(const Shape& shape, double x) noexcept {
  if (const auto* d = std::get_if<Discrete>(&shape)) return discrete_membership(*d, x);
  return detail::eval(detail::flatten(shape), x);
}

Interval support(const Shape& shape) noexcept {
  return std::visit(Overload{
                        [](const Trapezoid& t) {
                          return Interval{t.ml, t.mr};
                        },
                        [](const Triangle& t) {
                          return Interval{t.a, t.c};
                        },
                        [](const LeftShoulder& t) {
                          return Interval{-kInf, t.mr};
                        },
                        [](const RightShoulder& t) {
                          return Interval{t.ml, kInf};
                        },
                        [](const Rectangle& t) {
                          return Interval{t.start, t.end};
                        },
                        [](const Cosine& t) {
                          return Interval{t.center - 0.5 * t.width, t.center + 0.5 * t.width};
                        },
                        [](const PiShape& t) {
                          return Interval{t.bottom_left, t.bottom_right};
                        },
                        [](const auto&) {
                          return Interval{-kInf, kInf};
                        },
                    },
                    shape);
}

std::string_view shape_name(const Shape& shape) noexcept {
  static constexpr std::string_view kNames[] = {"trapezoid",
                                                "triangle",
                                                "left_shoulder",
                                                "right_shoulder",
                                                "rectangle",
                                                "gaussian",
                                                "bell",
                                                "sigmoid",
                                                "constant",
                                                "linear",
                                                "z_shape",
                                                "s_shape",
                                                "pi_shape",
                                                "cosine",
                                                "concave",
                                                "spike",
                                                "discrete",
                                                "binary",
                                                "sigmoid_difference",
                                                "sigmoid_product",
                                                "gaussian_product",
                                                "function"};
  return kNames[shape.index()];
}

std::string check_shape(const Shape& shape) {
  return std::visit(
      Overload{
          [](const Trapezoid& t) -> std::string {
            if (!finite({t.ml, t.mcl, t.mcr, t.mr})) return "trapezoid parameters must be finite";
            if (!(t.ml <= t.mcl && t.mcl <= t.mcr && t.mcr <= t.mr))
              return "trapezoid needs ml <= mcl <= mcr <= mr";
            return {};
          },
          [](const Triangle& t) -> std::string {
            if (!finite({t.a, t.b, t.c})) return "triangle parameters must be finite";
            if (!(t.a <= t.b && t.b <= t.c)) return "triangle needs a <= b <= c";
            return {};
          },
          [](const LeftShoulder& t) -> std::string {
            if (!finite({t.mcr, t.mr})) return "left_shoulder parameters must be finite";
            if (!(t.mcr < t.mr)) return "left_shoulder needs mcr < mr";
            return {};
          },
          [](const RightShoulder& t) -> std::string {
            if (!finite({t.ml, t.mcl})) return "right_shoulder parameters must be finite";
            if (!(t.ml < t.mcl)) return "right_shoulder needs ml < mcl";
            return {};
          },
          [](const Rectangle& t) -> std::string {
            if (!finite({t.start, t.end})) return "rectangle parameters must be finite";
            if (!(t.start <= t.end)) return "rectangle needs start <= end";
            return {};
          },
          [](const Gaussian& t) -> std::string {
            if (!finite({t.mean, t.sigma}) || !(t.sigma > 0))
              return "gaussian needs finite mean and sigma > 0";
            return {};
          },
          [](const Bell& t) -> std::string {
            if (!finite({t.center, t.width, t.slope}) || !(t.width > 0))
              return "bell needs finite parameters and width > 0";
            return {};
          },
          [](const Sigmoid& t) -> std::string {
            if (!finite({t.inflection, t.slope})) return "sigmoid parameters must be finite";
            return {};
          },
          [](const Constant& t) -> std::string {
            if (!std::isfinite(t.value)) return "constant must be finite";
            return {};
          },
          [](const ZShape& t) -> std::string {
            if (!finite({t.start, t.end}) || !(t.start < t.end)) return "z_shape needs start < end";
            return {};
          },
          [](const SShape& t) -> std::string {
            if (!finite({t.start, t.end}) || !(t.start < t.end)) return "s_shape needs start < end";
            return {};
          },
          [](const PiShape& t) -> std::string {
            if (!finite({t.bottom_left, t.top_left, t.top_right, t.bottom_right}) ||
                !(t.bottom_left < t.top_left && t.top_left <= t.top_right && t.top_right < t.bottom_right))
              return "pi_shape needs bottom_left < top_left <= top_right < bottom_right";
            return {};
          },
          [](const Cosine& t) -> std::string {
            if (!finite({t.center, t.width}) || !(t.width > 0))
              return "cosine needs a finite center and width > 0";
            return {};
          },
          [](const Concave& t) -> std::string {
            if (!finite({t.inflection, t.end}) || t.inflection == t.end)
              return "concave needs finite inflection != end";
            return {};
          },
          [](const Spike& t) -> std::string {
            if (!finite({t.center, t.width}) || !(t.width > 0))
              return "spike needs a finite center and width > 0";
            return {};
          },
          [](const Discrete& t) -> std::string {
            if (t.x.empty() || t.x.size() != t.y.size()) return "discrete needs x, y pairs";
            for (std::size_t i = 0; i < t.x.size(); ++i) {
              if (!finite({t.x[i], t.y[i]})) return "discrete points must be finite";
              if (i > 0 && !(t.x[i - 1] < t.x[i])) return "discrete needs strictly ascending x";
            }
            return {};
          },
          [](const Binary& t) -> std::string {
            if (!finite({t.start}) || std::isnan(t.direction) || t.direction == t.start)
              return "binary needs a finite start and a direction != start";
            return {};
          },
          [](const SigmoidDifference& t) -> std::string {
            if (!finite({t.left, t.rising, t.falling, t.right}))
              return "sigmoid_difference parameters must be finite";
            return {};
          },
          [](const SigmoidProduct& t) -> std::string {
            if (!finite({t.left, t.rising, t.falling, t.right}))
              return "sigmoid_product parameters must be finite";
            return {};
          },
          [](const GaussianProduct& t) -> std::string {
            if (!finite({t.mean_a, t.sigma_a, t.mean_b, t.sigma_b}) || !(t.sigma_a > 0) || !(t.sigma_b > 0))
              return "gaussian_product needs finite means and sigmas > 0";
            return {};
          },
          [](const Function& t) -> std::string {
            if (t.formula.find_first_not_of(" \t") == std::string::npos) return "function needs a formula";
            return {};
          },
          [](const Linear& t) -> std::string {
            for (double c : t.coefficients) {
              if (!std::isfinite(c)) return "linear coefficients must be finite";
            }
            if (!std::isfinite(t.constant)) return "linear constant must be finite";
            return {};
          },
      },
      shape);
}

}  // namespace fzm::fuzzy
