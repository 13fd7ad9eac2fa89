#include "fzm/cli/run_figure.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "fzm/process/child.hpp"

namespace fzm::cli {

namespace fs = std::filesystem;

std::pair<int, int> parse_figure_size(const std::string& text) {
  return figures::parse_size(text, "--figure-size");
}

figures::Bounds parse_figure_region(const std::string& text) {
  return figures::parse_region(text, "--figure-region");
}

std::string figure_caption(const sim::Summary& summary) {
  std::ostringstream c;
  c << to_string(summary.end) << ", " << summary.steps << " steps, " << summary.collisions << " collisions";
  for (const auto& r : summary.robots) {
    char buf[64];
    std::snprintf(buf, sizeof buf, ", %s path %.2f m", r.id.c_str(), r.path_length_m);
    c << buf;
  }
  return c.str();
}

std::vector<std::string> plot_arguments(const fs::path& recording, const FigureOptions& options,
                                        const std::string& title, const std::string& caption) {
  std::vector<std::string> argv{"plot",     recording.string(),
                                "-o",       options.file.string(),
                                "--width",  std::to_string(options.width_px),
                                "--height", std::to_string(options.height_px)};
  if (!options.region.empty()) argv.insert(argv.end(), {"--region", options.region});
  if (!title.empty()) argv.insert(argv.end(), {"--title", title});
  if (!caption.empty()) argv.insert(argv.end(), {"--caption", caption});
  return argv;
}

std::vector<fs::path> draw_recording(const std::string& fzm_program, const fs::path& recording,
                                     const FigureOptions& options, const std::string& title,
                                     const std::string& caption, const fs::path& log) {
  process::Spec spec;
  spec.argv = plot_arguments(recording, options, title, caption);
  spec.argv.insert(spec.argv.begin(), fzm_program);
  spec.output = process::Output::kFile;
  spec.output_file = log.string();
  process::Child plot = process::Child::spawn(spec);
  std::optional<process::ExitStatus> status = plot.wait_for(std::chrono::seconds(120));
  if (!status) status = plot.terminate(std::chrono::milliseconds(2000));
  std::vector<fs::path> files;
  std::string last;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("figure: ", 0) == 0) files.emplace_back(line.substr(8));
    if (!line.empty()) last = line;
  }
  if (!status->success()) {
    throw std::runtime_error("the figure: fzm plot " + status->describe() +
                             (last.empty() ? "" : ": " + last) + " (log: " + log.string() + ")");
  }
  return files;
}

}  // namespace fzm::cli
