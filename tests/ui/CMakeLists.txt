# GUI tests: one process (the window is expensive to bring up) under a private X server.
# run_under_x.sh starts xvfb-run when there is no display, with QT_QPA_PLATFORM=xcb.
find_package(Qt6 REQUIRED COMPONENTS Test)
file(GLOB _ui_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(rovis_ui_test ${_ui_tests} ui_test_main.cpp)
target_link_libraries(rovis_ui_test PRIVATE rovis_ui Qt6::Test GTest::gtest)
set(ROVIS_UI_TEST_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${ROVIS_UI_TEST_OUT})
target_compile_definitions(rovis_ui_test PRIVATE ROVIS_UI_TEST_OUT="${ROVIS_UI_TEST_OUT}"
                           ROVIS_APP="$<TARGET_FILE:rovis>")
add_dependencies(rovis_ui_test rovis)
find_program(XVFB_RUN xvfb-run)
if(NOT XVFB_RUN)
  message(WARNING "xvfb-run not found: the GUI tests need a display (apt-get install xvfb xauth)")
endif()
add_test(NAME rovis_ui_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_under_x.sh $<TARGET_FILE:rovis_ui_test>)
# Alone: it measures frame rates and needs both cores.
set_tests_properties(rovis_ui_test PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
