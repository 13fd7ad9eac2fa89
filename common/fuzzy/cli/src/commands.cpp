#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <vector>

#include "fzm/fuzzy/cli.hpp"
#include "fzm/fuzzy/io.hpp"

namespace fzm::fuzzy {
namespace {

std::string full(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string params(const Shape& shape) {
  std::ostringstream o;
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Trapezoid>) {
          o << "ml=" << s.ml << " mcl=" << s.mcl << " mcr=" << s.mcr << " mr=" << s.mr;
        } else if constexpr (std::is_same_v<T, Triangle>) {
          o << s.a << ' ' << s.b << ' ' << s.c;
        } else if constexpr (std::is_same_v<T, LeftShoulder>) {
          o << "mcr=" << s.mcr << " mr=" << s.mr;
        } else if constexpr (std::is_same_v<T, RightShoulder>) {
          o << "ml=" << s.ml << " mcl=" << s.mcl;
        } else if constexpr (std::is_same_v<T, Rectangle>) {
          o << s.start << ' ' << s.end;
        } else if constexpr (std::is_same_v<T, Gaussian>) {
          o << "mean=" << s.mean << " sigma=" << s.sigma;
        } else if constexpr (std::is_same_v<T, Bell>) {
          o << "center=" << s.center << " width=" << s.width << " slope=" << s.slope;
        } else if constexpr (std::is_same_v<T, Sigmoid>) {
          o << "inflection=" << s.inflection << " slope=" << s.slope;
        } else if constexpr (std::is_same_v<T, Constant>) {
          o << s.value;
        } else if constexpr (std::is_same_v<T, Linear>) {
          for (double c : s.coefficients) o << c << ' ';
          o << "+ " << s.constant;
        } else {
          // fuzzylite's other shapes: their FLL parameters.
          const std::string fll = to_fll(Term{"t", s, {}});
          o << fll.substr(fll.find(' ', 2) + 1);
        }
      },
      shape);
  return o.str();
}

}  // namespace

int eval_command(const std::string& file, std::istream& in, std::ostream& out, std::ostream& err) {
  std::optional<Controller> ctl;
  try {
    ctl.emplace(load_controller(file));
  } catch (const std::exception& e) {
    err << "fzm fuzzy eval: " << e.what() << '\n';
    return 1;
  }
  const std::size_t n = ctl->input_count();
  std::vector<double> x(n), y(ctl->output_count());
  std::string line;
  for (int row = 1; std::getline(in, line); ++row) {
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (w.empty() || w[0][0] == '#') continue;
    if (w.size() != n) {
      std::string names;
      for (const auto& v : ctl->model().inputs) names += " " + v.name;
      err << "fzm fuzzy eval: line " << row << ": expected " << n << " values (" << names.substr(1)
          << "), got " << w.size() << '\n';
      return 2;
    }
    for (std::size_t i = 0; i < n; ++i) {
      char* end = nullptr;
      x[i] = std::strtod(w[i].c_str(), &end);
      if (*end != '\0') {
        err << "fzm fuzzy eval: line " << row << ": '" << w[i] << "' is not a number\n";
        return 2;
      }
    }
    ctl->evaluate(x, y);
    for (std::size_t o = 0; o < y.size(); ++o) out << (o ? " " : "") << full(y[o]);
    out << '\n';
  }
  return 0;
}

