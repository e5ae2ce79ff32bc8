find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module; one gtest file per source file it tests:
# tests/<module>/<name>_test.cpp.
function(flypath_module_tests module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  set(target flypath_${module}_tests)
  add_executable(${target} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                             ${CMAKE_SOURCE_DIR}/renderer/src ${CMAKE_SOURCE_DIR}/assets/src
                             ${CMAKE_SOURCE_DIR}/report/src
                             ${CMAKE_SOURCE_DIR}/fuzz)
  target_include_directories(${target} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  # libtinygltf first (cli/CMakeLists.txt says why).
  target_link_libraries(${target} PRIVATE TinyGLTF::TinyGLTF flypath::warnings flypath::core flypath::assets
                        flypath::renderer flypath::scoring flypath::planner flypath::pipeline flypath::report GTest::gtest GTest::gtest_main TinyGLTF::TinyGLTF
                        nlohmann_json::nlohmann_json TBB::tbb ${OpenCV_LIBS}
                        OpenImageIO::OpenImageIO)
  target_compile_definitions(${target} PRIVATE
    FLYPATH_SOURCE_SCENES_DIR="${FLYPATH_SOURCE_SCENES_DIR}"
    FLYPATH_BINARY="$<TARGET_FILE:flypath>"
    FLYPATH_WRECKGEN_BINARY="$<TARGET_FILE:flypath-wreckgen>"
    FLYPATH_TEST_TMP="${CMAKE_BINARY_DIR}/test-tmp"
    FLYPATH_FUZZ_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/fuzz")
  # Only the cli and scenes suites run the programs; the others need not wait for them (the
  # sanitizer run, scripts/sanitize.sh, builds just those).
  if(module STREQUAL "cli" OR module STREQUAL "scenes")
    add_dependencies(${target} flypath flypath-wreckgen)
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(module core assets renderer scoring planner pipeline report scenes cli)
  flypath_module_tests(${module})
endforeach()

# The format tests write Draco- and meshopt-compressed files, and WebP and AVIF textures, with the
# libraries' own encoders.
target_link_libraries(flypath_assets_tests PRIVATE draco::draco meshoptimizer::meshoptimizer
                      PkgConfig::webp PkgConfig::avif)

# The fuzz targets' bodies (fuzz/*_target.cpp): the fuzz_regression_test.cpp files replay the
# stored findings (data/fuzz/TARGET/) through them, exactly as libFuzzer ran them.
target_sources(flypath_assets_tests PRIVATE ${CMAKE_SOURCE_DIR}/fuzz/gltf_target.cpp
               ${CMAKE_SOURCE_DIR}/fuzz/scene_file_target.cpp)
target_sources(flypath_pipeline_tests PRIVATE ${CMAKE_SOURCE_DIR}/fuzz/path_file_target.cpp)
# The generated closed model of the large-model benchmarks (bench/closed_model.h).
target_sources(flypath_renderer_tests PRIVATE ${CMAKE_SOURCE_DIR}/bench/closed_model.cpp)
target_include_directories(flypath_renderer_tests PRIVATE ${CMAKE_SOURCE_DIR}/bench)
