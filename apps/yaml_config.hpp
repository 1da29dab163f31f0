#pragma once
// YAML config files for a command: a flat map of long option names (without the dashes) to
// values or lists, e.g. `hand: human`, `crop: [-0.5, -0.5, 0.2, 0.5, 0.5, 1.5]`.
#include <CLI/CLI.hpp>
#include <set>
#include <string>

namespace graspga::app {

/// Applies the file to the options of `cmd` that the command line did not set (flags
/// override the file). @throws Error(kUsage) for a malformed file or an unknown option.
void apply_config_file(CLI::App& cmd, const std::string& path);

/// The options in force, one per line: `name: value  # description`; those in `skip` left
/// out (a command that describes its params by their own protocol, describe_params()).
std::string describe_options(const CLI::App& cmd, const std::set<std::string>& skip = {});

}  // namespace graspga::app
