// Inference, Eqs. (5), (10)/(11) and (16)/(17), checked against values worked
// out by hand; the pruned paths against the exhaustive reference.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "fzm/fuzzy/controller.hpp"

namespace fzm::fuzzy {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

InputVariable two_set_input(const std::string& name) {
  return InputVariable{
      name, "", "", 0.0, 1.0, false, {{"lo", LeftShoulder{0, 1}, {}}, {"hi", RightShoulder{0, 1}, {}}}};
}

// a, b in [0, 1] with lo/hi shoulders; z(lo,lo)=0, z(lo,hi)=1, z(hi,lo)=2, z(hi,hi)=4.
Model sugeno2x2() {
  Model m;
  m.kind = EngineKind::Sugeno;
  m.inputs = {two_set_input("a"), two_set_input("b")};
  OutputVariable z{"z", "", "", 0.0, 4.0};
  z.default_value = 0.0;
  z.terms = {
      {"z0", Constant{0}, {}}, {"z1", Constant{1}, {}}, {"z2", Constant{2}, {}}, {"z4", Constant{4}, {}}};
  m.outputs = {z};
  m.rules = {{{{0, 0}, {1, 0}}, {{0, 0}}, 1.0},
             {{{0, 0}, {1, 1}}, {{0, 1}}, 1.0},
             {{{0, 1}, {1, 0}}, {{0, 2}}, 1.0},
             {{{0, 1}, {1, 1}}, {{0, 3}}, 1.0}};
  return m;
}

// Eq. (10) with a = 0.25, b = 0.5: sigma = .75*.5, .75*.5, .25*.5, .25*.5;
// Eq. (11): (0*.375 + 1*.375 + 2*.125 + 4*.125) / 1 = 1.125.
TEST(Engine, SugenoProductWeightedAverage) {
  Controller c(sugeno2x2());
  EXPECT_EQ(c.path(), EvalPath::Table);
  EXPECT_DOUBLE_EQ(c.evaluate({0.25, 0.5}), 1.125);
}

// Minimum t-norm: sigma = .5, .5, .25, .25; (0 + .5 + .5 + 1) / 1.5.
TEST(Engine, SugenoMinimumConjunction) {
  Model m = sugeno2x2();
  m.conjunction = Norm::Minimum;
  Controller c(m);
  EXPECT_DOUBLE_EQ(c.evaluate({0.25, 0.5}), 2.0 / 1.5);
}

// First order: z(hi,hi) = 1 a + 2 b + 0.5 = 1.75 at (0.25, 0.5):
// (.375 + .25 + .125 * 1.75) / 1 = 0.84375.
TEST(Engine, SugenoFirstOrder) {
  Model m = sugeno2x2();
  m.outputs[0].terms[3] = {"zl", Linear{{1.0, 2.0}, 0.5}, {}};
  Controller c(m);
  EXPECT_DOUBLE_EQ(c.evaluate({0.25, 0.5}), 0.84375);
}

// Rule weight multiplies the firing strength: sigma4 = .0625,
// (.375 + .25 + .25) / .9375.
TEST(Engine, RuleWeight) {
  Model m = sugeno2x2();
  m.rules[3].weight = 0.5;
  Controller c(m);
  EXPECT_DOUBLE_EQ(c.evaluate({0.25, 0.5}), 0.875 / 0.9375);
}

Model single_triangle(double default_value) {
  Model m;
  m.kind = EngineKind::Sugeno;
  m.inputs = {InputVariable{"a", "", "", 0.0, 10.0, false, {{"mid", Triangle{0, 1, 2}, {}}}}};
  OutputVariable z{"z", "", "", 0.0, 2.0};
  z.default_value = default_value;
  // 3, outside the output range: a Sugeno constant may not be (validate),
  // a linear term may give it, which is what lock_range is for.
  z.terms = {{"three", Linear{{0.0}, 3.0}, {}}};
  m.outputs = {z};
  m.rules = {{{{0, 0}}, {{0, 0}}, 1.0}};
  return m;
}

TEST(Engine, DefaultWhenNoRuleFires) {
  Controller c(single_triangle(7.5));
  EXPECT_EQ(c.evaluate({1.0}), 3.0);
  EXPECT_EQ(c.evaluate({5.0}), 7.5);
  EXPECT_EQ(c.evaluate({kNaN}), 7.5);
  Controller n(single_triangle(kNaN));
  EXPECT_TRUE(std::isnan(n.evaluate({5.0})));  // NaN only because the user asked for it
}

TEST(Engine, LockPreviousAndLockRange) {
  Model m = single_triangle(7.5);
  m.outputs[0].lock_previous = true;
  Controller c(m);
  EXPECT_EQ(c.evaluate({5.0}), 7.5);  // nothing previous yet
  EXPECT_EQ(c.evaluate({1.0}), 3.0);
  EXPECT_EQ(c.evaluate({5.0}), 3.0);
  c.reset();
  EXPECT_EQ(c.evaluate({5.0}), 7.5);
  m.outputs[0].lock_previous = false;
  m.outputs[0].lock_range = true;
  Controller r(m);
  EXPECT_EQ(r.evaluate({1.0}), 2.0);  // 3 clamped into [0, 2]
  m.inputs[0].lock_range = true;
  m.inputs[0].max = 1.5;  // 9 clamped to 1.5: mid = 0.5, still fires
  Controller in(m);
  EXPECT_EQ(in.evaluate({9.0}), 2.0);
}

// Mamdani: neg = Triangle(-2,-1,0) (centroid -1), pos = Triangle(0,1,3)
// (centroid 4/3), output range [-2, 3]; a = 0.25 fires lo .75, hi .25.
Model mamdani1(Defuzzifier d) {
  Model m;
  m.kind = EngineKind::Mamdani;
  m.inputs = {two_set_input("a")};
  OutputVariable tau{"tau", "", "", -2.0, 3.0};
  tau.defuzzifier = d;
  tau.default_value = 0.0;
  tau.terms = {{"neg", Triangle{-2, -1, 0}, {}}, {"pos", Triangle{0, 1, 3}, {}}};
  m.outputs = {tau};
  m.rules = {{{{0, 0}}, {{0, 0}}, 1.0}, {{{0, 1}}, {{0, 1}}, 1.0}};
  return m;
}

// Eq. (5): (.75 * -1 + .25 * 4/3) / (.75 + .25).
TEST(Engine, MamdaniEq5WeightedAverageOfCentroids) {
  EXPECT_NEAR(representative_value(mamdani1(Defuzzifier::WeightedAverage).outputs[0], 1), 4.0 / 3.0, 1e-15);
  Controller c(mamdani1(Defuzzifier::WeightedAverage));
  EXPECT_NEAR(c.evaluate({0.25}), -0.75 + 0.25 * 4.0 / 3.0, 1e-15);
  Model m = mamdani1(Defuzzifier::WeightedAverage);
  m.outputs[0].terms[1].value = 2.0;  // explicit representative value
  Controller v(m);
  EXPECT_DOUBLE_EQ(v.evaluate({0.25}), -0.75 + 0.5);
}

// Sampled centroid, range [0, 4], resolution 4: samples 0.5, 1.5, 2.5, 3.5.
// A = Triangle(0,1,2) fired .75, B = Triangle(2,3,4) fired .25.
Model mamdani_centroid(Norm implication) {
  Model m = mamdani1(Defuzzifier::Centroid);
  m.implication = implication;
  m.outputs[0].min = 0;
  m.outputs[0].max = 4;
  m.outputs[0].resolution = 4;
  m.outputs[0].terms = {{"A", Triangle{0, 1, 2}, {}}, {"B", Triangle{2, 3, 4}, {}}};
  return m;
}

TEST(Engine, MamdaniCentroidMinImplication) {
  // y = min(.5,.75), min(.5,.75), min(.5,.25), min(.5,.25) = .5 .5 .25 .25
  // centroid = (.25 + .75 + .625 + .875) / 1.5
  Controller c(mamdani_centroid(Norm::Minimum));
  EXPECT_DOUBLE_EQ(c.evaluate({0.25}), 2.5 / 1.5);
}

TEST(Engine, MamdaniCentroidProductImplication) {
  // y = .375 .375 .125 .125; centroid = (.1875 + .5625 + .3125 + .4375) / 1
  Controller c(mamdani_centroid(Norm::Product));
  EXPECT_DOUBLE_EQ(c.evaluate({0.25}), 1.5);
}

TEST(Engine, CentroidWithNoAreaFallsBackToDefault) {
  Model m = mamdani_centroid(Norm::Minimum);
  m.outputs[0].terms[0].shape = Triangle{0.6, 0.8, 1.0};  // between samples 0.5 and 1.5
  m.outputs[0].terms[1].shape = Triangle{0.6, 0.8, 1.0};
  m.outputs[0].default_value = -3.0;
  Controller c(m);
  EXPECT_EQ(c.evaluate({0.25}), -3.0);
}

TEST(Engine, ValidationNamesTheProblem) {
  Model m = sugeno2x2();
  m.rules[0].antecedents[0].term = 9;
  EXPECT_THROW(Controller{m}, ModelError);
  m = sugeno2x2();
  m.outputs[0].terms[0].shape = Triangle{0, 1, 2};
  try {
    Controller c(m);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("Sugeno output"), std::string::npos) << e.what();
  }
  m = mamdani1(Defuzzifier::WeightedAverage);
  m.outputs[0].terms[0].shape = Triangle{5, 6, 7};  // outside [-2, 3]: no centroid
  EXPECT_THROW(Controller{m}, ModelError);
}

