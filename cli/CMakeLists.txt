add_executable(flypath
  main.cpp
  app.cpp
  common.cpp
  interrupt.cpp
  keyframe_ref.cpp
  plan_command.cpp
  render_job.cpp
  render_command.cpp
  video.cpp
  gltf_camera.cpp
  export_gltf_command.cpp
  run_command.cpp
  score_command.cpp
  still_command.cpp
  report.cpp
  report_command.cpp
  study.cpp
  study_command.cpp
)
target_include_directories(flypath PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flypath PRIVATE flypath::warnings flypath::pipeline CLI11::CLI11 TBB::tbb nlohmann_json::nlohmann_json
                      TinyGLTF::TinyGLTF)
install(TARGETS flypath RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
