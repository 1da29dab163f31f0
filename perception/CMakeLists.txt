add_library(graspga_perception
  src/io_common.cpp
  src/io_pcl.cpp
  src/pcd_header.cpp
  src/io_image.cpp
  src/camera.cpp
  src/preprocess.cpp
  src/segmentation.cpp
  src/input.cpp
  src/perceive.cpp
  src/free_space.cpp
  src/scene_view.cpp
  src/overlay.cpp
  src/plot.cpp)
target_include_directories(graspga_perception PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Public interface: Eigen and the project's own types only. PCL, OpenCV and yaml-cpp are
# private: nothing that includes a perception header pays for their headers.
target_link_libraries(graspga_perception PUBLIC graspga_core
  PRIVATE ${PCL_LIBRARIES} opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp)
target_include_directories(graspga_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(graspga_perception PRIVATE ${PCL_DEFINITIONS})
