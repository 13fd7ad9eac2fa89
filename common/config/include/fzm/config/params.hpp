#pragma once
/// @file
/// Parameters declared once. A parameter file's struct is described by a
/// ParamTable: each field's YAML key, the member it fills, its unit, its
/// range, its meaning; the default is the struct's own. From that one
/// declaration come
///   - reading (unknown and duplicate keys refused, every value converted
///     and range-checked where it stands in the file),
///   - validation of a struct built in code (the same ranges),
///   - cross-field checks, reported at the field's line,
///   - the `--list-params` listing and the docs' Markdown tables.
///
///   config::ParamTable<Params> t;
///   t.param("max_speed_mps", &Params::max_speed_mps).unit("m/s").positive().doc("...");
///   t.param("stuck.window_s", &Params::stuck, &StuckParams::window_s).unit("s").positive();
///   t.param("commit.sector_deg", &Params::commit, &CommitParams::sector_rad)
///       .unit("deg").stored_as(deg2rad, rad2deg).range_open_closed(0, 360);
///   t.choice<Side>("side", {{"left", Side::kLeft}, {"right", Side::kRight}}, &Params::side);
///   t.check("a_m", [](const Params& p) { return p.a_m < p.b_m ? "" : "must be below b_m"; });
///
/// A dotted key is a field of a nested mapping ("stuck.window_s" is
/// `stuck: {window_s: ...}`); the sections follow from the keys. Errors are
/// config::ConfigError, or the loader's own type derived from it (`Error`).

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "fzm/config/error.hpp"
#include "fzm/config/listing.hpp"
#include "fzm/config/yaml.hpp"

namespace fzm::config {

/// A closed, open or half-open interval; either end may be absent.
struct Bounds {
  std::optional<double> lo, hi;
  bool lo_open = false, hi_open = false;
  bool empty() const { return !lo && !hi; }
  /// `v` (in the member's units) against the ends mapped by `to_member`.
  bool contains(double v, double (*to_member)(double)) const;
  /// "> 0", ">= 0", "<= 60", "(0, 360]"; "" when unbounded.
  std::string text() const;
};

/// The physical limit of a parameter in `unit` (file units): a parameter
/// declared with one of these units and no end of its own in a direction
/// is kept within +-limit, so a typo such as 6e6 for 6 is refused where it
/// stands ("m": 10 km, "m/s": 100, "s": one day, "deg": a turn, "rad": 6.3); nullopt
/// for other units. The listings and the docs' tables show the ends.
std::optional<double> unit_limit(std::string_view unit);

/// The shortest text that reads back as `v` ("0.05", "180", "1e-06").
std::string format_number(double v);
/// `v` to 6 significant digits, for listings (0.5 rad shown as 28.6479 deg).
std::string format_shown(double v);

/// A name a choice parameter accepts; aliases are accepted but not listed.
template <class E>
struct Choice {
  std::string name;
  E value;
  bool alias = false;
};

namespace detail {
template <class Obj>
Obj& follow(Obj& obj) {
  return obj;
}
template <class Obj, class C, class V, class... Rest>
auto& follow(Obj& obj, V C::*member, Rest... rest) {
  return follow(obj.*member, rest...);
}
template <class T, class... M>
using member_t = std::remove_cvref_t<decltype(follow(std::declval<T&>(), std::declval<M>()...))>;
template <class V>
inline constexpr bool kAlwaysFalse = false;
inline double identity(double v) {
  return v;
}
}  // namespace detail

namespace detail {
// "" when `path` exists; else why not, without throwing (a name too long
// for the file system made std::filesystem::exists throw out of the
// loader: found by tests/fuzz/fuzz_arm_params).
inline std::string missing_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return "";
  if (ec && ec != std::errc::no_such_file_or_directory)
    return "cannot look for " + path.string() + ": " + ec.message();
  return "no such file " + path.string();
}
}  // namespace detail

