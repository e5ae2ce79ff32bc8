# The wreck generator: writes scenes/shipwreck/wreck.glb, byte-identical from its seed.
add_executable(flypath-wreckgen generate_wreck.cpp wreck_glb.cpp)
target_link_libraries(flypath-wreckgen PRIVATE flypath::warnings flypath::options glm::glm
                      TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
