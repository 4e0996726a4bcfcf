#pragma once
// "did you mean" for the command line, as the study-file checker has it for keys: an
// unknown subcommand or option is named, with the closest known one (closest_key).

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace sweep::apps {

/// The first unknown subcommand or option in `args` (argv without the program), said with
/// a suggestion and what is known; "" when every subcommand and option is known.
std::string unknown_argument_message(const CLI::App& app, const std::vector<std::string>& args);

}  // namespace sweep::apps
