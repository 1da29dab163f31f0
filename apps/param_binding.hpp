#pragma once
// The library's params structs bound to the command line by their visit() functions (the
// protocol of graspga/core/params.hpp): one binding per struct, so that a default, a range, a
// unit and a help text each live in one place. --config goes through the command-line
// options (yaml_config.hpp), the --paper preset through the protocol (apply_preset()).
#include <CLI/CLI.hpp>
#include <optional>
#include <set>
#include <string>
#include <type_traits>

#include "graspga/core/params.hpp"

namespace graspga::app {

/// Adds one option per field: --NAME, lengths in millimetres, enums by name, each checked
/// against its range.
class CliBinder {
 public:
  /// @param skip fields not offered (a command that sets them itself).
  explicit CliBinder(CLI::App& cmd, std::set<std::string> skip = {}) : cmd_(cmd), skip_(std::move(skip)) {}
  template <class T>
  void value(const char* name, T& x, const std::string& help, T lo, T hi) {
    if (skip_.count(name)) return;
    CLI::Option* opt = cmd_.add_option(std::string("--") + name, x, help)->capture_default_str();
    // CLI11 reads "-1" into an unsigned field as its largest value: refuse the sign first.
    if constexpr (std::is_unsigned_v<T>)
      opt->check(CLI::Validator(
          [](std::string& s) { return s.find('-') == std::string::npos ? std::string() : "must not be negative"; },
          "UNSIGNED"));
    opt->check(CLI::Range(lo, hi));
  }
  void length(const char* name, double& x_m, const std::string& help, double lo_m, double hi_m) {
    if (skip_.count(name)) return;
    cmd_.add_option_function<double>(
            std::string("--") + name, [&x_m](const double& mm) { x_m = 0.001 * mm; }, help)
        ->default_str(params_detail::show(1000.0 * x_m))
        ->check(CLI::Range(1000.0 * lo_m, 1000.0 * hi_m));
  }
  template <class E>
  void choice(const char* name, E& x, const std::string& help) {
    if (skip_.count(name)) return;
    std::vector<std::string> names;
    for (const auto& [n, v] : enum_names<E>()) names.push_back(n);
    const std::string option = std::string("--") + name;
    // The option keeps the name as given (so --print-config shows it); the field gets the value.
    cmd_.add_option_function<std::string>(
            option, [&x, option](const std::string& s) { x = parse_enum<E>(s, option); }, help)
        ->check(CLI::IsMember(names))
        ->default_str(enum_name(x));
  }
  void text(const char* name, std::string& x, const std::string& help) {
    if (skip_.count(name)) return;
    CLI::Option* opt = cmd_.add_option(std::string("--") + name, x, help);
    if (!x.empty()) opt->capture_default_str();
  }
  void texts(const char* name, std::vector<std::string>& x, const std::string& help) {
    if (skip_.count(name)) return;
    cmd_.add_option(std::string("--") + name, x, help)->delimiter(',');
  }
  void flag(const char* name, bool& x, const std::string& help, bool inverted = false) {
    if (skip_.count(name)) return;
    // A count: given (or `true` in --config) is 1, `false` is -1; an inverted switch clears.
    cmd_.add_flag_function(
        "--" + std::string(name), [&x, inverted](std::int64_t n) { x = (n > 0) != inverted; }, help);
  }
  template <class T>
  void numbers(const char* name, std::vector<T>& x, const std::string& help, std::size_t count, T, T) {
    if (skip_.count(name)) return;
    // Ranges: checked with the other fields (PerceptionParams::finalize(), check_ranges()).
    CLI::Option* opt = cmd_.add_option(std::string("--") + name, x, help)->delimiter(',');
    if (count > 0) opt->expected(static_cast<int>(count));
  }
  void optional(const char* name, std::optional<double>& x, const std::string& help, double, double) {
    if (skip_.count(name)) return;
    cmd_.add_option_function<double>(std::string("--") + name, [&x](const double& v) { x = v; }, help);
  }
  template <class S>
  void group(const char*, S& s) {
    visit(*this, s);
  }

 private:
  CLI::App& cmd_;
  std::set<std::string> skip_;
};

/// The long names of the options of `cmd` given on its command line or in --config.
inline std::set<std::string> given_options(const CLI::App& cmd) {
  std::set<std::string> given;
  for (const CLI::Option* opt : cmd.get_options())
    if (opt->count() > 0 && !opt->get_lnames().empty()) given.insert(opt->get_lnames()[0]);
  return given;
}

}  // namespace graspga::app
