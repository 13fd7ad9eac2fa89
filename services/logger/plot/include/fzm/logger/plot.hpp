#pragma once
// `fzm plot FILE -o run.png`: a recorded run drawn as the chapter's figures,
// and `fzm run --figure` (which records its run to a temporary database and
// draws it here): common/figures' mobile scene for robots (Fig. 9/10-like),
// its arm scene for arms (Fig. 8-like). Robot radii and arm geometry come
// from the recorded fzm/sim/robot_description. No DDS: the samples come from
// the database, decoded with the generated types once the stored IDL is
// checked to have this build's layout.
//
//   fzm::logger::LogFile log("run.db");
//   fzm::logger::PlotOptions o;
//   o.output = "run.png";
//   for (const auto& f : fzm::logger::plot(log, o, std::cerr)) ...;   // throws PlotError

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fzm/contract/topics.hpp"
#include "fzm/figures/arm.hpp"
#include "fzm/figures/mobile.hpp"
#include "fzm/logger/store.hpp"

namespace fzm::logger {

// Nothing to draw, a window or robot that selects nothing, an option out of
// range: the message is one line naming the file or the option.
class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PlotOptions {
  std::filesystem::path output;  // .png, .svg or .pdf (arm figures: .png)
  std::string robot;             // only this robot or arm; empty: all
  std::optional<double> from_s;  // simulated seconds (the samples' stamp_ns)
  std::optional<double> to_s;
  int width_px = 1000;
  int height_px = 0;                      // 0: 4/5 of the width
  std::string title;                      // empty: the recording's label, else its file name
  std::size_t footprints = 8;             // robot footprints per path
  std::size_t arm_poses = 14;             // arm poses per figure
  std::optional<figures::Bounds> region;  // mobile figures: the world rectangle shown; default: everything
  std::string caption;                    // empty: the recorded steps, time span, paths and contacts
  // Overrides of the recorded robot descriptions (fzm/sim/robot_description),
  // e.g. for a recording made before that topic existed:
  std::map<std::string, double> robot_radius_m;              // default: described, else 0.35 m
  std::map<std::string, figures::ArmGeometry> arm_geometry;  // default: described; needed to draw an arm
};

// The topics a figure is made from, as this build's types name them (the
// catalogue's names: string literals, so data() ends in a NUL).
struct PlotTopics {
  static constexpr const char* kWorld = contract::topics::kWorld.name.data();
  static constexpr const char* kMobileState = contract::topics::kMobileState.name.data();
  static constexpr const char* kCollision = contract::topics::kCollision.name.data();
  static constexpr const char* kLocalGoal = contract::topics::kLocalGoal.name.data();
  static constexpr const char* kPlan = contract::topics::kPlan.name.data();
  static constexpr const char* kMap = contract::topics::kTopologicalMap.name.data();
  static constexpr const char* kArmState = contract::topics::kArmState.name.data();
  static constexpr const char* kArmTarget = contract::topics::kArmTarget.name.data();
  static constexpr const char* kArmProximity = contract::topics::kLinkProximity.name.data();
  static constexpr const char* kDescription = contract::topics::kRobotDescription.name.data();
  static constexpr const char* kTracks = contract::topics::kTracks.name.data();
};

// What a recording holds for its figures, after the robot and time filters.
struct RecordedRun {
  figures::MobileScene mobile;                    // robots empty: no mobile state selected
  std::map<std::string, figures::ArmScene> arms;  // by arm id; geometry empty when unknown
  std::uint64_t mobile_states = 0;
  std::uint64_t first_step = 0, last_step = 0;
  double first_s = 0.0, last_s = 0.0;  // simulated time span of the selected states
  std::uint64_t undecodable = 0;
  std::vector<std::string> warnings;  // topics left out (type changed), undecodable samples
};

// Reads the figure topics of `log` (one pass, recorded order). Throws
// PlotError for a bad window; a recording with nothing drawable gives an
// empty run (plot() turns that into an error).
RecordedRun extract(LogFile& log, const PlotOptions& options);

// The files a run's figures go to, for `fzm plot` and `fzm run --figure`
// alike (docs/logger.md, "Figure files"): the mobile figure (if any) to
// `output`; each arm to `output` when it is the only figure, else to
// output's stem + "_<arm>" + extension (two arms a and b: f_a.png, f_b.png).
std::vector<std::filesystem::path> figure_files(const RecordedRun& run, const std::filesystem::path& output);

// Extracts and draws; returns the files written. Warnings go to `warn`.
// Throws PlotError (nothing drawable, an arm without geometry and nothing
// else to draw, a format an arm figure cannot take) or figures::FigureError
// (cannot write).
std::vector<std::filesystem::path> plot(LogFile& log, const PlotOptions& options, std::ostream& warn);

}  // namespace fzm::logger
