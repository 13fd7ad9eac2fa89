// `fzm fuzzy eval|show|plot` through their plain functions and through CLI11.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fzm/fuzzy/cli.hpp"
#include "fzm/fuzzy/io.hpp"

namespace fzm::fuzzy {
namespace {

const std::string kConfig = std::string(FZM_SOURCE_DIR) + "/config/controllers/";
const std::string kData = std::string(FZM_SOURCE_DIR) + "/tests/fuzzy/data/";

TEST(FuzzyCli, EvalPrintsFullPrecisionRows) {
  std::istringstream in("# d theta gamma\n3.0 0.8 0.0\n\n0.0 -2.0 2.0\n");
  std::ostringstream out, err;
  ASSERT_EQ(eval_command(kConfig + "steering.yaml", in, out, err), 0) << err.str();
  Controller c = load_controller(kConfig + "steering.yaml");
  char want[128];
  std::snprintf(want, sizeof want, "%.17g\n%.17g\n", c.evaluate({3.0, 0.8, 0.0}),
                c.evaluate({0.0, -2.0, 2.0}));
  EXPECT_EQ(out.str(), want);
  EXPECT_EQ(out.str().substr(out.str().find('\n') + 1), "-0.34999999999999998\n");  // right_big
}

TEST(FuzzyCli, EvalWorksOnFllWrittenByFuzzyliteAndPrintsNaN) {
  // gap 1.0: "small" Ramp(1, 0) is 0 there, "large" Ramp(0.5, 2) is 1/3; goal
  // 10: away. One rule fires: speed = fast = 0.6. Gap 5 is only "large" and
  // goal 20 is in no set: no rule fires, the file's `default: nan` is printed.
  std::istringstream in("1.0 10\n5 20\n");
  std::ostringstream out, err;
  ASSERT_EQ(eval_command(kData + "fuzzylite_sugeno.fll", in, out, err), 0) << err.str();
  EXPECT_EQ(out.str(), "0.59999999999999998\nnan\n");
}

// Issue 21: every example engine of Debian's fuzzylite package that comes
// with fuzzylite's own evaluation (an .fld table: inputs, then outputs, one
// row per input vector, in order) gives the same table through
// `fzm fuzzy eval`. The tables are printed with 9 decimals by fuzzylite at
// its default tolerance (macheps 1e-6), hence the tolerance here. One
// column is known to differ: tsukamoto.fld's Sigmoids, where fuzzylite's
// Sigmoid::tsukamoto takes an activation within 1e-6 of 1 as 1 (the range
// end) and fzm, comparing exactly like fuzzylite at macheps 0 (the oracle
// tests), inverts the sigmoid; that column must still differ, so the
// exception cannot go stale.
TEST(FuzzyCli, EvalMatchesTheTablesFuzzyliteShipsWithItsExamples) {
  const std::filesystem::path root = "/usr/share/doc/fuzzylite/examples";
  std::vector<std::filesystem::path> tables;
  if (std::filesystem::exists(root)) {
    for (const auto& f : std::filesystem::recursive_directory_iterator(root)) {
      if (f.path().extension() == ".fld") tables.push_back(f.path());
    }
  }
  ASSERT_EQ(tables.size(), 18u) << "install Debian's fuzzylite package (deploy/setup.sh)";
  std::size_t rows_checked = 0;
  for (const auto& fld : tables) {
    SCOPED_TRACE(fld.string());
    std::filesystem::path fll = fld;
    fll.replace_extension(".fll");
    const Model m = load_model(fll);
    std::ifstream table(fld);
    std::string line;
    std::getline(table, line);  // header: variable names
    std::vector<std::vector<double>> want;
    while (std::getline(table, line)) {
      std::istringstream words(line);
      std::vector<double> row;
      for (std::string w; words >> w;) row.push_back(std::strtod(w.c_str(), nullptr));  // "nan" too
      ASSERT_EQ(row.size(), m.inputs.size() + m.outputs.size()) << line;
      want.emplace_back(row.begin() + static_cast<long>(m.inputs.size()), row.end());
    }
    // The inputs as fuzzylite printed them (9 decimals), not re-rounded.
    std::ifstream again(fld);
    std::getline(again, line);
    std::ostringstream exact;
    while (std::getline(again, line)) {
      std::istringstream words(line);
      std::string w;
      for (std::size_t i = 0; i < m.inputs.size() && words >> w; ++i) exact << (i ? " " : "") << w;
      exact << '\n';
    }
    std::istringstream in(exact.str());
    std::ostringstream out, err;
    ASSERT_EQ(eval_command(fll.string(), in, out, err), 0) << err.str();
    std::istringstream got(out.str());
    std::size_t mismatches = 0, known = 0;
    const bool tsukamoto = fld.filename() == "tsukamoto.fld";
    for (const auto& row : want) {
      ASSERT_TRUE(std::getline(got, line));
      std::istringstream words(line);
      for (std::size_t o = 0; o < row.size(); ++o) {
        std::string w;
        ASSERT_TRUE(words >> w) << line;
        const double v = std::strtod(w.c_str(), nullptr);
        const double tol = 1e-6 * std::max(1.0, m.outputs[o].max - m.outputs[o].min);
        if (!((std::isnan(v) && std::isnan(row[o])) || std::abs(v - row[o]) <= tol)) {
          if (tsukamoto && m.outputs[o].name == "Sigmoids") {
            ++known;
            continue;
          }
          if (++mismatches <= 3)
            ADD_FAILURE() << "row " << rows_checked << " output " << m.outputs[o].name << ": table " << row[o]
                          << ", fzm " << v;
        }
      }
      ++rows_checked;
    }
    EXPECT_EQ(mismatches, 0u) << mismatches << " of " << want.size() << " rows";
    if (tsukamoto) {
      EXPECT_GT(known, 0u);
      std::printf("tsukamoto.fld: Sigmoids differs in %zu of %zu rows (macheps)\n", known, want.size());
    }
  }
  std::printf("%zu tables, %zu rows\n", tables.size(), rows_checked);
}

// Issue 21: eval and show take all 31 example engines (13 have no table).
TEST(FuzzyCli, EvalAndShowTakeEveryExampleEngine) {
  std::size_t files = 0;
  for (const auto& f : std::filesystem::recursive_directory_iterator("/usr/share/doc/fuzzylite/examples")) {
    if (f.path().extension() != ".fll") continue;
    SCOPED_TRACE(f.path().string());
    ++files;
    const Model m = load_model(f.path());
    std::string row;
    for (const InputVariable& v : m.inputs) row += std::to_string((v.min + v.max) / 2) + " ";
    std::istringstream in(row + "\n" + row + "\n");
    std::ostringstream out, err, shown;
    ASSERT_EQ(eval_command(f.path().string(), in, out, err), 0) << err.str();
    const std::string printed = out.str();
    EXPECT_EQ(std::count(printed.begin(), printed.end(), '\n'), 2);
    ASSERT_EQ(show_command(f.path().string(), shown, err), 0) << err.str();
    EXPECT_NE(shown.str().find(m.name), std::string::npos);
  }
  EXPECT_EQ(files, 31u);
}

TEST(FuzzyCli, EvalReportsBadRows) {
  std::istringstream wrong_count("1 2\n");
  std::ostringstream out, err;
  EXPECT_EQ(eval_command(kConfig + "steering.yaml", wrong_count, out, err), 2);
  EXPECT_EQ(err.str(),
            "fzm fuzzy eval: line 1: expected 3 values (distance goal_angle obstacle_angle), got 2\n");
  std::istringstream word("1 2 x\n");
  std::ostringstream err2;
  EXPECT_EQ(eval_command(kConfig + "steering.yaml", word, out, err2), 2);
  EXPECT_EQ(err2.str(), "fzm fuzzy eval: line 1: 'x' is not a number\n");
  std::istringstream none;
  std::ostringstream err3;
  EXPECT_EQ(eval_command("/nonexistent.yaml", none, out, err3), 1);
  EXPECT_NE(err3.str().find("/nonexistent.yaml: cannot open the file"), std::string::npos);
}

TEST(FuzzyCli, ShowDescribesTheController) {
  std::ostringstream out, err;
  ASSERT_EQ(show_command(kConfig + "arm_link2.yaml", out, err), 0) << err.str();
  const std::string s = out.str();
  EXPECT_NE(s.find("arm_link2: mamdani, 32 rules, AND = product"), std::string::npos) << s;
  EXPECT_NE(s.find("  1. distance [m] range -0.5 .. 0.5, 6 sets"), std::string::npos) << s;
  EXPECT_NE(s.find("  3. delta_theta [rad]"), std::string::npos) << s;
  EXPECT_NE(s.find("close_left: trapezoid ml=-0.2 mcl=-0.1 mcr=0 mr=0"), std::string::npos) << s;
  EXPECT_NE(s.find("Lbb: triangle 0.6 1 1.4 (Eq. 5 value 1)"), std::string::npos) << s;
}

TEST(FuzzyCli, PlotWritesAPng) {
  const auto dir = std::filesystem::temp_directory_path() / ("fzm_fuzzy_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string png = (dir / "sets.png").string();
  std::ostringstream err;
  ASSERT_EQ(plot_command(kConfig + "steering.yaml", png, 800, err), 0) << err.str();
  std::ifstream f(png, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  EXPECT_GT(std::filesystem::file_size(png), 5000u);
  EXPECT_EQ(plot_command(kConfig + "steering.yaml", (dir / "missing" / "x.png").string(), 800, err), 3);
  std::filesystem::remove_all(dir);
}

TEST(FuzzyCli, WiredThroughCli11WithoutExiting) {
  CLI::App app{"fzm"};
  fzm::app::CliContext context;
  add_fuzzy_commands(app, context);
  ::testing::internal::CaptureStdout();
  app.parse(
      std::vector<std::string>{kConfig + "velocity.yaml", "show", "fuzzy"});  // reversed, as CLI11 wants
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(context.exit_code, 0);
  EXPECT_NE(out.find("velocity: sugeno, 20 rules"), std::string::npos) << out;
  fzm::app::CliContext bad;
  CLI::App app2{"fzm"};
  add_fuzzy_commands(app2, bad);
  ::testing::internal::CaptureStderr();
  app2.parse(std::vector<std::string>{"/nonexistent.fll", "show", "fuzzy"});
  (void)::testing::internal::GetCapturedStderr();
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THROW(app2.parse(std::vector<std::string>{"fuzzy"}), CLI::ParseError);
}

}  // namespace
}  // namespace fzm::fuzzy
