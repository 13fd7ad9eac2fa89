#include "fzm/cli/expected.hpp"

#include "fzm/config/json.hpp"

#include <unistd.h>

#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace fzm::cli {

namespace fs = std::filesystem;

namespace {

bool is_hex16(const std::string& s) {
  if (s.size() != 16) return false;
  for (char c : s) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

}  // namespace

fs::path expected_file_for(const fs::path& scenario) {
  return scenario.parent_path() / (scenario.stem().string() + ".expected.json");
}

std::string scenario_display_path(const fs::path& scenario) {
  const fs::path p = scenario.lexically_normal();
  std::vector<fs::path> parts(p.begin(), p.end());
  for (std::size_t i = parts.size(); i-- > 0;) {
    if (parts[i] != "scenarios" || i + 1 == parts.size()) continue;
    fs::path out;
    for (std::size_t j = i; j < parts.size(); ++j) out /= parts[j];
    return out.generic_string();
  }
  return scenario.string();
}

std::string refresh_command(const std::string& scenario_display, int runs) {
  return "fzm run " + scenario_display + (runs > 1 ? " --repeat " + std::to_string(runs) : "") +
         " --write-expected";
}

std::string expected_to_json(const Expected& e) {
  std::ostringstream o;
  o << "{\n"
    << "  \"format\": " << config::json_string(kExpectedFormat) << ",\n"
    << "  \"scenario\": " << config::json_string(e.scenario) << ",\n"
    << "  \"end_reason\": " << config::json_string(e.end_reason) << ",\n"
    << "  \"steps\": " << e.steps << ",\n"
    << "  \"state_hash\": " << config::json_string(e.state_hash) << ",\n"
    << "  \"runs\": " << e.runs << ",\n"
    << "  \"refresh\": " << config::json_string(e.refresh) << "\n"
    << "}\n";
  return o.str();
}

Expected expected_from_json(const std::string& text, const std::string& file) {
  auto fail = [&](const std::string& why) -> ExpectedError { return ExpectedError(file + ": " + why); };
  YAML::Node n;
  try {
    n = YAML::Load(text);  // JSON is YAML; the project reads its JSON with yaml-cpp (sim/core summary.cpp)
  } catch (const YAML::Exception& e) {
    throw fail(std::string("not JSON: ") + e.what());
  }
  if (!n.IsMap()) throw fail("not a JSON object");
  static const std::set<std::string> kKnown = {"format",     "scenario", "end_reason", "steps",
                                               "state_hash", "runs",     "refresh"};
  for (const auto& kv : n) {
    const auto key = kv.first.as<std::string>();
    if (!kKnown.count(key)) throw fail("unknown field '" + key + "'");
  }
  auto need = [&](const char* key) {
    if (!n[key]) throw fail(std::string("missing field '") + key + "'");
    return n[key];
  };
  Expected e;
  try {
    const auto format = need("format").as<std::string>();
    if (format != kExpectedFormat)
      throw fail("format '" + format + "', this fzm reads '" + kExpectedFormat + "'");
    e.end_reason = need("end_reason").as<std::string>();
    e.steps = need("steps").as<std::uint64_t>();
    e.state_hash = need("state_hash").as<std::string>();
    if (!is_hex16(e.state_hash))
      throw fail("state_hash '" + e.state_hash + "' is not 16 lower-case hex digits");
    if (n["scenario"]) e.scenario = n["scenario"].as<std::string>();
    if (n["runs"]) e.runs = n["runs"].as<int>();
    if (n["refresh"]) e.refresh = n["refresh"].as<std::string>();
  } catch (const YAML::Exception& x) {
    throw fail(std::string("ill-typed field: ") + x.what());
  }
  return e;
}

Expected read_expected_file(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw ExpectedError(file.string() + ": cannot open (does not exist?)");
  std::stringstream s;
  s << in.rdbuf();
  return expected_from_json(s.str(), file.string());
}

void write_expected_file(const fs::path& file, const Expected& expected) {
  const fs::path tmp = file.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    out << expected_to_json(expected);
    if (!out.flush()) throw ExpectedError(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, file);
}

std::vector<Difference> compare(const Expected& e, const std::string& end_reason, std::uint64_t steps,
                                const std::string& state_hash) {
  std::vector<Difference> out;
  if (e.end_reason != end_reason) out.push_back({"end_reason", e.end_reason, end_reason});
  if (e.steps != steps) out.push_back({"steps", std::to_string(e.steps), std::to_string(steps)});
  if (e.state_hash != state_hash) out.push_back({"state_hash", e.state_hash, state_hash});
  return out;
}

std::string refresh_advice(const std::string& refresh) {
  return "If this change is intended, refresh it with:\n  " + refresh + "\n";
}

std::string mismatch_message(const std::string& file, int run, int runs,
                             const std::vector<Difference>& differences, const std::string& refresh) {
  std::ostringstream o;
  o << file << ": run " << run << " of " << runs << " differs from the recorded result:\n";
  std::size_t width = 0;
  for (const auto& d : differences) width = std::max(width, d.recorded.size());
  for (const auto& d : differences) {
    o << "  " << d.field << std::string(d.field.size() < 10 ? 10 - d.field.size() : 0, ' ') << "  recorded "
      << d.recorded << std::string(width - d.recorded.size(), ' ') << "  observed " << d.observed << "\n";
  }
  o << refresh_advice(refresh);
  return o.str();
}

std::string unreadable_message(const std::string& error, const std::string& refresh) {
  return error + "\nNo usable expected result for this scenario. To record the current one, run:\n  " +
         refresh + "\n";
}

}  // namespace fzm::cli
