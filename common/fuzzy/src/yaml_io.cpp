// The YAML controller format (docs/fuzzy.md), read with common/config's
// Reader and MapReader: every error is a LoadError
// "file:line:column: field: problem" at the offending node, the style of the
// project's other loaders plus the column (a term is often one flow-style line).
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "fzm/config/yaml.hpp"
#include "fzm/fuzzy/io.hpp"

namespace fzm::fuzzy {
namespace {

using config::item;
using config::join;
using config::MapReader;

class YamlReader {
 public:
  explicit YamlReader(const std::string& file)
      : reader_(file, &config::raise_as<LoadError>, config::Marks::lines_and_columns) {}

  YAML::Node parse(std::string_view text) const { return reader_.parse(text); }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& field, const std::string& problem) const {
    reader_.fail(n, field, problem);
  }

  // A mapping of these keys only, checked before any value is read (a typo
  // is reported as itself); `what` is the hint when `n` is no mapping.
  MapReader map(const YAML::Node& n, const std::string& field, const std::string& what,
                std::initializer_list<std::string_view> allowed) const {
    if (!n.IsMap()) fail(n, field, what);
    return MapReader(reader_, n, field, allowed);
  }

  // A word. YAML reads a bare null or ~ as null, not as the word.
  std::string string(const YAML::Node& n, const std::string& field) const {
    if (n.IsNull()) fail(n, field, "YAML null here; quote the word if a name is meant (\"null\")");
    return reader_.text(n, field);
  }

