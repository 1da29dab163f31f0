// `--config` files, applied to the real `plan` command's options (every planner parameter
// with its range checks).
#include <CLI/CLI.hpp>

#include "../../apps/plan_command.hpp"
#include "../../apps/yaml_config.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = graspga::fuzz::write_input("config.yaml", data, size);
  CLI::App app;
  graspga::app::PlanOptions options;
  graspga::app::add_plan_command(app, options);
  CLI::App* plan = app.get_subcommand("plan");
  graspga::fuzz::expect_clean("apply_config_file", [&] { graspga::app::apply_config_file(*plan, path); });
  return 0;
}