template <class T, class Error = ConfigError>
class ParamTable {
 public:
  /// How one field is read, checked and shown (the builder of param()).
  class Param {
   public:
    /// The unit as written in the file; a unit with a physical limit
    /// (unit_limit) bounds the ends no range call sets, before or after.
    Param& unit(std::string u) {
      unit_ = std::move(u);
      if (const auto limit = unit_limit(unit_)) {
        limit_ = *limit;
        // (Not an end that would contradict one given already.)
        if (!bounds_.lo && !(bounds_.hi && *bounds_.hi <= -*limit)) bounds_.lo = -*limit;
        if (!bounds_.hi && !(bounds_.lo && *bounds_.lo >= *limit)) bounds_.hi = *limit;
      }
      return *this;
    }
    Param& doc(std::string d) {
      doc_ = std::move(d);
      return *this;
    }
    /// The file's value v is stored as to_member(v) (e.g. degrees as radians);
    /// ranges are in the file's units, defaults are shown through from_member.
    Param& stored_as(double (*to_member)(double), double (*from_member)(double)) {
      to_member_ = to_member;
      from_member_ = from_member;
      return *this;
    }
    Param& positive() { return above(0.0); }
    Param& non_negative() { return at_least(0.0); }
    Param& above(double lo) { return lower(lo, true); }
    Param& at_least(double lo) { return lower(lo, false); }
    Param& below(double hi) { return upper(hi, true); }
    Param& at_most(double hi) { return upper(hi, false); }
    /// [lo, hi]
    Param& range(double lo, double hi) { return at_least(lo).at_most(hi); }
    /// The file may not leave it out ("missing").
    Param& required() {
      required_ = true;
      return *this;
    }
    /// A file that must exist when read ("no such file ...").
    Param& must_exist() {
      must_exist_ = true;
      return *this;
    }
    /// An optional number: this word (e.g. "auto") leaves it unset.
    Param& unset_word(std::string word) {
      unset_word_ = std::move(word);
      return *this;
    }

   private:
    friend class ParamTable;
    Param& lower(double lo, bool open) {
      bounds_.lo = lo;
      bounds_.lo_open = open;
      // A lower end at or above the unit's upper limit is meant alone.
      if (limit_ && bounds_.hi == *limit_ && lo >= *limit_) bounds_.hi.reset();
      return *this;
    }
    Param& upper(double hi, bool open) {
      bounds_.hi = hi;
      bounds_.hi_open = open;
      if (limit_ && bounds_.lo == -*limit_ && hi <= -*limit_) bounds_.lo.reset();
      return *this;
    }
    std::string range_reason() const {
      return std::string("must be ") + (bounds_.lo && bounds_.hi ? "in " : "") + bounds_.text();
    }
    double shown(double member) const { return from_member_ ? from_member_(member) : member; }
    double stored(double file) const { return to_member_ ? to_member_(file) : file; }
    // "" when `member` is in range.
    std::string check_number(double member) const {
      if (!std::isfinite(member)) return "must be finite";
      if (!bounds_.contains(member, to_member_ ? to_member_ : &detail::identity)) return range_reason();
      return "";
    }

    std::string key_, unit_, doc_, unset_word_, choices_;
    Bounds bounds_;
    std::optional<double> limit_;  // unit_limit(unit_)
    bool required_ = false;
    bool must_exist_ = false;
    double (*to_member_)(double) = nullptr;
    double (*from_member_)(double) = nullptr;
    std::function<void(const Param&, T&, const YAML::Node&, const Reader&, const std::filesystem::path&)>
        read_;
    std::function<std::string(const Param&, const T&)> check_;  // "" when valid
    std::function<std::string(const Param&, const T&)> show_;   // the value as a file would write it
  };

