add_library(graspga_perception
  src/io_common.cpp
  src/io_pcl.cpp
  src/pcd_header.cpp
  src/io_image.cpp
  src/image_codecs.cpp
  src/camera.cpp
  src/preprocess.cpp
  src/segmentation.cpp
  src/pcl_instances.cpp
  src/input.cpp
  src/perceive.cpp
  src/multiview.cpp
  src/free_space.cpp
  src/scene_view.cpp
  src/overlay.cpp
  src/plot.cpp
  src/scene_page.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/scene_page_assets.cpp)
target_include_directories(graspga_perception PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Public interface: Eigen and the project's own types only. PCL, OpenCV and yaml-cpp are
# private: nothing that includes a perception header pays for their headers.
target_link_libraries(graspga_perception PUBLIC graspga_core
  PRIVATE ${GRASPGA_PCL_LIBRARIES} liblzf::liblzf opencv_core opencv_imgproc PNG::PNG TIFF::TIFF JPEG::JPEG OpenEXR::OpenEXR yaml-cpp nlohmann_json::nlohmann_json)
target_include_directories(graspga_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(graspga_perception PRIVATE ${PCL_DEFINITIONS})

# view.html's renderer: three.js r111 and its OrbitControls from Debian's libjs-three
# (scripts/setup.sh installs it), embedded with the page's own template and script at build
# time, so that the page opens from disk, offline, and the binary needs no file at run time.
set(GRASPGA_THREE_DIR /usr/share/javascript/three CACHE PATH "three.js (Debian package libjs-three)")
set(_three ${GRASPGA_THREE_DIR}/three.min.js)
set(_orbit ${GRASPGA_THREE_DIR}/examples/js/controls/OrbitControls.js)
foreach(f ${_three} ${_orbit})
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "${f} not found: view.html embeds three.js from Debian's libjs-three "
                        "(sudo apt-get install libjs-three; scripts/setup.sh does it), or set GRASPGA_THREE_DIR")
  endif()
endforeach()
set(_page ${CMAKE_CURRENT_SOURCE_DIR}/src/page)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/scene_page_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/scene_page_assets.cpp
          "-DASSETS=kThreeJs=${_three}|kOrbitControlsJs=${_orbit}|kTemplateHtml=${_page}/view.html|kAppJs=${_page}/view.js"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  DEPENDS ${_three} ${_orbit} ${_page}/view.html ${_page}/view.js ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  COMMENT "Embedding three.js and the view.html page"
  VERBATIM)
# GCC 12 warns inside Eigen's umeyama (PCL's ICP) about a 3-vector loaded as a packet: a known
# false positive of -Warray-bounds on Eigen 3.4.
set_source_files_properties(src/multiview.cpp PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
