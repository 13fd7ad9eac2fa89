// The parameter file (config/arm.yaml), declared once: the table below gives
// the reading (unknown keys refused), the ranges, --list-params and the
// table in docs/arm.md. Every error names the file, the line and the field.
#include "fzm/arm/params.hpp"

#include "fzm/config/params.hpp"

namespace fzm::arm {
namespace {

using Table = config::ParamTable<ArmParams, ParamError>;

Table make_table() {
  Table t;
  t.param("controllers", &ArmParams::controllers)
      .must_exist()
      .doc("controller file of each link's fuzzy unit, base outwards, relative to the parameter file");
  t.param("propagation", &ArmParams::propagation).doc("distal links' distances fed to proximal units (§3.1)");
  t.param("propagation_range_m", &ArmParams::propagation_range_m)
      .unit("m")
      .non_negative()
      .doc("pass a distal distance on only while |d_k| <= this (§3.2); 0: always");
  t.choice<DistalRules>("distal_rules",
                        {{"one_input", DistalRules::kOneInput},
                         {"conjunctive", DistalRules::kConjunctive},
                         {"conjunctive_as_own", DistalRules::kConjunctiveAsOwn}},
                        &ArmParams::distal_rules)
      .doc(
          "proximal units' rule form: the files' one-input distal rules, or the chapter's conjunctive "
          "form built from each file's rules (docs/arm.md, \"The two distal rule forms\")");
  t.param("arrival_tolerance_rad", &ArmParams::arrival_tolerance_rad)
      .unit("rad")
      .positive()
      .doc("when a target's tolerance_rad is <= 0");
  t.param("stuck_time_s", &ArmParams::stuck_time_s)
      .unit("s")
      .positive()
      .doc("simulated time without progress → `ARM_STUCK`");
  t.param("stuck_progress_rad", &ArmParams::stuck_progress_rad)
      .unit("rad")
      .positive()
      .doc("progress = the distance to the target falling by this much");
  t.param("input_deadline_s", &ArmParams::input_deadline_s)
      .unit("s")
      .positive()
      .doc("wall-clock deadline on state/proximity: past it, zero motion and `ARM_STOPPED`");
  t.param("command_validity_s", &ArmParams::command_validity_s)
      .unit("s")
      .positive()
      .doc("`JointCommand.valid_for_s`: how long the simulator may hold a command");
  t.param("output_gain", &ArmParams::output_gain)
      .positive()
      .at_most(100)
      .doc("scale of the superposed command before the clamp to [-1, 1]");
  t.check("controllers",
          [](const ArmParams& p) { return p.controllers.empty() ? "at least one link unit is needed" : ""; });
  t.check("controllers", [](const ArmParams& p) {
    return p.controllers.size() > 8 ? "at most 8 links (the IDL bound)" : "";
  });
  return t;
}

using File = config::ParamFile<ArmParams, ParamError, make_table>;

}  // namespace

std::vector<config::ParamInfo> param_list() {
  return File::list();
}

void validate(const ArmParams& p) {
  File::validate(p, p.source);
}

ArmParams parse_params(const std::string& text, const std::filesystem::path& file) {
  return File::parse(text, file.string(), file.parent_path());
}

ArmParams load_params(const std::filesystem::path& file) {
  return File::load(file);
}

std::filesystem::path default_params_file() {
  const std::filesystem::path installed = std::filesystem::path(FZM_ARM_INSTALLED_CONFIG);
  if (std::filesystem::exists(installed)) return installed;
  return std::filesystem::path(FZM_ARM_SOURCE_CONFIG);
}

}  // namespace fzm::arm
