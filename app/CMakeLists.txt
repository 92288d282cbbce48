add_executable(rovis-cli
  cli/main.cpp
  cli/args.cpp
  cli/chain_args.cpp
  cli/cmd_simulate.cpp
  cli/cmd_detect.cpp
  cli/cmd_demo.cpp
  cli/cmd_evaluate.cpp
  cli/cmd_train.cpp
  cli/cmd_surface.cpp
  cli/cmd_calibrate.cpp
  cli/cmd_capture.cpp)
target_include_directories(rovis-cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rovis-cli PRIVATE rovis_eval rovis_control rovis_drivers opencv_imgcodecs)
target_compile_definitions(rovis-cli PRIVATE ROVIS_RESOURCES_DIR="${CMAKE_SOURCE_DIR}/resources")

if(ROVIS_BUILD_GUI)
  add_subdirectory(gui)
endif()
