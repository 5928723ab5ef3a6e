// Command-line messages shared by every ratchet subcommand: validators that
// say what was given and what is allowed, and one way to report a malformed
// command line (exit code 2, with a suggestion for a misspelt option).
#pragma once

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace ratchet {

// CLI11's Range says "Value abc not in range" for a word and prints its
// bounds as 300-digit doubles; this names the problem either way.
inline CLI::Validator whole_number(long long lo, long long hi) {
  const std::string allowed = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        long long v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec == std::errc::result_out_of_range) return "'" + text + "' is out of range: expected " + allowed;
        if (ec != std::errc() || end != text.data() + text.size() || text.empty())
          return "'" + text + "' is not a whole number: expected " + allowed;
        if (v < lo || v > hi) return "'" + text + "' is out of range: expected " + allowed;
        return {};
      },
      allowed);
}

// A real number >= lo (and finite): --spacing, --magnification, --seconds.
inline CLI::Validator real_at_least(double lo, bool strictly = false) {
  char bound[32];
  std::snprintf(bound, sizeof bound, "%g", lo);
  const std::string allowed = std::string("a number ") + (strictly ? "> " : ">= ") + bound;
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (ec != std::errc() || end != text.data() + text.size() || text.empty() || !std::isfinite(v))
          return "'" + text + "' is not a number: expected " + allowed;
        if (strictly ? !(v > lo) : !(v >= lo)) return "'" + text + "' is out of range: expected " + allowed;
        return {};
      },
      allowed);
}

namespace cli_detail {
inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// The closest "--name" of `app`'s options to `word`, if it is a plausible typo.
inline std::string closest_option(const CLI::App& app, const std::string& word) {
  const std::string bare = word.substr(0, word.find('='));
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const CLI::Option* opt : app.get_options()) {
    for (const std::string& name : opt->get_lnames()) {
      const std::string candidate = "--" + name;
      const std::size_t d = edit_distance(bare, candidate);
      if (d < best_d) best_d = d, best = candidate;
    }
  }
  return best_d <= std::max<std::size_t>(2, bare.size() / 4) ? best : std::string();
}
}  // namespace cli_detail

// --help and --version exit 0 as CLI11 prints them; every other parse error
// is bad input: "error: ..." on stderr, a suggestion for a misspelt option,
// the subcommand's --help, exit code 2.
inline int parse_error_exit(CLI::App& app, const CLI::ParseError& e) {
  if (e.get_exit_code() == 0) return app.exit(e);
  const std::vector<CLI::App*> parsed = app.get_subcommands();
  const CLI::App* where = parsed.empty() ? &app : parsed.back();
  // CLI11 names the top app after argv[0]: the program's name is its last part.
  std::string command = app.get_name().empty() ? "ratchet" : app.get_name();
  command = command.substr(command.find_last_of('/') + 1);
  if (where != &app) command += " " + where->get_name();
  std::string message = e.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    // "The following argument(s) was/were not expected: a b"
    const std::size_t colon = message.find(": ");
    const std::string list = colon == std::string::npos ? std::string() : message.substr(colon + 2);
    // The options among the extras (CLI11 lists them in reverse); a value
    // after an unknown option is not worth naming.
    std::vector<std::string> words, options;
    for (std::size_t start = 0; start < list.size();) {
      const std::size_t space = std::min(list.find(' ', start), list.size());
      words.insert(words.begin(), list.substr(start, space - start));
      start = space + 1;
    }
    for (const auto& w : words)
      if (w.rfind("-", 0) == 0) options.push_back(w);
    std::string named, hints;
    for (const auto& w : options.empty() ? words : options) {
      named += (named.empty() ? "" : " ") + w;
      if (w.rfind("--", 0) != 0) continue;
      const std::string guess = cli_detail::closest_option(*where, w);
      if (!guess.empty()) hints += (hints.empty() ? "" : ", ") + ("'" + w + "': did you mean " + guess + "?");
    }
    message = "`" + command + "` does not know " + (options.empty() ? "the argument " : "the option ") + named +
              (hints.empty() ? "" : " (" + hints + ")");
  }
  std::fprintf(stderr, "error: %s\nsee `%s --help` for the options\n", message.c_str(), command.c_str());
  return 2;
}

}  // namespace ratchet
