// The YAML format and the shipped chapter controllers: Tables 1-3 verbatim,
// the derived slices' symmetry, and errors that name file and line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <string>

#include "fzm/fuzzy/io.hpp"

namespace fzm::fuzzy {
namespace {

const std::string kConfig = std::string(FZM_SOURCE_DIR) + "/config/controllers/";

double constant_of(const Controller& c, const std::string& term) {
  const auto& terms = c.model().outputs[0].terms;
  const std::size_t t = find_term(terms, term);
  EXPECT_NE(t, npos) << term;
  return representative_value(c.model().outputs[0], t);
}

TEST(ShippedControllers, LoadWithDocumentedInputs) {
  struct Expect {
    const char* file;
    std::vector<std::string> inputs;
    std::size_t rules;
    EvalPath path;
  };
  const Expect expected[] = {
      {"steering.yaml", {"distance", "goal_angle", "obstacle_angle"}, 252, EvalPath::Table},
      {"velocity.yaml", {"obstacle_distance", "goal_distance"}, 20, EvalPath::Table},
      {"arm_link1.yaml",
       {"distance", "distal_distance_2", "distal_distance_3", "delta_theta"},
       34,
       EvalPath::Table},
      {"arm_link2.yaml", {"distance", "distal_distance_3", "delta_theta"}, 32, EvalPath::Table},
      {"arm_link3.yaml", {"distance", "delta_theta"}, 30, EvalPath::Table},
  };
  for (const Expect& e : expected) {
    Controller c = load_controller(kConfig + e.file);
    ASSERT_EQ(c.model().inputs.size(), e.inputs.size()) << e.file;
    for (std::size_t i = 0; i < e.inputs.size(); ++i)
      EXPECT_EQ(c.model().inputs[i].name, e.inputs[i]) << e.file;
    EXPECT_EQ(c.model().rules.size(), e.rules) << e.file;
    EXPECT_EQ(c.path(), e.path) << e.file;
    EXPECT_EQ(c.output_count(), 1u);
  }
  const Controller s = load_controller(kConfig + "steering.yaml");
  EXPECT_EQ(s.model().inputs[0].terms.size(), 4u);
  EXPECT_EQ(s.model().inputs[1].terms.size(), 9u);
  EXPECT_EQ(s.model().inputs[2].terms.size(), 7u);
}

// Table 2 as printed (gamma = far_left): rows goal angle, columns distance.
TEST(ShippedControllers, SteeringTable2Verbatim) {
  Controller c = load_controller(kConfig + "steering.yaml");
  const std::map<std::string, double> theta_core = {
      {"far_right", -2.0},    {"right", -0.8},  {"quite_right", -0.4},
      {"close_right", -0.15}, {"forward", 0.0}, {"close_left", 0.15},
      {"quite_left", 0.4},    {"left", 0.8},    {"far_left", 2.0}};
  const double d_core[] = {0.0, 0.6, 1.2, 3.0};  // very close, close, far, very far
  const std::vector<std::pair<std::string, std::vector<std::string>>> table2 = {
      {"far_right", {"right_big", "right_small", "left_very_big", "left_very_big"}},
      {"right", {"right_big", "right_small", "left_big", "left_big"}},
      {"quite_right", {"right_big", "right_small", "left_small", "left_small"}},
      {"close_right", {"right_big", "right_small", "left_very_small", "left_very_small"}},
      {"forward", {"null", "null", "null", "null"}},
      {"close_left", {"right_very_small", "right_very_small", "right_very_small", "right_very_small"}},
      {"quite_left", {"right_small", "right_small", "right_small", "right_small"}},
      {"left", {"right_big", "right_big", "right_big", "right_big"}},
      {"far_left", {"right_very_big", "right_very_big", "right_very_big", "right_very_big"}},
  };
  for (const auto& [row, cells] : table2) {
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_EQ(c.evaluate({d_core[k], theta_core.at(row), 2.0}), constant_of(c, cells[k]))
          << row << " " << k;
    }
  }
  // Sign convention: goal on the right (theta > 0), nothing near -> turn right (< 0).
  EXPECT_LT(c.evaluate({3.0, 0.8, 0.0}), 0.0);
  EXPECT_GT(c.evaluate({3.0, -0.8, 0.0}), 0.0);
}

// The derived slices mirror each other: s(d, theta, gamma) = -s(d, -theta,
// -gamma), except where the tie-break cells (goal and obstacle both ahead) fire.
TEST(ShippedControllers, SteeringSlicesAreMirrorSymmetric) {
  Controller c = load_controller(kConfig + "steering.yaml");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(0.0, 3.0), a(-3.1, 3.1);
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = d(rng), th = a(rng), g = a(rng);
    if (std::abs(th) < 0.15 && std::abs(g) < 0.3) continue;
    ASSERT_NEAR(c.evaluate({x, th, g}), -c.evaluate({x, -th, -g}), 1e-12) << x << " " << th << " " << g;
    ++checked;
  }
  EXPECT_GT(checked, 15000);
  EXPECT_LT(c.evaluate({0.0, 0.0, 0.0}), 0.0);  // the tie-break: turn right
}

