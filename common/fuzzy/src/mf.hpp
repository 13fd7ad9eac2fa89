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
    case MfKind::None:
      break;
  }
  return 0.0;
}

}  // namespace fzm::fuzzy::detail