// Random controllers: the table path, the rule-list path and the exhaustive
// reference agree on random inputs (overlapping, non-partition sets).
Model random_model(std::mt19937_64& rng, EngineKind kind, bool full_table) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> nterms(1, 5);
  Model m;
  m.kind = kind;
  m.conjunction = u(rng) < 0.5 ? Norm::Product : Norm::Minimum;
  m.implication = u(rng) < 0.5 ? Norm::Product : Norm::Minimum;
  const int n_in = 1 + static_cast<int>(u(rng) * 3);
  for (int i = 0; i < n_in; ++i) {
    InputVariable in{"x" + std::to_string(i), "", "", -1.0, 1.0, false, {}};
    const int n = nterms(rng);
    for (int t = 0; t < n; ++t) {
      double p[4] = {u(rng) * 2 - 1, u(rng) * 2 - 1, u(rng) * 2 - 1, u(rng) * 2 - 1};
      std::sort(p, p + 4);
      Shape s;
      switch (static_cast<int>(u(rng) * 5)) {
        case 0:
          s = Trapezoid{p[0], p[1], p[2], p[3]};
          break;
        case 1:
          s = Triangle{p[0], p[1], p[2]};
          break;
        case 2:
          s = LeftShoulder{p[0], p[0] + 0.1 + p[1] + 1};
          break;
        case 3:
          s = RightShoulder{p[0], p[0] + 0.5};
          break;
        default:
          s = Gaussian{p[0], 0.1 + u(rng)};
          break;
      }
      in.terms.push_back({"t" + std::to_string(t), s, {}});
    }
    m.inputs.push_back(in);
  }
  OutputVariable out{"y", "", "", -2.0, 2.0};
  out.default_value = 0.0;
  out.defuzzifier =
      kind == EngineKind::Mamdani && u(rng) < 0.5 ? Defuzzifier::Centroid : Defuzzifier::WeightedAverage;
  out.resolution = 50;
  for (int t = 0; t < 4; ++t) {
    const double c = u(rng) * 3 - 1.5;
    if (kind == EngineKind::Mamdani) {
      out.terms.push_back({"o" + std::to_string(t), Triangle{c - 0.5, c, c + 0.4}, {}});
    } else if (t == 3) {
      out.terms.push_back({"o3", Linear{std::vector<double>(m.inputs.size(), 0.7), -0.2}, {}});
    } else {
      out.terms.push_back({"o" + std::to_string(t), Constant{c}, {}});
    }
  }
  m.outputs.push_back(out);
  // Cartesian product of terms; in the non-table case drop some antecedents.
  std::vector<std::size_t> idx(m.inputs.size(), 0);
  for (;;) {
    Rule r;
    for (std::size_t i = 0; i < idx.size(); ++i) {
      if (full_table || u(rng) < 0.7) r.antecedents.push_back({i, idx[i]});
    }
    if (r.antecedents.empty()) r.antecedents.push_back({0, idx[0]});
    r.consequents.push_back({0, static_cast<std::size_t>(u(rng) * 4)});
    r.weight = u(rng) < 0.2 ? u(rng) : 1.0;
    if (u(rng) < 0.9) m.rules.push_back(r);
    std::size_t k = 0;
    while (k < idx.size() && ++idx[k] == m.inputs[k].terms.size()) idx[k++] = 0;
    if (k == idx.size()) break;
  }
  if (m.rules.empty()) m.rules.push_back({{{0, 0}}, {{0, 0}}, 1.0});
  return m;
}

