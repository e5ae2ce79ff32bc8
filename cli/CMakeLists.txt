# The commands as a library (the argument fuzzer links it too); main.cpp alone is the program.
add_library(flypath_cli STATIC
  app.cpp
  common.cpp
  interrupt.cpp
  keyframe_ref.cpp
  plan_job.cpp
  plan_command.cpp
  render_job.cpp
  render_command.cpp
  encode_job.cpp
  encode_command.cpp
  video.cpp
  export_gltf_command.cpp
  run_command.cpp
  score_command.cpp
  still_command.cpp
  report_command.cpp
  study_command.cpp
)
add_library(flypath::cli ALIAS flypath_cli)
target_compile_definitions(flypath_cli PRIVATE FLYPATH_VERSION="${PROJECT_VERSION}")
target_include_directories(flypath_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The cli headers take CLI11 and TBB's global_control (thread limits) as they are.
target_link_libraries(flypath_cli PUBLIC flypath::report CLI11::CLI11 TBB::tbb
                      PRIVATE flypath::warnings nlohmann_json::nlohmann_json fmt::fmt)

add_executable(flypath main.cpp)
# libtinygltf first: libdraco (which assets and libassimp link) exports the tinygltf it bundles,
# another version, and the program's tinygltf calls bind to whichever comes first on the link
# line. (Linking Draco statically is worse: its archive brings that tinygltf into the program.)
target_link_libraries(flypath PRIVATE TinyGLTF::TinyGLTF flypath::warnings flypath::cli)
install(TARGETS flypath RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
