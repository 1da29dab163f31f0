# The command-line programs: parse options, call the library, write files, map error kinds to
# exit codes (exit_codes.hpp). No algorithm lives here. The commands are a static library so
# that the fuzz harness of `--config` drives the real `plan` options.
add_library(graspga_cli STATIC segment_command.cpp hands_command.cpp plan_command.cpp yaml_config.cpp
            evaluate_command.cpp score_command.cpp view_page.cpp)
target_link_libraries(graspga_cli PUBLIC graspga_evaluation graspga_planner graspga_reconstruction graspga_perception
                      CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(graspga_cli PRIVATE GRASPGA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(graspga main.cpp)
target_link_libraries(graspga PRIVATE graspga_cli)

add_executable(graspga-make-scenes make_scenes.cpp)
target_link_libraries(graspga-make-scenes PRIVATE graspga_evaluation CLI11::CLI11)
