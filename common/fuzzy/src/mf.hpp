#pragma once
// Flat membership functions for the evaluation loop: one switch instead of a
// std::visit per call. term.cpp's public membership() goes through the same
// code, so the engine and the API cannot disagree.

#include <cmath>
#include <cstdint>
#include <limits>

#include "fzm/fuzzy/term.hpp"

namespace fzm::fuzzy::detail {

enum class MfKind : std::uint8_t {
  Trapezoid,
  Triangle,
  LeftShoulder,
  RightShoulder,
  Rectangle,
  Gaussian,
  Bell,
  Sigmoid,
  ZShape,
  SShape,
  PiShape,
  Cosine,
  Concave,
  Spike,
  Binary,
  SigmoidDifference,
  SigmoidProduct,
  GaussianProduct,
  None
};

struct Mf {
  MfKind kind = MfKind::None;
  double p0 = 0, p1 = 0, p2 = 0, p3 = 0;
};

Mf flatten(const Shape& shape) noexcept;

// The formulas are fuzzylite 6's with exact comparisons (fuzzylite compares
// within macheps = 1e-6 unless told otherwise). Zero-width sides cannot
// divide by zero: the branch needing them is unreachable.
inline double eval(const Mf& f, double x) noexcept {
  if (std::isnan(x)) return 0.0;
  switch (f.kind) {
    case MfKind::Trapezoid:  // p = ml, mcl, mcr, mr
      if (x < f.p0 || x > f.p3) return 0.0;
      if (x < f.p1) return (x - f.p0) / (f.p1 - f.p0);
      if (x <= f.p2) return 1.0;
      if (x < f.p3) return (f.p3 - x) / (f.p3 - f.p2);
      return 0.0;
    case MfKind::Triangle:  // p = a, b, c
      if (x < f.p0 || x > f.p2) return 0.0;
      if (x == f.p1) return 1.0;
      if (x < f.p1) return (x - f.p0) / (f.p1 - f.p0);
      return (f.p2 - x) / (f.p2 - f.p1);
    case MfKind::LeftShoulder:  // p = mcr, mr
      if (x <= f.p0) return 1.0;
      if (x >= f.p1) return 0.0;
      return (f.p1 - x) / (f.p1 - f.p0);
    case MfKind::RightShoulder:  // p = ml, mcl
      if (x <= f.p0) return 0.0;
      if (x >= f.p1) return 1.0;
      return (x - f.p0) / (f.p1 - f.p0);
    case MfKind::Rectangle:
      return (x >= f.p0 && x <= f.p1) ? 1.0 : 0.0;
    case MfKind::Gaussian:
      return std::exp((-(x - f.p0) * (x - f.p0)) / (2.0 * f.p1 * f.p1));
    case MfKind::Bell:
      return 1.0 / (1.0 + std::pow(std::abs((x - f.p0) / f.p1), 2.0 * f.p2));
    case MfKind::Sigmoid:
      return 1.0 / (1.0 + std::exp(-f.p1 * (x - f.p0)));
    case MfKind::ZShape:  // p = start, end
      if (x <= f.p0) return 1.0;
      if (x <= 0.5 * (f.p0 + f.p1)) return 1.0 - 2.0 * std::pow((x - f.p0) / (f.p1 - f.p0), 2);
      if (x < f.p1) return 2.0 * std::pow((x - f.p1) / (f.p1 - f.p0), 2);
      return 0.0;
    case MfKind::SShape:  // p = start, end
      if (x <= f.p0) return 0.0;
      if (x <= 0.5 * (f.p0 + f.p1)) return 2.0 * std::pow((x - f.p0) / (f.p1 - f.p0), 2);
      if (x < f.p1) return 1.0 - 2.0 * std::pow((x - f.p1) / (f.p1 - f.p0), 2);
      return 1.0;
    case MfKind::PiShape: {  // p = bottom left, top left, top right, bottom right
      double s = 1.0, z = 1.0;
      if (x <= f.p0) {
        s = 0.0;
      } else if (x <= 0.5 * (f.p0 + f.p1)) {
        s = 2.0 * std::pow((x - f.p0) / (f.p1 - f.p0), 2);
      } else if (x < f.p1) {
        s = 1.0 - 2.0 * std::pow((x - f.p1) / (f.p1 - f.p0), 2);
      }
      if (x <= f.p2) {
        z = 1.0;
      } else if (x <= 0.5 * (f.p2 + f.p3)) {
        z = 1.0 - 2.0 * std::pow((x - f.p2) / (f.p3 - f.p2), 2);
      } else if (x < f.p3) {
        z = 2.0 * std::pow((x - f.p3) / (f.p3 - f.p2), 2);
      } else {
        z = 0.0;
      }
      return s * z;
    }
    case MfKind::Cosine:  // p = center, width
      if (x < f.p0 - 0.5 * f.p1 || x > f.p0 + 0.5 * f.p1) return 0.0;
      return 0.5 * (1.0 + std::cos(2.0 / f.p1 * (4.0 * std::atan(1.0)) * (x - f.p0)));
    case MfKind::Concave:  // p = inflection, end
      if (f.p0 <= f.p1) {
        if (x < f.p1) return (f.p1 - f.p0) / (2.0 * f.p1 - f.p0 - x);
      } else if (x > f.p1) {
        return (f.p0 - f.p1) / (f.p0 - 2.0 * f.p1 + x);
      }
      return 1.0;
    case MfKind::Spike:  // p = center, width
      return std::exp(-std::abs(10.0 / f.p1 * (x - f.p0)));
    case MfKind::Binary:  // p = start, direction
      if (f.p1 > f.p0 && x >= f.p0) return 1.0;
      if (f.p1 < f.p0 && x <= f.p0) return 1.0;
      return 0.0;
    case MfKind::SigmoidDifference: {  // p = left, rising, falling, right
      const double a = 1.0 / (1.0 + std::exp(-f.p1 * (x - f.p0)));
      const double b = 1.0 / (1.0 + std::exp(-f.p2 * (x - f.p3)));
      return std::abs(a - b);
    }
    case MfKind::SigmoidProduct: {
      const double a = 1.0 + std::exp(-f.p1 * (x - f.p0));
      const double b = 1.0 + std::exp(-f.p2 * (x - f.p3));
      return 1.0 / (a * b);
    }
    case MfKind::GaussianProduct: {  // p = mean a, sigma a, mean b, sigma b
      double a = 1.0, b = 1.0;
      if (x < f.p0) a = std::exp((-(x - f.p0) * (x - f.p0)) / (2.0 * f.p1 * f.p1));
      if (x > f.p2) b = std::exp((-(x - f.p2) * (x - f.p2)) / (2.0 * f.p3 * f.p3));
      return a * b;
    }
    case MfKind::None:
      break;
  }
  return 0.0;
}

}  // namespace fzm::fuzzy::detail
