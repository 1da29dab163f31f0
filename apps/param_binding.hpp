#pragma once
// The library's params structs bound to the command line, and echoed to JSON, by their
// visit() functions (graspga/planner/plan/params.hpp): one binding per struct, so that a
// default, a range, a unit and a help text each live in one place. --config and
// --print-config go through the command-line options (yaml_config.hpp).
#include <CLI/CLI.hpp>
#include <map>
#include <set>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <type_traits>

#include "graspga/planner/plan/params.hpp"

namespace graspga::app {

/// A number as the CLI shows it (default stream formatting: 3, 0.05, 100000).
template <class T>
std::string show(const T& x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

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
        ->default_str(show(1000.0 * x_m))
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
  template <class S>
  void group(const char*, S& s) {
    visit(*this, s);
  }

 private:
  CLI::App& cmd_;
  std::set<std::string> skip_;
};

/// The fields as JSON, SI units in the names (standoff_m), nested by stage.
class JsonEcho {
 public:
  explicit JsonEcho(nlohmann::json& out) : out_(&out) {}
  template <class T>
  void value(const char* name, T& x, const std::string&, T, T) {
    (*out_)[key(name)] = x;
  }
  void length(const char* name, double& x_m, const std::string&, double, double) { (*out_)[key(name) + "_m"] = x_m; }
  template <class E>
  void choice(const char* name, E& x, const std::string&) {
    (*out_)[key(name)] = enum_name(x);
  }
  template <class S>
  void group(const char* name, S& s) {
    nlohmann::json* parent = out_;
    out_ = &(*parent)[name];
    visit(*this, s);
    out_ = parent;
  }

 private:
  static std::string key(const char* name) {
    std::string k = name;
    for (char& c : k)
      if (c == '-') c = '_';
    return k;
  }
  nlohmann::json* out_;
};

template <class P>
nlohmann::json to_json(const P& params) {
  nlohmann::json j = nlohmann::json::object();
  JsonEcho echo(j);
  P fields = params;  // visit() walks mutable fields; the echo only reads them
  visit(echo, fields);
  return j;
}

/// Each field as the command line would give it: option name -> value text.
class CliValues {
 public:
  template <class T>
  void value(const char* name, T& x, const std::string&, T, T) {
    values[name] = show(x);
  }
  void length(const char* name, double& x_m, const std::string&, double, double) { values[name] = show(1000.0 * x_m); }
  template <class E>
  void choice(const char* name, E& x, const std::string&) {
    values[name] = enum_name(x);
  }
  template <class S>
  void group(const char*, S& s) {
    visit(*this, s);
  }
  std::map<std::string, std::string> values;
};

/// A preset (e.g. PlannerParams::paper()) applied to a parsed command: every field where it
/// differs from the defaults, unless the option was given (on the command line or in
/// --config). The preset itself is the params struct's: nothing is repeated here.
template <class P>
void apply_preset(CLI::App& cmd, const P& preset) {
  CliValues def, pre;
  P defaults{}, fields = preset;
  visit(def, defaults);
  visit(pre, fields);
  for (const auto& [name, value] : pre.values) {
    if (def.values[name] == value) continue;
    CLI::Option* opt = cmd.get_option("--" + name);
    if (opt->count() > 0) continue;
    opt->add_result(value);
    opt->run_callback();
  }
}

}  // namespace graspga::app
