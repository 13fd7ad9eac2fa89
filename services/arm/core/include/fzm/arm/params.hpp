#pragma once
/// @file
/// fzm-arm's parameters: one struct, defaults in the struct, validated once at
/// load (config/arm.yaml; every field declared once in src/params.cpp, listed
/// by param_list() and in docs/arm.md).

#include <filesystem>
#include <string>
#include <vector>

#include "fzm/arm/controller.hpp"
#include "fzm/config/error.hpp"
#include "fzm/config/listing.hpp"

namespace fzm::arm {

/// How the two commands of one unit (nearest obstacle left, then right) are
/// combined. The chapter says "superimposed"; we read it as their sum,
/// clamped to the motor command's range [-1, 1] (docs/arm.md).
struct ArmParams {
  /// Controller file of each link's fuzzy unit, base outwards (absolute after load).
  std::vector<std::filesystem::path> controllers;
  /// Distal links' distances fed to proximal units (chapter §3.1). Off: a
  /// proximal unit is told "far" for every distal link, as if they saw nothing.
  bool propagation = true;
  /// A distal link's distance is passed on only while that link is "about to
  /// collide" (chapter §3.2): |d_k| <= propagation_range_m; farther, the
  /// proximal unit is told "far". 0: always passed on.
  double propagation_range_m = 0.0;
  /// The proximal units' rule form (docs/arm.md, "The two distal rule
  /// forms"): the files' one-input distal rules, or the chapter's
  /// conjunctive form built from each file's Table 1.
  DistalRules distal_rules = DistalRules::kOneInput;
  /// Used when an ArmTarget carries tolerance_rad <= 0.
  double arrival_tolerance_rad = 0.035;
  /// Simulated time without progress after which the arm is ARM_STUCK.
  double stuck_time_s = 4.0;
  /// Progress means the distance to the target fell by at least this much.
  double stuck_progress_rad = 0.01;
  /// Wall-clock deadline on ArmState/LinkProximity: past it, zero motion and ARM_STOPPED.
  double input_deadline_s = 1.0;
  /// JointCommand.valid_for_s: how long the simulator may hold a command.
  double command_validity_s = 0.2;
  /// Scale applied to the superposed command before clamping to [-1, 1].
  double output_gain = 1.0;

  /// Where the parameters came from (for messages).
  std::string source = "<defaults>";
};

/// Reads and validates a parameter file; controller paths relative to the
/// file's folder. Throws ParamError naming the file and field.
ArmParams load_params(const std::filesystem::path& file);
/// Parses YAML text; `file` names it in errors and anchors relative paths.
ArmParams parse_params(const std::string& text, const std::filesystem::path& file);
/// Throws ParamError naming the offending field.
void validate(const ArmParams& params);
/// Every field of the file: key, unit, range, default, meaning (docs/arm.md's
/// table and `fzm-arm --list-params`).
std::vector<config::ParamInfo> param_list();

/// The parameter file used when --params is not given: the installed
/// share/fuzzymotion/config/arm.yaml if present, else the source tree's.
std::filesystem::path default_params_file();

/// A parameter file that cannot be used: "file:line: field: problem".
class ParamError : public config::ConfigError {
 public:
  using ConfigError::ConfigError;
};

}  // namespace fzm::arm
