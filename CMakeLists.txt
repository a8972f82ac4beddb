# c3reg: 2D-3D registration of endoscope video to a known mesh, and ground-truth rendering (C3VD's method on CPUs).
cmake_minimum_required(VERSION 3.16)
project(c3reg VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(C3REG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(C3REG_BUILD_TESTS "Build the Catch2 test suite" ON)
# The libFuzzer harnesses of tests/fuzz (clang only): everything is built with the fuzzer's coverage instrumentation,
# ASan and UBSan, so build them in their own folder (the test suite does, in <build>/fuzz; see tests/fuzz/README.md).
option(C3REG_FUZZ "Build the libFuzzer harnesses (clang++, with ASan and UBSan)" OFF)

add_compile_options(-Wall -Wextra)
if(C3REG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(C3REG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "C3REG_FUZZ needs clang++ (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # fuzzer-no-link: coverage for the fuzzer in every library; only the harnesses link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# video: dense optical flow (c3reg sync); videoio: sequence.video (frame_source.h); calib3d: hand-eye and
# checkerboards; highgui: c3reg align's window.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs video videoio calib3d highgui)
find_package(Ceres REQUIRED)
find_package(embree 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(meshoptimizer REQUIRED)  # per-stage simplified meshes (mesh_simplify.h)
find_package(OpenEXR 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # nerfstudio's transforms.json (c3reg export), read back by its test
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)

# Plugins land here in the build tree; the loader searches it by default.
set(C3REG_PLUGIN_DIR ${CMAKE_BINARY_DIR}/plugins)

# c3reg_add_plugin(NAME <name> [ALGORITHM <sources>] ADAPTER <sources> [LIBS <libs>])
# The algorithm sources become a static library c3reg_<name>_algo (linked by the tests, knows nothing of YAML or
# dlopen); the adapter sources become the loadable module libc3reg_<name>.so in the plugin folder.
function(c3reg_add_plugin)
  cmake_parse_arguments(P "" "NAME" "ALGORITHM;ADAPTER;LIBS" ${ARGN})
  set(module_libs c3reg_core ${P_LIBS})
  if(P_ALGORITHM)
    add_library(c3reg_${P_NAME}_algo STATIC ${P_ALGORITHM})
    target_include_directories(c3reg_${P_NAME}_algo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(c3reg_${P_NAME}_algo PUBLIC c3reg_core ${P_LIBS})
    set(module_libs c3reg_${P_NAME}_algo)
  endif()
  add_library(c3reg_${P_NAME} MODULE ${P_ADAPTER})
  target_link_libraries(c3reg_${P_NAME} PRIVATE ${module_libs})
  set_target_properties(c3reg_${P_NAME} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${C3REG_PLUGIN_DIR}
                                                    CXX_VISIBILITY_PRESET hidden
                                                    INSTALL_RPATH "$ORIGIN/../..")  # lib/c3reg/plugins -> lib
  install(TARGETS c3reg_${P_NAME} LIBRARY DESTINATION lib/c3reg/plugins)
  set_property(GLOBAL APPEND PROPERTY C3REG_PLUGINS c3reg_${P_NAME})
endfunction()

add_subdirectory(framework)
add_subdirectory(plugins)
if(C3REG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(C3REG_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
add_subdirectory(benchmarks)

# The CMake package of the SDK: find_package(c3reg) gives c3reg::core and c3reg_add_plugin(NAME SOURCES ...).
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/c3regConfig.cmake.in ${CMAKE_BINARY_DIR}/c3regConfig.cmake
                              INSTALL_DESTINATION lib/cmake/c3reg)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/c3regConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(EXPORT c3regTargets NAMESPACE c3reg:: DESTINATION lib/cmake/c3reg)
install(FILES ${CMAKE_BINARY_DIR}/c3regConfig.cmake ${CMAKE_BINARY_DIR}/c3regConfigVersion.cmake
              cmake/c3regPlugin.cmake DESTINATION lib/cmake/c3reg)
