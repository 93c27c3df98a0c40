cmake_minimum_required(VERSION 3.25)
project(lumicap VERSION 0.1.0 LANGUAGES C CXX)

# One build description for both targets:
#   native     lumicap_core + GoogleTest executable against Debian's OpenCV (ctest)
#   emscripten lumicap_core + the same tests run under Node, and the web module
# See CMakePresets.json; tools/build.mjs drives it.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LUMICAP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LUMICAP_SANITIZE "Native debug build with AddressSanitizer and UBSan" OFF)

# ---- Header-only dependencies, staged so /usr/include never reaches emscripten ----
set(LUMICAP_STAGED_INCLUDE "${CMAKE_BINARY_DIR}/staged-include")
set(LUMICAP_HEADER_SOURCES
  "/usr/include/glm"
  "/usr/include/nlohmann"
  "/usr/include/tiny_gltf.h"
  "/usr/include/stb/stb_image.h"
  "/usr/include/stb/stb_image_write.h")
foreach(src IN LISTS LUMICAP_HEADER_SOURCES)
  if(NOT EXISTS "${src}")
    message(FATAL_ERROR "Missing header dependency ${src}: run 'npm run setup' (installs libglm-dev, libtinygltf-dev, nlohmann-json3-dev, libstb-dev).")
  endif()
  file(COPY "${src}" DESTINATION "${LUMICAP_STAGED_INCLUDE}")
endforeach()

# ---- Where set-up keeps fetched sources and assets (tools/lib/common.mjs cacheRoot) ----
if(DEFINED ENV{LUMICAP_CACHE})
  set(LUMICAP_CACHE_DIR "$ENV{LUMICAP_CACHE}")
else()
  set(LUMICAP_CACHE_DIR "$ENV{HOME}/.cache/lumicap")
endif()
set(LUMICAP_ASSETS_DIR "${LUMICAP_CACHE_DIR}/assets")

# ---- Mesh decompression: the upstream decoders ----
# KHR_draco_mesh_compression (Draco 1.5.5) and EXT_meshopt_compression (meshoptimizer
# 0.18). The native build links Debian's own binaries (libdraco-dev,
# libmeshoptimizer-dev): the upstream decoders as Debian ships them, the reference
# the wasm build is tested against. The wasm core and the ASan/libFuzzer build compile
# the same versions from Debian's source packages, unpacked by set-up
# (tools/lib/decoder-sources.mjs).
set(LUMICAP_DRACO_ROOT "${LUMICAP_CACHE_DIR}/src/draco/draco-src")
set(LUMICAP_MESHOPT_ROOT "${LUMICAP_CACHE_DIR}/src/meshoptimizer/meshoptimizer-src")
if(EMSCRIPTEN OR LUMICAP_FUZZ)
  set(LUMICAP_DECODERS_FROM_SOURCE ON)
else()
  set(LUMICAP_DECODERS_FROM_SOURCE OFF)
endif()
if(LUMICAP_DECODERS_FROM_SOURCE)
foreach(root IN ITEMS "${LUMICAP_DRACO_ROOT}" "${LUMICAP_MESHOPT_ROOT}")
  if(NOT EXISTS "${root}/.unpacked")
    message(FATAL_ERROR "Missing decoder sources in ${root}: run 'npm run setup' (unpacks Debian's draco and meshoptimizer sources).")
  endif()
endforeach()
# Draco's decoder file lists, read from Draco's own CMakeLists (the lists its
# emscripten decoder build uses), so no file list is copied here.
file(READ "${LUMICAP_DRACO_ROOT}/CMakeLists.txt" LUMICAP_DRACO_CMAKE)
set(LUMICAP_DRACO_SOURCES "")
foreach(list_name IN ITEMS draco_attributes_sources draco_compression_attributes_dec_sources
    draco_compression_attributes_pred_schemes_dec_sources draco_compression_bit_coders_sources
    draco_compression_decode_sources draco_compression_entropy_sources draco_compression_mesh_traverser_sources
    draco_compression_mesh_dec_sources draco_compression_options_sources draco_compression_point_cloud_dec_sources
    draco_core_sources draco_mesh_sources draco_metadata_dec_sources draco_metadata_sources
    draco_point_cloud_sources draco_points_dec_sources)
  string(REGEX MATCH "list\\([ \n]*APPEND[ \n]+${list_name}[ \n]+([^)]*)\\)" found "${LUMICAP_DRACO_CMAKE}")
  if(NOT found)
    message(FATAL_ERROR "Draco's CMakeLists.txt has no list ${list_name}: unexpected Draco version")
  endif()
  string(REGEX MATCHALL "\"[$]{draco_src_root}/[^\"]+[.]cc\"" files "${CMAKE_MATCH_1}")
  foreach(f IN LISTS files)
    string(REPLACE "\"" "" f "${f}")
    string(REPLACE "\${draco_src_root}" "${LUMICAP_DRACO_ROOT}/src/draco" f "${f}")
    list(APPEND LUMICAP_DRACO_SOURCES "${f}")
  endforeach()
