#include "fzm/app/params_option.hpp"

#include <cstdio>
#include <memory>

namespace fzm::app {

void add_list_params_option(CLI::App& app, std::function<std::vector<config::ParamInfo>()> list) {
  auto markdown = std::make_shared<bool>(false);
  // Declared first: CLI11 runs callbacks in declaration order, so the flag is
  // set when --list-params prints.
  app.add_flag("--markdown", *markdown,
               "with --list-params: as the Markdown table of the service's docs page");
  app.add_flag_callback(
      "--list-params",
      [markdown, list = std::move(list)] {
        const auto rows = list();
        const std::string text = *markdown ? config::markdown_table(rows) : config::help_listing(rows);
        std::fputs(text.c_str(), stdout);
        throw CLI::Success();
      },
      "print every field of the parameter file (default, unit, range, meaning) and exit");
}

}  // namespace fzm::app
