#include "hands_command.hpp"

#include "graspga/pipeline/exit_codes.hpp"

#include <filesystem>
#include <iomanip>
#include <iostream>

#include "graspga/core/error.hpp"
#include "graspga/planner/hand/hand_check.hpp"
#include "graspga/planner/hand/hand_model.hpp"
#include "graspga/planner/problem/search_space.hpp"

namespace graspga::app {

void add_hands_command(CLI::App& app, HandsOptions& o) {
  auto* cmd = app.add_subcommand("hands",
                                 "list the hand models found (bundled and on GRASPGA_HAND_PATH), "
                                 "or describe and check one");
  cmd->add_option("HAND", o.hand, "a hand name (barrett, human, parallel, ...) or the path to a hand's sidecar .yaml");
  cmd->add_flag("--check", o.check,
                "validate the hand: limits, contacts on link surfaces, self-collision at rest; "
                "exit 3 if there are problems");
}

int run_hands(const HandsOptions& o) {
  if (o.hand.empty()) {
    std::cout << std::left << std::setw(12) << "name" << std::setw(6) << "DOF" << std::setw(13) << "eigengrasps"
              << std::setw(10) << "contacts" << std::setw(8) << "links"
              << "file\n";
    for (const auto& path : list_hands()) {
      try {
        const HandModel h = load_hand(path);
        std::cout << std::left << std::setw(12) << h.name << std::setw(6) << h.dof_count() << std::setw(13)
                  << h.eigengrasp_count() << std::setw(10) << h.contacts.size() << std::setw(8) << h.links.size()
                  << path << "\n";
      } catch (const std::exception& e) {  // a bad file on the path is reported and skipped
        std::cout << std::left << std::setw(12) << std::filesystem::path(path).stem().string()
                  << "(does not load: " << e.what() << ")\n";
      }
    }
    std::cout << "search path:";
    for (const auto& d : hand_search_path()) std::cout << " " << d;
    std::cout << "\n";
    return 0;
  }
  const HandModel h = load_hand(find_hand(o.hand));
  std::cout << h.name << ": " << h.notes << "\n  " << h.dof_count() << " DOF, " << h.eigengrasp_count()
            << " eigengrasps, " << h.contacts.size() << " virtual contacts, " << h.links.size() << " links, "
            << h.joints.size() << " joints; reach " << static_cast<int>(std::lround(1000 * hand_reach_m(h)))
            << " mm\n  files: " << h.sidecar_path << ", " << h.urdf_path << "\n";
  for (const auto& d : h.dofs) {
    std::cout << "  dof " << d.name << " [" << d.lower << ", " << d.upper << "] (rad or m) ->";
    for (const auto& c : d.couplings) std::cout << " " << h.joints[static_cast<std::size_t>(c.joint)].name;
    if (d.close != 0) std::cout << "; closes " << (d.close > 0 ? "up" : "down") << (d.compliant ? ", compliant" : "");
    std::cout << "\n";
  }
  if (!o.check) return 0;
  const HandCheckReport r = check_hand(h);
  for (const auto& w : r.warnings) std::cout << "  warning: " << w << "\n";
  for (const auto& p : r.problems) std::cout << "  problem: " << p << "\n";
  std::cout << (r.ok() ? "check passed" : "check FAILED") << " (" << r.problems.size() << " problems, "
            << r.warnings.size() << " warnings)\n";
  return r.ok() ? 0 : exit_code(ErrorKind::kBadInput);
}

}  // namespace graspga::app
