#pragma once
/// @file
/// `fzm fuzzy ...`: evaluate, describe and plot controller files. The work is
/// in plain functions over streams; add_fuzzy_commands only wires CLI11.

#include <iosfwd>
#include <string>

#include "fzm/app/cli_context.hpp"

namespace fzm::fuzzy {

/// Reads rows of whitespace-separated input values (declared input order;
/// blank lines and lines starting with '#' are skipped) and prints each row's
/// outputs (declared order) at full precision, "nan" where undefined.
/// Returns 0, 1 if the file cannot be loaded, 2 on a malformed row (stops there).
int eval_command(const std::string& file, std::istream& in, std::ostream& out, std::ostream& err);

/// Describes the controller: kind, operators, inputs and outputs with their
/// sets, rule count and evaluation path. Returns 0 or 1.
int show_command(const std::string& file, std::ostream& out, std::ostream& err);

/// Draws every input's and output's sets into a PNG (one panel per variable).
/// Returns 0, 1 if the file cannot be loaded, 3 if the PNG cannot be written.
int plot_command(const std::string& file, const std::string& png, int width, std::ostream& err);

/// Adds `fuzzy eval FILE`, `fuzzy show FILE`, `fuzzy plot FILE -o PNG`.
void add_fuzzy_commands(CLI::App& root, fzm::app::CliContext& context);

}  // namespace fzm::fuzzy
