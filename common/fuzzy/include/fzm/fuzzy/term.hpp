#pragma once
/// @file
/// Membership functions and rule consequents as small value types.
///
/// The chapter's sets (Eqs. (1)-(4), (6)-(8), (12)-(14)) are Trapezoid,
/// LeftShoulder and RightShoulder; the other shapes are the ones users bring
/// from fuzzylite and similar tools, with fuzzylite 6's definitions.

#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace fzm::fuzzy {

/// The chapter's asymmetric trapezoid, Eqs. (1), (6), (12): 0 outside
/// (ml, mr), 1 on [mcl, mcr], linear in between. A triangle when mcl == mcr;
/// vertical sides (ml == mcl or mcr == mr) are allowed.
/// Requires ml <= mcl <= mcr <= mr.
/// Eq. (1) as printed uses min(..., 0), which would make every value <= 0;
/// Eqs. (6) and (12) use max(..., 0), the evident intent, implemented here.
struct Trapezoid {
  double ml, mcl, mcr, mr;
};

/// Triangle (a, b, c), a <= b <= c: 0 outside [a, c], 1 at b.
struct Triangle {
  double a, b, c;
};

/// The leftmost set of a partition, Eqs. (2), (7), (13): 1 for x <= mcr,
/// falling linearly to 0 at mr, 0 beyond. Requires mcr < mr.
/// (fuzzylite: Ramp mr mcr.)
struct LeftShoulder {
  double mcr, mr;
};

/// The rightmost set, Eqs. (3), (8), (14): 0 for x <= ml, rising linearly to
/// 1 at mcl, 1 beyond. Requires ml < mcl. (fuzzylite: Ramp ml mcl.)
struct RightShoulder {
  double ml, mcl;
};

/// 1 on [start, end], 0 elsewhere.
struct Rectangle {
  double start, end;
};

/// exp(-(x - mean)^2 / (2 sigma^2)), sigma > 0.
struct Gaussian {
  double mean, sigma;
};

/// Generalised bell 1 / (1 + |(x - center) / width|^(2 slope)), width > 0.
struct Bell {
  double center, width, slope;
};

/// 1 / (1 + exp(-slope (x - inflection))).
struct Sigmoid {
  double inflection, slope;
};

/// Zero-order Sugeno consequent: a crisp value.
struct Constant {
  double value;
};

/// First-order Sugeno consequent: sum_i coefficients[i] * input_i + constant.
/// coefficients has one entry per input variable, in declared order.
struct Linear {
  std::vector<double> coefficients;
  double constant = 0.0;
};

using Shape = std::variant<Trapezoid, Triangle, LeftShoulder, RightShoulder, Rectangle, Gaussian, Bell,
                           Sigmoid, Constant, Linear>;

/// A named term of a variable. `value` is the representative value of an
/// output membership set used by the Eq. (5) weighted average (default: the
/// set's centroid over the output range); it is ignored elsewhere.
struct Term {
  std::string name;
  Shape shape;
  std::optional<double> value;
};

/// True for membership functions, false for Constant and Linear.
bool is_membership(const Shape& shape) noexcept;

/// Degree of membership of x. Precondition: is_membership(shape).
/// NaN gives 0 (a NaN input fires no rule).
double membership(const Shape& shape, double x) noexcept;

/// Closed interval outside which the membership is exactly 0 (possibly
/// infinite ends).
struct Interval {
  double lo, hi;
};
Interval support(const Shape& shape) noexcept;

/// The YAML key of the shape: "trapezoid", "left_shoulder", "constant", ...
std::string_view shape_name(const Shape& shape) noexcept;

/// Empty when the parameters are valid, otherwise what is wrong.
std::string check_shape(const Shape& shape);

}  // namespace fzm::fuzzy
