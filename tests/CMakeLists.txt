find_package(GTest REQUIRED)
include(GoogleTest)

set(ROVIS_TEST_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Shared test data (real stereo chessboard images)")

# One test executable per stage folder under tests/core: rovis_<stage>_test.
file(GLOB _stage_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/core/*)
foreach(_dir ${_stage_dirs})
  get_filename_component(_stage ${_dir} NAME)
  file(GLOB _src CONFIGURE_DEPENDS ${_dir}/*_test.cpp)
  if(NOT _src)
    continue()
  endif()
  add_executable(rovis_${_stage}_test ${_src})
  target_link_libraries(rovis_${_stage}_test PRIVATE rovis_eval rovis_control GTest::gtest
                        GTest::gtest_main)
  if(TARGET rovis_${_stage})  # a stage outside the evaluation's dependencies (e.g. drivers)
    target_link_libraries(rovis_${_stage}_test PRIVATE rovis_${_stage})
  endif()
  target_compile_definitions(rovis_${_stage}_test PRIVATE
      ROVIS_TEST_DATA_DIR="${ROVIS_TEST_DATA_DIR}"
      ROVIS_RESOURCES_DIR="${CMAKE_SOURCE_DIR}/resources")
  gtest_discover_tests(rovis_${_stage}_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

add_subdirectory(app)
# The chain on scenes drawn by VTK instead of core/sim (tests/support/vtk_desk): needs X.
if(TARGET rovis_vtk_desk)
  add_executable(rovis_vtk_desk_test vtk/vtk_desk_test.cpp)
  target_link_libraries(rovis_vtk_desk_test PRIVATE rovis_eval rovis_vtk_desk GTest::gtest
                        GTest::gtest_main)
  add_test(NAME rovis_vtk_desk_test
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ui/run_under_x.sh $<TARGET_FILE:rovis_vtk_desk_test>)
  set_tests_properties(rovis_vtk_desk_test PROPERTIES TIMEOUT 600)
endif()
if(ROVIS_BUILD_GUI)
  add_subdirectory(ui)
endif()
