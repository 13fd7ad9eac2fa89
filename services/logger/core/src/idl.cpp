#include "fzm/logger/idl.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <set>
#include <sstream>

namespace fzm::logger {

std::size_t primitive_size(Primitive p) {
  switch (p) {
    case Primitive::kBool:
    case Primitive::kOctet:
    case Primitive::kChar:
    case Primitive::kInt8:
    case Primitive::kUInt8:
      return 1;
    case Primitive::kInt16:
    case Primitive::kUInt16:
      return 2;
    case Primitive::kInt32:
    case Primitive::kUInt32:
    case Primitive::kFloat32:
      return 4;
    case Primitive::kInt64:
    case Primitive::kUInt64:
    case Primitive::kFloat64:
      return 8;
  }
  return 1;
}

const char* primitive_name(Primitive p) {
  switch (p) {
    case Primitive::kBool:
      return "boolean";
    case Primitive::kOctet:
      return "octet";
    case Primitive::kChar:
      return "char";
    case Primitive::kInt8:
      return "int8";
    case Primitive::kUInt8:
      return "uint8";
    case Primitive::kInt16:
      return "short";
    case Primitive::kUInt16:
      return "unsigned short";
    case Primitive::kInt32:
      return "long";
    case Primitive::kUInt32:
      return "unsigned long";
    case Primitive::kInt64:
      return "long long";
    case Primitive::kUInt64:
      return "unsigned long long";
    case Primitive::kFloat32:
      return "float";
    case Primitive::kFloat64:
      return "double";
  }
  return "?";
}

bool StructDef::keyed() const {
  return std::any_of(fields.begin(), fields.end(), [](const Field& f) { return f.key; });
}

namespace {

struct Token {
  enum class Kind { kIdent, kNumber, kString, kPunct, kEnd };
  Kind kind = Kind::kEnd;
  std::string text;
  int line = 0;
};

std::vector<Token> tokenize(std::string_view text, std::string_view file) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  const auto fail = [&](const std::string& what) {
    throw IdlError(std::string(file) + ".idl:" + std::to_string(line) + ": " + what);
  };
  bool line_start = true;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
      line_start = true;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (c == '#' && line_start) {  // preprocessor directive: skipped to end of line
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    line_start = false;
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
      const auto end = text.find("*/", i + 2);
      if (end == std::string_view::npos) fail("unterminated comment");
      line += static_cast<int>(std::count(text.begin() + static_cast<std::ptrdiff_t>(i),
                                          text.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
      i = end + 2;
      continue;
    }
    Token t;
    t.line = line;
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const auto start = i;
      while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_')) ++i;
      t.kind = Token::Kind::kIdent;
      t.text = std::string(text.substr(start, i - start));
    } else if (std::isdigit(static_cast<unsigned char>(c))) {
      const auto start = i;
      while (i < text.size() && std::isalnum(static_cast<unsigned char>(text[i]))) ++i;
      t.kind = Token::Kind::kNumber;
      t.text = std::string(text.substr(start, i - start));
    } else if (c == '"') {
      const auto end = text.find('"', i + 1);
      if (end == std::string_view::npos) fail("unterminated string literal");
      t.kind = Token::Kind::kString;
      t.text = std::string(text.substr(i + 1, end - i - 1));
      i = end + 1;
    } else if (c == ':' && i + 1 < text.size() && text[i + 1] == ':') {
      t.kind = Token::Kind::kPunct;
      t.text = "::";
      i += 2;
    } else if (std::string_view("{};<>,:@()[]=-").find(c) != std::string_view::npos) {
      t.kind = Token::Kind::kPunct;
      t.text = std::string(1, c);
      ++i;
    } else {
      fail(std::string("unexpected character '") + c + "'");
    }
    out.push_back(std::move(t));
  }
  Token end;
  end.line = line;
  out.push_back(end);
  return out;
}

}  // namespace

class IdlParser {
 public:
  IdlParser(TypeRegistry& registry, std::string_view text, std::string_view file)
      : registry_(registry), file_(file), tokens_(tokenize(text, file)) {}

  void parse() {
    while (!at_end()) definition();
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw IdlError(file_ + ".idl:" + std::to_string(peek().line) + ": " + what);
  }
  const Token& peek(std::size_t ahead = 0) const {
    return tokens_[std::min(pos_ + ahead, tokens_.size() - 1)];
  }
  bool at_end() const { return peek().kind == Token::Kind::kEnd; }
  Token next() {
    Token t = peek();
    if (pos_ < tokens_.size() - 1) ++pos_;
    return t;
  }
  bool is(std::string_view text) const {
    return peek().kind != Token::Kind::kEnd && peek().kind != Token::Kind::kString && peek().text == text;
  }
  bool accept(std::string_view text) {
    if (!is(text)) return false;
    next();
    return true;
  }
  void expect(std::string_view text) {
    if (!accept(text)) fail("expected '" + std::string(text) + "', found '" + peek().text + "'");
  }
  std::string identifier() {
    if (peek().kind != Token::Kind::kIdent) fail("expected an identifier, found '" + peek().text + "'");
    return next().text;
  }
  std::uint32_t number() {
    if (peek().kind != Token::Kind::kNumber) fail("expected a number, found '" + peek().text + "'");
    const auto t = next();
    std::uint32_t v = 0;
    const auto* end = t.text.data() + t.text.size();
    auto [ptr, ec] = std::from_chars(t.text.data(), end, v);
    if (ec != std::errc{} || ptr != end) fail("bad number '" + t.text + "'");
    return v;
  }