TEST(Engine, PrunedPathsMatchExhaustiveReference) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> x(-1.2, 1.2);
  for (int trial = 0; trial < 300; ++trial) {
    const EngineKind kind = trial % 2 ? EngineKind::Mamdani : EngineKind::Sugeno;
    const Model m = random_model(rng, kind, trial % 3 != 0);
    Controller fast(m), rules(m, CompileOptions{false});
    EXPECT_EQ(rules.path(), EvalPath::Rules);
    std::vector<double> in(m.inputs.size());
    for (int k = 0; k < 50; ++k) {
      for (double& v : in) v = x(rng);
      double a = 0, b = 0, ref = 0;
      fast.evaluate(in, std::span<double>(&a, 1));
      rules.evaluate(in, std::span<double>(&b, 1));
      fast.evaluate_exhaustive(in, std::span<double>(&ref, 1));
      ASSERT_NEAR(a, ref, 1e-12) << "trial " << trial;
      ASSERT_NEAR(b, ref, 1e-12) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace fzm::fuzzy

namespace fzm::fuzzy {
namespace {

// Above 2^22 term samples the centroid evaluates sets per sample instead of
// precomputing them; both give the hand-computed value's limit.
TEST(Engine, HighResolutionCentroidWithoutPrecomputedSamples) {
  Model m = mamdani_centroid(Norm::Minimum);
  m.outputs[0].resolution = 1000000;
  m.outputs[0].terms.push_back({"C", Triangle{3, 3.5, 4}, {}});
  m.outputs[0].terms.push_back({"D", Triangle{3, 3.5, 4}, {}});
  m.outputs[0].terms.push_back({"E", Triangle{3, 3.5, 4}, {}});
  Controller c(m);
  // Continuous centroid of min(A, .75) U min(B, .25): A clipped is a trapezoid
  // symmetric about 1 (area .75 * 1.25), B clipped symmetric about 3 (area .25 * 1.75).
  const double a = 0.75 * (2 - 0.75), b = 0.25 * (2 - 0.25);
  EXPECT_NEAR(c.evaluate({0.25}), (a * 1 + b * 3) / (a + b), 1e-9);
}

}  // namespace
}  // namespace fzm::fuzzy
