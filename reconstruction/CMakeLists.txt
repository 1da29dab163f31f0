add_library(graspga_reconstruction src/object_model.cpp src/meshing.cpp)
target_include_directories(graspga_reconstruction PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(graspga_reconstruction PUBLIC graspga_perception PRIVATE ${GRASPGA_PCL_LIBRARIES})
# PCL (qhull, Poisson, greedy projection) is private: only meshing.cpp includes it.
target_include_directories(graspga_reconstruction SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
