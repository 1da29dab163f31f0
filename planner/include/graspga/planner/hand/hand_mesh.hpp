#pragma once
/// @file
/// The hand drawn as triangles: its collision shapes posed by a kinematic state.
#include "graspga/core/mesh.hpp"
#include "graspga/planner/hand/hand_model.hpp"
#include "graspga/planner/hand/kinematics.hpp"

namespace graspga {

/// The hand's collision shapes as one triangle mesh, posed as in `state` (frame of the
/// state's base pose). For pictures and scene files.
TriangleMesh hand_mesh(const HandModel& hand, const HandState& state);

}  // namespace graspga
