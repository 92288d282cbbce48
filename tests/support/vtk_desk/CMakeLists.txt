# The VTK desk renderer: the simulator's scenes drawn by another renderer (VTK's OpenGL), for
# the test that the chain is not fitted to core/sim and for bench/vtk_scenes.cpp. Needs VTK
# (found with the GUI) and an X display when it runs.
add_library(rovis_vtk_desk STATIC vtk_desk_renderer.cpp vtk_desk_textures.cpp)
target_include_directories(rovis_vtk_desk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(rovis_vtk_desk PUBLIC rovis_sim PRIVATE ${VTK_LIBRARIES} ${OpenCV_LIBS})
vtk_module_autoinit(TARGETS rovis_vtk_desk MODULES ${VTK_LIBRARIES})