  // Any number strtod reads whole, NaN and the infinities in YAML's
  // spellings too: `default: nan` is part of the format. Ranges, shapes,
  // weights and resolutions check their own values below.
  double number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(n, field, "expected a number");
    std::string s = n.Scalar();
    if (s == ".inf" || s == ".Inf" || s == "+.inf") s = "inf";
    if (s == "-.inf" || s == "-.Inf") s = "-inf";
    if (s == ".nan" || s == ".NaN" || s == "NaN") s = "nan";
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || errno == ERANGE)
      fail(n, field, "expected a number, got '" + n.Scalar() + "'");
    return v;
  }

  bool boolean(const YAML::Node& n, const std::string& field) const { return reader_.boolean(n, field); }

  // A list of `count` numbers (any number of them for 0).
  std::vector<double> numbers(const YAML::Node& n, std::size_t count, const std::string& field,
                              const std::string& note = "") const {
    if (!n.IsSequence() || (count != 0 && n.size() != count))
      fail(n, field,
           "expected a list of " + (count ? std::to_string(count) : std::string("several")) + " numbers" +
               note);
    std::vector<double> v;
    for (std::size_t i = 0; i < n.size(); ++i) v.push_back(number(n[i], item(field, i)));
    return v;
  }

  std::pair<double, double> range(MapReader& var) const {
    const YAML::Node n = var.get("range");
    const auto v = numbers(n, 2, var.field("range"));
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !(v[0] < v[1]))
      fail(n, var.field("range"), "must be [min, max], min < max");
    return {v[0], v[1]};
  }

  Term term(const YAML::Node& n, const std::string& field, std::size_t inputs) const {
    MapReader m = map(n, field, "a term is a map such as {name: close, triangle: [0, 0.5, 1]}",
                      {"name", "value", "trapezoid", "triangle", "left_shoulder", "right_shoulder", "ramp",
                       "rectangle", "gaussian", "bell", "sigmoid", "constant", "linear"});
    Term t;
    t.name = string(m.get("name"), m.field("name"));
    int shapes = 0;
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      const YAML::Node& v = kv.second;
      const std::string f = m.field(key);
      if (key == "name") continue;
      if (key == "value") {
        t.value = number(v, f);
        continue;
      }
      ++shapes;
      if (key == "trapezoid") {
        const auto p = numbers(v, 4, f);
        t.shape = Trapezoid{p[0], p[1], p[2], p[3]};
      } else if (key == "triangle") {
        const auto p = numbers(v, 3, f);
        t.shape = Triangle{p[0], p[1], p[2]};
      } else if (key == "left_shoulder") {
        const auto p = numbers(v, 2, f);
        t.shape = LeftShoulder{p[0], p[1]};
      } else if (key == "right_shoulder") {
        const auto p = numbers(v, 2, f);
        t.shape = RightShoulder{p[0], p[1]};
      } else if (key == "ramp") {  // fuzzylite's Ramp start end is one of the shoulders
        const auto p = numbers(v, 2, f);
        if (p[0] == p[1]) fail(v, f, "ramp needs start != end");
        t.shape = p[0] < p[1] ? Shape{RightShoulder{p[0], p[1]}} : Shape{LeftShoulder{p[1], p[0]}};
      } else if (key == "rectangle") {
        const auto p = numbers(v, 2, f);
        t.shape = Rectangle{p[0], p[1]};
      } else if (key == "gaussian") {
        const auto p = numbers(v, 2, f);
        t.shape = Gaussian{p[0], p[1]};
      } else if (key == "bell") {
        const auto p = numbers(v, 3, f);
        t.shape = Bell{p[0], p[1], p[2]};
      } else if (key == "sigmoid") {
        const auto p = numbers(v, 2, f);
        t.shape = Sigmoid{p[0], p[1]};
      } else if (key == "constant") {
        t.shape = Constant{number(v, f)};
      } else {  // linear: the allow-list above admits no other key
        const auto p = numbers(v, inputs + 1, f, " (one coefficient per input, then the constant)");
        t.shape = Linear{std::vector<double>(p.begin(), p.end() - 1), p.back()};
      }
      if (std::string problem = check_shape(t.shape); !problem.empty()) fail(v, f, problem);
    }
    if (shapes != 1)
      fail(n, field, "term '" + t.name + "' needs exactly one shape (trapezoid, triangle, ...)");
    return t;
  }

  // A term that does not fit its variable's range, reported at its line.
  void fit(const YAML::Node& n, const std::string& field, const Term& t, double min, double max) const {
    if (std::string problem = term_range_problem(t, min, max); !problem.empty())
      fail(n, field, "term '" + t.name + "': " + problem);
  }

  std::vector<Term> terms(MapReader& var, std::size_t inputs) const {
    const YAML::Node n = var.get("terms");
    const std::string f = var.field("terms");
    if (!n.IsSequence() || n.size() == 0) fail(n, f, "expected a non-empty list of terms");
    std::vector<Term> out;
    std::set<std::string> seen;
    for (std::size_t k = 0; k < n.size(); ++k) {
      out.push_back(term(n[k], item(f, k), inputs));
      if (!seen.insert(out.back().name).second)
        fail(n[k], item(f, k), "duplicate term '" + out.back().name + "'");
    }
    return out;
  }

  std::size_t term_index(const std::vector<Term>& ts, const std::string& var, const YAML::Node& n,
                         const std::string& field) const {
    const std::string name = string(n, field);
    const std::size_t k = find_term(ts, name);
    if (k == npos) {
      std::string known;
      for (const Term& t : ts) known += (known.empty() ? "" : ", ") + t.name;
      fail(n, field, "'" + var + "' has no term '" + name + "' (terms: " + known + ")");
    }
    return k;
  }

  std::size_t input_index(const Model& m, const YAML::Node& n, const std::string& field) const {
    const std::size_t i = find_input(m, string(n, field));
    if (i == npos) fail(n, field, "no input named '" + n.Scalar() + "'");
    return i;
  }

  std::size_t output_index(const Model& m, const YAML::Node& n, const std::string& field) const {
    const std::size_t o = find_output(m, string(n, field));
    if (o == npos) fail(n, field, "no output named '" + n.Scalar() + "'");
    return o;
  }

  void add_antecedent(const Model& m, Rule& r, std::size_t input, const YAML::Node& term_node,
                      const std::string& field) const {
    for (const Antecedent& a : r.antecedents) {
      if (a.input == input)
        fail(term_node, field, "input '" + m.inputs[input].name + "' appears twice in this rule");
    }
    r.antecedents.push_back(
        {input, term_index(m.inputs[input].terms, m.inputs[input].name, term_node, field)});
  }

  void table(Model& m, const YAML::Node& node, const std::string& field) const {
    MapReader t = map(node, field, "a table is a map {rows, columns, where, output, cells, weight}",
                      {"rows", "columns", "where", "output", "cells", "weight"});
    const std::size_t rows = input_index(m, t.get("rows"), t.field("rows"));
    const YAML::Node cols_node = t.find("columns");
    const std::size_t cols = cols_node ? input_index(m, cols_node, t.field("columns")) : npos;
    if (cols == rows) fail(cols_node, t.field("columns"), "rows and columns must be different inputs");
    const std::size_t out = output_index(m, t.get("output"), t.field("output"));
    const YAML::Node weight = t.find("weight");
    Rule base;
    base.weight = weight ? number(weight, t.field("weight")) : 1.0;
    if (const YAML::Node where = t.find("where")) {
      const std::string fw = t.field("where");
      if (!where.IsMap()) fail(where, fw, "expected a map {input: term, ...}");
      for (const auto& kv : where) {
        const std::string f = join(fw, kv.first.Scalar());
        const std::size_t i = input_index(m, kv.first, f);
        if (i == rows || i == cols)
          fail(kv.first, f, "'" + kv.first.Scalar() + "' is already the rows or columns");
        add_antecedent(m, base, i, kv.second, f);
      }
    }
    const YAML::Node cells = t.get("cells");
    const std::string fc = t.field("cells");
    if (!cells.IsMap()) fail(cells, fc, "expected a map {row_term: [one output term per column term]}");
    const OutputVariable& ov = m.outputs[out];
    for (const auto& kv : cells) {
      const std::string f = join(fc, kv.first.Scalar());
      Rule row = base;
      add_antecedent(m, row, rows, kv.first, f);
      auto add_cell = [&](Rule r, const YAML::Node& cell, const std::string& cell_field) {
        if (cell.IsScalar() && cell.Scalar() == "_") return;  // no rule in this cell
        r.consequents.push_back({out, term_index(ov.terms, ov.name, cell, cell_field)});
        m.rules.push_back(std::move(r));
      };
      if (cols == npos) {
        add_cell(row, kv.second, f);
        continue;
      }
      const auto& cterms = m.inputs[cols].terms;
      if (!kv.second.IsSequence() || kv.second.size() != cterms.size())
        fail(kv.second, f,
             "row '" + kv.first.Scalar() + "' needs " + std::to_string(cterms.size()) +
                 " cells, one per term of '" + m.inputs[cols].name + "' in declared order");
      for (std::size_t c = 0; c < cterms.size(); ++c) {
        Rule r = row;
        r.antecedents.push_back({cols, c});
        add_cell(r, kv.second[c], item(f, c));
      }
    }
  }

  void rule(Model& m, const YAML::Node& n, const std::string& field) const {
    const std::string what = "a rule is {table: ...} or {if: {...}, then: {...}}";
    if (n.IsMap() && n["table"]) {
      MapReader t = map(n, field, what, {"table"});
      table(m, t.get("table"), t.field("table"));
      return;
    }
    MapReader rm = map(n, field, what, {"if", "then", "weight"});
    Rule r;
    const YAML::Node ifs = rm.get("if"), thens = rm.get("then");
    const std::string fi = rm.field("if"), ft = rm.field("then");
    if (!ifs.IsMap() || ifs.size() == 0) fail(ifs, fi, "expected a map {input: term, ...}");
    if (!thens.IsMap() || thens.size() == 0) fail(thens, ft, "expected a map {output: term, ...}");
    for (const auto& kv : ifs) {
      const std::string f = join(fi, kv.first.Scalar());
      add_antecedent(m, r, input_index(m, kv.first, f), kv.second, f);
    }
    for (const auto& kv : thens) {
      const std::string f = join(ft, kv.first.Scalar());
      const std::size_t o = output_index(m, kv.first, f);
      for (const Consequent& c : r.consequents) {
        if (c.output == o) fail(kv.first, f, "output appears twice in this rule");
      }
      r.consequents.push_back({o, term_index(m.outputs[o].terms, m.outputs[o].name, kv.second, f)});
    }
    if (const YAML::Node w = rm.find("weight")) {
      r.weight = number(w, rm.field("weight"));
      if (!std::isfinite(r.weight) || r.weight < 0) fail(w, rm.field("weight"), "must be finite and >= 0");
    }
    m.rules.push_back(std::move(r));
  }

  InputVariable input(const Model& m, const YAML::Node& n, const std::string& field) const {
    MapReader in =
        map(n, field, "an input is a map", {"name", "description", "units", "range", "lock_range", "terms"});
    InputVariable v;
    v.name = string(in.get("name"), in.field("name"));
    if (find_input(m, v.name) != npos) fail(n, field, "duplicate input '" + v.name + "'");
    if (const YAML::Node d = in.find("description")) v.description = string(d, in.field("description"));
    if (const YAML::Node u = in.find("units")) v.units = string(u, in.field("units"));
    std::tie(v.min, v.max) = range(in);
    if (const YAML::Node l = in.find("lock_range")) v.lock_range = boolean(l, in.field("lock_range"));
    v.terms = terms(in, 0);
    const YAML::Node ts = in.get("terms");
    for (std::size_t k = 0; k < v.terms.size(); ++k) {
      const std::string f = item(in.field("terms"), k);
      if (!is_membership(v.terms[k].shape)) fail(ts[k], f, "inputs take membership functions only");
      fit(ts[k], f, v.terms[k], v.min, v.max);
    }
    return v;
  }

  OutputVariable output(const Model& m, const YAML::Node& n, const std::string& field) const {
    MapReader out = map(n, field, "an output is a map",
                        {"name", "description", "units", "range", "defuzzifier", "resolution", "default",
                         "lock_range", "lock_previous", "terms"});
    OutputVariable v;
    v.name = string(out.get("name"), out.field("name"));
    if (find_output(m, v.name) != npos || find_input(m, v.name) != npos)
      fail(n, field, "duplicate name '" + v.name + "'");
    if (const YAML::Node d = out.find("description")) v.description = string(d, out.field("description"));
    if (const YAML::Node u = out.find("units")) v.units = string(u, out.field("units"));
    std::tie(v.min, v.max) = range(out);
    const YAML::Node d = out.get("defuzzifier");
    const std::string fd = out.field("defuzzifier");
    const std::string defuzzifier = string(d, fd);
    if (defuzzifier == "weighted_average") {
      v.defuzzifier = Defuzzifier::WeightedAverage;
    } else if (defuzzifier == "centroid") {
      v.defuzzifier = Defuzzifier::Centroid;
      if (m.kind != EngineKind::Mamdani) fail(d, fd, "centroid needs type: mamdani");
    } else {
      fail(d, fd, "expected weighted_average or centroid");
    }
    if (const YAML::Node r = out.find("resolution")) {
      const double res = number(r, out.field("resolution"));
      if (!(res >= 1 && res <= 1e6) || res != std::floor(res))
        fail(r, out.field("resolution"), "expected an integer in [1, 1000000]");
      v.resolution = static_cast<int>(res);
    }
    // Explicit by design: no silent fallback.
    v.default_value = number(out.get("default"), out.field("default"));
    if (const YAML::Node l = out.find("lock_range")) v.lock_range = boolean(l, out.field("lock_range"));
    if (const YAML::Node l = out.find("lock_previous"))
      v.lock_previous = boolean(l, out.field("lock_previous"));
    v.terms = terms(out, m.inputs.size());
    const YAML::Node ts = out.get("terms");
    for (std::size_t k = 0; k < v.terms.size(); ++k) {
      const std::string f = item(out.field("terms"), k);
      const bool mf = is_membership(v.terms[k].shape);
      if (m.kind == EngineKind::Mamdani && !mf) fail(ts[k], f, "a mamdani output takes membership functions");
      if (m.kind == EngineKind::Sugeno && mf)
        fail(ts[k], f, "a sugeno output takes constant or linear terms");
      fit(ts[k], f, v.terms[k], v.min, v.max);
    }
    return v;
  }

  // A non-empty list under `key`.
  YAML::Node list(MapReader& top, const std::string& key) const {
    const YAML::Node n = top.get(key);
    if (!n.IsSequence() || n.size() == 0) fail(n, top.field(key), "expected a non-empty list");
    return n;
  }

  Model model(const YAML::Node& root) const {
    MapReader top =
        map(root, "", "a controller file is a map with name, type, inputs, outputs, rules",
            {"name", "description", "type", "conjunction", "implication", "inputs", "outputs", "rules"});
    Model m;
    m.name = string(top.get("name"), "name");
    if (const YAML::Node d = top.find("description")) m.description = string(d, "description");
    const YAML::Node type = top.get("type");
    const std::string kind = string(type, "type");
    if (kind == "mamdani") {
      m.kind = EngineKind::Mamdani;
    } else if (kind == "sugeno") {
      m.kind = EngineKind::Sugeno;
    } else {
      fail(type, "type", "expected mamdani or sugeno");
    }
    auto norm = [&](const std::string& key, Norm fallback) {
      const YAML::Node n = top.find(key);
      if (!n) return fallback;
      const std::string s = string(n, key);
      if (s == "product") return Norm::Product;
      if (s == "minimum") return Norm::Minimum;
      fail(n, key, "expected product or minimum");
    };
    m.conjunction = norm("conjunction", Norm::Product);
    m.implication = norm("implication", Norm::Minimum);

    const YAML::Node inputs = list(top, "inputs");
    for (std::size_t i = 0; i < inputs.size(); ++i)
      m.inputs.push_back(input(m, inputs[i], item("inputs", i)));
    const YAML::Node outputs = list(top, "outputs");
    for (std::size_t o = 0; o < outputs.size(); ++o)
      m.outputs.push_back(output(m, outputs[o], item("outputs", o)));
    const YAML::Node rules = list(top, "rules");
    for (std::size_t r = 0; r < rules.size(); ++r) rule(m, rules[r], item("rules", r));
    return m;
  }

 private:
  config::Reader reader_;
};

}  // namespace

