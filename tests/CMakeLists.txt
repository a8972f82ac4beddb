# One Catch2 binary over tests/test_*.cpp; each TEST_CASE becomes a ctest test.
find_package(Catch2 REQUIRED)
include(Catch)
file(GLOB C3REG_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(c3reg_tests main.cpp ${C3REG_TEST_SOURCES})
get_property(plugin_targets GLOBAL PROPERTY C3REG_PLUGINS)
set(algo_libs)
foreach(t ${plugin_targets})
  if(TARGET ${t}_algo)
    list(APPEND algo_libs ${t}_algo)
  endif()
endforeach()
find_package(ZLIB REQUIRED)  # test_png_structure.cpp writes chunks with correct CRCs
target_link_libraries(c3reg_tests PRIVATE c3reg_core ${algo_libs} Catch2::Catch2 ZLIB::ZLIB nlohmann_json::nlohmann_json)
# The CT colons (README's "The CT colon") ship in data/; -DC3REG_SHARED_DATA_DIR=... points the tests at another copy.
# The tests that read them fail, naming this folder, when it is absent.
set(C3REG_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/data CACHE PATH "The data folder that holds gca-colon/")
target_compile_definitions(c3reg_tests PRIVATE C3REG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               C3REG_SHARED_DATA_DIR="${C3REG_SHARED_DATA_DIR}"
                                               C3REG_BINARY_DIR="${CMAKE_BINARY_DIR}"
                                               C3REG_CMAKE_COMMAND="${CMAKE_COMMAND}"
                                               C3REG_PLUGIN_DIR="${C3REG_PLUGIN_DIR}")
# Tests that load plugins or run the program need them built first.
add_dependencies(c3reg_tests c3reg ${plugin_targets})
add_subdirectory(broken_plugins)
# The timeout only guards against a hang. The system tests register real sequences: on a 2-core AMD EPYC VM under
# ctest -j2, beside the fuzz tree's build, the end-to-end registration and the quick paper sweeps took over 300 s.
catch_discover_tests(c3reg_tests PROPERTIES TIMEOUT 900)
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_tests.cmake)

# python/c3reg_io against what the program writes (tests/python/test_c3reg_io.py makes a small sequence with c3reg
# synth, rendergt and register, then reads every output back). Debian's python3-numpy, -opencv and -yaml live in
# /usr/bin/python3's dist-packages, not in another python3 that may come first on PATH (pyenv, a venv), so that one
# is preferred; -DC3REG_PYTHON=... names another.
find_program(C3REG_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH DOC "Python 3 with numpy, cv2 and yaml")
if(NOT C3REG_PYTHON)
  find_program(C3REG_PYTHON NAMES python3)
endif()
if(NOT C3REG_PYTHON)
  message(FATAL_ERROR "no python3 for the python_reader test: run scripts/install-deps.sh")
endif()
add_test(NAME python_reader
         COMMAND ${CMAKE_COMMAND} -E env C3REG_BIN=$<TARGET_FILE:c3reg> PYTHONPATH=${PROJECT_SOURCE_DIR}/python
                 C3REG_TEST_SCRATCH=${CMAKE_BINARY_DIR}/test_data/python_reader PYTHONDONTWRITEBYTECODE=1
                 ${C3REG_PYTHON} -m unittest -v test_c3reg_io
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(python_reader PROPERTIES TIMEOUT 300)
# The depth network's training tools (python/depth_net) end to end at a tiny size: pairs made by c3reg, a seeded
# few-step training twice (same weights), the ONNX export scored through OpenCV DNN and run by `c3reg depth`.
add_test(NAME depth_net_training
         COMMAND ${CMAKE_COMMAND} -E env C3REG_BIN=$<TARGET_FILE:c3reg> PYTHONDONTWRITEBYTECODE=1
                 C3REG_TEST_SCRATCH=${CMAKE_BINARY_DIR}/test_data/depth_net ${C3REG_PYTHON} -m unittest -v test_depth_net
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(depth_net_training PROPERTIES TIMEOUT 300)

# Tiny ONNX models with closed-form outputs for the onnx depth estimator's tests, written at build time by
# onnx.helper (Debian's python3-onnx) rather than kept as binaries in the repository.
set(C3REG_TEST_ONNX_DIR ${CMAKE_BINARY_DIR}/test_data/onnx)
add_custom_command(OUTPUT ${C3REG_TEST_ONNX_DIR}/grey.onnx ${C3REG_TEST_ONNX_DIR}/grey_fixed_16x20.onnx
                          ${C3REG_TEST_ONNX_DIR}/three_channels.onnx
                   COMMAND ${C3REG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/onnx/make_test_models.py ${C3REG_TEST_ONNX_DIR}
                   DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/onnx/make_test_models.py
                   COMMENT "ONNX test models (python3-onnx)")
add_custom_target(c3reg_test_onnx_models DEPENDS ${C3REG_TEST_ONNX_DIR}/grey.onnx)
add_dependencies(c3reg_tests c3reg_test_onnx_models)
target_compile_definitions(c3reg_tests PRIVATE C3REG_TEST_ONNX_DIR="${C3REG_TEST_ONNX_DIR}")

# c3reg sweep --slurm against a real Slurm: scripts/slurm-local.sh starts a single-node cluster (munged, slurmctld,
# slurmd on localhost, everything in build/slurm) before the test and stops it after. Needs Debian's slurm-wlm
# and munge (scripts/install-deps.sh); the test fails, not skips, when the cluster cannot start.
set(C3REG_SLURM_DIR ${CMAKE_BINARY_DIR}/slurm)
add_test(NAME slurm.start COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh start ${C3REG_SLURM_DIR})
add_test(NAME slurm.stop COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh stop ${C3REG_SLURM_DIR})
add_test(NAME slurm_sweep
         COMMAND ${PROJECT_SOURCE_DIR}/tests/slurm/test_slurm_sweep.sh $<TARGET_FILE:c3reg> ${C3REG_SLURM_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm.start PROPERTIES FIXTURES_SETUP slurm TIMEOUT 120)
set_tests_properties(slurm.stop PROPERTIES FIXTURES_CLEANUP slurm TIMEOUT 60)
set_tests_properties(slurm_sweep PROPERTIES FIXTURES_REQUIRED slurm TIMEOUT 1800)
