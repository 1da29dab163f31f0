find_package(Threads REQUIRED)
find_package(fcl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(Qhull REQUIRED)
add_library(graspga_planner
  src/hand/hand_loader.cpp
  src/hand/hand_check.cpp
  src/hand/hand_mesh.cpp
  src/hand/kinematics.cpp
  src/problem/search_space.cpp
  src/problem/object_fields.cpp
  src/problem/object_geometry.cpp
  src/problem/potential_quality.cpp
  src/problem/evaluator.cpp
  src/problem/collision_checker.cpp
  src/problem/grasp_problem.cpp
  src/problem/problem_params.cpp
  src/search/optimizer.cpp
  src/search/ga.cpp
  src/search/baselines.cpp
  src/search/grasp_objective.cpp
  src/grasp/pregrasp.cpp
  src/grasp/execution.cpp
  src/grasp/wrench_quality.cpp
  src/grasp/score.cpp
  src/plan/params.cpp
  src/plan/planner.cpp
  src/plan/diagnosis.cpp)
target_include_directories(graspga_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Public interface: Eigen and the project's types. URDF, YAML and FCL are private.
target_link_libraries(graspga_planner PUBLIC graspga_reconstruction PRIVATE fcl ${urdfdom_LIBRARIES} yaml-cpp Threads::Threads Qhull::qhull_r)
target_include_directories(graspga_planner SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(graspga_planner PRIVATE GRASPGA_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
