#include "graspga/pipeline/params.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <sstream>

#include "graspga/core/error.hpp"

namespace graspga {

template <>
const std::vector<std::pair<std::string, OutputFrame>>& enum_names<OutputFrame>() {
  static const std::vector<std::pair<std::string, OutputFrame>> names = {{"camera", OutputFrame::kCamera},
                                                                         {"world", OutputFrame::kWorld}};
  return names;
}

void PerceptionParams::finalize() {
  check_ranges(*this);
  const int given = int(fx.has_value()) + int(fy.has_value()) + int(cx.has_value()) + int(cy.has_value());
  if (given > 0 && given < 4)
    throw Error(ErrorKind::kUsage,
                "--fx --fy --cx --cy must be given together (got " + std::to_string(given) + " of 4)");
  if (given == 4) {
    CameraIntrinsics K;
    K.fx = *fx;
    K.fy = *fy;
    K.cx = *cx;
    K.cy = *cy;
    input.intrinsics = K;
  }
  if (!inputs.empty()) input.path = inputs[0];
  if (inputs.size() > 1 && !input.rgb_path.empty())
    throw Error(ErrorKind::kUsage,
                "--rgb names one colour image: with several views put rgb.png beside each depth image");
  if (inputs.size() < 2 && !poses.empty())
    throw Error(ErrorKind::kUsage, "--poses is for several views of one scene (one input given)");
  if (world_frame() && inputs.size() < 2 && views_in_memory < 2)
    throw Error(ErrorKind::kUsage,
                "--frame world needs several views with their poses (one input given: its camera frame is the only "
                "frame known)");
  intrinsics_given = input.intrinsics_path;
  input = with_companion_files(input);
  if (!crop.empty()) {
    seg.preprocess.crop_min_m = Eigen::Vector3f(crop[0], crop[1], crop[2]);
    seg.preprocess.crop_max_m = Eigen::Vector3f(crop[3], crop[4], crop[5]);
    if (!seg.preprocess.crop_box_enabled())
      throw Error(ErrorKind::kUsage, "--crop: each minimum must not exceed its maximum");
  }
  if (!up.empty()) {
    Eigen::Vector3f u(up[0], up[1], up[2]);
    if (!(u.norm() > 0)) throw Error(ErrorKind::kUsage, "--up must be a non-zero vector");
    seg.plane.up_hint_C = u.normalized();
  }
}

PerceptionParams plan_perception(const PipelineParams& params) {
  PerceptionParams po = params.perception;
  po.finalize();
  po.fusion.threads = params.planner.search.threads;  // --threads bounds the fusion's workers too
  po.seg.threads = params.planner.search.threads;     // and the labelling's
  return po;
}

std::vector<InputSpec> PerceptionParams::view_specs() const {
  std::vector<InputSpec> out{input};
  for (std::size_t k = 1; k < inputs.size(); ++k) {
    InputSpec s = input;
    s.path = inputs[k];
    s.rgb_path.clear();
    s.intrinsics_path = intrinsics_given;  // else each view's camera_info.yaml
    out.push_back(with_companion_files(s));
  }
  return out;
}

TargetSelector PerceptionParams::selector() const {
  if (!object_pixel.empty()) {
    TargetSelector s;
    s.mode = TargetSelector::Mode::kPixel;
    s.pixel_u = object_pixel[0];
    s.pixel_v = object_pixel[1];
    return s;
  }
  return TargetSelector::parse(object);
}

namespace {

using Entries = std::vector<std::pair<std::string, std::vector<std::string>>>;

void read_map(const YAML::Node& map, const std::string& path, bool groups, Entries& out) {
  for (const auto& kv : map) {
    if (!kv.first.IsScalar())
      throw Error(ErrorKind::kUsage, path + ": an option name must be a plain word, found a list or a map");
    const std::string name = kv.first.as<std::string>();
    if (groups && kv.second.IsMap()) {  // a group (the params echo of grasps.json): its entries
      read_map(kv.second, path, groups, out);
      continue;
    }
    std::vector<std::string> values;
    if (kv.second.IsSequence()) {
      for (const auto& v : kv.second) {
        if (!v.IsScalar()) throw Error(ErrorKind::kUsage, path + ": '" + name + "' must be a list of plain values");
        values.push_back(v.as<std::string>());
      }
    } else if (kv.second.IsScalar()) {
      values.push_back(kv.second.as<std::string>());
    } else if (!kv.second.IsNull()) {
      throw Error(ErrorKind::kUsage, path + ": '" + name + "' must be a value or a list");
    } else {
      throw Error(ErrorKind::kUsage, path + ": '" + name + "' has no value");
    }
    out.emplace_back(name, std::move(values));
  }
}

}  // namespace

Entries read_config(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(ErrorKind::kBadInput, path + ": expected a YAML config file, found a directory");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(ErrorKind::kBadInput, path + ": config file not found or not readable");
  } catch (const YAML::Exception& e) {
    throw Error(ErrorKind::kUsage, path + ": malformed YAML: " + e.what());
  }
  Entries out;
  if (root.IsNull()) return out;
  if (!root.IsMap()) throw Error(ErrorKind::kUsage, path + ": expected a map of option names to values");
  try {
    // grasps.json (JSON is YAML) reads back by its echo of the options in force.
    if (root["schema"] && root["schema"].IsScalar() && root["params"] && root["params"].IsMap())
      read_map(root["params"], path, true, out);
    else
      read_map(root, path, false, out);
  } catch (const YAML::Exception& e) {  // a value yaml-cpp cannot convert
    throw Error(ErrorKind::kUsage, path + ": malformed entry: " + e.what());
  }
  return out;
}

