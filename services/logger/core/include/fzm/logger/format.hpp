#pragma once
// Text forms of decoded samples: YAML-like (echo), JSON, and CSV columns.

#include <iosfwd>
#include <string>
#include <vector>

#include "fzm/config/json.hpp"
#include "fzm/logger/cdr.hpp"

namespace fzm::logger {

// Shortest text that reads back to the same value (floats: as float32 when
// the IDL type is float). Non-finite: inf, -inf, nan.
std::string scalar_text(const Value& v);

// YAML-like block, as `ros2 topic echo` prints: "name: value" per line,
// nested structs indented, sequences of scalars inline "[1, 2]", sequences
// of structs as "- " items. Strings are double-quoted.
void write_yaml(std::ostream& out, const Value& v, int indent = 0);

// Compact JSON. Non-finite floats are written as the strings "inf", "-inf",
// "nan" (JSON has no literal for them); enums as their enumerator's name.
void write_json(std::ostream& out, const Value& v);
/// A JSON string literal (common/config's, shared by every JSON writer).
using config::json_string;

// CSV: columns follow the IDL declaration order, nested members dotted
// ("pose.x_m"), sequence elements indexed ("ranges_m[3]"); a sequence gets
// as many columns as its longest instance in the export, shorter ones leave
// cells empty. Build the layout over every sample first, then write rows.
class CsvLayout {
 public:
  void add(const Value& v);
  std::vector<std::string> header() const;
  std::vector<std::string> row(const Value& v) const;

 private:
  struct Node {
    // Declared here, defaulted below: clang 14 with libstdc++ 12 cannot
    // decide whether a std::pair<std::string, Node> is default-constructible
    // while Node is still incomplete (the fuzz build, tests/fuzz).
    Node();
    std::vector<std::pair<std::string, Node>> fields;  // struct
    std::vector<Node> items;                           // sequence, longest seen
    bool sequence = false;
    bool scalar = false;
  };
  static void merge(Node& node, const Value& v);
  static void columns(const Node& node, const std::string& prefix, std::vector<std::string>& out);
  static void cells(const Node& node, const Value* v, std::vector<std::string>& out);
  Node root_;
};

// One CSV cell: quoted when it holds a comma, quote or newline.
std::string csv_cell(const std::string& s);

}  // namespace fzm::logger