Model parse_yaml(std::string_view text, const std::string& file) {
  const YamlReader reader(file);
  Model m = reader.model(reader.parse(text));
  try {
    validate(m);
  } catch (const ModelError& e) {
    throw LoadError(file, 0, 0, e.what());
  }
  return m;
}

namespace {

void emit_number(YAML::Emitter& e, double v) {
  // yaml-cpp writes .nan/.inf, which number() reads back.
  e << v;
}

void emit_term(YAML::Emitter& e, const Term& t) {
  e << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << t.name;
  auto list = [&](const char* key, std::initializer_list<double> v) {
    e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double x : v) emit_number(e, x);
    e << YAML::EndSeq;
  };
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Trapezoid>) {
          list("trapezoid", {s.ml, s.mcl, s.mcr, s.mr});
        } else if constexpr (std::is_same_v<T, Triangle>) {
          list("triangle", {s.a, s.b, s.c});
        } else if constexpr (std::is_same_v<T, LeftShoulder>) {
          list("left_shoulder", {s.mcr, s.mr});
        } else if constexpr (std::is_same_v<T, RightShoulder>) {
          list("right_shoulder", {s.ml, s.mcl});
        } else if constexpr (std::is_same_v<T, Rectangle>) {
          list("rectangle", {s.start, s.end});
        } else if constexpr (std::is_same_v<T, Gaussian>) {
          list("gaussian", {s.mean, s.sigma});
        } else if constexpr (std::is_same_v<T, Bell>) {
          list("bell", {s.center, s.width, s.slope});
        } else if constexpr (std::is_same_v<T, Sigmoid>) {
          list("sigmoid", {s.inflection, s.slope});
        } else if constexpr (std::is_same_v<T, Constant>) {
          e << YAML::Key << "constant" << YAML::Value;
          emit_number(e, s.value);
        } else if constexpr (std::is_same_v<T, Linear>) {
          e << YAML::Key << "linear" << YAML::Value << YAML::Flow << YAML::BeginSeq;
          for (double c : s.coefficients) emit_number(e, c);
          emit_number(e, s.constant);
          e << YAML::EndSeq;
        }
        // fuzzylite's other shapes: refused by to_yaml before this point.
      },
      t.shape);
  if (t.value) {
    e << YAML::Key << "value" << YAML::Value;
    emit_number(e, *t.value);
  }
  e << YAML::EndMap;
}

