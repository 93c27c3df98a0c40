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
    wasm-core/src/scheduling/capture_scheduler.cpp
    wasm-core/src/scheduling/state_codec.cpp
    wasm-core/src/grid/cube_faces.cpp
    wasm-core/src/grid/direction_cones.cpp
    wasm-core/src/grid/probe_grid.cpp)
  target_include_directories(lumicap_parsers PUBLIC wasm-core/include)
  target_include_directories(lumicap_parsers SYSTEM PUBLIC "${LUMICAP_STAGED_INCLUDE}")
  target_compile_options(lumicap_parsers PUBLIC ${LUMICAP_SAN} -fsanitize=fuzzer-no-link)
  target_link_options(lumicap_parsers PUBLIC -fsanitize=address,undefined)
  foreach(target gltf_json gltf_glb state_codec)
    add_executable(lumicap_fuzz_${target} tests/fuzz/fuzz_${target}.cpp)
    target_link_libraries(lumicap_fuzz_${target} PRIVATE lumicap_parsers)
    target_link_options(lumicap_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
  add_executable(lumicap_fuzz_seeds tests/fuzz/make_seeds.cpp)
  target_link_libraries(lumicap_fuzz_seeds PRIVATE lumicap_parsers)
  find_package(GTest REQUIRED)
  add_executable(lumicap_parser_tests tests/native/gltf_test.cpp tests/native/gltf_features_test.cpp tests/native/gltf_hostile_test.cpp tests/native/state_codec_test.cpp)
  target_link_libraries(lumicap_parser_tests PRIVATE lumicap_parsers GTest::gtest GTest::gtest_main)
  if(DEFINED ENV{LUMICAP_CACHE})
    target_compile_definitions(lumicap_parser_tests PRIVATE LUMICAP_ASSETS_DIR="$ENV{LUMICAP_CACHE}/assets")
  else()
    target_compile_definitions(lumicap_parser_tests PRIVATE LUMICAP_ASSETS_DIR="$ENV{HOME}/.cache/lumicap/assets")
  endif()
  enable_testing()
  include(GoogleTest)
  gtest_discover_tests(lumicap_parser_tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "asan.")
  # Each fuzz target briefly (a fixed number of runs over its seed corpus): a smoke run
  # for correctness; npm run fuzz runs them for real.
  # libFuzzer adds what it finds to its first corpus directory: a scratch one in the
  # build tree, so the committed seeds stay as they are.
  foreach(target gltf_json gltf_glb state_codec)
    file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/ctest-corpus/${target}")
    add_test(NAME fuzz.${target} COMMAND lumicap_fuzz_${target} -runs=20000 -seed=1 -max_len=4096
             -dict=${CMAKE_SOURCE_DIR}/tests/fuzz/${target}.dict
             "${CMAKE_BINARY_DIR}/ctest-corpus/${target}" "${CMAKE_SOURCE_DIR}/tests/fuzz/corpus/${target}")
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
target_link_libraries(lumicap_core PUBLIC ${OpenCV_LIBS} PRIVATE lumicap_warnings)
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
  if(DEFINED ENV{LUMICAP_CACHE})
    set(LUMICAP_ASSETS_DIR "$ENV{LUMICAP_CACHE}/assets")
  else()
    set(LUMICAP_ASSETS_DIR "$ENV{HOME}/.cache/lumicap/assets")
  endif()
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
