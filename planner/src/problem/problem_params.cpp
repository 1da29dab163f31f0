#include "graspga/planner/problem/problem_params.hpp"

namespace graspga {

template <>
const std::vector<std::pair<std::string, SpaceKind>>& enum_names<SpaceKind>() {
  static const std::vector<std::pair<std::string, SpaceKind>> names{{"paper", SpaceKind::kPaper},
                                                                    {"auto", SpaceKind::kAuto}};
  return names;
}
template <>
const std::vector<std::pair<std::string, QTarget>>& enum_names<QTarget>() {
  static const std::vector<std::pair<std::string, QTarget>> names{{"surface", QTarget::kSurface},
                                                                  {"points", QTarget::kPoints}};
  return names;
}
}  // namespace graspga
