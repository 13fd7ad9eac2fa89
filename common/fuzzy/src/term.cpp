#include "fzm/fuzzy/term.hpp"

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
                        [](const Constant&) { return Mf{}; },
                        [](const Linear&) { return Mf{}; },
                    },
                    shape);
}

}  // namespace detail

bool is_membership(const Shape& shape) noexcept {
  return !std::holds_alternative<Constant>(shape) && !std::holds_alternative<Linear>(shape);
}

double membership(const Shape& shape, double x) noexcept {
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
                        [](const auto&) {
                          return Interval{-kInf, kInf};
                        },
                    },
                    shape);
}

std::string_view shape_name(const Shape& shape) noexcept {
  static constexpr std::string_view kNames[] = {"trapezoid", "triangle", "left_shoulder", "right_shoulder",
                                                "rectangle", "gaussian", "bell",          "sigmoid",
                                                "constant",  "linear"};
  return kNames[shape.index()];
}

std::string check_shape(const Shape& shape) {
  return std::visit(Overload{
                        [](const Trapezoid& t) -> std::string {
                          if (!finite({t.ml, t.mcl, t.mcr, t.mr}))
                            return "trapezoid parameters must be finite";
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
