# Benchmarks on ground truth: the scene generator, the judge on the true mesh and the
# benchmark loop behind `graspga evaluate`. The planner knows nothing of it.
add_library(graspga_evaluation src/scenegen.cpp src/ground_truth.cpp src/benchmark.cpp)
target_include_directories(graspga_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(graspga_evaluation PUBLIC graspga_planner graspga_reconstruction graspga_perception
  PRIVATE nlohmann_json::nlohmann_json)
