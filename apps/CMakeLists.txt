# The command-line programs: parse options, call the library, write files, map error kinds to
# exit codes (exit_codes.hpp). No algorithm lives here. The commands are a static library so
# that the fuzz harness of `--config` drives the real `plan` options.
add_library(graspga_cli STATIC segment_command.cpp hands_command.cpp plan_command.cpp yaml_config.cpp
            evaluate_command.cpp score_command.cpp)
target_link_libraries(graspga_cli PUBLIC graspga_evaluation graspga_pipeline
                      CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(graspga_cli PRIVATE GRASPGA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(graspga main.cpp)
target_link_libraries(graspga PRIVATE graspga_cli)
# `graspga batch` / `manifest` run the Python package with the Python it was built for: the
# system's, where Debian's numpy, pytest and Dask are (not a pyenv or conda python3 earlier on
# PATH); -DPYTHON_EXECUTABLE=... chooses another. python/ builds the module for the same one.
if(NOT PYTHON_EXECUTABLE)
  if(EXISTS /usr/bin/python3)
    set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
  else()
    find_program(PYTHON_EXECUTABLE python3)
  endif()
endif()
target_compile_definitions(graspga PRIVATE GRASPGA_PYTHON_EXECUTABLE="${PYTHON_EXECUTABLE}")

add_executable(graspga-make-scenes make_scenes.cpp)
target_link_libraries(graspga-make-scenes PRIVATE graspga_evaluation graspga_pipeline CLI11::CLI11)

# `cmake --install build`: the programs, and the bundled hands where the installed programs look
# (PREFIX/share/graspga/hands, beside bin/); the Python package: python/CMakeLists.txt.
install(TARGETS graspga graspga-make-scenes RUNTIME DESTINATION bin)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/hands/ DESTINATION share/graspga/hands)
