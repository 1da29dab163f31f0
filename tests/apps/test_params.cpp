// Every parameter of every stage through the five bindings of its one visit(): the CLI
// option, a --config file, --print-config, the Python keywords (params_from_args(), what
// the module calls) and the JSON echo of grasps.json read back. Each field gets a value
// other than its default, within its range, and must come out the same everywhere.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "graspga/pipeline/params.hpp"
#include "graspga/pipeline/result_json.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

/// A value of `f` other than its default, as typed (one entry per list item).
std::vector<std::string> other_value(const ParamField& f) {
  using K = ParamField::Kind;
  switch (f.kind) {
    case K::kValue:
    case K::kLength:
      if (f.name == "population") return {"2"};  // even
      return {f.values.at(0) != f.lo ? f.lo : f.hi};
    case K::kChoice:
      for (const auto& c : f.choices)
        if (c != f.values.at(0)) return {c};
      return {};
    case K::kText:
      return {f.name == "object" ? "largest" : f.name + "-value"};
    case K::kTexts:
      return {"a.txt", "b.txt"};
    case K::kFlag:
      return {"true"};
    case K::kNumbers:
      return std::vector<std::string>(f.count ? f.count : 2, f.lo);
    case K::kOptional:
      return {f.lo};
  }
  return {};
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

/// The --print-config line of `name`, or "".
std::string config_line(const std::string& text, const std::string& name) {
  std::size_t at = 0;
  while ((at = text.find(name + ": ", at)) != std::string::npos) {
    if (at == 0 || text[at - 1] == '\n') return text.substr(at, text.find('\n', at) - at);
    at += 1;
  }
  return "";
}

/// What --print-config shows for a field set to `v`.
std::string shown(const ParamField& f, const std::vector<std::string>& v) {
  if (f.kind == ParamField::Kind::kNumbers || f.kind == ParamField::Kind::kTexts) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", \"" : "\"") + v[i] + "\"";
    return f.name + ": [" + s + "]";
  }
  return f.name + ": \"" + v.at(0) + "\"";
}

TEST(Params, EveryFieldRoundTripsThroughEveryBinding) {
  const std::vector<ParamField> fields = param_fields(PipelineParams{});
  ASSERT_GT(fields.size(), 60u);
  const std::string dir = test::temp_dir("params_round_trip");
  std::set<std::string> names;
  for (const ParamField& f : fields) {
    SCOPED_TRACE(f.name);
    EXPECT_TRUE(names.insert(f.name).second) << "two fields named " << f.name;
    const std::vector<std::string> v = other_value(f);
    ASSERT_FALSE(v.empty());
    // The Python keywords' binding: the field changes, and only that field.
    std::vector<std::string> args = {"--" + f.name};
    if (f.kind != ParamField::Kind::kFlag) args.push_back(joined(v));
    const PipelineParams p = params_from_args(args);
    const std::vector<ParamField> got = param_fields(p);
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (fields[i].name == f.name)
        EXPECT_NE(got[i].values, fields[i].values);
      else
        EXPECT_EQ(got[i].values, fields[i].values) << "set " << f.name << ", changed " << fields[i].name;
    }
    // The JSON echo, read back as a config file, gives the same params.
    {
      nlohmann::json g = {{"schema", "graspga.grasps/1"}, {"params", config_json(p)}};
      const std::string path = dir + "/echo_" + f.name + ".json";
      std::ofstream(path) << g.dump(2);
      PipelineParams back;
      back.config = path;
      resolve_params(back, {});
      EXPECT_EQ(param_fields(back).size(), got.size());
      const std::vector<ParamField> b = param_fields(back);
      for (std::size_t i = 0; i < b.size(); ++i) EXPECT_EQ(b[i].values, got[i].values) << b[i].name;
    }
    // The CLI option and a --config file, each seen by --print-config.
    const std::string want = shown(f, f.kind == ParamField::Kind::kFlag ? std::vector<std::string>{"true"} : v);
    const test::ProgramRun cli = test::run_graspga("plan x.png " + [&] {
      std::string a;
      for (const auto& s : args) a += "'" + s + "' ";
      return a;
    }() + "--print-config");
    ASSERT_EQ(cli.code, 0) << cli.out;
    EXPECT_EQ(config_line(cli.out, f.name).substr(0, want.size()), want) << cli.out.substr(0, 200);
    const std::string yaml = dir + "/" + f.name + ".yaml";
    {
      std::ofstream out(yaml);
      out << f.name << ": ";
      if (f.kind == ParamField::Kind::kNumbers || f.kind == ParamField::Kind::kTexts)
        out << "[" << joined(v) << "]\n";
      else
        out << "\"" << v.at(0) << "\"\n";
    }
    const test::ProgramRun cfg = test::run_graspga("plan x.png --config " + yaml + " --print-config");
    ASSERT_EQ(cfg.code, 0) << cfg.out;
    EXPECT_EQ(config_line(cfg.out, f.name).substr(0, want.size()), want);
  }
}

TEST(Params, PythonKeywordsAndConfigFollowTheCommandLinesRules) {
  // A bad name or value is a usage error naming it; given options win over the file; the
  // paper's preset leaves what was given.
  EXPECT_THROW(params_from_args({"--frobnicate", "3"}), Error);
  EXPECT_THROW(params_from_args({"--max-q", "-1"}), Error);
  EXPECT_THROW(params_from_args({"--seed", "-1"}), Error);
  EXPECT_THROW(params_from_args({"--friction", "nan"}), Error);
  EXPECT_THROW(params_from_args({"--crop", "1,2,3"}), Error);
  const std::string dir = test::temp_dir("params_rules");
  std::ofstream(dir + "/c.yaml") << "seed: 7\nmax-q: 44\n";
  const PipelineParams p = params_from_args({"--config", dir + "/c.yaml", "--seed", "3", "--paper", "--refine", "2"});
  EXPECT_EQ(p.planner.search.seed, 3u);
  EXPECT_EQ(p.planner.selection.max_q_mm, 44.0);
  EXPECT_EQ(p.planner.refinement.candidates, 2u);                   // given: the preset leaves it
  EXPECT_EQ(p.planner.problem.space, PlannerParams::paper().problem.space);  // not given: the preset's
  EXPECT_THROW(perception_from_args({"--seed", "3"}), Error);       // not a segment option
}

}  // namespace
}  // namespace graspga
