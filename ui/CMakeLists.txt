# rovis_ui: the widgets, views and worker-thread glue of the operator application.
set(CMAKE_AUTOMOC ON)
file(GLOB _ui_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(rovis_ui STATIC ${_ui_src})
target_include_directories(rovis_ui PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rovis_ui PUBLIC Qt6::Widgets Qt6::OpenGLWidgets rovis_pipeline rovis_control
                      rovis_drivers rovis_sim ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS rovis_ui MODULES ${VTK_LIBRARIES})
qt_add_resources(rovis_ui rovis_ui_styles PREFIX /rovis BASE ${CMAKE_SOURCE_DIR}/resources
                 FILES ${CMAKE_SOURCE_DIR}/resources/ui/high_contrast.qss
                       ${CMAKE_SOURCE_DIR}/resources/ui/normal.qss)
# English source strings; German compiled by lrelease into :/i18n/rovis_de.qm.
qt_add_translations(rovis_ui TS_FILES ${CMAKE_SOURCE_DIR}/translations/rovis_de.ts
                    RESOURCE_PREFIX /i18n LUPDATE_OPTIONS -no-obsolete)
