#include "graspga/planner/hand/hand_mesh.hpp"

#include <algorithm>
#include <cmath>

namespace graspga {

std::vector<TriangleMesh> hand_link_meshes(const HandModel& hand, const HandState& state) {
  std::vector<TriangleMesh> out(hand.links.size());
  for (std::size_t l = 0; l < hand.links.size(); ++l)
    for (const auto& s : hand.links[l].shapes) {
      TriangleMesh m;
      const float x = static_cast<float>(s.size.x()), y = static_cast<float>(s.size.y()),
                  z = static_cast<float>(s.size.z());
      if (s.type == ShapeType::kBox) {
        m = make_box(x, y, z);
        m.transform(Eigen::Isometry3f(Eigen::Translation3f(0, 0, -0.5f * z)));
      } else if (s.type == ShapeType::kCylinder) {
        m = make_revolution({{0, 0}, {x, 0}, {x, y}, {0, y}}, 16);
        m.transform(Eigen::Isometry3f(Eigen::Translation3f(0, 0, -0.5f * y)));
      } else if (s.type == ShapeType::kMesh) {
        m = *s.mesh;
      } else {
        std::vector<Eigen::Vector2f> profile;
        for (int k = 0; k <= 8; ++k)
          profile.emplace_back(x * std::sin(static_cast<float>(M_PI) * k / 8),
                               -x * std::cos(static_cast<float>(M_PI) * k / 8));
        m = make_revolution(profile, 16);
      }
      m.transform((state.X_OL[l] * s.X_LS).cast<float>());
      out[l].append(m);
    }
  return out;
}

TriangleMesh hand_mesh(const HandModel& hand, const HandState& state) {
  TriangleMesh out;
  for (const auto& m : hand_link_meshes(hand, state)) out.append(m);
  return out;
}

std::vector<PageMesh> hand_page_meshes(const HandModel& hand, const HandState& state, const std::string& layer,
                                       const Rgb8& color, float opacity) {
  std::vector<PageMesh> out;
  const std::vector<TriangleMesh> links = hand_link_meshes(hand, state);
  for (std::size_t l = 0; l < links.size(); ++l) {
    if (links[l].empty()) continue;
    const float shade = 0.8f + 0.1f * static_cast<float>(out.size() % 4);  // 0.8, 0.9, 1.0, 1.1
    Rgb8 c;
    for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(std::min(255.f, shade * color[k]));
    out.push_back({layer, links[l], c, opacity, true});
  }
  return out;
}

}  // namespace graspga