  /// A field of a supported type: a number (floating point or integer), bool,
  /// std::string, std::filesystem::path (resolved against the file's
  /// folder), std::optional<double>, std::vector<std::filesystem::path>.
  /// `members` is the chain of members from T to the field.
  template <class... M>
  Param& param(std::string key, M... members) {
    using V = detail::member_t<T, M...>;
    Param& p = add(std::move(key));
    auto get = [=](T& t) -> V& { return detail::follow(t, members...); };
    auto cget = [=](const T& t) -> const V& { return detail::follow(t, members...); };
    if constexpr (std::is_floating_point_v<V> || (std::is_integral_v<V> && !std::is_same_v<V, bool>)) {
      p.read_ = [get](const Param& self, T& t, const YAML::Node& n, const Reader& r,
                      const std::filesystem::path&) {
        double v = 0.0;
        if constexpr (std::is_floating_point_v<V>) {
          v = self.stored(r.number(n, self.key_));
        } else {
          const std::int64_t i = r.integer(n, self.key_);
          if (std::is_unsigned_v<V> && i < 0) r.fail(n, self.key_, "must be >= 0");
          if constexpr (sizeof(V) < sizeof(std::int64_t)) {
            if (i > static_cast<std::int64_t>(std::numeric_limits<V>::max()) ||
                i < static_cast<std::int64_t>(std::numeric_limits<V>::min())) {
              r.fail(n, self.key_, "integer out of range");
            }
          }
          v = static_cast<double>(i);
        }
        if (const std::string why = self.check_number(v); !why.empty()) r.fail(n, self.key_, why);
        get(t) = static_cast<V>(v);
      };
      p.check_ = [cget](const Param& self, const T& t) {
        return self.check_number(static_cast<double>(cget(t)));
      };
      p.show_ = [cget](const Param& self, const T& t) {
        return format_shown(self.shown(static_cast<double>(cget(t))));
      };
    } else if constexpr (std::is_same_v<V, std::optional<double>>) {
      p.read_ = [get](const Param& self, T& t, const YAML::Node& n, const Reader& r,
                      const std::filesystem::path&) {
        if (!self.unset_word_.empty() && n.IsScalar() && n.Scalar() == self.unset_word_) {
          get(t).reset();
          return;
        }
        const double v = self.stored(r.number(n, self.key_));
        if (const std::string why = self.check_number(v); !why.empty()) r.fail(n, self.key_, why);
        get(t) = v;
      };
      p.check_ = [cget](const Param& self, const T& t) {
        return cget(t) ? self.check_number(*cget(t)) : std::string();
      };
      p.show_ = [cget](const Param& self, const T& t) {
        return cget(t) ? format_shown(self.shown(*cget(t))) : self.unset_word_;
      };
    } else if constexpr (std::is_same_v<V, bool>) {
      p.read_ = [get](const Param& self, T& t, const YAML::Node& n, const Reader& r,
                      const std::filesystem::path&) { get(t) = r.boolean(n, self.key_); };
      p.show_ = [cget](const Param&, const T& t) { return std::string(cget(t) ? "true" : "false"); };
      p.choices_ = "true, false";
    } else if constexpr (std::is_same_v<V, std::string>) {
      p.read_ = [get](const Param& self, T& t, const YAML::Node& n, const Reader& r,
                      const std::filesystem::path&) { get(t) = r.text(n, self.key_); };
      p.show_ = [cget](const Param&, const T& t) { return cget(t); };
    } else if constexpr (std::is_same_v<V, std::filesystem::path>) {
      p.read_ = [get](const Param& self, T& t, const YAML::Node& n, const Reader& r,
                      const std::filesystem::path& base) {
        const std::filesystem::path path = resolve(base, r.text(n, self.key_));
        if (self.must_exist_)
          if (const std::string why = detail::missing_file(path); !why.empty()) r.fail(n, self.key_, why);
        get(t) = path;
      };
      p.show_ = [cget](const Param&, const T& t) { return cget(t).string(); };
    } else if constexpr (std::is_same_v<V, std::vector<std::filesystem::path>>) {
      p.read_ = [get](const Param& self, T& t, const YAML::Node& n, const Reader& r,
                      const std::filesystem::path& base) {
        if (!n.IsSequence()) r.fail(n, self.key_, "expected a list of file names");
        std::vector<std::filesystem::path> out;
        for (std::size_t i = 0; i < n.size(); ++i) {
          const std::string field = item(self.key_, i);
          const std::filesystem::path path = resolve(base, r.non_empty_text(n[i], field));
          if (self.must_exist_)
            if (const std::string why = detail::missing_file(path); !why.empty()) r.fail(n[i], field, why);
          out.push_back(path);
        }
        get(t) = std::move(out);
      };
      p.show_ = [cget](const Param&, const T& t) {
        std::string s;
        for (const auto& f : cget(t)) s += (s.empty() ? "" : ", ") + f.string();
        return s;
      };
    } else {
      static_assert(detail::kAlwaysFalse<V>, "ParamTable::param: unsupported member type (use choice())");
    }
    return p;
  }

