// graspga: vision-driven grasp planning from the command line.
#include <CLI/CLI.hpp>
#include <malloc.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "graspga/core/error.hpp"
#include "graspga/pipeline/exit_codes.hpp"
#include "evaluate_command.hpp"
#include "hands_command.hpp"
#include "plan_command.hpp"
#include "score_command.hpp"
#include "segment_command.hpp"

namespace {

/// `graspga batch` and `graspga manifest` are the Python package's (Dask is Python): this
/// program runs `python3 -m graspga NAME ARGS...`, with the build tree's package on
/// PYTHONPATH when it is there (an installed package is on the system Python's path).
int run_python_command(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (!ec) {
    const fs::path package = exe.parent_path().parent_path() / "python";
    if (fs::is_regular_file(package / "graspga" / "__init__.py")) {
      const char* old = std::getenv("PYTHONPATH");
      const std::string path = package.string() + (old && *old ? ":" + std::string(old) : "");
      ::setenv("PYTHONPATH", path.c_str(), 1);
    }
    if (fs::exists(exe.parent_path() / "graspga-make-scenes"))
      ::setenv("GRASPGA_MAKE_SCENES", (exe.parent_path() / "graspga-make-scenes").c_str(), 0);
  }
  const char* python = std::getenv("GRASPGA_PYTHON");
  if (!python || !*python) python = GRASPGA_PYTHON_EXECUTABLE;
  std::vector<std::string> args = {python, "-m", "graspga"};
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  ::execv(python, cargs.data());
  std::cerr << "graspga: error: `graspga " << argv[1] << "` runs the Python package with " << python
            << ", which could not be started (" << std::strerror(errno)
            << "); install python3, or set GRASPGA_PYTHON to a Python with the graspga module\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace graspga;
  // glibc gives freed memory back to the kernel past 128 KiB at the top of the heap, and a
  // plan frees and allocates its grids, clouds and images again and again: every page comes
  // back through a page fault (about a sixth of a segmentation's time here). Kept instead
  // (the peak is the same; a plan's RSS ends higher, 144 -> 161 MB): 1.18 -> 1.15 s.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest: blocks up to 32 MiB from the heap
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);
  if (argc > 1 && (std::string(argv[1]) == "batch" || std::string(argv[1]) == "manifest"))
    return run_python_command(argc, argv);
  CLI::App app{
      "graspga: a grasp planner driven by vision. A depth image or a PCD/PLY cloud goes in; the table is\n"
      "removed, the object segmented and meshed; a genetic algorithm plans the pregrasp.\n"
      "Units: metres and the camera optical frame at every interface.\n" +
      exit_codes_help()};
  app.require_subcommand(1);
  app.set_version_flag("--version", "graspga 0.1.0");
  app::SegmentOptions seg;
  app::add_segment_command(app, seg);
  app::HandsOptions hands;
  app::add_hands_command(app, hands);
  app::PlanOptions plan;
  app::add_plan_command(app, plan);
  app::EvaluateOptions evaluate;
  app::add_evaluate_command(app, evaluate);
  app::ScoreOptions score;
  app::add_score_command(app, score);
  // Listed for --help; run by run_python_command() before parsing.
  app.add_subcommand("batch",
                     "plan every scene of a manifest, one JSON line each, on a Dask cluster or this machine's cores "
                     "(resumable; Python: graspga batch --help)");
  app.add_subcommand("manifest",
                     "write a batch manifest for folders of depth images, clouds and meshes "
                     "(graspga manifest --help)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }
  try {
    if (app.got_subcommand("segment")) return app::run_segment(seg);
    if (app.got_subcommand("hands")) return app::run_hands(hands);
    if (app.got_subcommand("plan")) return app::run_plan(plan);
    if (app.got_subcommand("evaluate")) return app::run_evaluate(evaluate);
    if (app.got_subcommand("score")) return app::run_score(score);
  } catch (const Error& e) {
    std::cerr << "graspga: error: " << e.what() << "\n";
    return exit_code(e.kind());
  } catch (const std::exception& e) {
    std::cerr << "graspga: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return 0;
}