void emit_variable_head(YAML::Emitter& e, const std::string& name, const std::string& description,
                        const std::string& units, double min, double max, bool lock_range) {
  e << YAML::Key << "name" << YAML::Value << name;
  if (!description.empty()) e << YAML::Key << "description" << YAML::Value << description;
  if (!units.empty()) e << YAML::Key << "units" << YAML::Value << units;
  e << YAML::Key << "range" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  emit_number(e, min);
  emit_number(e, max);
  e << YAML::EndSeq;
  if (lock_range) e << YAML::Key << "lock_range" << YAML::Value << true;
}

}  // namespace

std::string to_yaml(const Model& m) {
  validate(m);
  if (!fast_path_eligible(m))
    throw ModelError(
        "the controller uses fuzzylite features beyond the YAML format's (terms other than trapezoid .. "
        "sigmoid, heights, hedges, OR, several rule blocks, other norms or defuzzifiers); write it as FLL");
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << m.name;
  if (!m.description.empty()) e << YAML::Key << "description" << YAML::Value << m.description;
  e << YAML::Key << "type" << YAML::Value << std::string(to_string(m.kind));
  e << YAML::Key << "conjunction" << YAML::Value << std::string(to_string(m.conjunction));
  e << YAML::Key << "implication" << YAML::Value << std::string(to_string(m.implication));
  e << YAML::Key << "inputs" << YAML::Value << YAML::BeginSeq;
  for (const InputVariable& v : m.inputs) {
    e << YAML::BeginMap;
    emit_variable_head(e, v.name, v.description, v.units, v.min, v.max, v.lock_range);
    e << YAML::Key << "terms" << YAML::Value << YAML::BeginSeq;
    for (const Term& t : v.terms) emit_term(e, t);
    e << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "outputs" << YAML::Value << YAML::BeginSeq;
  for (const OutputVariable& v : m.outputs) {
    e << YAML::BeginMap;
    emit_variable_head(e, v.name, v.description, v.units, v.min, v.max, v.lock_range);
    e << YAML::Key << "defuzzifier" << YAML::Value << std::string(to_string(v.defuzzifier));
    if (v.defuzzifier == Defuzzifier::Centroid) e << YAML::Key << "resolution" << YAML::Value << v.resolution;
    e << YAML::Key << "default" << YAML::Value;
    emit_number(e, v.default_value);
    if (v.lock_previous) e << YAML::Key << "lock_previous" << YAML::Value << true;
    e << YAML::Key << "terms" << YAML::Value << YAML::BeginSeq;
    for (const Term& t : v.terms) emit_term(e, t);
    e << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "rules" << YAML::Value << YAML::BeginSeq;
  for (const Rule& r : m.rules) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "if" << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const Antecedent& a : r.antecedents)
      e << YAML::Key << m.inputs[a.input].name << YAML::Value << m.inputs[a.input].terms[a.term].name;
    e << YAML::EndMap << YAML::Key << "then" << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const Consequent& c : r.consequents)
      e << YAML::Key << m.outputs[c.output].name << YAML::Value << m.outputs[c.output].terms[c.term].name;
    e << YAML::EndMap;
    if (r.weight != 1.0) {
      e << YAML::Key << "weight" << YAML::Value;
      emit_number(e, r.weight);
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  if (!e.good()) throw ModelError("YAML export failed: " + e.GetLastError());
  return std::string(e.c_str()) + "\n";
}

Model load_model(const std::filesystem::path& path) {
  const std::string text = config::read_text_as<LoadError>(path);
  if (path.extension() == ".fll") return parse_fll(text, path.string());
  return parse_yaml(text, path.string());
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
