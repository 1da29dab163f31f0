add_executable(bench_segmentation bench_segmentation.cpp)
target_link_libraries(bench_segmentation PRIVATE graspga_evaluation graspga_reconstruction graspga_perception benchmark::benchmark)

add_executable(eval_reconstruction eval_reconstruction.cpp)
target_link_libraries(eval_reconstruction PRIVATE graspga_evaluation graspga_reconstruction graspga_perception)
target_compile_definitions(eval_reconstruction PRIVATE GRASPGA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_evaluation bench_evaluation.cpp)
target_link_libraries(bench_evaluation PRIVATE graspga_planner graspga_evaluation benchmark::benchmark)
target_compile_definitions(bench_evaluation PRIVATE GRASPGA_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(bench_ga bench_ga.cpp)
target_link_libraries(bench_ga PRIVATE graspga_planner graspga_evaluation benchmark::benchmark)
target_compile_definitions(bench_ga PRIVATE GRASPGA_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(graspga-experiments experiments.cpp)
target_link_libraries(graspga-experiments PRIVATE graspga_planner graspga_evaluation CLI11::CLI11 opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(graspga-experiments SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(graspga-experiments PRIVATE GRASPGA_DATA_DIR="${PROJECT_SOURCE_DIR}/data" GRASPGA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(eval_any_scene eval_any_scene.cpp)
target_link_libraries(eval_any_scene PRIVATE graspga_planner graspga_evaluation)