std::set<std::string> resolve_params(PipelineParams& params, const Entries& given,
                                     const std::set<std::string>& given_elsewhere) {
  std::set<std::string> named = given_elsewhere;
  for (const auto& [name, values] : given) {
    if (!set_param(params, name, values))
      throw Error(ErrorKind::kUsage, "unknown option '" + name + "' (see graspga plan --help)");
    named.insert(name);
  }
  if (!params.config.empty()) {
    for (const auto& [name, values] : read_config(params.config)) {
      if (named.count(name)) continue;  // given: it wins over the file
      try {
        if (!set_param(params, name, values))
          throw Error(ErrorKind::kUsage, "unknown option '" + name + "' (see graspga plan --help)");
      } catch (const Error& e) {
        throw Error(e.kind(), params.config + ": '" + name + "': " + e.what());
      }
      named.insert(name);
    }
  }
  if (params.paper) {
    const std::set<std::string> preset = apply_preset(params.planner, PlannerParams::paper(), named);
    named.insert(preset.begin(), preset.end());
  }
  params.planner.validate();
  return named;
}

std::string yaml_quoted(const std::string& v) {
  std::string q = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string describe_params(const PipelineParams& params, const std::set<std::string>& given) {
  std::ostringstream out;
  for (const ParamField& f : param_fields(params)) {
    const bool unset = f.values.empty() || (f.kind == ParamField::Kind::kFlag && f.values[0] == "false" &&
                                            !given.count(f.name));
    if (unset) {
      out << "# " << f.name << ":  # " << f.help << " (not set)\n";
      continue;
    }
    std::string value;
    const bool list = f.kind == ParamField::Kind::kNumbers || f.kind == ParamField::Kind::kTexts;
    if (!list) {
      value = yaml_quoted(f.values[0]);
    } else {
      for (std::size_t i = 0; i < f.values.size(); ++i) value += (i ? ", " : "") + yaml_quoted(f.values[i]);
      value = "[" + value + "]";
    }
    out << f.name << ": " << value << "  # " << f.help << (given.count(f.name) ? "" : " (default)") << "\n";
  }
  return out.str();
}

Entries parse_option_args(const PipelineParams& params, const std::vector<std::string>& args) {
  std::map<std::string, ParamField::Kind> kinds;
  for (const ParamField& f : param_fields(params)) kinds[f.name] = f.kind;
  Entries out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() < 3 || a.compare(0, 2, "--") != 0)
      throw Error(ErrorKind::kUsage, "expected an option --NAME, got '" + a + "'");
    const std::string name = a.substr(2);
    for (const auto& [n, v] : out)
      if (n == name) throw Error(ErrorKind::kUsage, "--" + name + " given twice");
    const auto kind = kinds.find(name);
    if (name == "paper" || (kind != kinds.end() && kind->second == ParamField::Kind::kFlag)) {
      out.emplace_back(name, std::vector<std::string>{});
      continue;
    }
    if (name != "config" && kind == kinds.end())
      throw Error(ErrorKind::kUsage, "unknown option '" + name + "' (see graspga plan --help)");
    if (i + 1 >= args.size()) throw Error(ErrorKind::kUsage, "--" + name + " needs a value");
    out.emplace_back(name, std::vector<std::string>{args[++i]});
  }
  return out;
}

PipelineParams params_from_args(const std::vector<std::string>& args, std::set<std::string>* named) {
  PipelineParams p;
  Entries entries;
  for (auto& [name, values] : parse_option_args(p, args)) {
    if (name == "paper")
      p.paper = true;
    else if (name == "config")
      p.config = values.at(0);
    else
      entries.emplace_back(name, std::move(values));
  }
  const std::set<std::string> n = resolve_params(p, entries);
  if (named) *named = n;
  return p;
}

PerceptionParams perception_from_args(const std::vector<std::string>& args) {
  std::set<std::string> named;
  const PipelineParams p = params_from_args(args, &named);
  const std::set<std::string> perception = param_names(p.perception);
  for (const auto& name : named)
    if (!perception.count(name))
      throw Error(ErrorKind::kUsage, "--" + name + ": not an option of segment (see graspga segment --help)");
  return p.perception;
}

}  // namespace graspga
