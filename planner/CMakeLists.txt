find_package(Threads REQUIRED)
find_package(fcl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(Qhull REQUIRED)
add_library(graspga_planner
  src/hand_loader.cpp
  src/kinematics.cpp
  src/search_space.cpp
  src/object_fields.cpp
  src/evaluator.cpp
  src/collision_checker.cpp
  src/hand_check.cpp
  src/optimizer.cpp
  src/ga.cpp
  src/baselines.cpp
  src/grasp_objective.cpp
  src/pregrasp.cpp
  src/grasp_quality.cpp
  src/potential_quality.cpp
  src/pipeline.cpp)
target_include_directories(graspga_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Public interface: Eigen and the project's types. URDF, YAML and FCL are private.
target_link_libraries(graspga_planner PUBLIC graspga_reconstruction PRIVATE fcl ${urdfdom_LIBRARIES} yaml-cpp Threads::Threads Qhull::qhull_r)
target_include_directories(graspga_planner SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_definitions(graspga_planner PRIVATE GRASPGA_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
