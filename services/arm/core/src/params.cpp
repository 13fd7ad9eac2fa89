#include "fzm/arm/params.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace fzm::arm {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const YAML::Node& node, const std::string& what) {
  std::string where = file.string();
  const YAML::Mark m = node.Mark();
  if (!m.is_null()) where += ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
  throw ParamError(where + ": " + what);
}

double number(const std::filesystem::path& file, const YAML::Node& node, const std::string& key) {
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    fail(file, node, key + ": expected a number, got '" + (node.IsScalar() ? node.Scalar() : "?") + "'");
  }
}

bool boolean(const std::filesystem::path& file, const YAML::Node& node, const std::string& key) {
  if (node.IsScalar() && (node.Scalar() == "true" || node.Scalar() == "false"))
    return node.Scalar() == "true";
  fail(file, node, key + ": expected true or false");
}

}  // namespace

void validate(const ArmParams& p) {
  const auto positive = [&](double v, const char* field) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw ParamError(p.source + ": " + field + ": must be a positive number, got " + std::to_string(v));
    }
  };
  if (p.controllers.empty()) throw ParamError(p.source + ": controllers: at least one link unit is needed");
  if (p.controllers.size() > 8) throw ParamError(p.source + ": controllers: at most 8 links (the IDL bound)");
  if (!std::isfinite(p.propagation_range_m) || p.propagation_range_m < 0.0) {
    throw ParamError(p.source + ": propagation_range_m: must be >= 0 (0: no limit)");
  }
  positive(p.arrival_tolerance_rad, "arrival_tolerance_rad");
  positive(p.stuck_time_s, "stuck_time_s");
  positive(p.stuck_progress_rad, "stuck_progress_rad");
  positive(p.input_deadline_s, "input_deadline_s");
  positive(p.command_validity_s, "command_validity_s");
  positive(p.output_gain, "output_gain");
}

ArmParams parse_params(const std::string& text, const std::filesystem::path& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ParamError(file.string() + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw ParamError(file.string() + ": expected a map of parameters");
  ArmParams p;
  p.source = file.string();
  const std::filesystem::path base = file.parent_path();
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    const YAML::Node& v = kv.second;
    if (key == "controllers") {
      if (!v.IsSequence()) fail(file, v, "controllers: expected a list of controller files, base outwards");
      for (const auto& e : v) {
        if (!e.IsScalar() || e.Scalar().empty()) fail(file, e, "controllers: expected a file name");
        std::filesystem::path path(e.Scalar());
        if (path.is_relative()) path = base / path;
        if (!std::filesystem::exists(path)) fail(file, e, "controllers: no such file " + path.string());
        p.controllers.push_back(path.lexically_normal());
      }
    } else if (key == "propagation") {
      p.propagation = boolean(file, v, key);
    } else if (key == "propagation_range_m") {
      p.propagation_range_m = number(file, v, key);
    } else if (key == "arrival_tolerance_rad") {
      p.arrival_tolerance_rad = number(file, v, key);
    } else if (key == "stuck_time_s") {
      p.stuck_time_s = number(file, v, key);
    } else if (key == "stuck_progress_rad") {
      p.stuck_progress_rad = number(file, v, key);
    } else if (key == "input_deadline_s") {
      p.input_deadline_s = number(file, v, key);
    } else if (key == "command_validity_s") {
      p.command_validity_s = number(file, v, key);
    } else if (key == "output_gain") {
      p.output_gain = number(file, v, key);
    } else {
      fail(file, kv.first, "unknown parameter '" + key + "'");
    }
  }
  validate(p);
  return p;
}

ArmParams load_params(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ParamError(file.string() + ": cannot read the parameter file");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ParamError(file.string() + ": read error");
  return parse_params(ss.str(), file);
}

std::filesystem::path default_params_file() {
  const std::filesystem::path installed = std::filesystem::path(FZM_ARM_INSTALLED_CONFIG);
  if (std::filesystem::exists(installed)) return installed;
  return std::filesystem::path(FZM_ARM_SOURCE_CONFIG);
}

}  // namespace fzm::arm
