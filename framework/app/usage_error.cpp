// Usage errors (see usage_error.h).
#include "usage_error.h"

#include <cstdlib>
#include <iostream>

#include "c3reg/params.h"

namespace c3reg_app {
namespace {

// "synth phantom" (empty for the root), the words a user types after the program's name.
std::string subcommand_path(const CLI::App* cmd) {
  std::string path;
  for (; cmd && cmd->get_parent(); cmd = cmd->get_parent()) path = cmd->get_name() + (path.empty() ? "" : " ") + path;
  return path;
}

// "c3reg synth phantom": the root's own name is argv[0], which is not what a user types.
std::string command_path(const CLI::App* cmd) {
  const std::string sub = subcommand_path(cmd);
  return sub.empty() ? "c3reg" : "c3reg " + sub;
}

bool is_number(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

// Long names only: a one-letter option is one typo away from any other, so suggesting one would be noise.
std::vector<std::string> option_names(const CLI::App* cmd) {
  std::vector<std::string> names;
  for (const CLI::Option* opt : cmd->get_options()) {
    for (const auto& l : opt->get_lnames()) names.push_back("--" + l);
  }
  return names;
}

std::vector<const CLI::App*> subcommands_of(const CLI::App* cmd) {
  return cmd->get_subcommands([](const CLI::App*) { return true; });
}

std::vector<std::string> subcommand_names(const CLI::App* cmd) {
  std::vector<std::string> names;
  for (const CLI::App* sub : subcommands_of(cmd)) names.push_back(sub->get_name());
  return names;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string suggestion(const std::string& word, const std::vector<std::string>& candidates, const std::string& prefix) {
  const std::string near = c3reg::nearest_name(word, candidates);
  return near.empty() ? "" : "; did you mean '" + prefix + near + "'?";
}

}  // namespace

std::string usage_error_message(const CLI::App& app, const CLI::ParseError& error, const std::vector<std::string>& args) {
  // Walk the words as CLI11 does, down the subcommands, and stop at the first that no command knows: an option that
  // is not one of its command's, or a word where a command expected a subcommand. Option values and positionals of
  // a command without subcommands are not judged here (CLI11's message covers them).
  const CLI::App* cmd = &app;
  for (const std::string& word : args) {
    if (word == "--") break;
    if (word.size() > 1 && word[0] == '-' && !is_number(word)) {
      const std::string name = word.substr(0, word.find('='));
      if (cmd->get_option_no_throw(name) == nullptr) {
        return "unknown option '" + name + "' for '" + command_path(cmd) + "'" +
               (name.rfind("--", 0) == 0 ? suggestion(name, option_names(cmd), "") : "") + "; see '" + command_path(cmd) + " --help'";
      }
      continue;
    }
    const std::vector<const CLI::App*> subs = subcommands_of(cmd);
    if (subs.empty()) continue;
    const CLI::App* sub = nullptr;
    for (const CLI::App* c : subs)
      if (c->check_name(word)) sub = c;
    if (sub == nullptr) {
      const std::string within = cmd == &app ? "" : subcommand_path(cmd) + " ";
      return "unknown command '" + within + word + "'" + suggestion(word, subcommand_names(cmd), within) + "; see '" +
             command_path(cmd) + " --help' for its commands";
    }
    cmd = sub;
  }
  std::string what = error.what();
  if (what == "A subcommand is required")
    return "'" + command_path(cmd) + "' needs a command: " + joined(subcommand_names(cmd)) + "; see '" +
           command_path(cmd) + " --help'";
  return command_path(cmd) + ": " + what + "; see '" + command_path(cmd) + " --help'";
}

int report_parse_error(const CLI::App& app, const CLI::ParseError& error, const std::vector<std::string>& args) {
  const std::string kind = error.get_name();
  if (kind == "CallForHelp" || kind == "CallForAllHelp" || kind == "CallForVersion")
    return app.exit(error);
  std::cerr << "c3reg: error: " << usage_error_message(app, error, args) << "\n";
  return kExitUsage;
}

}  // namespace c3reg_app
