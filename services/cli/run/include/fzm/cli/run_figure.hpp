#pragma once
// `fzm run … --figure FILE`: what the run records over DDS for its figure
// and how the figure is drawn. Mobile scenarios (the world has robots) give
// a Fig. 9-like figure (fzm_figures); arm-only scenarios a Fig. 8-like one
// per arm (fzm_arm_recorder's figure code), the first arm to FILE and any
// further arm to FILE's stem + "_<arm>.png". Create the recorder before
// fzm-sim starts and count it in fzm-sim's --min-subscribers.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fzm/figures/mobile.hpp"
#include "fzm/sim/scenario.hpp"
#include "fzm/sim/summary.hpp"

namespace fzm::cli {

struct FigureOptions {
  std::filesystem::path file;
  int width_px = 1000;
  int height_px = 800;
  std::optional<figures::Bounds> region;  // mobile figures: the world rectangle shown
};

// Parses "WxH" (e.g. "1000x800"); throws std::invalid_argument naming the option.
std::pair<int, int> parse_figure_size(const std::string& text);
// Parses "X0,Y0,X1,Y1" (metres, world frame); throws std::invalid_argument.
figures::Bounds parse_figure_region(const std::string& text);

// The figure files a scenario's figure writes for `file` (one for a mobile
// scenario, one per arm for an arm scenario).
std::vector<std::filesystem::path> figure_files(const sim::Scenario& scenario,
                                                const std::filesystem::path& file);

class FigureRecorder {
 public:
  // Joins `domain` and subscribes the world, mobile states, collisions and
  // (when the world has arms) the arm topics.
  FigureRecorder(const sim::Scenario& scenario, int domain);
  ~FigureRecorder();
  FigureRecorder(const FigureRecorder&) = delete;
  FigureRecorder& operator=(const FigureRecorder&) = delete;

  // Waits (up to `timeout`) until no further state sample arrives for a
  // moment: the sim's last samples may still be in flight when it exits.
  void settle(std::chrono::milliseconds timeout);
  // Draws the figure(s); returns the files written. Throws
  // figures::FigureError / arm figure errors (std::runtime_error).
  std::vector<std::filesystem::path> write(const FigureOptions& options, const sim::Summary* summary) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fzm::cli
