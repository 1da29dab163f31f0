#pragma once
/// @file
/// The pipeline's results as JSON (docs/formats.md): segments.json, the views of a fused
/// scene, and the parameter echo (grasps.json's `params`). grasps.json itself is made by
/// plan_perceived() (PlanProducts::grasps).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graspga/core/params.hpp"
#include "graspga/pipeline/params.hpp"

namespace graspga {

/// Several views (perceived.views): one entry each with its pose as given (X_WC) and as used
/// (X_FC, F = the first view's camera frame), the registration's correction and residuals.
nlohmann::json views_json(const Perceived& perceived);

/// segments.json of a perceived scene; `models` one per object, or empty.
nlohmann::json segments_json(const PerceptionParams& params, const Perceived& perceived,
                             const std::vector<ObjectModel>& models);

/// The options in force as a config file gives them (grasps.json's `params`): the CLI's names
/// and units, perception's fields under `perception`, the planner's by stage; a list, a
/// switch or a number that is not set is left out. `graspga plan --config grasps.json` reads
/// it back (read_config()).
nlohmann::json config_json(const PipelineParams& params);

/// The fields of a params struct as JSON, SI units in the names (standoff_m), nested by
/// group (the protocol of graspga/core/params.hpp).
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
  void text(const char* name, std::string& x, const std::string&) { (*out_)[key(name)] = x; }
  void texts(const char* name, std::vector<std::string>& x, const std::string&) { (*out_)[key(name)] = x; }
  void flag(const char* name, bool& x, const std::string&, bool inverted = false) {
    (*out_)[key(name)] = x != inverted;
  }
  template <class T>
  void numbers(const char* name, std::vector<T>& x, const std::string&, std::size_t, T, T) {
    (*out_)[key(name)] = x;
  }
  void optional(const char* name, std::optional<double>& x, const std::string&, double, double) {
    (*out_)[key(name)] = x ? nlohmann::json(*x) : nlohmann::json(nullptr);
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

}  // namespace graspga
