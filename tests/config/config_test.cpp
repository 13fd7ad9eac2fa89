// common/config on hand-written YAML: unknown keys refused at their line,
// ranges, NaN and infinities, wrong types, required fields, defaults kept,
// cross-field rules, the listing and the Markdown table.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "fzm/config/error.hpp"
#include "fzm/config/params.hpp"
#include "fzm/config/yaml.hpp"

namespace fzm::config {
namespace {

double deg2rad(double d) {
  return d * std::numbers::pi / 180.0;
}
double rad2deg(double r) {
  return r * 180.0 / std::numbers::pi;
}

enum class Mode { kFast, kSlow };

struct Inner {
  double window_s = 8.0;
  int count = 3;
};

struct Params {
  double speed_mps = 0.5;
  double sector_rad = std::numbers::pi / 2;
  std::optional<double> far_m;
  bool enabled = true;
  std::string name = "fuzzy";
  std::filesystem::path file;
  Mode mode = Mode::kFast;
  Inner inner;
};

// A loader's own error type, as every loader derives one.
class MyError : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

const ParamTable<Params, MyError>& table() {
  static const auto kTable = [] {
    ParamTable<Params, MyError> t;
    t.param("speed_mps", &Params::speed_mps).unit("m/s").positive().at_most(5).doc("cruise speed");
    t.param("sector_deg", &Params::sector_rad).unit("deg").stored_as(deg2rad, rad2deg).above(0).at_most(360);
    t.param("far_m", &Params::far_m)
        .unit("m")
        .positive()
        .unset_word("auto")
        .doc("d fed when nothing is seen");
    t.param("enabled", &Params::enabled);
    t.param("name", &Params::name);
    t.param("file", &Params::file).required().doc("the controller");
    t.choice<Mode>("mode", {{"fast", Mode::kFast}, {"slow", Mode::kSlow}, {"quick", Mode::kFast, true}},
                   &Params::mode);
    t.param("inner.window_s", &Params::inner, &Inner::window_s).unit("s").non_negative();
    t.param("inner.count", &Params::inner, &Inner::count).range(1, 8);
    t.check("inner.window_s", [](const Params& p) {
      return p.inner.window_s <= 20 * p.speed_mps ? "" : "must be at most 20 x speed_mps";
    });
    return t;
  }();
  return kTable;
}

Params read(const std::string& text) {
  Params p;
  table().read_text(text, "p.yaml", "/base", p);
  return p;
}

void expect_error(const std::string& text, const std::string& field, int line, const std::string& words) {
  try {
    read(text);
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const MyError& e) {
    EXPECT_EQ(e.file(), "p.yaml") << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(e.problem().find(words), std::string::npos) << e.what();
    const std::string where = "p.yaml" + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": ";
    EXPECT_EQ(std::string(e.what()), where + (field.empty() ? "" : field + ": ") + e.problem());
  }
}

TEST(ConfigError, DescribesFileLineFieldAndProblem) {
  EXPECT_STREQ(ConfigError("a.yaml", 3, "x.y", "bad").what(), "a.yaml:3: x.y: bad");
  EXPECT_STREQ(ConfigError("a.yaml", 0, "", "bad").what(), "a.yaml: bad");
  EXPECT_STREQ(ConfigError("a.yaml", 3, 7, "", "bad").what(), "a.yaml:3:7: bad");
  const ConfigError plain("--level: unknown");
  EXPECT_STREQ(plain.what(), "--level: unknown");
  EXPECT_EQ(plain.problem(), "--level: unknown");
  EXPECT_EQ(plain.line(), 0);
}

TEST(ParamTable, DefaultsKeptForAbsentFields) {
  const Params p = read("file: c.yaml\n");
  const Params d;
  EXPECT_EQ(p.speed_mps, d.speed_mps);
  EXPECT_EQ(p.sector_rad, d.sector_rad);
  EXPECT_FALSE(p.far_m.has_value());
  EXPECT_TRUE(p.enabled);
  EXPECT_EQ(p.mode, Mode::kFast);
  EXPECT_EQ(p.inner.count, 3);
  EXPECT_EQ(p.file, "/base/c.yaml");  // relative to the file's folder
}

TEST(ParamTable, ReadsEveryKindAndUnit) {
  const Params p = read(
      "file: /abs/c.yaml\nspeed_mps: 1.5\nsector_deg: 90\nfar_m: 3\nenabled: false\nname: plan\n"
      "mode: quick\ninner: {window_s: 12, count: 8}\n");
  EXPECT_EQ(p.file, "/abs/c.yaml");
  EXPECT_DOUBLE_EQ(p.speed_mps, 1.5);
  EXPECT_DOUBLE_EQ(p.sector_rad, std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(*p.far_m, 3);
  EXPECT_FALSE(p.enabled);
  EXPECT_EQ(p.name, "plan");
  EXPECT_EQ(p.mode, Mode::kFast);  // an alias
  EXPECT_DOUBLE_EQ(p.inner.window_s, 12);
  EXPECT_EQ(p.inner.count, 8);
  EXPECT_FALSE(read("file: c\nfar_m: 2\n").far_m == std::nullopt);
  EXPECT_FALSE(read("file: c\nfar_m: auto\n").far_m.has_value());
}

TEST(ParamTable, UnknownAndDuplicateKeysRefusedAtTheirLine) {
  expect_error("file: c\nspeed_mp: 1\n", "speed_mp", 2, "unknown key");
  expect_error("file: c\ninner:\n  window: 1\n", "inner.window", 3, "unknown key");
  expect_error("file: c\nfile: d\n", "file", 2, "duplicate key");
  expect_error("file: c\ninner: 3\n", "inner", 2, "expected a mapping");
  expect_error("- 1\n", "", 1, "expected a mapping at the top level");
}

TEST(ParamTable, RangesInTheFilesUnits) {
  expect_error("file: c\nspeed_mps: 0\n", "speed_mps", 2, "must be in (0, 5]");
  expect_error("file: c\nspeed_mps: 5.5\n", "speed_mps", 2, "must be in (0, 5]");
  EXPECT_DOUBLE_EQ(read("file: c\nspeed_mps: 5\n").speed_mps, 5);
  expect_error("file: c\nsector_deg: 361\n", "sector_deg", 2, "must be in (0, 360]");
  EXPECT_DOUBLE_EQ(read("file: c\nsector_deg: 360\n").sector_rad, deg2rad(360));
  expect_error("file: c\nfar_m: -1\n", "far_m", 2, "must be in (0, 10000]");
  expect_error("file: c\ninner:\n  window_s: -0.1\n", "inner.window_s", 3, "must be in [0, 86400]");
  expect_error("file: c\ninner:\n  count: 9\n", "inner.count", 3, "must be in [1, 8]");
}

TEST(ParamTable, NanAndInfinitiesRefused) {
  expect_error("file: c\nspeed_mps: .nan\n", "speed_mps", 2, "expected a finite number, got '.nan'");
  expect_error("file: c\nspeed_mps: .inf\n", "speed_mps", 2, "expected a finite number");
  expect_error("file: c\nspeed_mps: -.inf\n", "speed_mps", 2, "expected a finite number");
}

// Issue 15: a parameter's unit brings its physical limit (unit_limit) to
// the ends its range leaves open, in every table: a footprint of 9.2e18 m
// or a duration of 1e300 s is refused at its line, and so is NaN from code.
TEST(ParamTable, UnitsBringTheirPhysicalLimits) {
  expect_error("file: c\nfar_m: 9.2e18\n", "far_m", 2, "must be in (0, 10000]");
  expect_error("file: c\ninner:\n  window_s: 1e300\n", "inner.window_s", 3, "must be in [0, 86400]");
  EXPECT_DOUBLE_EQ(*read("file: c\nfar_m: 10000\n").far_m, 10000);
  EXPECT_EQ(unit_limit("m"), 10000.0);
  EXPECT_EQ(unit_limit("m/s"), 100.0);
  EXPECT_EQ(unit_limit("s"), 86400.0);
  EXPECT_EQ(unit_limit("deg"), 360.0);
  EXPECT_FALSE(unit_limit("").has_value());
  // An explicit end wins, in either order of the calls.
  struct Q {
    double a_m = 1, b_m = 1, c_s = 1;
  };
  ParamTable<Q> t;
  t.param("a_m", &Q::a_m).unit("m").at_most(5);
  t.param("b_m", &Q::b_m).at_least(20000).unit("m");  // a lower end past the limit is meant alone
  t.param("c_s", &Q::c_s).unit("s");
  const auto rows = t.list();
  EXPECT_EQ(rows[0].range, "[-10000, 5]");
  EXPECT_EQ(rows[1].range, ">= 20000");
  EXPECT_EQ(rows[2].range, "[-86400, 86400]");
  Q q;
  q.c_s = std::nan("");
  EXPECT_THROW(t.validate(q, "<code>"), ConfigError);
  q = Q{};
  q.a_m = -2e4;
  EXPECT_THROW(t.validate(q, "<code>"), ConfigError);
}

// Found by tests/fuzz/fuzz_arm_params: a name longer than the file system
// takes made the must_exist check throw std::filesystem::filesystem_error.
TEST(ParamTable, AFileNameTooLongIsAnErrorAtItsLine) {
  struct F {
    std::filesystem::path file;
    std::vector<std::filesystem::path> files;
    std::string source;
  };
  ParamTable<F> t;
  t.param("file", &F::file).must_exist();
  t.param("files", &F::files).must_exist();
  const std::string longname(300, 'x');
  F f;
  for (const std::string& text : {"file: " + longname + "\n", "files:\n  - " + longname + "\n"}) {
    try {
      t.read_text(text, "f.yaml", "/tmp", f);
      ADD_FAILURE() << text;
    } catch (const ConfigError& e) {
      EXPECT_GT(e.line(), 0) << e.what();
      EXPECT_NE(e.problem().find("cannot look for"), std::string::npos) << e.what();
    }
  }
}

TEST(ParamTable, WrongTypesRefused) {
  expect_error("file: c\nspeed_mps: fast\n", "speed_mps", 2, "expected a number, got 'fast'");
  expect_error("file: c\nspeed_mps: [1]\n", "speed_mps", 2, "expected a number");
  expect_error("file: c\ninner: {count: 1.5}\n", "inner.count", 2, "expected an integer");
  expect_error("file: c\nenabled: yes\n", "enabled", 2, "expected true or false");
  expect_error("file: c\nname: {a: 1}\n", "name", 2, "expected a string");
  expect_error("file: c\nmode: medium\n", "mode", 2, "expected fast or slow");
}

TEST(ParamTable, MissingRequiredField) {
  expect_error("speed_mps: 1\n", "file", 0, "missing");
}

TEST(ParamTable, CrossFieldRuleAtTheFieldsLine) {
  expect_error("file: c\nspeed_mps: 0.05\ninner:\n  window_s: 2\n", "inner.window_s", 4, "at most 20 x");
  // Not in the file: the line of its section, or none.
  expect_error("file: c\nspeed_mps: 0.05\ninner:\n  count: 2\n", "inner.window_s", 4, "at most 20 x");
  expect_error("file: c\nspeed_mps: 0.05\n", "inner.window_s", 0, "at most 20 x");
}

TEST(ParamTable, SyntaxErrorsNameTheLine) {
  expect_error("file: c\ninner: [1, 2\n", "", 3, "");
}

TEST(ParamTable, ValidatesAStructBuiltInCode) {
  Params p;
  EXPECT_NO_THROW(table().validate(p, "<code>"));
  p.speed_mps = std::nan("");
  try {
    table().validate(p, "<code>");
    ADD_FAILURE();
  } catch (const MyError& e) {
    EXPECT_STREQ(e.what(), "<code>: speed_mps: must be finite");
  }
  p = Params{};
  p.sector_rad = 7.0;
  EXPECT_THROW(table().validate(p, "<code>"), MyError);
  p = Params{};
  p.mode = static_cast<Mode>(7);
  try {
    table().validate(p, "<code>");
    ADD_FAILURE();
  } catch (const ConfigError& e) {  // the base catches every loader's error
    EXPECT_EQ(e.problem(), "must be fast or slow");
  }
}

TEST(ParamTable, ListingAndMarkdown) {
  const auto rows = table().list();
  ASSERT_EQ(rows.size(), 9u);
  EXPECT_EQ(rows[0].key, "speed_mps");
  EXPECT_EQ(rows[0].unit, "m/s");
  EXPECT_EQ(rows[0].range, "(0, 5]");
  EXPECT_EQ(rows[0].fallback, "0.5");
  EXPECT_EQ(rows[1].fallback, "90");  // shown in the file's unit
  EXPECT_EQ(rows[2].range, "(0, 10000], or auto");
  EXPECT_EQ(rows[2].fallback, "auto");
  EXPECT_EQ(rows[5].fallback, "required");
  EXPECT_EQ(rows[6].range, "one of: fast, slow");
  const std::string md = markdown_table(rows);
  EXPECT_EQ(md.substr(0, md.find('\n')), "| parameter | unit | range | default | meaning |");
  EXPECT_NE(md.find("| `speed_mps` | m/s | (0, 5] | 0.5 | cruise speed |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| `enabled` | — | one of: true, false | true | — |\n"), std::string::npos) << md;
  const std::string help = help_listing(rows);
  EXPECT_NE(help.find("speed_mps       default 0.5 m/s, (0, 5]\n      cruise speed\n"), std::string::npos)
      << help;
}

TEST(MapReader, RefusesKeysNobodyAskedFor) {
  const Reader r("w.yaml");
  const YAML::Node root = parse("a: 1\nb: 2\nc: x\n", "w.yaml");
  MapReader m(r, root, "");
  EXPECT_EQ(m.number("a"), 1);
  EXPECT_EQ(m.positive("b", 9.0), 2);
  EXPECT_EQ(m.number("z", 4.0), 4.0);
  try {
    m.finish();
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "w.yaml:3: c: unknown key");
  }
  try {
    m.get("y");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "w.yaml:1: y: missing");
  }
}

// The up-front key check of the structured loaders (deployments, maps,
// controller files): a typo is reported as itself, with what was expected,
// before a required field it was meant to be is found missing.
TEST(MapReader, AllowListRefusesTyposDuplicatesAndNonNamesAtOnce) {
  const Reader r("w.yaml");
  auto refused = [&](const std::string& text) -> std::string {
    const YAML::Node root = parse(text, "w.yaml");
    try {
      MapReader m(r, root["m"], "m", {"speed", "name"});
      return "no error";
    } catch (const ConfigError& e) {
      return e.what();
    }
  };
  EXPECT_EQ(refused("m:\n  speed: 1\n  name: x\n"), "no error");
  EXPECT_EQ(refused("m:\n  sped: 1\n"), "w.yaml:2: m.sped: unknown key (expected one of: speed, name)");
  EXPECT_EQ(refused("m:\n  speed: 1\n  speed: 2\n"), "w.yaml:3: m.speed: duplicate key");
  EXPECT_EQ(refused("m: {speed: 1, [a]: 2}\n"), "w.yaml:1: m: expected a name as key");
  EXPECT_EQ(refused("m: [1]\n"), "w.yaml:1: m: expected a mapping");
}

struct ColumnError : ConfigError {
  ColumnError(std::string file, int line, int column, std::string field, const std::string& problem)
      : ConfigError(std::move(file), line, column, std::move(field), problem) {}
};
struct LineError : ConfigError {
  LineError(std::string file, int line, std::string field, const std::string& problem)
      : ConfigError(std::move(file), line, std::move(field), problem) {}
};

// Columns only where a reader asks for them (the controller files); each
// loader's own error type, with or without a column, through raise_as.
TEST(Reader, MarksColumnsWhenAskedAndRaisesTheLoadersType) {
  const YAML::Node root = parse("a: 1\nb: {c: x}\n", "w.yaml");
  const Reader columns("w.yaml", &raise_as<ColumnError>, Marks::lines_and_columns);
  try {
    columns.number(root["b"]["c"], "b.c");
    ADD_FAILURE();
  } catch (const ColumnError& e) {
    EXPECT_STREQ(e.what(), "w.yaml:2:8: b.c: expected a number, got 'x'");
    EXPECT_EQ(e.column(), 8);
  }
  try {
    columns.parse("a: [1\n", "syntax: ");
    ADD_FAILURE();
  } catch (const ColumnError& e) {
    EXPECT_GT(e.column(), 0) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("w.yaml:", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(": syntax: "), std::string::npos) << e.what();
  }
  const Reader lines("w.yaml", &raise_as<LineError>);
  try {
    lines.number(root["b"]["c"], "b.c");
    ADD_FAILURE();
  } catch (const LineError& e) {
    EXPECT_STREQ(e.what(), "w.yaml:2: b.c: expected a number, got 'x'");
    EXPECT_EQ(e.column(), 0);
  }
  try {
    (void)read_text_as<ColumnError>("/nonexistent/p.yaml");
    ADD_FAILURE();
  } catch (const ColumnError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/p.yaml: cannot open the file");
  }
}

TEST(ReadText, MissingFileNamed) {
  try {
    read_text("/nonexistent/p.yaml");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/p.yaml: cannot open the file");
  }
}

}  // namespace
}  // namespace fzm::config

namespace fzm::config {
namespace {

TEST(Listing, GeneratedBlockOfADocument) {
  const std::string doc = "a\n<!-- generated: t -->\n| x |\n<!-- end generated: t -->\nb\n";
  EXPECT_EQ(generated_block(doc, "t"), "| x |\n");
  EXPECT_FALSE(generated_block(doc, "u").has_value());
  EXPECT_FALSE(generated_block("<!-- generated: t -->\n", "t").has_value());
}

}  // namespace
}  // namespace fzm::config
