#include "graspga/planner/problem/collision_checker.hpp"

#include <fcl/fcl.h>

namespace graspga {

struct CollisionChecker::Impl {
  const HandModel* hand = nullptr;
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> object;
  bool table = true;
  // Prototypes built once, here, on one thread: FCL's CollisionObject constructor writes the
  // shared geometry's local bounding box (computeLocalAABB), so constructing objects of one
  // geometry in several threads is a data race (ThreadSanitizer found it). check() copies
  // them (the copy writes nothing shared) and moves the copies.
  std::vector<std::vector<fcl::CollisionObjectd>> link_objects;  // per link, per shape
  std::unique_ptr<fcl::CollisionObjectd> object_proto;
};

namespace {

std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> make_bvh(const TriangleMesh& mesh) {
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> v;
  std::vector<fcl::Triangle> t;
  for (const auto& p : mesh.vertices) v.emplace_back(p.cast<double>());
  for (const auto& tri : mesh.triangles)
    t.emplace_back(static_cast<std::size_t>(tri[0]), static_cast<std::size_t>(tri[1]),
                   static_cast<std::size_t>(tri[2]));
  bvh->beginModel();
  bvh->addSubModel(v, t);
  bvh->endModel();
  return bvh;
}

std::shared_ptr<fcl::CollisionGeometryd> make_shape(const CollisionShape& s) {
  switch (s.type) {
    case ShapeType::kBox:
      return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case ShapeType::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
    case ShapeType::kSphere:
      return std::make_shared<fcl::Sphered>(s.size.x());
    case ShapeType::kMesh:
      return make_bvh(*s.mesh);
  }
  return nullptr;
}

fcl::Transform3d to_fcl(const Eigen::Isometry3d& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

bool collide(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  fcl::CollisionRequestd req;
  fcl::CollisionResultd res;
  return fcl::collide(&a, &b, req, res) > 0;
}

}  // namespace

CollisionChecker::CollisionChecker(const HandModel& hand, const TriangleMesh& mesh, bool with_table)
    : impl_(std::make_unique<Impl>()) {
  impl_->hand = &hand;
  impl_->table = with_table;
  if (!mesh.empty()) impl_->object = make_bvh(mesh);
  for (const auto& link : hand.links) {
    std::vector<fcl::CollisionObjectd> objects;
    for (const auto& s : link.shapes) objects.emplace_back(make_shape(s), fcl::Transform3d::Identity());
    impl_->link_objects.push_back(std::move(objects));
  }
  if (impl_->object)
    impl_->object_proto = std::make_unique<fcl::CollisionObjectd>(impl_->object, fcl::Transform3d::Identity());
}

CollisionChecker::~CollisionChecker() = default;
CollisionChecker::CollisionChecker(CollisionChecker&&) noexcept = default;
CollisionChecker& CollisionChecker::operator=(CollisionChecker&&) noexcept = default;

CollisionReport CollisionChecker::check(const HandState& state, bool self_collision) const {
  CollisionReport r;
  const HandModel& hand = *impl_->hand;
  std::vector<std::vector<fcl::CollisionObjectd>> objs = impl_->link_objects;
  for (std::size_t l = 0; l < hand.links.size(); ++l)
    for (std::size_t s = 0; s < hand.links[l].shapes.size(); ++s) {
      objs[l][s].setTransform(to_fcl(state.X_OL[l] * hand.links[l].shapes[s].X_LS));
      objs[l][s].computeAABB();
    }
  const fcl::CollisionObjectd* object = impl_->object_proto.get();
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    bool hit = false;
    for (std::size_t s = 0; s < objs[l].size(); ++s) {
      if (object && collide(objs[l][s], *object)) {
        r.object = true;
        hit = true;
      }
      // The table: the shape's lowest point at or below z = 0, which is FCL's own half-space
      // test (a box's support, a mesh's vertices) without the traversal of the mesh's BVH.
      const CollisionShape& shape = hand.links[l].shapes[s];
      if (impl_->table && shape_lowest_z(shape, state.X_OL[l] * shape.X_LS) <= 0) {
        r.table = true;
        hit = true;
      }
    }
    if (hit) r.links.push_back(hand.links[l].name);
  }
  if (self_collision) {
    // Adjacent links touch by design: a link's parent, skipping shapeless links (two joints
    // at one place are modelled with an empty link between them).
    auto effective_parent = [&](std::size_t l) {
      int j = hand.links[l].parent_joint;
      while (j >= 0) {
        const int p = hand.joints[static_cast<std::size_t>(j)].parent_link;
        if (!hand.links[static_cast<std::size_t>(p)].shapes.empty()) return p;
        j = hand.links[static_cast<std::size_t>(p)].parent_joint;
      }
      return -1;
    };
    auto adjacent = [&](std::size_t a, std::size_t b) {
      return effective_parent(a) == static_cast<int>(b) || effective_parent(b) == static_cast<int>(a);
    };
    for (std::size_t a = 0; a < hand.links.size(); ++a)
      for (std::size_t b = a + 1; b < hand.links.size(); ++b) {
        if (adjacent(a, b)) continue;
        bool hit = false;
        for (const auto& oa : objs[a])
          for (const auto& ob : objs[b]) hit = hit || collide(oa, ob);
        if (hit) {
          r.self = true;
          r.self_pairs.emplace_back(hand.links[a].name, hand.links[b].name);
        }
      }
  }
  return r;
}

}  // namespace graspga
