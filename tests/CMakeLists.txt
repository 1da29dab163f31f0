find_package(GTest REQUIRED)
include(GoogleTest)

function(graspga_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE graspga_evaluation graspga_reconstruction graspga_perception GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE GRASPGA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRASPGA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Under a sanitizer a test runs 5 to 20 times slower: it gets 900 s, not 300.
  set(timeout 300)
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    target_compile_definitions(${name} PRIVATE GRASPGA_SANITIZED=1)
    set(timeout 900)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout})
endfunction()

graspga_test(test_core core/test_random.cpp core/test_atomic_file.cpp core/test_parallel.cpp)
graspga_test(test_perception perception/test_io.cpp perception/test_camera.cpp perception/test_segmentation.cpp
             perception/test_any_camera.cpp perception/test_multiview.cpp perception/test_image_formats.cpp)
# The format tests write their files with the codec libraries themselves.
target_link_libraries(test_perception PRIVATE TIFF::TIFF JPEG::JPEG OpenEXR::OpenEXR)
graspga_test(test_reconstruction reconstruction/test_mesh.cpp reconstruction/test_object_model.cpp evaluation/test_scenegen.cpp)
graspga_test(test_cli apps/test_cli.cpp apps/test_plan.cpp apps/test_score.cpp apps/test_bad_inputs.cpp
             apps/test_outputs.cpp apps/test_params.cpp)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json graspga_pipeline yaml-cpp)
add_dependencies(test_cli graspga graspga-make-scenes)

graspga_test(test_planner planner/test_hands.cpp planner/test_evaluator.cpp planner/test_optimizers.cpp planner/test_grasp_quality.cpp
  planner/test_plan.cpp)
target_link_libraries(test_planner PRIVATE graspga_planner)
graspga_test(test_hot_path planner/test_no_allocation.cpp)
target_link_libraries(test_hot_path PRIVATE graspga_planner)
add_subdirectory(fuzz)

# view.html in a real browser: headless Chromium (Debian's package) driven over the DevTools
# protocol by tests/viewer/check_view.py; skipped (77) where Chromium is not installed.
foreach(case plan_depth_image segment_objects plan_mesh plan_unorganized evaluate_pictures)
  add_test(NAME Viewer.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/view_case.sh ${case} $<TARGET_FILE:graspga> ${PROJECT_SOURCE_DIR})
  set_tests_properties(Viewer.${case} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS browser)
endforeach()
