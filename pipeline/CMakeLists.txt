# The pipeline: the parameters of every stage (one protocol, graspga/core/params.hpp), the
# source, perception to plan in one call, the result's JSON and the output files. The CLI, the
# Python module and `evaluate` all call it.
add_library(graspga_pipeline src/params.cpp src/pipeline.cpp src/result_json.cpp src/outputs.cpp src/view_page.cpp)
target_include_directories(graspga_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(graspga_pipeline PUBLIC graspga_planner graspga_reconstruction graspga_perception
  nlohmann_json::nlohmann_json PRIVATE yaml-cpp)
