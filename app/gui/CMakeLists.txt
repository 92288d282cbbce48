add_executable(rovis main.cpp)
target_link_libraries(rovis PRIVATE rovis_ui)
# Next to rovis-cli: build/app/rovis.
set_target_properties(rovis PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/app)
