cmake_minimum_required(VERSION 3.25)
project(flypath VERSION 0.2.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# build/flypath and build/flypath-bench, where the README says they are.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

set(FLYPATH_IS_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(FLYPATH_BUILD_TESTS "Build the GoogleTest suite" ${FLYPATH_IS_TOP_LEVEL})
option(FLYPATH_BUILD_BENCH "Build flypath-bench" ${FLYPATH_IS_TOP_LEVEL})
option(FLYPATH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FLYPATH_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang; see scripts/fuzz.sh)" OFF)

include(GNUInstallDirs)

find_package(embree 3 REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio)
find_package(TBB REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(draco REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(assimp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(webp REQUIRED IMPORTED_TARGET libwebp)
pkg_check_modules(avif REQUIRED IMPORTED_TARGET libavif)
# nanoflann (Debian's libnanoflann-dev) is one header, without a CMake package there.
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
add_library(nanoflann INTERFACE IMPORTED)
target_include_directories(nanoflann SYSTEM INTERFACE ${NANOFLANN_INCLUDE_DIR})

# Warnings live in one INTERFACE target that every project target links privately.
add_library(flypath_warnings INTERFACE)
add_library(flypath::warnings ALIAS flypath_warnings)
target_compile_options(flypath_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wno-missing-field-initializers)
# GCC 12 reports -Wrestrict on std::string concatenation that cannot overlap (GCC bug 105329,
# fixed in 13); with warnings as errors in CI it would fail on correct code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(flypath_warnings INTERFACE -Wno-restrict)
endif()

add_library(flypath_options INTERFACE)
add_library(flypath::options ALIAS flypath_options)
if(FLYPATH_SANITIZE)
  # float-cast-overflow (a double too large for the integer or float it is converted to) is not
  # part of GCC's "undefined" group; every report aborts the run (-fno-sanitize-recover=all).
  target_compile_options(flypath_options INTERFACE -fsanitize=address,undefined,float-cast-overflow
                         -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(flypath_options INTERFACE -fsanitize=address,undefined,float-cast-overflow)
endif()

# Where the built-in scenes are found: an installed tree first, then the source tree.
set(FLYPATH_SOURCE_SCENES_DIR ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
set(FLYPATH_INSTALL_SCENES_DIR ${CMAKE_INSTALL_DATADIR}/flypath/scenes)

# flypath_module(NAME SOURCES ... [PUBLIC deps ...] [PRIVATE deps ...]): the static library
# flypath::NAME from the module folder, its public headers in include/, private ones in src/.
function(flypath_module name)
  cmake_parse_arguments(arg "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(flypath_${name} STATIC ${arg_SOURCES})
  add_library(flypath::${name} ALIAS flypath_${name})
  target_include_directories(flypath_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(flypath_${name} PUBLIC ${arg_PUBLIC}
                        PRIVATE flypath::warnings ${arg_PRIVATE})
  set_target_properties(flypath_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# One library per module, each depending only on the ones above it (docs/architecture.md "Modules").
add_subdirectory(core)
add_subdirectory(assets)
add_subdirectory(renderer)
add_subdirectory(scoring)
add_subdirectory(planner)
add_subdirectory(pipeline)
add_subdirectory(report)
add_subdirectory(scenes)
add_subdirectory(cli)

if(FLYPATH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLYPATH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FLYPATH_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

install(DIRECTORY scenes/shipwreck scenes/site DESTINATION ${FLYPATH_INSTALL_SCENES_DIR})