  std::string scoped(const std::string& name) const {
    std::string out;
    for (const auto& m : scope_) out += m + "::";
    return out + name;
  }

  // Annotations before a member or declaration: returns true if @key seen.
  bool annotations() {
    bool key = false;
    while (accept("@")) {
      const auto name = identifier();
      bool value = true;
      if (accept("(")) {
        int depth = 1;
        std::string inside;
        while (depth > 0) {
          if (at_end()) fail("unterminated annotation @" + name);
          const auto t = next();
          if (t.text == "(") ++depth;
          if (t.text == ")") --depth;
          if (depth > 0) inside += t.text;
        }
        if (inside == "FALSE" || inside == "false") value = false;
      }
      if (name == "key") key = value;
    }
    return key;
  }

  void definition() {
    annotations();
    if (accept("module")) {
      scope_.push_back(identifier());
      expect("{");
      while (!is("}")) {
        if (at_end()) fail("unterminated module " + scope_.back());
        definition();
      }
      expect("}");
      accept(";");
      scope_.pop_back();
    } else if (accept("struct")) {
      struct_definition();
    } else if (accept("enum")) {
      enum_definition();
    } else if (accept(";")) {
      // stray semicolon
    } else {
      fail("unsupported declaration '" + peek().text + "' (supported: module, struct, enum)");
    }
  }

  void struct_definition() {
    StructDef def;
    def.name = scoped(identifier());
    def.file = file_;
    if (accept(";")) return;  // forward declaration
    if (is(":")) fail("struct inheritance is not supported");
    expect("{");
    while (!accept("}")) {
      if (at_end()) fail("unterminated struct " + def.name);
      const bool key = annotations();
      TypeRef type = type_spec();
      do {
        Field f;
        f.name = identifier();
        f.type = type;
        f.key = key;
        if (is("[")) fail("arrays are not supported (member " + f.name + ")");
        if (std::any_of(def.fields.begin(), def.fields.end(),
                        [&](const Field& o) { return o.name == f.name; })) {
          fail("duplicate member " + f.name + " in " + def.name);
        }
        def.fields.push_back(std::move(f));
      } while (accept(","));
      expect(";");
    }
    expect(";");
    if (registry_.structs_.count(def.name) != 0 || registry_.enums_.count(def.name) != 0) {
      fail("redefinition of " + def.name);
    }
    registry_.struct_order_.push_back(def.name);
    registry_.structs_.emplace(def.name, std::move(def));
  }

  void enum_definition() {
    EnumDef def;
    def.name = scoped(identifier());
    def.file = file_;
    expect("{");
    while (!accept("}")) {
      if (at_end()) fail("unterminated enum " + def.name);
      annotations();
      def.enumerators.push_back(identifier());
      if (accept("=")) fail("explicit enumerator values are not supported");
      if (!accept(",")) {
        expect("}");
        break;
      }
    }
    expect(";");
    if (def.enumerators.empty()) fail("empty enum " + def.name);
    registry_.enums_.emplace(def.name, std::move(def));
  }

  TypeRef primitive(Primitive p) {
    TypeRef t;
    t.kind = TypeRef::Kind::kPrimitive;
    t.primitive = p;
    return t;
  }