  /// A field whose file value is one of some names (an enum, a side, a
  /// boolean spelt several ways): "expected a, b or c" otherwise.
  template <class E, class... M>
  Param& choice(std::string key, std::vector<Choice<E>> choices, M... members) {
    using V = detail::member_t<T, M...>;
    static_assert(std::is_same_v<V, E>, "ParamTable::choice: the choices' type must be the member's");
    Param& p = add(std::move(key));
    std::vector<std::string> names;
    for (const auto& c : choices)
      if (!c.alias) names.push_back(c.name);
    std::string listed;
    for (std::size_t i = 0; i < names.size(); ++i)
      listed += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
    std::string commas;
    for (const auto& n : names) commas += (commas.empty() ? "" : ", ") + n;
    p.choices_ = commas;
    auto get = [=](T& t) -> V& { return detail::follow(t, members...); };
    auto cget = [=](const T& t) -> const V& { return detail::follow(t, members...); };
    p.read_ = [get, choices, listed](const Param& self, T& t, const YAML::Node& n, const Reader& r,
                                     const std::filesystem::path&) {
      const std::string s = r.text(n, self.key_);
      for (const auto& c : choices) {
        if (c.name == s) {
          get(t) = c.value;
          return;
        }
      }
      r.fail(n, self.key_, "expected " + listed);
    };
    p.check_ = [cget, choices, listed](const Param&, const T& t) {
      for (const auto& c : choices)
        if (c.value == cget(t)) return std::string();
      return "must be " + listed;
    };
    p.show_ = [cget, choices](const Param&, const T& t) {
      for (const auto& c : choices)
        if (c.value == cget(t)) return c.name;
      return std::string("?");
    };
    return p;
  }

  /// A rule across fields: `rule` returns "" when the struct is fine, else
  /// the reason, reported against `field` (at its line when read from a file).
  ParamTable& check(std::string field, std::function<std::string(const T&)> rule) {
    checks_.push_back({std::move(field), std::move(rule)});
    return *this;
  }

  /// Reads `root` (the parsed file `file`) into `out`, over the values it
  /// already has (the defaults); relative paths resolve from `base_dir`.
  /// Throws Error.
  void read(const YAML::Node& root, const std::string& file, const std::filesystem::path& base_dir,
            T& out) const {
    rethrow([&] {
      const Reader r(file);
      if (!root.IsMap()) r.fail(root, "", "expected a mapping at the top level");
      std::map<std::string, YAML::Node> seen;
      walk(r, root, "", base_dir, out, seen);
      for (const auto& p : params_) {
        if (p->required_ && !seen.count(p->key_)) r.fail(enclosing(seen, p->key_), p->key_, "missing");
      }
      for (const auto& c : checks_) {
        if (const std::string why = c.rule(out); !why.empty()) {
          const auto it = seen.find(c.field);
          r.fail(it != seen.end() ? it->second : enclosing(seen, c.field), c.field, why);
        }
      }
    });
  }

  /// Parses `text` as the file `file` and reads it over `out`. Throws Error.
  void read_text(std::string_view text, const std::string& file, const std::filesystem::path& base_dir,
                 T& out) const {
    YAML::Node root;
    rethrow([&] { root = parse(text, file); });
    read(root, file, base_dir, out);
  }

  /// Checks a struct built in code with the same ranges and rules; errors
  /// name `file` (the struct's source) and the field, with no line.
  void validate(const T& p, const std::string& file) const {
    for (const auto& f : params_) {
      if (!f->check_) continue;
      if (const std::string why = f->check_(*f, p); !why.empty()) throw Error(file, 0, f->key_, why);
    }
    for (const auto& c : checks_) {
      if (const std::string why = c.rule(p); !why.empty()) throw Error(file, 0, c.field, why);
    }
  }

