# One static library per stage of the chain; a stage links only the stages it reads from.
function(rovis_stage name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(_src)
    add_library(rovis_${name} STATIC ${_src})
    set(_scope PUBLIC)
  else()  # a stage that is headers only
    add_library(rovis_${name} INTERFACE)
    set(_scope INTERFACE)
  endif()
  add_library(rovis::${name} ALIAS rovis_${name})
  target_include_directories(rovis_${name} ${_scope} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(rovis_${name} ${_scope} ${ARG_DEPS})
endfunction()

rovis_stage(common DEPS opencv_core opencv_imgproc)
rovis_stage(camera DEPS rovis_common opencv_calib3d Eigen3::Eigen)
rovis_stage(roi DEPS rovis_camera opencv_aruco)
rovis_stage(sim DEPS rovis_camera rovis_roi opencv_imgproc opencv_imgcodecs opencv_aruco
                     nlohmann_json::nlohmann_json)
rovis_stage(segmentation DEPS rovis_common)
rovis_stage(features DEPS rovis_segmentation)
rovis_stage(control DEPS rovis_segmentation opencv_imgproc)
rovis_stage(classify DEPS rovis_features)
rovis_stage(stereo DEPS rovis_camera rovis_features)
rovis_stage(pipeline DEPS rovis_roi rovis_segmentation rovis_features rovis_classify rovis_stereo
                          opencv_imgcodecs nlohmann_json::nlohmann_json)
rovis_stage(eval DEPS rovis_pipeline rovis_sim rovis_control)
