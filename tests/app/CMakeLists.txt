# End-to-end tests of rovis-cli: real processes, real files, exit codes and messages.
add_executable(rovis_cli_test cli_test.cpp)
target_link_libraries(rovis_cli_test PRIVATE nlohmann_json::nlohmann_json opencv_imgcodecs opencv_calib3d
                      opencv_imgproc opencv_videoio GTest::gtest GTest::gtest_main)
target_compile_definitions(rovis_cli_test PRIVATE ROVIS_CLI="$<TARGET_FILE:rovis-cli>")
add_dependencies(rovis_cli_test rovis-cli)
gtest_discover_tests(rovis_cli_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