  TypeRef type_spec() {
    if (accept("unsigned")) {
      if (accept("short")) return primitive(Primitive::kUInt16);
      if (accept("long"))
        return accept("long") ? primitive(Primitive::kUInt64) : primitive(Primitive::kUInt32);
      fail("expected 'short' or 'long' after 'unsigned'");
    }
    if (accept("long")) {
      if (accept("long")) return primitive(Primitive::kInt64);
      if (is("double")) fail("long double is not supported");
      return primitive(Primitive::kInt32);
    }
    static const std::map<std::string, Primitive, std::less<>> kSimple{
        {"short", Primitive::kInt16},   {"double", Primitive::kFloat64}, {"float", Primitive::kFloat32},
        {"boolean", Primitive::kBool},  {"octet", Primitive::kOctet},    {"char", Primitive::kChar},
        {"int8", Primitive::kInt8},     {"uint8", Primitive::kUInt8},    {"int16", Primitive::kInt16},
        {"uint16", Primitive::kUInt16}, {"int32", Primitive::kInt32},    {"uint32", Primitive::kUInt32},
        {"int64", Primitive::kInt64},   {"uint64", Primitive::kUInt64},
    };
    if (peek().kind == Token::Kind::kIdent) {
      if (auto it = kSimple.find(peek().text); it != kSimple.end()) {
        next();
        return primitive(it->second);
      }
    }
    if (accept("string")) {
      TypeRef t;
      t.kind = TypeRef::Kind::kString;
      if (accept("<")) {
        t.bound = number();
        expect(">");
      }
      return t;
    }
    if (is("wstring") || is("wchar") || is("any") || is("fixed") || is("map")) {
      fail("type '" + peek().text + "' is not supported");
    }
    if (accept("sequence")) {
      expect("<");
      TypeRef t;
      t.kind = TypeRef::Kind::kSequence;
      t.element = std::make_shared<const TypeRef>(type_spec());
      if (accept(",")) t.bound = number();
      expect(">");
      return t;
    }
    return named_type();
  }

  TypeRef named_type() {
    std::string name;
    bool absolute = accept("::");
    name = identifier();
    while (accept("::")) name += "::" + identifier();
    // Resolve from the innermost scope outwards (IDL's name lookup).
    std::vector<std::string> candidates;
    if (!absolute) {
      for (std::size_t n = scope_.size(); n > 0; --n) {
        std::string prefix;
        for (std::size_t i = 0; i < n; ++i) prefix += scope_[i] + "::";
        candidates.push_back(prefix + name);
      }
    }
    candidates.push_back(name);
    for (const auto& c : candidates) {
      TypeRef t;
      t.name = c;
      if (registry_.structs_.count(c) != 0) {
        t.kind = TypeRef::Kind::kStruct;
        return t;
      }
      if (registry_.enums_.count(c) != 0) {
        t.kind = TypeRef::Kind::kEnum;
        return t;
      }
    }
    fail("unknown type '" + name + "' (types must be declared before use)");
  }

  TypeRegistry& registry_;
  std::string file_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  std::vector<std::string> scope_;
};

void TypeRegistry::parse(std::string_view text, std::string_view file) {
  IdlParser(*this, text, file).parse();
}

const StructDef* TypeRegistry::find_struct(std::string_view name) const {
  auto it = structs_.find(name);
  return it == structs_.end() ? nullptr : &it->second;
}

const EnumDef* TypeRegistry::find_enum(std::string_view name) const {
  auto it = enums_.find(name);
  return it == enums_.end() ? nullptr : &it->second;
}

namespace {

std::vector<std::string> includes_of(const IdlFile& file) {
  std::vector<std::string> out;
  std::istringstream in(file.text);
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line.compare(first, 8, "#include") != 0) continue;
    const auto open = line.find_first_of("\"<", first + 8);
    const auto close = line.find_first_of("\">", open + 1);
    if (open == std::string::npos || close == std::string::npos) continue;
    auto name = line.substr(open + 1, close - open - 1);
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".idl") == 0) name.resize(name.size() - 4);
    out.push_back(name);
  }
  return out;
}

std::string without_includes(const std::string& text) {
  std::istringstream in(text);
  std::ostringstream out;
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line.compare(first, 8, "#include") == 0) continue;
    out << line << '\n';
  }
  return out.str();
}

const IdlFile& find_file(const std::vector<IdlFile>& files, std::string_view name) {
  for (const auto& f : files) {
    if (f.name == name) return f;
  }
  throw IdlError("IDL file '" + std::string(name) + ".idl' is not in the schema set");
}

void collect(const std::vector<IdlFile>& files, std::string_view name, std::vector<std::string>& order,
             std::set<std::string, std::less<>>& visiting) {
  if (std::find(order.begin(), order.end(), name) != order.end()) return;
  if (!visiting.insert(std::string(name)).second) {
    throw IdlError("circular #include involving " + std::string(name) + ".idl");
  }
  const auto& file = find_file(files, name);
  for (const auto& inc : includes_of(file)) collect(files, inc, order, visiting);
  order.emplace_back(name);
}

}  // namespace

std::string self_contained_idl(const std::vector<IdlFile>& files, std::string_view file) {
  std::vector<std::string> order;
  std::set<std::string, std::less<>> visiting;
  collect(files, file, order, visiting);
  std::string out;
  for (const auto& name : order) {
    out += "// ---- " + name + ".idl\n";
    out += without_includes(find_file(files, name).text);
  }
  return out;
}

TypeRegistry parse_all(const std::vector<IdlFile>& files) {
  TypeRegistry registry;
  for (const auto& f : files) registry.parse(f.text, f.name);
  return registry;
}

}  // namespace fzm::logger
