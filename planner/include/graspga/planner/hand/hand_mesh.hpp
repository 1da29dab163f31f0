#pragma once
/// @file
/// The hand drawn as triangles: its collision shapes posed by a kinematic state.
#include <vector>

#include "graspga/core/mesh.hpp"
#include "graspga/perception/scene_page.hpp"
#include "graspga/planner/hand/hand_model.hpp"
#include "graspga/planner/hand/kinematics.hpp"

namespace graspga {

/// The hand's collision shapes as one triangle mesh, posed as in `state` (frame of the
/// state's base pose). For pictures and scene files.
TriangleMesh hand_mesh(const HandModel& hand, const HandState& state);
/// The same, one mesh per link (in `hand.links` order; empty for a link without shapes).
std::vector<TriangleMesh> hand_link_meshes(const HandModel& hand, const HandState& state);
/// The hand's links as view.html meshes on one layer, flat-shaded, in `color` with each link a
/// little lighter or darker than the one before it (so that links and fingers read apart).
std::vector<PageMesh> hand_page_meshes(const HandModel& hand, const HandState& state, const std::string& layer,
                                       const Rgb8& color, float opacity = 1.f);

}  // namespace graspga