endforeach()
list(REMOVE_DUPLICATES LUMICAP_DRACO_SOURCES)
# Draco's generated feature header: Debian's own (/usr/include/draco/draco_features.h)
# without the transcoder, which is not decoding.
file(WRITE "${CMAKE_BINARY_DIR}/draco-features/draco/draco_features.h"
  "#pragma once\n#define DRACO_POINT_CLOUD_COMPRESSION_SUPPORTED\n#define DRACO_MESH_COMPRESSION_SUPPORTED\n"
  "#define DRACO_NORMAL_ENCODING_SUPPORTED\n#define DRACO_STANDARD_EDGEBREAKER_SUPPORTED\n"
  "#define DRACO_PREDICTIVE_EDGEBREAKER_SUPPORTED\n#define DRACO_BACKWARDS_COMPATIBILITY_SUPPORTED\n"
  "#define DRACO_ATTRIBUTE_INDICES_DEDUPLICATION_SUPPORTED\n#define DRACO_ATTRIBUTE_VALUES_DEDUPLICATION_SUPPORTED\n")
set(LUMICAP_MESHOPT_SOURCES "${LUMICAP_MESHOPT_ROOT}/src/vertexcodec.cpp" "${LUMICAP_MESHOPT_ROOT}/src/indexcodec.cpp" "${LUMICAP_MESHOPT_ROOT}/src/vertexfilter.cpp")
# One static library of both decoders; upstream code, so lumicap's warnings stay off it.
function(lumicap_add_decoders name)
  add_library(${name} STATIC ${LUMICAP_DRACO_SOURCES} ${LUMICAP_MESHOPT_SOURCES})
  target_include_directories(${name} SYSTEM PUBLIC "${LUMICAP_DRACO_ROOT}/src" "${CMAKE_BINARY_DIR}/draco-features" "${LUMICAP_MESHOPT_ROOT}/src")
  target_compile_options(${name} PRIVATE -w ${ARGN})
endfunction()
else()
  find_package(draco 1.5 REQUIRED CONFIG)
  find_package(meshoptimizer 0.18 REQUIRED CONFIG)
  add_library(lumicap_decoders INTERFACE)
  target_link_libraries(lumicap_decoders INTERFACE draco::draco meshoptimizer::meshoptimizer)
endif()

