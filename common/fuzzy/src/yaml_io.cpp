// The YAML controller format (docs/fuzzy.md). Every error names the file,
// line and column of the offending node.
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "fzm/fuzzy/io.hpp"

namespace fzm::fuzzy {
namespace {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& problem) const {
    const YAML::Mark m = node.Mark();
    if (m.is_null()) throw LoadError(file_, 0, 0, problem);
    throw LoadError(file_, m.line + 1, m.column + 1, problem);
  }

  void allow_keys(const YAML::Node& map, std::initializer_list<const char*> keys) const {
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      bool ok = false;
      for (const char* k : keys) ok = ok || key == k;
      if (!ok) fail(kv.first, "unknown key '" + key + "'");
    }
  }

  YAML::Node require(const YAML::Node& map, const char* key) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, std::string("missing '") + key + "'");
    return n;
  }

  std::string string(const YAML::Node& n) const {
    if (n.IsNull()) fail(n, "YAML null here; quote the word if a name is meant (\"null\")");
    if (!n.IsScalar()) fail(n, "expected a string");
    return n.Scalar();
  }

  double number(const YAML::Node& n) const {
    if (!n.IsScalar()) fail(n, "expected a number");
    std::string s = n.Scalar();
    if (s == ".inf" || s == ".Inf" || s == "+.inf") s = "inf";
    if (s == "-.inf" || s == "-.Inf") s = "-inf";
    if (s == ".nan" || s == ".NaN" || s == "NaN") s = "nan";
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || errno == ERANGE) fail(n, "'" + n.Scalar() + "' is not a number");
    return v;
  }

  bool boolean(const YAML::Node& n) const {
    const std::string s = string(n);
    if (s == "true") return true;
    if (s == "false") return false;
    fail(n, "expected true or false");
  }

  std::vector<double> numbers(const YAML::Node& n, std::size_t count, const std::string& what) const {
    if (!n.IsSequence() || (count != 0 && n.size() != count))
      fail(n, what + " takes a list of " + (count ? std::to_string(count) : std::string("several")) +
                  " numbers");
    std::vector<double> v;
    for (const auto& e : n) v.push_back(number(e));
    return v;
  }

  std::pair<double, double> range(const YAML::Node& map) const {
    const YAML::Node n = require(map, "range");
    const auto v = numbers(n, 2, "range");
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !(v[0] < v[1]))
      fail(n, "range must be [min, max], min < max");
    return {v[0], v[1]};
  }

  Term term(const YAML::Node& n, std::size_t inputs) const {
    if (!n.IsMap()) fail(n, "a term is a map such as {name: close, triangle: [0, 0.5, 1]}");
    Term t;
    t.name = string(require(n, "name"));
    int shapes = 0;
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      const YAML::Node& v = kv.second;
      if (key == "name") continue;
      if (key == "value") {
        t.value = number(v);
        continue;
      }
      ++shapes;
      if (key == "trapezoid") {
        const auto p = numbers(v, 4, key);
        t.shape = Trapezoid{p[0], p[1], p[2], p[3]};
      } else if (key == "triangle") {
        const auto p = numbers(v, 3, key);
        t.shape = Triangle{p[0], p[1], p[2]};
      } else if (key == "left_shoulder") {
        const auto p = numbers(v, 2, key);
        t.shape = LeftShoulder{p[0], p[1]};
      } else if (key == "right_shoulder") {
        const auto p = numbers(v, 2, key);
        t.shape = RightShoulder{p[0], p[1]};
      } else if (key == "ramp") {  // fuzzylite's Ramp start end is one of the shoulders
        const auto p = numbers(v, 2, key);
        if (p[0] == p[1]) fail(v, "ramp needs start != end");
        t.shape = p[0] < p[1] ? Shape{RightShoulder{p[0], p[1]}} : Shape{LeftShoulder{p[1], p[0]}};
      } else if (key == "rectangle") {
        const auto p = numbers(v, 2, key);
        t.shape = Rectangle{p[0], p[1]};
      } else if (key == "gaussian") {
        const auto p = numbers(v, 2, key);
        t.shape = Gaussian{p[0], p[1]};
      } else if (key == "bell") {
        const auto p = numbers(v, 3, key);
        t.shape = Bell{p[0], p[1], p[2]};
      } else if (key == "sigmoid") {
        const auto p = numbers(v, 2, key);
        t.shape = Sigmoid{p[0], p[1]};
      } else if (key == "constant") {
        t.shape = Constant{number(v)};
      } else if (key == "linear") {
        const auto p = numbers(v, inputs + 1, "linear (one coefficient per input, then the constant)");
        t.shape = Linear{std::vector<double>(p.begin(), p.end() - 1), p.back()};
      } else {
        fail(kv.first, "unknown term shape '" + key + "'");
      }
      if (std::string problem = check_shape(t.shape); !problem.empty()) fail(v, problem);
    }
    if (shapes != 1) fail(n, "term '" + t.name + "' needs exactly one shape (trapezoid, triangle, ...)");
    return t;
  }

  // A term that does not fit its variable's range, reported at its line.
  void fit(const YAML::Node& n, const Term& t, double min, double max) const {
    if (std::string problem = term_range_problem(t, min, max); !problem.empty())
      fail(n, "term '" + t.name + "': " + problem);
  }

  std::vector<Term> terms(const YAML::Node& var, std::size_t inputs) const {
    const YAML::Node n = require(var, "terms");
    if (!n.IsSequence() || n.size() == 0) fail(n, "terms is a non-empty list");
    std::vector<Term> out;
    std::set<std::string> seen;
    for (const auto& e : n) {
      out.push_back(term(e, inputs));
      if (!seen.insert(out.back().name).second) fail(e, "duplicate term '" + out.back().name + "'");
    }
    return out;
  }

  std::size_t term_index(const std::vector<Term>& ts, const std::string& var, const YAML::Node& n) const {
    const std::string name = string(n);
    const std::size_t k = find_term(ts, name);
    if (k == npos) {
      std::string known;
      for (const Term& t : ts) known += (known.empty() ? "" : ", ") + t.name;
      fail(n, "'" + var + "' has no term '" + name + "' (terms: " + known + ")");
    }
    return k;
  }

  std::size_t input_index(const Model& m, const YAML::Node& n) const {
    const std::size_t i = find_input(m, string(n));
    if (i == npos) fail(n, "no input named '" + n.Scalar() + "'");
    return i;
  }

  std::size_t output_index(const Model& m, const YAML::Node& n) const {
    const std::size_t o = find_output(m, string(n));
    if (o == npos) fail(n, "no output named '" + n.Scalar() + "'");
    return o;
  }

  void add_antecedent(const Model& m, Rule& r, std::size_t input, const YAML::Node& term_node) const {
    for (const Antecedent& a : r.antecedents) {
      if (a.input == input)
        fail(term_node, "input '" + m.inputs[input].name + "' appears twice in this rule");
    }
    r.antecedents.push_back({input, term_index(m.inputs[input].terms, m.inputs[input].name, term_node)});
  }

  void table(Model& m, const YAML::Node& t) const {
    allow_keys(t, {"rows", "columns", "where", "output", "cells", "weight"});
    const std::size_t rows = input_index(m, require(t, "rows"));
    const YAML::Node cols_node = t["columns"];
    const std::size_t cols = cols_node ? input_index(m, cols_node) : npos;
    if (cols == rows) fail(cols_node, "rows and columns must be different inputs");
    const std::size_t out = output_index(m, require(t, "output"));
    const double weight = t["weight"] ? number(t["weight"]) : 1.0;
    Rule base;
    base.weight = weight;
    if (const YAML::Node where = t["where"]) {
      if (!where.IsMap()) fail(where, "where is a map {input: term, ...}");
      for (const auto& kv : where) {
        const std::size_t i = input_index(m, kv.first);
        if (i == rows || i == cols)
          fail(kv.first, "'" + kv.first.Scalar() + "' is already the rows or columns");
        add_antecedent(m, base, i, kv.second);
      }
    }
    const YAML::Node cells = require(t, "cells");
    if (!cells.IsMap()) fail(cells, "cells is a map {row_term: [one output term per column term]}");
    const OutputVariable& ov = m.outputs[out];
    for (const auto& kv : cells) {
      Rule row = base;
      add_antecedent(m, row, rows, kv.first);
      auto add_cell = [&](Rule r, const YAML::Node& cell) {
        if (cell.IsScalar() && cell.Scalar() == "_") return;  // no rule in this cell
        r.consequents.push_back({out, term_index(ov.terms, ov.name, cell)});
        m.rules.push_back(std::move(r));
      };
      if (cols == npos) {
        add_cell(row, kv.second);
        continue;
      }
      const auto& cterms = m.inputs[cols].terms;
      if (!kv.second.IsSequence() || kv.second.size() != cterms.size())
        fail(kv.second, "row '" + kv.first.Scalar() + "' needs " + std::to_string(cterms.size()) +
                            " cells, one per term of '" + m.inputs[cols].name + "' in declared order");
      for (std::size_t c = 0; c < cterms.size(); ++c) {
        Rule r = row;
        r.antecedents.push_back({cols, c});
        add_cell(r, kv.second[c]);
      }
    }
  }

  void rule(Model& m, const YAML::Node& n) const {
    if (!n.IsMap()) fail(n, "a rule is {table: ...} or {if: {...}, then: {...}}");
    if (n["table"]) {
      allow_keys(n, {"table"});
      table(m, n["table"]);
      return;
    }
    allow_keys(n, {"if", "then", "weight"});
    Rule r;
    const YAML::Node ifs = require(n, "if"), thens = require(n, "then");
    if (!ifs.IsMap() || ifs.size() == 0) fail(ifs, "if is a map {input: term, ...}");
    if (!thens.IsMap() || thens.size() == 0) fail(thens, "then is a map {output: term, ...}");
    for (const auto& kv : ifs) add_antecedent(m, r, input_index(m, kv.first), kv.second);
    for (const auto& kv : thens) {
      const std::size_t o = output_index(m, kv.first);
      for (const Consequent& c : r.consequents) {
        if (c.output == o) fail(kv.first, "output appears twice in this rule");
      }
      r.consequents.push_back({o, term_index(m.outputs[o].terms, m.outputs[o].name, kv.second)});
    }
    if (n["weight"]) {
      r.weight = number(n["weight"]);
      if (!std::isfinite(r.weight) || r.weight < 0) fail(n["weight"], "weight must be finite and >= 0");
    }
    m.rules.push_back(std::move(r));
  }

  Model model(const YAML::Node& root) const {
    if (!root.IsMap()) fail(root, "a controller file is a map with name, type, inputs, outputs, rules");
    allow_keys(root,
               {"name", "description", "type", "conjunction", "implication", "inputs", "outputs", "rules"});
    Model m;
    m.name = string(require(root, "name"));
    if (root["description"]) m.description = string(root["description"]);
    const YAML::Node type = require(root, "type");
    if (string(type) == "mamdani") {
      m.kind = EngineKind::Mamdani;
    } else if (string(type) == "sugeno") {
      m.kind = EngineKind::Sugeno;
    } else {
      fail(type, "type is mamdani or sugeno");
    }
    auto norm = [&](const char* key, Norm fallback) {
      const YAML::Node n = root[key];
      if (!n) return fallback;
      if (string(n) == "product") return Norm::Product;
      if (string(n) == "minimum") return Norm::Minimum;
      fail(n, std::string(key) + " is product or minimum");
    };
    m.conjunction = norm("conjunction", Norm::Product);
    m.implication = norm("implication", Norm::Minimum);

    const YAML::Node inputs = require(root, "inputs");
    if (!inputs.IsSequence() || inputs.size() == 0) fail(inputs, "inputs is a non-empty list");
    for (const auto& n : inputs) {
      if (!n.IsMap()) fail(n, "an input is a map");
      allow_keys(n, {"name", "description", "units", "range", "lock_range", "terms"});
      InputVariable v;
      v.name = string(require(n, "name"));
      if (find_input(m, v.name) != npos) fail(n, "duplicate input '" + v.name + "'");
      if (n["description"]) v.description = string(n["description"]);
      if (n["units"]) v.units = string(n["units"]);
      std::tie(v.min, v.max) = range(n);
      if (n["lock_range"]) v.lock_range = boolean(n["lock_range"]);
      v.terms = terms(n, 0);
      for (std::size_t k = 0; k < v.terms.size(); ++k) {
        if (!is_membership(v.terms[k].shape)) fail(n["terms"][k], "inputs take membership functions only");
        fit(n["terms"][k], v.terms[k], v.min, v.max);
      }
      m.inputs.push_back(std::move(v));
    }
    const YAML::Node outputs = require(root, "outputs");
    if (!outputs.IsSequence() || outputs.size() == 0) fail(outputs, "outputs is a non-empty list");
    for (const auto& n : outputs) {
      if (!n.IsMap()) fail(n, "an output is a map");
      allow_keys(n, {"name", "description", "units", "range", "defuzzifier", "resolution", "default",
                     "lock_range", "lock_previous", "terms"});
      OutputVariable v;
      v.name = string(require(n, "name"));
      if (find_output(m, v.name) != npos || find_input(m, v.name) != npos)
        fail(n, "duplicate name '" + v.name + "'");
      if (n["description"]) v.description = string(n["description"]);
      if (n["units"]) v.units = string(n["units"]);
      std::tie(v.min, v.max) = range(n);
      const YAML::Node d = require(n, "defuzzifier");
      if (string(d) == "weighted_average") {
        v.defuzzifier = Defuzzifier::WeightedAverage;
      } else if (string(d) == "centroid") {
        v.defuzzifier = Defuzzifier::Centroid;
        if (m.kind != EngineKind::Mamdani) fail(d, "centroid needs type: mamdani");
      } else {
        fail(d, "defuzzifier is weighted_average or centroid");
      }
      if (const YAML::Node r = n["resolution"]) {
        const double res = number(r);
        if (!(res >= 1 && res <= 1e6) || res != std::floor(res))
          fail(r, "resolution is an integer in [1, 1000000]");
        v.resolution = static_cast<int>(res);
      }
      v.default_value = number(require(n, "default"));  // explicit by design: no silent fallback
      if (n["lock_range"]) v.lock_range = boolean(n["lock_range"]);
      if (n["lock_previous"]) v.lock_previous = boolean(n["lock_previous"]);
      v.terms = terms(n, m.inputs.size());
      for (std::size_t k = 0; k < v.terms.size(); ++k) {
        const bool mf = is_membership(v.terms[k].shape);
        if (m.kind == EngineKind::Mamdani && !mf)
          fail(n["terms"][k], "a mamdani output takes membership functions");
        if (m.kind == EngineKind::Sugeno && mf)
          fail(n["terms"][k], "a sugeno output takes constant or linear terms");
        fit(n["terms"][k], v.terms[k], v.min, v.max);
      }
      m.outputs.push_back(std::move(v));
    }
    const YAML::Node rules = require(root, "rules");
    if (!rules.IsSequence() || rules.size() == 0) fail(rules, "rules is a non-empty list");
    for (const auto& n : rules) rule(m, n);
    return m;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace

Model parse_yaml(std::string_view text, const std::string& file) {
  YamlReader reader(file);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw LoadError(file, e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1,
                    e.msg);
  }
  Model m = reader.model(root);
  try {
    validate(m);
  } catch (const ModelError& e) {
    throw LoadError(file, 0, 0, e.what());
  }
  return m;
}

Model load_model(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LoadError(path.string(), 0, 0, "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw LoadError(path.string(), 0, 0, "read error");
  if (path.extension() == ".fll") return parse_fll(text.str(), path.string());
  return parse_yaml(text.str(), path.string());
}

Controller load_controller(const std::filesystem::path& path, CompileOptions options) {
  Model m = load_model(path);
  try {
    return Controller(std::move(m), options);
  } catch (const ModelError& e) {
    throw LoadError(path.string(), 0, 0, e.what());
  }
}

}  // namespace fzm::fuzzy
