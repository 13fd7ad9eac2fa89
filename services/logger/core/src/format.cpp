#include "fzm/logger/format.hpp"

#include <charconv>
#include <cmath>
#include <ostream>

namespace fzm::logger {

namespace {

bool is_scalar(const Value& v) {
  return v.kind != Value::Kind::kStruct && v.kind != Value::Kind::kSequence;
}

std::string float_text(const Value& v) {
  if (std::isnan(v.f)) return "nan";
  if (std::isinf(v.f)) return v.f > 0 ? "inf" : "-inf";
  char buf[64];
  std::to_chars_result r{};
  if (v.primitive == Primitive::kFloat32) {
    r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(v.f));
  } else {
    r = std::to_chars(buf, buf + sizeof buf, v.f);
  }
  std::string s(buf, r.ptr);
  // Keep floats recognisable as floats ("1.0", not "1").
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

void indent_to(std::ostream& out, int indent) {
  for (int i = 0; i < indent; ++i) out << ' ';
}

}  // namespace

std::string scalar_text(const Value& v) {
  switch (v.kind) {
    case Value::Kind::kBool:
      return v.b ? "true" : "false";
    case Value::Kind::kInt:
      return std::to_string(v.i);
    case Value::Kind::kUInt:
      return std::to_string(v.u);
    case Value::Kind::kFloat:
      return float_text(v);
    case Value::Kind::kString:
      return v.s;
    case Value::Kind::kEnum:
      return v.s;
    default:
      return {};
  }
}

void write_yaml(std::ostream& out, const Value& v, int indent) {
  for (const auto& [name, field] : v.fields) {
    indent_to(out, indent);
    out << name << ':';
    if (field.kind == Value::Kind::kStruct) {
      out << '\n';
      write_yaml(out, field, indent + 2);
    } else if (field.kind == Value::Kind::kSequence) {
      if (field.items.empty() || is_scalar(field.items.front())) {
        out << " [";
        for (std::size_t i = 0; i < field.items.size(); ++i) {
          const auto& item = field.items[i];
          out << (i ? ", " : "")
              << (item.kind == Value::Kind::kString ? json_string(item.s) : scalar_text(item));
        }
        out << "]\n";
      } else {
        out << '\n';
        for (const auto& item : field.items) {
          indent_to(out, indent);
          out << "-\n";
          write_yaml(out, item, indent + 2);
        }
      }
    } else if (field.kind == Value::Kind::kString) {
      out << ' ' << json_string(field.s) << '\n';
    } else {
      out << ' ' << scalar_text(field) << '\n';
    }
  }
}

void write_json(std::ostream& out, const Value& v) {
  switch (v.kind) {
    case Value::Kind::kStruct: {
      out << '{';
      bool first = true;
      for (const auto& [name, field] : v.fields) {
        out << (first ? "" : ",") << json_string(name) << ':';
        write_json(out, field);
        first = false;
      }
      out << '}';
      return;
    }
    case Value::Kind::kSequence: {
      out << '[';
      for (std::size_t i = 0; i < v.items.size(); ++i) {
        if (i) out << ',';
        write_json(out, v.items[i]);
      }
      out << ']';
      return;
    }
    case Value::Kind::kString:
    case Value::Kind::kEnum:
      out << json_string(v.s);
      return;
    case Value::Kind::kFloat:
      if (!std::isfinite(v.f)) {
        out << json_string(scalar_text(v));
      } else {
        out << scalar_text(v);
      }
      return;
    default:
      out << scalar_text(v);
      return;
  }
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

CsvLayout::Node::Node() = default;

void CsvLayout::merge(Node& node, const Value& v) {
  if (v.kind == Value::Kind::kStruct) {
    if (node.fields.empty()) {
      for (const auto& [name, f] : v.fields) node.fields.emplace_back(name, Node{});
    }
    for (std::size_t i = 0; i < v.fields.size() && i < node.fields.size(); ++i) {
      merge(node.fields[i].second, v.fields[i].second);
    }
  } else if (v.kind == Value::Kind::kSequence) {
    node.sequence = true;
    if (node.items.size() < v.items.size()) node.items.resize(v.items.size());
    for (std::size_t i = 0; i < v.items.size(); ++i) merge(node.items[i], v.items[i]);
  } else {
    node.scalar = true;
  }
}

void CsvLayout::add(const Value& v) {
  merge(root_, v);
}

void CsvLayout::columns(const Node& node, const std::string& prefix, std::vector<std::string>& out) {
  if (node.sequence) {
    for (std::size_t i = 0; i < node.items.size(); ++i) {
      columns(node.items[i], prefix + "[" + std::to_string(i) + "]", out);
    }
  } else if (!node.fields.empty()) {
    for (const auto& [name, child] : node.fields)
      columns(child, prefix.empty() ? name : prefix + "." + name, out);
  } else if (node.scalar) {
    out.push_back(prefix);
  }
}

void CsvLayout::cells(const Node& node, const Value* v, std::vector<std::string>& out) {
  if (node.sequence) {
    for (std::size_t i = 0; i < node.items.size(); ++i) {
      const Value* item = v != nullptr && i < v->items.size() ? &v->items[i] : nullptr;
      cells(node.items[i], item, out);
    }
  } else if (!node.fields.empty()) {
    for (std::size_t i = 0; i < node.fields.size(); ++i) {
      const Value* f = v != nullptr && i < v->fields.size() ? &v->fields[i].second : nullptr;
      cells(node.fields[i].second, f, out);
    }
  } else if (node.scalar) {
    out.push_back(v != nullptr ? csv_cell(scalar_text(*v)) : std::string());
  }
}

std::vector<std::string> CsvLayout::header() const {
  std::vector<std::string> out;
  columns(root_, "", out);
  return out;
}

std::vector<std::string> CsvLayout::row(const Value& v) const {
  std::vector<std::string> out;
  cells(root_, &v, out);
  return out;
}

}  // namespace fzm::logger
