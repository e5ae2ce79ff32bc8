find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(flypath-bench ${bench_sources})
# libtinygltf first (cli/CMakeLists.txt says why).
target_link_libraries(flypath-bench PRIVATE TinyGLTF::TinyGLTF flypath::warnings flypath::pipeline benchmark::benchmark TBB::tbb)
# The hand-drawn views of the scoring tests (tests/support/synthetic_view.h).
target_include_directories(flypath-bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(flypath-bench PRIVATE
  FLYPATH_SOURCE_SCENES_DIR="${FLYPATH_SOURCE_SCENES_DIR}")
