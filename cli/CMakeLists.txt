add_executable(flypath
  main.cpp
  common.cpp
  keyframe_ref.cpp
  still_command.cpp
)
target_include_directories(flypath PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flypath PRIVATE flypath::warnings flypath::renderer flypath::scoring
                      flypath::planner CLI11::CLI11 TBB::tbb nlohmann_json::nlohmann_json)
install(TARGETS flypath RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