int show_command(const std::string& file, std::ostream& out, std::ostream& err) {
  std::optional<Controller> ctl;
  try {
    ctl.emplace(load_controller(file));
  } catch (const std::exception& e) {
    err << "fzm fuzzy show: " << e.what() << '\n';
    return 1;
  }
  const Model& m = ctl->model();
  out << m.name << ": " << to_string(m.kind) << ", " << m.rules.size() << " rules";
  if (m.blocks.empty()) {
    out << ", AND = " << to_string(m.conjunction);
    if (m.kind == EngineKind::Mamdani)
      out << ", implication = " << to_string(m.implication) << ", aggregation = maximum";
  } else {
    out << " in " << m.blocks.size() << " block" << (m.blocks.size() > 1 ? "s" : "");
    for (const RuleBlock& b : m.blocks) {
      out << " [" << (b.name.empty() ? "(unnamed)" : b.name) << ": AND = " << to_string(b.conjunction)
          << ", OR = " << to_string(b.disjunction) << ", implication = " << to_string(b.implication)
          << ", activation = " << to_string(b.activation.kind) << (b.enabled ? "" : ", disabled") << "]";
    }
  }
  out << ", evaluated by "
      << (ctl->path() == EvalPath::Table   ? "dense rule tables"
          : ctl->path() == EvalPath::Rules ? "rule list"
                                           : "the general path (fuzzylite's semantics)")
      << '\n';
  if (!m.description.empty()) out << "  " << m.description << '\n';
  auto units = [](const std::string& u) { return u.empty() ? std::string() : " [" + u + "]"; };
  out << "inputs (in evaluation order):\n";
  for (std::size_t i = 0; i < m.inputs.size(); ++i) {
    const InputVariable& v = m.inputs[i];
    out << "  " << i + 1 << ". " << v.name << units(v.units) << " range " << v.min << " .. " << v.max
        << (v.lock_range ? " (clamped)" : "") << ", " << v.terms.size() << " sets";
    if (!v.description.empty()) out << " -- " << v.description;
    out << '\n';
    for (const Term& t : v.terms)
      out << "       " << t.name << ": " << shape_name(t.shape) << ' ' << params(t.shape) << '\n';
  }
  out << "outputs:\n";
  for (std::size_t o = 0; o < m.outputs.size(); ++o) {
    const OutputVariable& v = m.outputs[o];
    out << "  " << o + 1 << ". " << v.name << units(v.units) << " range " << v.min << " .. " << v.max << ", "
        << to_string(v.defuzzifier);
    if (v.defuzzifier == Defuzzifier::Centroid) out << " (resolution " << v.resolution << ")";
    out << ", default " << full(v.default_value) << (v.lock_range ? ", clamped" : "")
        << (v.lock_previous ? ", keeps previous" : "");
    if (!v.description.empty()) out << " -- " << v.description;
    out << '\n';
    for (std::size_t t = 0; t < v.terms.size(); ++t) {
      const Term& term = v.terms[t];
      out << "       " << term.name << ": " << shape_name(term.shape) << ' ' << params(term.shape);
      if (is_membership(term.shape) && !is_integral(v.defuzzifier) &&
          v.weighted == WeightedType::TakagiSugeno)
        out << " (Eq. 5 value " << representative_value(v, t) << ")";
      out << '\n';
    }
  }
  return 0;
}

void add_fuzzy_commands(CLI::App& root, fzm::app::CliContext& context) {
  CLI::App* fuzzy =
      root.add_subcommand("fuzzy", "Evaluate, describe and plot fuzzy controller files (YAML or .fll)");
  fuzzy->require_subcommand(1);

  auto file = std::make_shared<std::string>();
  CLI::App* eval = fuzzy->add_subcommand("eval", "Read input rows from stdin, print the outputs of each row");
  eval->add_option("FILE", *file, "controller file (.yaml or .fll)")->required();
  eval->callback(
      [&context, file] { context.exit_code = eval_command(*file, std::cin, std::cout, std::cerr); });

  auto show_file = std::make_shared<std::string>();
  CLI::App* show = fuzzy->add_subcommand("show", "Describe a controller: inputs, sets, outputs, rules");
  show->add_option("FILE", *show_file, "controller file (.yaml or .fll)")->required();
  show->callback(
      [&context, show_file] { context.exit_code = show_command(*show_file, std::cout, std::cerr); });

  auto plot_file = std::make_shared<std::string>();
  auto png = std::make_shared<std::string>("sets.png");
  auto width = std::make_shared<int>(900);
  CLI::App* plot = fuzzy->add_subcommand("plot", "Draw each input's and output's sets into a PNG");
  plot->add_option("FILE", *plot_file, "controller file (.yaml or .fll)")->required();
  plot->add_option("-o,--output", *png, "PNG to write")->capture_default_str();
  plot->add_option("--width", *width, "image width in pixels")
      ->capture_default_str()
      ->check(CLI::Range(300, 8000));
  plot->callback([&context, plot_file, png, width] {
    context.exit_code = plot_command(*plot_file, *png, *width, std::cerr);
  });
}

}  // namespace fzm::fuzzy
