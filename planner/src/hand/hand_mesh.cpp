#include "graspga/planner/hand/hand_mesh.hpp"

#include <cmath>

namespace graspga {

TriangleMesh hand_mesh(const HandModel& hand, const HandState& state) {
  TriangleMesh out;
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
      out.append(m);
    }
  return out;
}

}  // namespace graspga
