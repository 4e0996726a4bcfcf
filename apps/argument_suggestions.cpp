#include "argument_suggestions.hpp"

#include <cstdlib>

#include "sweep/orchestrator/config/run_config.hpp"

namespace sweep::apps {
namespace {

// A value such as "-1" or "-0.5" is an option's argument, not an option.
bool is_number(const std::string& text) {
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size();
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

std::string did_you_mean(const std::string& given, const std::vector<std::string>& known) {
  const std::string near = orchestrator::closest_key(given, known);
  return near.empty() ? "" : " (did you mean '" + near + "'?)";
}

// The long and short names of a command's options, with their dashes.
std::vector<std::string> option_names(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* option : command.get_options()) {
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
    for (const std::string& name : option->get_snames()) names.push_back("-" + name);
  }
  return names;
}

}  // namespace

std::string unknown_argument_message(const CLI::App& app, const std::vector<std::string>& args) {
  const CLI::App* command = &app;
  std::string command_name = "sweep";
  for (const std::string& arg : args) {
    if (arg == "--") break;
    if (arg.size() > 1 && arg[0] == '-' && !is_number(arg)) {
      const std::string name = arg.substr(0, arg.find('='));
      if (command->get_option_no_throw(name) != nullptr) continue;
      const std::vector<std::string> known = option_names(*command);
      return "unknown option '" + name + "' for `" + command_name + "`" +
             did_you_mean(name, known) + "; its options: " + joined(known);
    }
    if (command != &app) continue;  // a positional argument of the subcommand
    std::vector<std::string> subcommands;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      subcommands.push_back(sub->get_name());
    const CLI::App* sub = nullptr;
    for (const CLI::App* candidate : app.get_subcommands([](const CLI::App*) { return true; }))
      if (candidate->get_name() == arg) sub = candidate;
    if (sub == nullptr)
      return "unknown subcommand '" + arg + "'" + did_you_mean(arg, subcommands) +
             "; subcommands: " + joined(subcommands);
    command = sub;
    command_name = "sweep " + arg;
  }
  return "";
}

}  // namespace sweep::apps
