# The command-line programs: parse options, call the library, write files, map error kinds to
# exit codes (exit_codes.hpp). No algorithm lives here.
add_executable(graspga main.cpp segment_command.cpp hands_command.cpp plan_command.cpp yaml_config.cpp evaluate_command.cpp score_command.cpp)
target_link_libraries(graspga PRIVATE graspga_evaluation graspga_planner graspga_reconstruction graspga_perception CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(graspga PRIVATE GRASPGA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(graspga-make-scenes make_scenes.cpp)
target_link_libraries(graspga-make-scenes PRIVATE graspga_evaluation CLI11::CLI11)