  /// One row per parameter, defaults taken from `defaults`.
  std::vector<ParamInfo> list(const T& defaults = T{}) const {
    std::vector<ParamInfo> rows;
    for (const auto& p : params_) {
      std::string range = p->bounds_.text();
      if (!p->choices_.empty()) range = "one of: " + p->choices_;
      if (!p->unset_word_.empty()) range = range.empty() ? p->unset_word_ : range + ", or " + p->unset_word_;
      std::string fallback = p->show_(*p, defaults);
      if (p->required_) fallback = "required";
      rows.push_back({p->key_, p->unit_, range, fallback, p->doc_});
    }
    return rows;
  }

 private:
  struct Rule {
    std::string field;
    std::function<std::string(const T&)> rule;
  };

  Param& add(std::string key) {
    params_.push_back(std::make_unique<Param>());
    params_.back()->key_ = std::move(key);
    return *params_.back();
  }

  template <class F>
  static void rethrow(F&& f) {
    if constexpr (std::is_same_v<Error, ConfigError>) {
      f();
    } else {
      try {
        f();
      } catch (const Error&) {
        throw;
      } catch (const ConfigError& e) {
        throw Error(e.file(), e.line(), e.field(), e.problem());
      }
    }
  }

  const Param* find(const std::string& key) const {
    for (const auto& p : params_)
      if (p->key_ == key) return p.get();
    return nullptr;
  }

  // The names directly under `prefix` ("" is the top).
  std::vector<std::string> children(const std::string& prefix) const {
    std::vector<std::string> out;
    const std::string head = prefix.empty() ? "" : prefix + ".";
    for (const auto& p : params_) {
      if (p->key_.compare(0, head.size(), head) != 0) continue;
      const std::string rest = p->key_.substr(head.size());
      const std::string name = rest.substr(0, rest.find('.'));
      if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
    }
    return out;
  }

  void walk(const Reader& r, const YAML::Node& map, const std::string& prefix,
            const std::filesystem::path& base, T& out, std::map<std::string, YAML::Node>& seen) const {
    r.check_keys(map, prefix, children(prefix));
    for (const auto& kv : map) {
      const std::string key = join(prefix, kv.first.Scalar());
      seen[key] = kv.second;
      if (const Param* p = find(key)) {
        p->read_(*p, out, kv.second, r, base);
      } else {
        walk(r, kv.second, key, base, out, seen);
      }
    }
  }

  // The innermost section of `key` present in the file (an invalid node: none).
  static YAML::Node enclosing(const std::map<std::string, YAML::Node>& seen, std::string key) {
    for (auto dot = key.rfind('.'); dot != std::string::npos; dot = key.rfind('.')) {
      key.resize(dot);
      if (const auto it = seen.find(key); it != seen.end()) return it->second;
    }
    return YAML::Node(YAML::NodeType::Undefined);
  }

  std::vector<std::unique_ptr<Param>> params_;
  std::vector<Rule> checks_;
};

/// What every service's parameter file offers, over one ParamTable built
/// once by `Make` (the table's declaration is the only code a params.cpp
/// writes): the listing, parsing, loading and validation. T has a `source`
/// (the file it came from).
///
///   using File = config::ParamFile<NavigatorParams, ParamError, make_table>;
///   NavigatorParams load_params(const fs::path& p) { return File::load(p); }
template <class T, class Error, ParamTable<T, Error> (*Make)()>
struct ParamFile {
  static const ParamTable<T, Error>& table() {
    static const ParamTable<T, Error> kTable = Make();
    return kTable;
  }
  static std::vector<ParamInfo> list() { return table().list(); }
  /// `text` as the file `file` over T's defaults; T::source = `file`;
  /// relative paths from `base_dir`. Throws Error.
  static T parse(std::string_view text, const std::string& file, const std::filesystem::path& base_dir) {
    T p;
    p.source = file;
    table().read_text(text, file, base_dir, p);
    return p;
  }
  /// The file at `path`, relative paths from its folder. Throws Error.
  static T load(const std::filesystem::path& path) {
    const std::string text = read_text_as<Error>(path);
    return parse(text, path.string(), path.parent_path());
  }
  /// A struct built in code, checked as a file would be; errors name `file`.
  static void validate(const T& p, const std::string& file) { table().validate(p, file); }
};

}  // namespace fzm::config
