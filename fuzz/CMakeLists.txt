# libFuzzer targets (scripts/fuzz.sh builds them with clang into build-fuzz and runs each).
# The libraries are instrumented with -fsanitize=fuzzer-no-link (scripts/fuzz.sh passes it in
# CMAKE_CXX_FLAGS) and ASan+UBSan (FLYPATH_SANITIZE); only the fuzzer executables link libFuzzer.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FLYPATH_BUILD_FUZZERS needs clang (libFuzzer): use scripts/fuzz.sh")
endif()

function(flypath_fuzzer name)
  add_executable(${name} ${ARGN})
  # libtinygltf first (cli/CMakeLists.txt says why).
  target_link_libraries(${name} PRIVATE TinyGLTF::TinyGLTF flypath::warnings flypath::pipeline)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

# Each target's body is in *_target.cpp (declared in fuzz_targets.h), which the regression
# tests (tests/*/fuzz_regression_test.cpp) compile too; *_fuzzer.cpp is libFuzzer's entry point.
# The model loader's targets: the same body on a file named with EXTENSION.
function(flypath_model_fuzzer name extension)
  flypath_fuzzer(${name} gltf_fuzzer.cpp gltf_target.cpp)
  target_compile_definitions(${name} PRIVATE FLYPATH_FUZZ_EXTENSION="${extension}")
endfunction()
flypath_model_fuzzer(fuzz_gltf_text .gltf)
flypath_model_fuzzer(fuzz_gltf_binary .glb)
flypath_model_fuzzer(fuzz_obj .obj)
flypath_model_fuzzer(fuzz_ply .ply)
# The point-cloud readers: XYZ/PTS text, and LAS (by its signature).
flypath_model_fuzzer(fuzz_xyz .xyz)
flypath_model_fuzzer(fuzz_las .las)
# STL, FBX, COLLADA, 3DS and OFF: a name no format claims, so the content decides.
flypath_model_fuzzer(fuzz_formats .model)
# Writes the compressed glTF seeds (Draco and meshopt data need their encoders).
add_executable(fuzz_compressed_seeds compressed_seeds.cpp)
target_link_libraries(fuzz_compressed_seeds PRIVATE flypath::warnings draco::draco
                      meshoptimizer::meshoptimizer nlohmann_json::nlohmann_json glm::glm
                      PkgConfig::webp PkgConfig::avif)
# It builds the documents with the tests' glTF builder (tests/support/gltf_builder.h).
target_include_directories(fuzz_compressed_seeds PRIVATE ${CMAKE_SOURCE_DIR}/tests)
flypath_fuzzer(fuzz_scene_file scene_file_fuzzer.cpp scene_file_target.cpp)
flypath_fuzzer(fuzz_path_file path_file_fuzzer.cpp path_file_target.cpp)

# The command line parser: the cli library, so the commands register their options exactly as
# the program does; the fuzzer parses and never runs them.
flypath_fuzzer(fuzz_cli_args cli_args_fuzzer.cpp)
target_link_libraries(fuzz_cli_args PRIVATE TinyGLTF::TinyGLTF flypath::cli)
