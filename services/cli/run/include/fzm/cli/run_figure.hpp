#pragma once
// `fzm run … --figure FILE`: the run is recorded (to the --record database,
// else to a temporary one in the run's log folder) and drawn by `fzm plot`,
// so both commands share one extraction, one drawing (common/figures) and
// one file-naming rule (docs/logger.md, "Figure files"): a mobile figure to
// FILE; one arm alone to FILE; otherwise each arm to FILE's stem + "_<arm>"
// + extension. Robot radii and arm geometry come from the recorded
// fzm/sim/robot_description.
//
// `fzm plot` is run as a child process (the `fzm` beside this program), as
// it was written when this file was in sim/, which may not include a
// service. Here, in the composition root, it could call fzm::logger::plot()
// directly.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fzm/figures/figure.hpp"
#include "fzm/sim/summary.hpp"

namespace fzm::cli {

struct FigureOptions {
  std::filesystem::path file;
  int width_px = 1000;
  int height_px = 800;
  std::string region;  // mobile figures: "X0,Y0,X1,Y1" (checked), empty: everything
};

// Parses "WxH" (e.g. "1000x800"); throws std::invalid_argument naming the option.
std::pair<int, int> parse_figure_size(const std::string& text);
// Parses "X0,Y0,X1,Y1" (metres, world frame); throws std::invalid_argument.
figures::Bounds parse_figure_region(const std::string& text);

// The line under the figure's title: how the run ended, its steps,
// collisions and each robot's path length.
std::string figure_caption(const sim::Summary& summary);

// The `fzm plot` command line (after the program) that draws `recording`.
std::vector<std::string> plot_arguments(const std::filesystem::path& recording, const FigureOptions& options,
                                        const std::string& title, const std::string& caption);

// Runs `fzm plot` (`fzm_program`: its path) with `log` as its output and
// returns the files it wrote; throws std::runtime_error with its last
// output line when it fails.
std::vector<std::filesystem::path> draw_recording(const std::string& fzm_program,
                                                  const std::filesystem::path& recording,
                                                  const FigureOptions& options, const std::string& title,
                                                  const std::string& caption,
                                                  const std::filesystem::path& log);

}  // namespace fzm::cli
