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

/// fuzzylite 6's other shapes, with its definitions (docs/fuzzy.md, FLL).
/// 1 up to start, an S-curve down to 0 at end.
struct ZShape {
  double start, end;
};
/// 0 up to start, an S-curve up to 1 at end.
struct SShape {
  double start, end;
};
/// SShape(bottom_left, top_left) * ZShape(top_right, bottom_right).
struct PiShape {
  double bottom_left, top_left, top_right, bottom_right;
};
/// Raised cosine of `width` around `center`, 0 outside.
struct Cosine {
  double center, width;
};
/// (end - inflection) / (2 end - inflection - x) before end (increasing when
/// inflection <= end, mirrored otherwise), 1 beyond.
struct Concave {
  double inflection, end;
};
/// exp(-|10 (x - center) / width|).
struct Spike {
  double center, width;
};
/// Piecewise linear through points (x[i], y[i]), x ascending; constant
/// beyond the ends.
struct Discrete {
  std::vector<double> x, y;
};
/// 1 on the side of `start` that `direction` points to (x >= start when
/// direction > start, x <= start when direction < start), 0 elsewhere.
struct Binary {
  double start, direction;
};
/// |sigmoid(left, rising) - sigmoid(right, falling)|.
struct SigmoidDifference {
  double left, rising, falling, right;
};
/// sigmoid(left, rising) * sigmoid(right, falling).
struct SigmoidProduct {
  double left, rising, falling, right;
};
/// Left half of Gaussian(mean_a, sigma_a) below mean_a times the right half
/// of Gaussian(mean_b, sigma_b) above mean_b (1 in between).
struct GaussianProduct {
  double mean_a, sigma_a, mean_b, sigma_b;
};
/// A formula (muparser syntax plus fuzzylite's function names) of x and of
/// the controller's variables by name: the inputs, and the outputs' latest
/// values. As a membership function x is the value being fuzzified; as a
/// Takagi-Sugeno consequent x is the rule's activation degree.
struct Function {
  std::string formula;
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
                           Sigmoid, Constant, Linear, ZShape, SShape, PiShape, Cosine, Concave, Spike,
                           Discrete, Binary, SigmoidDifference, SigmoidProduct, GaussianProduct, Function>;

/// A named term of a variable. `value` is the representative value of an
/// output membership set used by the Eq. (5) weighted average (default: the
/// set's centroid over the output range); it is ignored elsewhere.
struct Term {
  std::string name;
  Shape shape;
  std::optional<double> value;
  /// fuzzylite's height: the membership is scaled by it (membership
  /// functions only; 1 on the chapter's fast path).
  double height = 1.0;
};

/// True for membership functions, false for Constant, Linear and Function
/// (a Function is both; it needs a Controller to be evaluated).
bool is_membership(const Shape& shape) noexcept;

/// Degree of membership of x (height 1). Precondition: is_membership(shape).
/// NaN gives 0 (a NaN input fires no rule).
double membership(const Shape& shape, double x) noexcept;

/// fuzzylite's Discrete membership (membership() calls it).
double discrete_membership(const Discrete& d, double x) noexcept;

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
