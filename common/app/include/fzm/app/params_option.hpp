#pragma once
// `--list-params [--markdown]` for a service with a parameter file: prints
// every field the file may hold (key, default, unit, range, meaning: the
// service's config::ParamTable) and exits 0 before anything starts.
// `--markdown` prints the table the service's docs page carries.

#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

#include "fzm/config/listing.hpp"

namespace fzm::app {

void add_list_params_option(CLI::App& app, std::function<std::vector<config::ParamInfo>()> list);

}  // namespace fzm::app