// Table 3: rows goal distance, columns obstacle distance.
TEST(ShippedControllers, VelocityTable3Verbatim) {
  Controller c = load_controller(kConfig + "velocity.yaml");
  const double obstacle_core[] = {0.0, 0.6, 1.2, 3.0};
  const std::vector<std::pair<double, std::vector<std::string>>> table3 = {
      {0.0, {"negative_high", "negative_high", "negative_high", "negative_high"}},  // contact
      {0.2, {"negative_high", "negative_high", "negative", "negative_low"}},        // very close
      {0.5, {"negative_high", "negative", "nil", "nil"}},                           // close
      {1.0, {"negative_high", "negative", "positive_low", "positive"}},             // far
      {10.0, {"negative_high", "negative", "positive", "positive_high"}},           // very far
  };
  for (const auto& [goal, cells] : table3) {
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_EQ(c.evaluate({obstacle_core[k], goal}), constant_of(c, cells[k])) << goal << " " << k;
    }
  }
}

// Table 1: rows delta theta, columns distance; at the sets' cores only one
// rule fires, so Eq. (5) returns that set's representative value.
TEST(ShippedControllers, ArmTable1Verbatim) {
  const std::vector<std::pair<double, std::vector<std::string>>> table1 = {
      {-1.0, {"Ls", "Rs", "Rbb", "Lb", "Ls", "Ls"}},      // far left
      {-0.2, {"Lss", "Rs", "Rbb", "Ls", "Lss", "Lss"}},   // left
      {0.0, {"nil", "nil", "nil", "nil", "nil", "nil"}},  // contact
      {0.2, {"Rss", "Rss", "Rs", "Lbb", "Ls", "Rss"}},    // right
      {1.0, {"Rs", "Rs", "Rb", "Lbb", "Ls", "Rs"}},       // far right
  };
  const double d2_core[] = {-0.5, -0.22, -0.05, 0.05, 0.22, 0.5};
  Controller c2 = load_controller(kConfig + "arm_link2.yaml");
  Controller c3 = load_controller(kConfig + "arm_link3.yaml");
  Controller c1 = load_controller(kConfig + "arm_link1.yaml");
  for (const auto& [dtheta, cells] : table1) {
    for (std::size_t k = 0; k < 6; ++k) {
      const double want = constant_of(c2, cells[k]);
      EXPECT_NEAR(c2.evaluate({d2_core[k], 0.4, dtheta}), want, 1e-15) << dtheta << " " << k;
      EXPECT_NEAR(c3.evaluate({d2_core[k] * 0.8, dtheta}), want, 1e-15) << dtheta << " " << k;
      EXPECT_NEAR(c1.evaluate({d2_core[k] * 1.4, -0.5, 0.4, dtheta}), want, 1e-15) << dtheta << " " << k;
    }
  }
  EXPECT_NEAR(constant_of(c2, "Lbb"), 1.0, 1e-15);
  EXPECT_NEAR(constant_of(c2, "Rss"), -0.1, 1e-15);
}

// A distal link in contact on its left averages Rb (-0.6) into Table 1's
// command: Ls (0.3) becomes (0.3 - 0.6) / 2.
TEST(ShippedControllers, ArmDistalRulesSlowAndReverse) {
  Controller c2 = load_controller(kConfig + "arm_link2.yaml");
  EXPECT_NEAR(c2.evaluate({-0.5, -0.05, -1.0}), (0.3 - 0.6) / 2, 1e-15);
  EXPECT_NEAR(c2.evaluate({0.05, -0.05, -1.0}), (0.6 - 0.6) / 2, 1e-15);  // Lb -> stop
  Controller c1 = load_controller(kConfig + "arm_link1.yaml");
  // Both distal links in contact on the left: (Ls + Rb + Rb) / 3.
  EXPECT_NEAR(c1.evaluate({-0.7, -0.05, -0.05, -1.0}), (0.3 - 1.2) / 3, 1e-15);
  // Mirror symmetry of the whole unit.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> d(-0.7, 0.7), a(-3.0, 3.0);
  for (int i = 0; i < 5000; ++i) {
    const double x = d(rng), y = d(rng), z = d(rng), t = a(rng);
    ASSERT_NEAR(c1.evaluate({x, y, z, t}), -c1.evaluate({-x, -y, -z, -t}), 1e-12);
  }
}

