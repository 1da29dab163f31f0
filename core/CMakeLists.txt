# The ground floor: errors, clouds, images, meshes and the mesh file formats, the work split
# over threads (parallel.hpp). Eigen and the threads library only.
find_package(Threads REQUIRED)
add_library(graspga_core src/cloud.cpp src/image.cpp src/mesh.cpp src/mesh_io.cpp src/atomic_file.cpp src/output_folder.cpp)
target_include_directories(graspga_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(graspga_core PUBLIC Eigen3::Eigen Threads::Threads)
