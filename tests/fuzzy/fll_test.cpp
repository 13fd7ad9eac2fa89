// FLL import/export: round trips give the same outputs, unsupported features
// are refused with the line that uses them.
#include <gtest/gtest.h>

#include <random>

#include "fzm/fuzzy/io.hpp"

namespace fzm::fuzzy {
namespace {

const std::string kConfig = std::string(FZM_SOURCE_DIR) + "/config/controllers/";
const std::string kData = std::string(FZM_SOURCE_DIR) + "/tests/fuzzy/data/";

void expect_same_outputs(const Model& a, const Model& b, std::uint64_t seed, double tol) {
  Controller ca(a), cb(b);
  ASSERT_EQ(ca.input_count(), cb.input_count());
  ASSERT_EQ(ca.output_count(), cb.output_count());
  std::mt19937_64 rng(seed);
  std::vector<double> in(ca.input_count()), oa(ca.output_count()), ob(cb.output_count());
  for (int k = 0; k < 2000; ++k) {
    for (std::size_t i = 0; i < in.size(); ++i) {
      const auto& v = a.inputs[i];
      const double span = v.max - v.min;
      in[i] = std::uniform_real_distribution<double>(v.min - 0.1 * span, v.max + 0.1 * span)(rng);
    }
    ca.evaluate(in, oa);
    cb.evaluate(in, ob);
    for (std::size_t o = 0; o < oa.size(); ++o) {
      if (std::isnan(oa[o])) {
        ASSERT_TRUE(std::isnan(ob[o]));
      } else {
        ASSERT_NEAR(oa[o], ob[o], tol) << "sample " << k;
      }
    }
  }
}

TEST(Fll, ShippedControllersSurviveExport) {
  for (const char* f :
       {"steering.yaml", "velocity.yaml", "arm_link1.yaml", "arm_link2.yaml", "arm_link3.yaml"}) {
    SCOPED_TRACE(f);
    const Model yaml = load_model(kConfig + f);
    const Model fll = parse_fll(to_fll(yaml), f);
    EXPECT_EQ(fll.rules.size(), yaml.rules.size());
    expect_same_outputs(yaml, fll, 11, 1e-15);
    // import -> export -> import
    expect_same_outputs(fll, parse_fll(to_fll(fll)), 12, 0.0);
  }
}

TEST(Fll, CentroidControllerRoundTrip) {
  Model m = load_model(kConfig + "arm_link2.yaml");
  m.outputs[0].defuzzifier = Defuzzifier::Centroid;
  m.outputs[0].resolution = 250;
  m.implication = Norm::Product;
  const Model back = parse_fll(to_fll(m));
  EXPECT_EQ(back.kind, EngineKind::Mamdani);
  EXPECT_EQ(back.outputs[0].resolution, 250);
  EXPECT_EQ(back.implication, Norm::Product);
  expect_same_outputs(m, back, 13, 0.0);
}

TEST(Fll, FilesWrittenByFuzzyliteLoad) {
  const Model mam = load_model(kData + "fuzzylite_mamdani.fll");
  EXPECT_EQ(mam.kind, EngineKind::Mamdani);
  EXPECT_EQ(mam.inputs.size(), 2u);
  EXPECT_EQ(mam.rules.size(), 7u);
  EXPECT_DOUBLE_EQ(mam.rules[3].weight, 0.8);
  EXPECT_EQ(mam.outputs[0].resolution, 200);
  EXPECT_EQ(mam.conjunction, Norm::Minimum);
  EXPECT_EQ(mam.implication, Norm::Product);
  // Ramp 1.5 0.25 is the left shoulder with mcr = 0.25, mr = 1.5.
  const auto* near = std::get_if<LeftShoulder>(&mam.inputs[0].terms[0].shape);
  ASSERT_NE(near, nullptr);
  EXPECT_EQ(near->mcr, 0.25);
  EXPECT_EQ(near->mr, 1.5);
  expect_same_outputs(mam, parse_fll(to_fll(mam)), 14, 0.0);

  const Model ts = load_model(kData + "fuzzylite_sugeno.fll");
  EXPECT_EQ(ts.kind, EngineKind::Sugeno);
  EXPECT_TRUE(std::isnan(ts.outputs[0].default_value));
  const auto* slow = std::get_if<Linear>(&ts.outputs[0].terms[1].shape);
  ASSERT_NE(slow, nullptr);
  EXPECT_EQ(slow->coefficients, (std::vector<double>{0.2, 0.05}));
  EXPECT_EQ(slow->constant, -0.1);
  expect_same_outputs(ts, parse_fll(to_fll(ts)), 15, 0.0);
}

std::string error_of(const std::string& text) {
  try {
    (void)parse_fll(text, "x.fll");
  } catch (const LoadError& e) {
    return e.what();
  }
  return "no error";
}

const char* const kTiny = R"(Engine: tiny
InputVariable: a
  enabled: true
  range: 0 1
  term: lo Ramp 1 0
  term: hi Ramp 0 1
OutputVariable: z
  enabled: true
  range: 0 1
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: 0.5
  term: zero Constant 0
  term: one Constant 1
RuleBlock: rules
  enabled: true
  conjunction: none
  activation: General
  rule: if a is lo then z is zero
  rule: if a is hi then z is one
)";

std::string edit(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(Fll, TinyEngineAndDefault) {
  Controller c(parse_fll(kTiny));
  EXPECT_DOUBLE_EQ(c.evaluate({0.25}), 0.25);
  EXPECT_DOUBLE_EQ(c.model().outputs[0].default_value, 0.5);
}

// Issue 21: fuzzylite's whole language is read; what is left to refuse is
// what fuzzylite itself cannot evaluate, at its line.
TEST(Fll, ProblemsAreRefusedWithTheirLine) {
  EXPECT_EQ(error_of(edit(kTiny, "if a is lo then", "if a is lo and a is hi then")),
            "x.fll:19:1: rule 1: uses 'and' but the conjunction is none");
  EXPECT_EQ(error_of(edit(kTiny, "if a is lo then", "if a is lo or a is hi then")),
            "x.fll:19:1: rule 1: uses 'or' but the disjunction is none");
  EXPECT_EQ(error_of(edit(kTiny, "if a is lo then", "if a is lo or (a is hi then")),
            "x.fll:19:1: rule: missing ')'");
  EXPECT_EQ(error_of(edit(kTiny, "if a is lo then", "if a is quite lo then")),
            "x.fll:19:1: rule: 'a' has no term 'quite'");
  EXPECT_EQ(error_of(edit(kTiny, "term: hi Ramp 0 1", "term: hi Wave 0.5 1")),
            "x.fll:6:1: term type 'Wave' is not one of fuzzylite's");
  EXPECT_EQ(error_of(edit(kTiny, "term: hi Ramp 0 1", "term: hi Cosine 0.5 1 1 1")),
            "x.fll:6:1: Cosine takes 2 parameters (and an optional height)");
  EXPECT_EQ(error_of(edit(kTiny, "then z is one", "then z is two")),
            "x.fll:20:1: rule: output 'z' has no term 'two'");
  EXPECT_EQ(error_of(edit(kTiny, "activation: General", "activation: Loudest 2")),
            "x.fll:18:1: activation 'Loudest' is not one of fuzzylite's");
  EXPECT_EQ(error_of(edit(kTiny, "conjunction: none", "conjunction: Average")),
            "x.fll:17:1: conjunction 'Average' is not one of fuzzylite's t-norms");
  EXPECT_EQ(
      error_of(edit(edit(kTiny, "Constant 0", "Triangle 0 0.2 0.4"), "Constant 1", "Triangle 0.6 0.8 1")),
      "x.fll:11:1: WeightedAverage TakagiSugeno on membership sets: use Tsukamoto or Automatic");
  EXPECT_EQ(error_of(edit(edit(kTiny, "Constant 0", "Triangle 0 0.2 0.4"), "WeightedAverage TakagiSugeno",
                          "Centroid 100")),
            "x.fll:11:1: Centroid needs an aggregation");
  EXPECT_EQ(error_of(edit(kTiny, "range: 0 1\n  term: lo", "range: 1 0\n  term: lo")),
            "x.fll:4:1: range must be finite with min < max");
  EXPECT_EQ(error_of(edit(kTiny, "activation: General", "activation: Highest 1e300")),
            "x.fll:18:1: '1e300' is not a number of rules (0 .. 1000000)");
  EXPECT_EQ(error_of(edit(kTiny, "if a is lo then",
                          "if " + std::string(101, '(') + "a is lo" + std::string(101, ')') + " then")),
            "x.fll:19:1: rule: parentheses nested deeper than 100");
  // A formula muparser cannot read, or naming no variable, when compiled.
  for (const char* formula : {"1 +* a", "b + 1"}) {
    const Model m = parse_fll(edit(kTiny, "term: hi Ramp 0 1", std::string("term: hi Function ") + formula));
    try {
      Controller c(m);
      ADD_FAILURE() << formula;
    } catch (const ModelError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(std::string("function '") + formula + "': ", 0), 0u) << e.what();
    }
  }
}

// Issue 21: the features beyond the chapter's are read into the model and
// select the general path; the chapter's FLL keeps the fast path.
TEST(Fll, WholeLanguageIsRead) {
  EXPECT_NE(Controller(parse_fll(kTiny)).path(), EvalPath::General);
  const Model m = parse_fll(
      edit(edit(edit(kTiny, "conjunction: none", "conjunction: Minimum\n  disjunction: Maximum"),
                "term: hi Ramp 0 1", "term: hi Cosine 0.5 1 0.8\n  term: mid Function 1 - abs(a - 0.5)"),
           "if a is lo then z is zero",
           "if (a is very lo or a is not mid) and a is any then z is somewhat zero with 0.5"),
      "x.fll");
  ASSERT_EQ(m.rules.size(), 2u);
  const Rule& r = m.rules[0];
  EXPECT_TRUE(r.antecedents.empty());
  // postfix: a is very lo, a is not mid, or, a is any, and
  ASSERT_EQ(r.expression.size(), 5u);
  EXPECT_EQ(r.expression[0].hedges, std::vector<Hedge>{Hedge::Very});
  EXPECT_EQ(r.expression[2].kind, RuleToken::Kind::Or);
  EXPECT_EQ(r.expression[3].hedges, std::vector<Hedge>{Hedge::Any});
  EXPECT_EQ(r.expression[4].kind, RuleToken::Kind::And);
  EXPECT_EQ(r.consequents[0].hedges, std::vector<Hedge>{Hedge::Somewhat});
  EXPECT_DOUBLE_EQ(r.weight, 0.5);
  EXPECT_DOUBLE_EQ(m.inputs[0].terms[1].height, 0.8);
  EXPECT_TRUE(std::holds_alternative<Function>(m.inputs[0].terms[2].shape));
  Controller c(m);
  EXPECT_EQ(c.path(), EvalPath::General);
  // a = 0: lo = 1, very lo = 1; rule 1 fires 0.5 * 1, somewhat -> sqrt(0.5);
  // hi (Cosine around 0.5, width 1) is 0 at 0: z = 0.
  EXPECT_DOUBLE_EQ(c.evaluate({0.0}), 0.0);
  // The export reads back to the same outputs.
  Controller back(parse_fll(to_fll(m)));
  for (double a : {0.1, 0.3, 0.5, 0.77, 1.0}) EXPECT_DOUBLE_EQ(back.evaluate({a}), c.evaluate({a})) << a;
}

// Issue 15: a Sugeno constant outside its output range, at its line.
TEST(Fll, TermsOutsideTheirRangeAreRefusedAtTheirLine) {
  EXPECT_EQ(error_of(edit(kTiny, "term: one Constant 1", "term: one Constant 7")),
            "x.fll:14:1: term 'one': constant 7 outside the output range [0, 1]");
  EXPECT_EQ(
      error_of(edit(kTiny, "term: hi Ramp 0 1", "term: hi Ramp 3 4")),
      "x.fll:6:1: term 'hi': right_shoulder parameter 3 too far outside the range [0, 1] (at most one range "
      "width past either end)");
}

}  // namespace
}  // namespace fzm::fuzzy