std::string error_of(const std::string& text) {
  try {
    (void)parse_yaml(text, "ctl.yaml");
  } catch (const LoadError& e) {
    return e.what();
  }
  return "no error";
}

const char* const kSmall = R"(name: small
type: sugeno
inputs:
  - name: a
    range: [0, 1]
    terms:
      - {name: lo, left_shoulder: [0, 1]}
      - {name: hi, right_shoulder: [0, 1]}
outputs:
  - name: z
    range: [0, 1]
    defuzzifier: weighted_average
    default: nan
    terms:
      - {name: "null", constant: 0}
      - {name: one, constant: 1}
rules:
  - table:
      rows: a
      output: z
      cells:
        lo: "null"
        hi: one
)";

TEST(YamlFormat, SmallControllerAndExplicitNaNDefault) {
  const Model m = parse_yaml(kSmall);
  EXPECT_EQ(m.rules.size(), 2u);
  EXPECT_TRUE(std::isnan(m.outputs[0].default_value));
  Controller c(m);
  EXPECT_DOUBLE_EQ(c.evaluate({0.25}), 0.25);
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

// Since issue 13 the YAML reader is common/config's (Reader, MapReader): the
// messages name the field as every loader's do, "file:line:column: field:
// problem", and an unknown key lists the keys expected.
TEST(YamlFormat, ErrorsNameFileLineAndProblem) {
  EXPECT_EQ(error_of(replace(kSmall, "hi: one", "hi: two")),
            "ctl.yaml:23:13: rules[0].table.cells.hi: 'z' has no term 'two' (terms: null, one)");
  EXPECT_EQ(error_of(replace(kSmall, "lo: \"null\"", "lo: null")),
            "ctl.yaml:22:13: rules[0].table.cells.lo: YAML null here; quote the word if a name is meant "
            "(\"null\")");
  EXPECT_EQ(error_of(replace(kSmall, "    default: nan\n", "")),
            "ctl.yaml:10:5: outputs[0].default: missing");
  EXPECT_EQ(error_of(replace(kSmall, "left_shoulder: [0, 1]", "left_shoulder: [1, 0]")),
            "ctl.yaml:7:35: inputs[0].terms[0].left_shoulder: left_shoulder needs mcr < mr");
  EXPECT_EQ(error_of(replace(kSmall, "range: [0, 1]\n    terms", "rnge: [0, 1]\n    terms")),
            "ctl.yaml:5:5: inputs[0].rnge: unknown key (expected one of: name, description, units, range, "
            "lock_range, terms)");
  EXPECT_EQ(error_of(replace(kSmall, "rows: a", "rows: b")),
            "ctl.yaml:19:13: rules[0].table.rows: no input named 'b'");
  EXPECT_NE(error_of(replace(kSmall, "[0, 1]", "[0, 1")).find("ctl.yaml:"), std::string::npos);
  EXPECT_EQ(error_of(replace(kSmall, "type: sugeno", "type: fuzzy")),
            "ctl.yaml:2:7: type: expected mamdani or sugeno");
  // yaml-cpp would keep one of two equal keys silently.
  EXPECT_EQ(error_of(replace(kSmall, "    default: nan\n", "    default: nan\n    default: 0\n")),
            "ctl.yaml:14:5: outputs[0].default: duplicate key");
}

// Issue 15: a Sugeno constant outside its output range was accepted
// without a word; every term must fit its variable's universe, reported at
// the term's line.
TEST(YamlFormat, TermsOutsideTheirRangeAreRefusedAtTheirLine) {
  EXPECT_EQ(error_of(replace(kSmall, "{name: one, constant: 1}", "{name: one, constant: 1.5}")),
            "ctl.yaml:16:9: outputs[0].terms[1]: term 'one': constant 1.5 outside the output range [0, 1]");
  EXPECT_EQ(
      error_of(replace(kSmall, "{name: one, constant: 1}", "{name: one, constant: -9.2e18}")),
      "ctl.yaml:16:9: outputs[0].terms[1]: term 'one': constant -9.2e+18 outside the output range [0, 1]");
  EXPECT_EQ(error_of(replace(kSmall, "right_shoulder: [0, 1]", "right_shoulder: [5, 6]")),
            "ctl.yaml:8:9: inputs[0].terms[1]: term 'hi': right_shoulder parameter 5 too far outside the "
            "range [0, 1] (at most one "
            "range width past either end)");
  EXPECT_EQ(
      error_of(replace(kSmall, "right_shoulder: [0, 1]", "right_shoulder: [1.5, 1.8]")),
      "ctl.yaml:8:9: inputs[0].terms[1]: term 'hi': right_shoulder is 0 everywhere inside the range [0, 1]");
  // Shoulders may reach past the ends (a common way to write them).
  EXPECT_EQ(error_of(replace(kSmall, "right_shoulder: [0, 1]", "right_shoulder: [0.5, 1.8]")), "no error");
}

TEST(YamlFormat, TableRowsNeedOneCellPerColumnTerm) {
  const std::string two_inputs =
      replace(replace(kSmall, "outputs:", R"(  - name: b
    range: [0, 1]
    terms:
      - {name: lo, left_shoulder: [0, 1]}
      - {name: hi, right_shoulder: [0, 1]}
outputs:)"),
              "        lo: \"null\"\n        hi: one\n", "        lo: [\"null\", one]\n        hi: [one]\n");
  const std::string fixed = replace(two_inputs, "rows: a", "rows: a\n      columns: b");
  EXPECT_EQ(error_of(fixed),
            "ctl.yaml:29:13: rules[0].table.cells.hi: row 'hi' needs 2 cells, one per term of 'b' in "
            "declared order");
}

TEST(YamlFormat, MissingFileIsALoadError) {
  EXPECT_THROW(load_controller("/nonexistent/ctl.yaml"), LoadError);
}

// Issue 21: YAML export. Same outputs, to the bit, after to_yaml and
// parse_yaml; a second round trip writes the same text.
void expect_same_outputs_exactly(const Model& a, const Model& b, std::uint64_t seed) {
  Controller ca(a), cb(b);
  ASSERT_EQ(ca.input_count(), cb.input_count());
  ASSERT_EQ(ca.output_count(), cb.output_count());
  std::mt19937_64 rng(seed);
  std::vector<double> in(ca.input_count()), oa(ca.output_count()), ob(cb.output_count());
  for (int k = 0; k < 2000; ++k) {
    for (std::size_t i = 0; i < in.size(); ++i) {
      const double span = a.inputs[i].max - a.inputs[i].min;
      in[i] = std::uniform_real_distribution<double>(a.inputs[i].min - 0.1 * span,
                                                     a.inputs[i].max + 0.1 * span)(rng);
    }
    ca.evaluate(in, oa);
    cb.evaluate(in, ob);
    for (std::size_t o = 0; o < oa.size(); ++o) {
      if (std::isnan(oa[o])) {
        ASSERT_TRUE(std::isnan(ob[o])) << k;
      } else {
        ASSERT_EQ(oa[o], ob[o]) << k;
      }
    }
  }
}

TEST(YamlExport, ShippedControllersRoundTrip) {
  for (const char* f :
       {"steering.yaml", "velocity.yaml", "arm_link1.yaml", "arm_link2.yaml", "arm_link3.yaml"}) {
    SCOPED_TRACE(f);
    const Model m = load_model(kConfig + f);
    const std::string text = to_yaml(m);
    const Model back = parse_yaml(text, "exported.yaml");
    EXPECT_EQ(back.rules.size(), m.rules.size());
    EXPECT_EQ(back.inputs[0].description, m.inputs[0].description);
    EXPECT_EQ(back.inputs[0].units, m.inputs[0].units);
    expect_same_outputs_exactly(m, back, 31);
    EXPECT_EQ(to_yaml(back), text);
  }
}

TEST(YamlExport, FllFilesWithinTheFormatRoundTripOthersAreRefused) {
  std::size_t exported = 0, refused = 0;
  for (const auto& f : std::filesystem::recursive_directory_iterator("/usr/share/doc/fuzzylite/examples")) {
    if (f.path().extension() != ".fll") continue;
    SCOPED_TRACE(f.path().string());
    const Model m = load_model(f.path());
    if (!fast_path_eligible(m)) {
      EXPECT_THROW((void)to_yaml(m), ModelError);
      ++refused;
      continue;
    }
    const Model back = parse_yaml(to_yaml(m), "exported.yaml");
    expect_same_outputs_exactly(m, back, 32);
    ++exported;
  }
  // 12 of Debian's 31 example engines stay within the YAML format.
  EXPECT_EQ(exported, 12u);
  EXPECT_EQ(refused, 19u);
  std::printf("%zu exported, %zu refused\n", exported, refused);
}

TEST(YamlExport, NamesThatLookLikeOtherYamlAreQuoted) {
  Model m = load_model(kConfig + "velocity.yaml");
  m.name = "yes";
  m.description = "a: b # not a comment";
  m.outputs[0].terms[0].name = "null";
  const Model back = parse_yaml(to_yaml(m), "exported.yaml");
  EXPECT_EQ(back.name, "yes");
  EXPECT_EQ(back.description, "a: b # not a comment");
  EXPECT_EQ(back.outputs[0].terms[0].name, "null");
}

}  // namespace
}  // namespace fzm::fuzzy