# ---- Fuzz build (clang, parsers only, no OpenCV): npm run fuzz, and briefly in npm test ----
# libFuzzer targets for every parser in the core (glTF JSON, .glb, scheduler state),
# and the parsers' GoogleTests, all under AddressSanitizer and UBSan.
option(LUMICAP_FUZZ "Parsers only, built with clang: libFuzzer targets and their tests under ASan and UBSan" OFF)
if(LUMICAP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LUMICAP_FUZZ needs clang (libFuzzer): use the 'fuzz' preset")
  endif()
  set(LUMICAP_SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
  add_library(lumicap_parsers STATIC
    wasm-core/src/gltf/gltf_loader.cpp
    wasm-core/src/gltf/gltf_json_guard.cpp
    wasm-core/src/gltf/gltf_decompress.cpp
    wasm-core/src/scheduling/capture_scheduler.cpp
    wasm-core/src/scheduling/state_codec.cpp
    wasm-core/src/grid/cube_faces.cpp
    wasm-core/src/grid/direction_cones.cpp
    wasm-core/src/grid/probe_grid.cpp)
  target_include_directories(lumicap_parsers PUBLIC wasm-core/include)
  target_include_directories(lumicap_parsers SYSTEM PUBLIC "${LUMICAP_STAGED_INCLUDE}")
  target_compile_options(lumicap_parsers PUBLIC ${LUMICAP_SAN} -fsanitize=fuzzer-no-link)
  lumicap_add_decoders(lumicap_decoders_san ${LUMICAP_SAN} -fsanitize=fuzzer-no-link)
  target_link_libraries(lumicap_parsers PUBLIC lumicap_decoders_san)
  target_link_options(lumicap_parsers PUBLIC -fsanitize=address,undefined)
  foreach(target gltf_json gltf_glb state_codec)
    add_executable(lumicap_fuzz_${target} tests/fuzz/fuzz_${target}.cpp)
    target_link_libraries(lumicap_fuzz_${target} PRIVATE lumicap_parsers)
    target_link_options(lumicap_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
  add_executable(lumicap_fuzz_seeds tests/fuzz/make_seeds.cpp)
  target_link_libraries(lumicap_fuzz_seeds PRIVATE lumicap_parsers)
  find_package(GTest REQUIRED)
  add_executable(lumicap_parser_tests tests/native/gltf_test.cpp tests/native/gltf_features_test.cpp tests/native/gltf_compression_test.cpp tests/native/gltf_hostile_test.cpp tests/native/state_codec_test.cpp)
  target_link_libraries(lumicap_parser_tests PRIVATE lumicap_parsers GTest::gtest GTest::gtest_main)
  target_compile_definitions(lumicap_parser_tests PRIVATE LUMICAP_ASSETS_DIR="${LUMICAP_ASSETS_DIR}")
  enable_testing()
  include(GoogleTest)
  gtest_discover_tests(lumicap_parser_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "asan.")
  # Each fuzz target briefly (a fixed number of runs over its seed corpus): a smoke run
  # for correctness; npm run fuzz runs them for real.
  # libFuzzer adds what it finds to its first corpus directory: a scratch one in the
  # build tree, so the committed seeds stay as they are.
  # The .glb fuzzer also starts from fetched compressed files (Draco and meshopt Boxes).
  set(LUMICAP_FUZZ_EXTRA_SEEDS_gltf_glb "${LUMICAP_ASSETS_DIR}/models/Box/glTF_Binary" "${LUMICAP_ASSETS_DIR}/models/gltfpack/fuzz-seeds")
  foreach(target gltf_json gltf_glb state_codec)
    file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/ctest-corpus/${target}")
    add_test(NAME fuzz.${target} COMMAND lumicap_fuzz_${target} -runs=20000 -seed=1 -max_len=4096
             -dict=${CMAKE_SOURCE_DIR}/tests/fuzz/${target}.dict
             "${CMAKE_BINARY_DIR}/ctest-corpus/${target}" "${CMAKE_SOURCE_DIR}/tests/fuzz/corpus/${target}" ${LUMICAP_FUZZ_EXTRA_SEEDS_${target}})
  endforeach()
  return()
endif()

# ---- OpenCV: Debian's package natively, our cached wasm build under emscripten ----
if(EMSCRIPTEN)
  if(NOT OpenCV_DIR)
    if(DEFINED ENV{LUMICAP_OPENCV_WASM_DIR})
      set(OpenCV_DIR "$ENV{LUMICAP_OPENCV_WASM_DIR}/lib/cmake/opencv4")
    else()
      message(FATAL_ERROR "Set LUMICAP_OPENCV_WASM_DIR (printed by 'node tools/opencv-dir.mjs') or OpenCV_DIR for the wasm build.")
    endif()
  endif()
  find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc video photo NO_DEFAULT_PATH PATHS "${OpenCV_DIR}")
else()
  find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc video photo)
endif()

# ---- Warnings and sanitizers ----
add_library(lumicap_warnings INTERFACE)
target_compile_options(lumicap_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(LUMICAP_SANITIZE AND NOT EMSCRIPTEN)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- The core library (no emscripten headers here) ----
file(GLOB_RECURSE LUMICAP_CORE_SOURCES CONFIGURE_DEPENDS wasm-core/src/*.cpp)
add_library(lumicap_core STATIC ${LUMICAP_CORE_SOURCES})
target_include_directories(lumicap_core PUBLIC wasm-core/include)
target_include_directories(lumicap_core SYSTEM PUBLIC "${LUMICAP_STAGED_INCLUDE}" ${OpenCV_INCLUDE_DIRS})
if(LUMICAP_DECODERS_FROM_SOURCE)
  lumicap_add_decoders(lumicap_decoders)
endif()
target_link_libraries(lumicap_core PUBLIC ${OpenCV_LIBS} PRIVATE lumicap_decoders lumicap_warnings)
target_compile_definitions(lumicap_core PRIVATE LUMICAP_VERSION="${PROJECT_VERSION}")

# ---- Native measurement tools (not tests; they print numbers) ----
if(NOT EMSCRIPTEN)
  add_executable(lumicap_cone_coverage tools/native/cone_coverage.cpp)
  target_link_libraries(lumicap_cone_coverage PRIVATE lumicap_core)
  add_executable(lumicap_bench_core tools/native/bench_core.cpp)
  target_link_libraries(lumicap_bench_core PRIVATE lumicap_core)
  add_executable(lumicap_bench_ecc tools/native/bench_ecc.cpp)
  target_link_libraries(lumicap_bench_ecc PRIVATE lumicap_core)
  # The native side of tests/unit/radiometry.test.ts (wasm and native calibrations compared).
  add_executable(lumicap_calibrate_bracket tools/native/calibrate_bracket.cpp)
  target_link_libraries(lumicap_calibrate_bracket PRIVATE lumicap_core)
endif()

# ---- WebAssembly modules ----
if(EMSCRIPTEN)
  set(LUMICAP_WASM_COMMON_LINK
    --bind
    -sMODULARIZE=1
    -sEXPORT_NAME=createLumicapCore
    -sALLOW_MEMORY_GROWTH=1
    -sINITIAL_MEMORY=33554432
    -sFILESYSTEM=0
    -sDISABLE_EXCEPTION_CATCHING=0
    # No functions made from strings (embind): the app runs under a CSP without unsafe-eval.
    -sDYNAMIC_EXECUTION=0)
  set(LUMICAP_WASM_OPT $<IF:$<CONFIG:Debug>,-O0 -g -sASSERTIONS=2,-Os>)

  # Browser module: an ES module loaded by web/src/core/coreModule.ts.
  add_executable(lumicap_core_web wasm-core/bindings/jsbindings.cpp)
  target_link_libraries(lumicap_core_web PRIVATE lumicap_core lumicap_warnings)
  set_target_properties(lumicap_core_web PROPERTIES OUTPUT_NAME "lumicap_core" SUFFIX ".mjs")
  target_link_options(lumicap_core_web PRIVATE ${LUMICAP_WASM_COMMON_LINK} ${LUMICAP_WASM_OPT}
    -sEXPORT_ES6=1 -sENVIRONMENT=web,worker)

  # Node module of the same bindings: TypeScript unit tests and benchmarks run it.
  add_executable(lumicap_core_node wasm-core/bindings/jsbindings.cpp)
  target_link_libraries(lumicap_core_node PRIVATE lumicap_core lumicap_warnings)
  set_target_properties(lumicap_core_node PROPERTIES OUTPUT_NAME "lumicap_core_node" SUFFIX ".cjs")
  target_link_options(lumicap_core_node PRIVATE ${LUMICAP_WASM_COMMON_LINK} ${LUMICAP_WASM_OPT}
    -sENVIRONMENT=node)
endif()

# Core compiled with exceptions enabled: OpenCV reports failures as cv::Exception.
if(EMSCRIPTEN)
  target_compile_options(lumicap_core PUBLIC -fexceptions)
  target_link_options(lumicap_core PUBLIC -fexceptions)
endif()

# ---- Tests: the same GoogleTest sources natively and under Node ----
if(LUMICAP_BUILD_TESTS)
  enable_testing()
  if(EMSCRIPTEN)
    # GoogleTest from Debian's source (googletest package), compiled with emcc.
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
    set(gtest_disable_pthreads ON CACHE BOOL "" FORCE)
    add_subdirectory(/usr/src/googletest "${CMAKE_BINARY_DIR}/googletest" EXCLUDE_FROM_ALL)
    set(LUMICAP_GTEST_LIBS GTest::gtest_main)
  else()
    find_package(GTest REQUIRED)
    set(LUMICAP_GTEST_LIBS GTest::gtest GTest::gtest_main)
  endif()

  file(GLOB LUMICAP_TEST_SOURCES CONFIGURE_DEPENDS tests/native/*.cpp)
  add_executable(lumicap_tests ${LUMICAP_TEST_SOURCES})
  target_link_libraries(lumicap_tests PRIVATE lumicap_core ${LUMICAP_GTEST_LIBS})
  # The fetched assets (npm run setup): glTF sample models for the loader tests.
  target_compile_definitions(lumicap_tests PRIVATE LUMICAP_ASSETS_DIR="${LUMICAP_ASSETS_DIR}")
  if(EMSCRIPTEN)
    set_target_properties(lumicap_tests PROPERTIES SUFFIX ".cjs")
    # NODERAWFS: the tests read the fetched sample models from the host's disk.
    target_link_options(lumicap_tests PRIVATE -sENVIRONMENT=node -sALLOW_MEMORY_GROWTH=1 -sEXIT_RUNTIME=1 -sNODERAWFS=1 -O2)
  endif()

  if(EMSCRIPTEN)
    set(LUMICAP_TEST_PREFIX "wasm.")
  else()
    set(LUMICAP_TEST_PREFIX "native.")
  endif()
  include(GoogleTest)
  # PRE_TEST discovery: lists the tests when ctest runs (through node under emscripten).
  gtest_discover_tests(lumicap_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "${LUMICAP_TEST_PREFIX}")
endif()
