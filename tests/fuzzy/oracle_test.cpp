// Oracle tests: the shipped controllers, fuzzylite-written files and random
// controllers (random sets, random rule tables and rule lists, both engine
// kinds) evaluated by fzm and by fuzzylite 6 on thousands of random inputs.
// fuzzylite gets our model through our FLL export and its own importer.
#include <fl/Headers.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "fl_engines.hpp"
#include "fzm/fuzzy/io.hpp"

namespace fzm::fuzzy {
namespace {

const std::string kConfig = std::string(FZM_SOURCE_DIR) + "/config/controllers/";
const std::string kData = std::string(FZM_SOURCE_DIR) + "/tests/fuzzy/data/";

class Oracle : public ::testing::Test {
 protected:
  // fuzzylite compares within macheps (1e-6 by default): a membership within
  // 1e-6 of a vertex snaps, and rules firing below 1e-6 are dropped. Exact
  // comparisons make it compute the textbook functions.
  void SetUp() override {
    saved_ = fl::fuzzylite::macheps();
    fl::fuzzylite::setMachEps(0.0);
  }
  void TearDown() override { fl::fuzzylite::setMachEps(saved_); }
  double saved_ = 0;
};

std::unique_ptr<fl::Engine> to_fuzzylite(const Model& m) {
  const std::string text = to_fll(m);
  std::unique_ptr<fl::Engine> e(fl::FllImporter().fromString(text));
  std::string why;
  EXPECT_TRUE(e->isReady(&why)) << why << "\n" << text;
  return e;
}

// Compares on `samples` random inputs drawn over each input's range +-10 %.
// Returns the largest difference seen.
double compare(const Model& m, fl::Engine& fl_engine, int samples, std::uint64_t seed, double tol) {
  Controller c(m);
  std::mt19937_64 rng(seed);
  std::vector<double> in(c.input_count()), out(c.output_count());
  double worst = 0;
  for (int k = 0; k < samples; ++k) {
    for (std::size_t i = 0; i < in.size(); ++i) {
      const double span = m.inputs[i].max - m.inputs[i].min;
      in[i] = std::uniform_real_distribution<double>(m.inputs[i].min - 0.1 * span,
                                                     m.inputs[i].max + 0.1 * span)(rng);
      fl_engine.getInputVariable(i)->setValue(in[i]);
    }
    fl_engine.process();
    c.evaluate(in, out);
    for (std::size_t o = 0; o < out.size(); ++o) {
      const double want = fl_engine.getOutputVariable(o)->getValue();
      if (std::isnan(want) || std::isnan(out[o])) {
        EXPECT_EQ(std::isnan(want), std::isnan(out[o]))
            << "sample " << k << " fuzzylite " << want << " fzm " << out[o];
        if (std::isnan(want) != std::isnan(out[o])) return 1e300;
        continue;
      }
      const double diff = std::abs(want - out[o]);
      worst = std::max(worst, diff);
      if (diff > tol) {
        ADD_FAILURE() << "sample " << k << ": fuzzylite " << want << " fzm " << out[o];
        return diff;
      }
    }
  }
  return worst;
}

TEST_F(Oracle, ShippedSugenoControllers) {
  for (const char* f : {"steering.yaml", "velocity.yaml"}) {
    SCOPED_TRACE(f);
    const Model m = load_model(kConfig + f);
    auto e = to_fuzzylite(m);
    EXPECT_LE(compare(m, *e, 5000, 1, 1e-9), 1e-9);
  }
}

TEST_F(Oracle, ShippedArmUnitsEq5AndCentroid) {
  for (const char* f : {"arm_link1.yaml", "arm_link2.yaml", "arm_link3.yaml"}) {
    SCOPED_TRACE(f);
    Model m = load_model(kConfig + f);
    auto eq5 = to_fuzzylite(m);  // Eq. (5) exported as Takagi-Sugeno constants
    EXPECT_LE(compare(m, *eq5, 5000, 2, 1e-9), 1e-9);
    m.outputs[0].defuzzifier = Defuzzifier::Centroid;
    for (Norm impl : {Norm::Minimum, Norm::Product}) {
      for (int res : {100, 1000}) {
        m.implication = impl;
        m.outputs[0].resolution = res;
        auto cen = to_fuzzylite(m);
        EXPECT_LE(compare(m, *cen, 3000, 3, 1e-6), 1e-6);
      }
    }
  }
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(Oracle, FilesWrittenByFuzzylite) {
  auto mam = testing::fl_mamdani();
  auto ts = testing::fl_sugeno();
  // The committed files are what fuzzylite's exporter writes for these engines.
  EXPECT_EQ(read(kData + "fuzzylite_mamdani.fll"), fl::FllExporter().toString(mam.get()) + "\n");
  EXPECT_EQ(read(kData + "fuzzylite_sugeno.fll"), fl::FllExporter().toString(ts.get()) + "\n");
  EXPECT_LE(compare(load_model(kData + "fuzzylite_mamdani.fll"), *mam, 5000, 4, 1e-6), 1e-6);
  EXPECT_LE(compare(load_model(kData + "fuzzylite_sugeno.fll"), *ts, 5000, 5, 1e-9), 1e-9);
}

Shape random_set(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(0, 1);
  auto at = [&] { return lo + (hi - lo) * u(rng); };
  double p[4] = {at(), at(), at(), at()};
  std::sort(p, p + 4);
  const double w = hi - lo;
  switch (static_cast<int>(u(rng) * 8)) {
    case 0:
      return Trapezoid{p[0], p[1], p[2], p[3]};
    case 1:
      return Triangle{p[0], p[1], p[2]};
    case 2:
      return LeftShoulder{p[0], p[0] + 0.05 * w + (p[3] - p[0])};
    case 3:
      return RightShoulder{p[0], p[0] + 0.05 * w + (p[3] - p[0])};
    case 4:
      return Rectangle{p[0], p[2]};
    case 5:
      return Gaussian{p[1], 0.05 * w + 0.3 * w * u(rng)};
    case 6:
      return Bell{p[1], 0.05 * w + 0.3 * w * u(rng), 0.5 + 3 * u(rng)};
    default:
      return Sigmoid{p[1], (u(rng) < 0.5 ? -1 : 1) * (1 + 20 * u(rng)) / w};
  }
}

Model random_model(std::mt19937_64& rng, EngineKind kind) {
  std::uniform_real_distribution<double> u(0, 1);
  Model m;
  m.name = "random";
  m.kind = kind;
  m.conjunction = u(rng) < 0.5 ? Norm::Product : Norm::Minimum;
  m.implication = u(rng) < 0.5 ? Norm::Product : Norm::Minimum;
  const int n_in = 1 + static_cast<int>(u(rng) * 3);
  for (int i = 0; i < n_in; ++i) {
    InputVariable in;
    in.name = "in" + std::to_string(i);
    in.min = -1.0 - 2 * u(rng);
    in.max = in.min + 0.5 + 4 * u(rng);
    in.lock_range = u(rng) < 0.2;
    const int n = 1 + static_cast<int>(u(rng) * 6);
    for (int t = 0; t < n; ++t)
      in.terms.push_back({"t" + std::to_string(t), random_set(rng, in.min, in.max), {}});
    m.inputs.push_back(in);
  }
  const int n_out = 1 + static_cast<int>(u(rng) * 2);
  for (int o = 0; o < n_out; ++o) {
    OutputVariable out;
    out.name = "out" + std::to_string(o);
    out.min = -2;
    out.max = 2;
    out.lock_range = u(rng) < 0.2;
    out.lock_previous = u(rng) < 0.2;
    out.default_value = std::numeric_limits<double>::quiet_NaN();
    const int n = 2 + static_cast<int>(u(rng) * 5);
    if (kind == EngineKind::Mamdani) {
      out.defuzzifier = Defuzzifier::Centroid;
      const int res[] = {50, 100, 200};
      out.resolution = res[static_cast<int>(u(rng) * 3)];
      for (int t = 0; t < n; ++t) {
        Shape s = random_set(rng, -2.0, 2.0);
        if (const auto* r = std::get_if<Rectangle>(&s); r && r->end - r->start < 0.2)
          s = Rectangle{r->start, r->start + 0.2};
        if (const auto* tr = std::get_if<Triangle>(&s); tr && tr->c - tr->a < 0.2)
          s = Triangle{tr->a, tr->a + 0.1, tr->a + 0.2};
        if (const auto* tz = std::get_if<Trapezoid>(&s); tz && tz->mr - tz->ml < 0.2)
          s = Trapezoid{tz->ml, tz->ml + 0.05, tz->ml + 0.1, tz->ml + 0.2};
        out.terms.push_back({"o" + std::to_string(t), s, {}});
      }
    } else {
      for (int t = 0; t < n; ++t) {
        if (u(rng) < 0.3) {
          Linear lin;
          for (int i = 0; i < n_in; ++i) lin.coefficients.push_back(u(rng) * 2 - 1);
          lin.constant = u(rng) - 0.5;
          out.terms.push_back({"o" + std::to_string(t), lin, {}});
        } else {
          out.terms.push_back({"o" + std::to_string(t), Constant{u(rng) * 4 - 2}, {}});
        }
      }
    }
    m.outputs.push_back(out);
  }
  const bool table = u(rng) < 0.5;
  std::vector<std::size_t> idx(m.inputs.size(), 0);
  for (;;) {
    if (u(rng) < 0.85) {
      Rule r;
      for (std::size_t i = 0; i < idx.size(); ++i) {
        if (table || u(rng) < 0.7) r.antecedents.push_back({i, idx[i]});
      }
      if (r.antecedents.empty()) r.antecedents.push_back({0, idx[0]});
      std::shuffle(r.antecedents.begin(), r.antecedents.end(), rng);
      for (std::size_t o = 0; o < m.outputs.size(); ++o) {
        if (o == 0 || u(rng) < 0.7)
          r.consequents.push_back(
              {o, static_cast<std::size_t>(u(rng) * static_cast<double>(m.outputs[o].terms.size()))});
      }
      if (u(rng) < 0.2) r.weight = u(rng);
      m.rules.push_back(r);
    }
    std::size_t k = 0;
    while (k < idx.size() && ++idx[k] == m.inputs[k].terms.size()) idx[k++] = 0;
    if (k == idx.size()) break;
  }
  if (m.rules.empty()) m.rules.push_back({{{0, 0}}, {{0, 0}}, 1.0});
  return m;
}

TEST_F(Oracle, RandomSugenoControllers) {
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Model m = random_model(rng, EngineKind::Sugeno);
    auto e = to_fuzzylite(m);
    ASSERT_LE(compare(m, *e, 1000, 100 + static_cast<std::uint64_t>(trial), 1e-9), 1e-9) << to_fll(m);
  }
}

TEST_F(Oracle, RandomMamdaniCentroidControllers) {
  std::mt19937_64 rng(43);
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Model m = random_model(rng, EngineKind::Mamdani);
    auto e = to_fuzzylite(m);
    ASSERT_LE(compare(m, *e, 1000, 200 + static_cast<std::uint64_t>(trial), 1e-6), 1e-6) << to_fll(m);
  }
}

// Issue 21: fzm and fuzzylite each read the same FLL file and are compared
// on the same sequence of inputs (lock-previous carries state), output by
// output, within 1e-9 of the output's range.
// `example`: also require mostly finite outputs and print a line per file.
// Returns the number of finite outputs compared.
std::size_t compare_file_engines(const std::string& text, const std::string& name, int samples,
                                 std::uint64_t seed, bool example = true) {
  SCOPED_TRACE(name);
  Model m;
  try {
    m = parse_fll(text, name);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "fzm does not read it: " << e.what();
    return 0;
  }
  std::unique_ptr<fl::Engine> e(fl::FllImporter().fromString(text));
  std::string why;
  EXPECT_TRUE(e->isReady(&why)) << why;
  Controller c(m);
  std::mt19937_64 rng(seed);
  std::vector<double> in(c.input_count()), out(c.output_count());
  std::size_t finite = 0;
  for (int k = 0; k < samples; ++k) {
    for (std::size_t i = 0; i < in.size(); ++i) {
      const double span = m.inputs[i].max - m.inputs[i].min;
      in[i] = std::uniform_real_distribution<double>(m.inputs[i].min - 0.1 * span,
                                                     m.inputs[i].max + 0.1 * span)(rng);
      e->getInputVariable(i)->setValue(in[i]);
    }
    e->process();
    for (std::size_t o = 0; o < out.size(); ++o) finite += std::isfinite(e->getOutputVariable(o)->getValue());
    c.evaluate(in, out);
    for (std::size_t o = 0; o < out.size(); ++o) {
      const double want = e->getOutputVariable(o)->getValue();
      const double tol = 1e-9 * std::max(1.0, m.outputs[o].max - m.outputs[o].min);
      const bool same = (std::isnan(want) && std::isnan(out[o])) || std::abs(want - out[o]) <= tol;
      if (!same) {
        ADD_FAILURE() << "sample " << k << " output " << m.outputs[o].name << ": fuzzylite " << want
                      << " fzm " << out[o] << " (path " << static_cast<int>(c.path()) << ")";
        return finite;
      }
    }
  }
  if (!example) return finite;
  // Most samples give a finite output: the comparison is not of NaNs.
  EXPECT_GT(finite, out.size() * static_cast<std::size_t>(samples) / 2);
  std::printf("%-70s %s path, %zu of %zu outputs finite\n", name.c_str(),
              c.path() == EvalPath::General ? "general" : "fast", finite,
              out.size() * static_cast<std::size_t>(samples));
  return finite;
}

std::vector<std::string> example_files() {
  std::vector<std::string> files;
  const std::filesystem::path root = "/usr/share/doc/fuzzylite/examples";
  if (!std::filesystem::exists(root)) return files;
  for (const auto& f : std::filesystem::recursive_directory_iterator(root)) {
    if (f.path().extension() == ".fll") files.push_back(f.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Every example engine Debian's fuzzylite package ships (31 FLL files in
// fuzzylite 6.0+dfsg-6; deploy/setup.sh installs the package).
TEST_F(Oracle, DebianExampleEngines) {
  const auto files = example_files();
  ASSERT_GE(files.size(), 31u) << "install Debian's fuzzylite package (deploy/setup.sh)";
  std::uint64_t seed = 300;
  for (const std::string& f : files) compare_file_engines(read(f), f, 2000, seed++);
}

// Issue 21: random engines built with fuzzylite's own C++ API, exported by
// its FllExporter; fzm reads that FLL and fuzzylite re-imports it, and both
// are compared like the example engines. Each test stresses one feature
// family and randomises the others.
struct Features {
  bool all_terms = false;      // every term type, heights, Function
  bool rule_language = false;  // hedges, OR, NOT, any, parentheses, outputs in antecedents
  bool blocks = false;         // several blocks, every norm, every activation
  bool defuzzifiers = false;   // every defuzzifier and weighted type, locks
};

class FlBuilder {
 public:
  FlBuilder(std::uint64_t seed, Features f) : rng_(seed), f_(f) {}

  double u() { return std::uniform_real_distribution<double>(0, 1)(rng_); }
  int pick(int n) { return static_cast<int>(u() * n) % n; }

  fl::Term* membership_term(const std::string& name, double lo, double hi, bool monotonic) {
    const double w = hi - lo;
    auto at = [&] { return lo + w * u(); };
    double p[4] = {at(), at(), at(), at()};
    std::sort(p, p + 4);
    if (p[3] - p[0] < 0.1 * w) p[3] = p[0] + 0.1 * w;
    if (p[1] == p[0]) p[1] = p[0] + 0.01 * w;
    if (p[2] <= p[1]) p[2] = p[1] + 0.01 * w;
    if (p[3] <= p[2]) p[3] = p[2] + 0.01 * w;
    fl::Term* t = nullptr;
    const bool up = u() < 0.5;
    if (monotonic) {
      switch (pick(5)) {
        case 0:
          t = up ? new fl::Ramp(name, p[0], p[3]) : new fl::Ramp(name, p[3], p[0]);
          break;
        case 1:
          t = new fl::Sigmoid(name, p[1], (up ? 1 : -1) * (2 + 20 * u()) / w);
          break;
        case 2:
          t = new fl::SShape(name, p[0], p[3]);
          break;
        case 3:
          t = new fl::ZShape(name, p[0], p[3]);
          break;
        default:
          t = up ? new fl::Concave(name, p[0], p[3]) : new fl::Concave(name, p[3], p[0]);
          break;
      }
      return t;
    }
    const int kinds = f_.all_terms ? 20 : 8;
    switch (pick(kinds)) {
      case 0:
        t = new fl::Triangle(name, p[0], p[1], p[3]);
        break;
      case 1:
        t = new fl::Trapezoid(name, p[0], p[1], p[2], p[3]);
        break;
      case 2:
        t = up ? new fl::Ramp(name, p[0], p[3]) : new fl::Ramp(name, p[3], p[0]);
        break;
      case 3:
        t = new fl::Rectangle(name, p[0], p[3]);
        break;
      case 4:
        t = new fl::Gaussian(name, p[1], 0.05 * w + 0.3 * w * u());
        break;
      case 5:
        t = new fl::Bell(name, p[1], 0.05 * w + 0.3 * w * u(), 0.5 + 3 * u());
        break;
      case 6:
        t = new fl::Sigmoid(name, p[1], (up ? 1 : -1) * (2 + 20 * u()) / w);
        break;
      case 7:
        t = new fl::Triangle(name, p[0], p[2], p[3]);
        break;
      case 8:
        t = new fl::ZShape(name, p[0], p[3]);
        break;
      case 9:
        t = new fl::SShape(name, p[0], p[3]);
        break;
      case 10:
        t = new fl::PiShape(name, p[0], p[1], p[2], p[3]);
        break;
      case 11:
        t = new fl::Cosine(name, p[1], 0.1 * w + 0.5 * w * u());
        break;
      case 12:
        t = up ? new fl::Concave(name, p[0], p[3]) : new fl::Concave(name, p[3], p[0]);
        break;
      case 13:
        t = new fl::Spike(name, p[1], 0.1 * w + w * u());
        break;
      case 14: {
        std::vector<fl::Discrete::Pair> xy;
        for (int k = 0; k < 4; ++k) xy.push_back({p[k], u()});
        t = new fl::Discrete(name, xy);
        break;
      }
      case 15:
        t = new fl::Binary(name, p[1], up ? fl::inf : -fl::inf);
        break;
      case 16:
        t = new fl::SigmoidDifference(name, p[0], (5 + 20 * u()) / w, (5 + 20 * u()) / w, p[3]);
        break;
      case 17:
        t = new fl::SigmoidProduct(name, p[0], (5 + 20 * u()) / w, -(5 + 20 * u()) / w, p[3]);
        break;
      case 18:
        t = new fl::GaussianProduct(name, p[1], 0.05 * w + 0.2 * w * u(), p[2], 0.05 * w + 0.2 * w * u());
        break;
      default:
        t = new fl::Triangle(name, p[0], p[1], p[3]);
        break;
    }
    if (f_.all_terms && u() < 0.3) t->setHeight(0.2 + 0.8 * u());
    return t;
  }

  std::unique_ptr<fl::Engine> engine() {
    auto e = std::make_unique<fl::Engine>("random");
    const int n_in = 1 + pick(3);
    for (int i = 0; i < n_in; ++i) {
      auto* v = new fl::InputVariable("in" + std::to_string(i), -1.0 - u(), 1.0 + u());
      v->setLockValueInRange(u() < 0.2);
      const int n = 2 + pick(4);
      for (int t = 0; t < n; ++t)
        v->addTerm(membership_term("t" + std::to_string(t), v->getMinimum(), v->getMaximum(), false));
      if (f_.all_terms && u() < 0.3) {
        // fuzzylite's importer evaluates a formula once when it reads it:
        // name only the variables already read.
        auto* fn =
            new fl::Function("fn", i == 0 ? "0.5 + 0.5 * sin(3 * x)" : "0.5 + 0.5 * sin(3 * x) * cos(in0)");
        v->addTerm(fn);
      }
      e->addInputVariable(v);
    }
    const int n_out = 1 + pick(2);
    for (int o = 0; o < n_out; ++o) {
      auto* v = new fl::OutputVariable("out" + std::to_string(o), -2.0, 2.0);
      v->setDefaultValue(u() < 0.5 ? fl::nan : 0.25);
      v->setLockPreviousValue(u() < 0.3);
      v->setLockValueInRange(u() < 0.3);
      const int n = 2 + pick(4);
      // integral, Takagi-Sugeno or Tsukamoto
      const int kind = f_.defuzzifiers ? pick(3) : (u() < 0.5 ? 0 : 1);
      if (kind == 0) {
        const char* names[] = {"Centroid", "Bisector", "SmallestOfMaximum", "MeanOfMaximum",
                               "LargestOfMaximum"};
        const int d = f_.defuzzifiers ? pick(5) : 0;
        const int res = 50 + pick(250);
        fl::Defuzzifier* def = d == 0   ? static_cast<fl::Defuzzifier*>(new fl::Centroid(res))
                               : d == 1 ? static_cast<fl::Defuzzifier*>(new fl::Bisector(res))
                               : d == 2 ? static_cast<fl::Defuzzifier*>(new fl::SmallestOfMaximum(res))
                               : d == 3 ? static_cast<fl::Defuzzifier*>(new fl::MeanOfMaximum(res))
                                        : static_cast<fl::Defuzzifier*>(new fl::LargestOfMaximum(res));
        (void)names;
        v->setDefuzzifier(def);
        v->setAggregation(snorm(f_.blocks || f_.defuzzifiers));
        for (int t = 0; t < n; ++t) v->addTerm(membership_term("o" + std::to_string(t), -2.0, 2.0, false));
      } else {
        const bool sum = f_.defuzzifiers && u() < 0.5;
        if (kind == 1) {
          const char* type = u() < 0.5 ? "TakagiSugeno" : "Automatic";
          v->setDefuzzifier(sum ? static_cast<fl::Defuzzifier*>(new fl::WeightedSum(type))
                                : static_cast<fl::Defuzzifier*>(new fl::WeightedAverage(type)));
          for (int t = 0; t < n; ++t) {
            const std::string name = "o" + std::to_string(t);
            const double r = u();
            if (r < 0.2) {
              std::vector<fl::scalar> c;
              for (int i = 0; i <= n_in; ++i) c.push_back(u() - 0.5);
              v->addTerm(new fl::Linear(name, c, e.get()));
            } else if (r < 0.3 && f_.all_terms) {
              v->addTerm(new fl::Function(name, "in0 * x - 0.5"));
            } else {
              v->addTerm(new fl::Constant(name, 4 * u() - 2));
            }
          }
        } else {
          const char* type = u() < 0.5 ? "Tsukamoto" : "Automatic";
          v->setDefuzzifier(sum ? static_cast<fl::Defuzzifier*>(new fl::WeightedSum(type))
                                : static_cast<fl::Defuzzifier*>(new fl::WeightedAverage(type)));
          for (int t = 0; t < n; ++t) v->addTerm(membership_term("o" + std::to_string(t), -2.0, 2.0, true));
        }
        if (u() < 0.5) v->setAggregation(snorm(true));
      }
      e->addOutputVariable(v);
    }
    const int n_blocks = f_.blocks ? 1 + pick(3) : 1;
    for (int b = 0; b < n_blocks; ++b) {
      auto* rb = new fl::RuleBlock("b" + std::to_string(b));
      const bool any_norm = f_.blocks;
      rb->setConjunction(tnorm(any_norm));
      rb->setDisjunction(snorm(any_norm));
      rb->setImplication(tnorm(any_norm));
      rb->setActivation(activation(f_.blocks));
      const int n_rules = 3 + pick(10);
      for (int r = 0; r < n_rules; ++r) rb->addRule(fl::Rule::parse(rule(*e), e.get()));
      e->addRuleBlock(rb);
    }
    return e;
  }

 private:
  fl::TNorm* tnorm(bool any) {
    const char* names[] = {"Minimum",         "AlgebraicProduct", "BoundedDifference", "DrasticProduct",
                           "EinsteinProduct", "HamacherProduct",  "NilpotentMinimum"};
    return fl::FactoryManager::instance()->tnorm()->constructObject(names[pick(any ? 7 : 2)]);
  }
  fl::SNorm* snorm(bool any) {
    const char* names[] = {"Maximum",     "AlgebraicSum",     "BoundedSum",    "DrasticSum",  "EinsteinSum",
                           "HamacherSum", "NilpotentMaximum", "NormalizedSum", "UnboundedSum"};
    return fl::FactoryManager::instance()->snorm()->constructObject(names[pick(any ? 9 : 1)]);
  }
  fl::Activation* activation(bool any) {
    switch (any ? pick(7) : 0) {
      case 1:
        return new fl::First(1 + pick(3), u() < 0.5 ? 0.0 : 0.3 * u());
      case 2:
        return new fl::Last(1 + pick(3), u() < 0.5 ? 0.0 : 0.3 * u());
      case 3:
        return new fl::Highest(1 + pick(3));
      case 4:
        return new fl::Lowest(1 + pick(3));
      case 5:
        return new fl::Proportional;
      case 6: {
        const fl::Threshold::Comparison c[] = {
            fl::Threshold::LessThan,   fl::Threshold::LessThanOrEqualTo,    fl::Threshold::EqualTo,
            fl::Threshold::NotEqualTo, fl::Threshold::GreaterThanOrEqualTo, fl::Threshold::GreaterThan};
        return new fl::Threshold(c[pick(6)], 0.5 * u());
      }
      default:
        return new fl::General;
    }
  }
  std::string proposition(const fl::Engine& e, bool allow_outputs) {
    const bool out = allow_outputs && e.numberOfOutputVariables() > 0 && u() < 0.2;
    const fl::Variable* v =
        out ? static_cast<const fl::Variable*>(e.getOutputVariable(
                  static_cast<std::size_t>(pick(static_cast<int>(e.numberOfOutputVariables())))))
            : static_cast<const fl::Variable*>(e.getInputVariable(
                  static_cast<std::size_t>(pick(static_cast<int>(e.numberOfInputVariables())))));
    std::string s = v->getName() + " is";
    if (f_.rule_language) {
      const char* hedges[] = {"not", "very", "somewhat", "extremely", "seldom"};
      while (u() < 0.3) s += std::string(" ") + hedges[pick(5)];
      if (u() < 0.05) return s + " any";
    }
    return s + " " +
           v->getTerm(static_cast<std::size_t>(pick(static_cast<int>(v->numberOfTerms()))))->getName();
  }
  std::string expression(const fl::Engine& e, int depth) {
    if (depth == 0 || u() < 0.35) return proposition(e, f_.rule_language);
    const char* op = f_.rule_language && u() < 0.5 ? " or " : " and ";
    std::string a = expression(e, depth - 1), b = expression(e, depth - 1);
    if (f_.rule_language && u() < 0.5) b = "(" + b + ")";
    return a + op + b;
  }
  std::string rule(const fl::Engine& e) {
    std::string s = "if " + expression(e, 3) + " then ";
    std::vector<std::size_t> outs;
    for (std::size_t o = 0; o < e.numberOfOutputVariables(); ++o) {
      if (o == 0 || u() < 0.6) outs.push_back(o);
    }
    for (std::size_t k = 0; k < outs.size(); ++k) {
      const fl::OutputVariable* v = e.getOutputVariable(outs[k]);
      s += (k ? " and " : "") + v->getName() + " is";
      if (f_.rule_language && u() < 0.3) s += u() < 0.5 ? " very" : " somewhat";
      s += " " + v->getTerm(static_cast<std::size_t>(pick(static_cast<int>(v->numberOfTerms()))))->getName();
    }
    if (u() < 0.3) s += " with " + std::to_string(0.1 + 0.9 * u());
    return s;
  }

  std::mt19937_64 rng_;
  Features f_;
};

void random_feature_engines(Features f, std::uint64_t seed, int engines) {
  fl::fuzzylite::setDecimals(9);
  std::size_t finite = 0, general = 0;
  for (int k = 0; k < engines; ++k) {
    FlBuilder b(seed + static_cast<std::uint64_t>(k), f);
    auto e = b.engine();
    const std::string text = fl::FllExporter().toString(e.get());
    finite += compare_file_engines(text, "random engine " + std::to_string(k) + ":\n" + text, 300,
                                   seed + 1000 + static_cast<std::uint64_t>(k), false);
    if (::testing::Test::HasFailure()) break;
    general += Controller(parse_fll(text)).path() == EvalPath::General;
  }
  fl::fuzzylite::setDecimals(3);
  // The comparisons are mostly of numbers, and of the general path.
  EXPECT_GT(finite, static_cast<std::size_t>(engines) * 300 / 2);
  EXPECT_GT(general, static_cast<std::size_t>(engines) / 2);
  std::printf("%d engines: %zu on the general path, %zu finite outputs compared\n", engines, general, finite);
}

TEST_F(Oracle, RandomEnginesAllTermTypes) {
  random_feature_engines({true, false, false, false}, 5000, 150);
}
TEST_F(Oracle, RandomEnginesHedgesOrNotAny) {
  random_feature_engines({false, true, false, false}, 6000, 150);
}
TEST_F(Oracle, RandomEnginesBlocksNormsActivations) {
  random_feature_engines({false, false, true, false}, 7000, 150);
}
TEST_F(Oracle, RandomEnginesDefuzzifiersLocks) {
  random_feature_engines({false, false, false, true}, 8000, 150);
}
TEST_F(Oracle, RandomEnginesEverything) {
  random_feature_engines({true, true, true, true}, 9000, 150);
}

}  // namespace
}  // namespace fzm::fuzzy
