# The framework core (libc3reg_core.so: interfaces, config, registry, pipeline) and the c3reg program.
file(GLOB C3REG_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/synth/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/gt/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/sweep/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/recording/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/quality/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/report/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/export/*.cpp)

add_custom_target(c3reg_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/version.h.in -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/generated/c3reg/version.h
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/c3reg/version.h
  COMMENT "Recording the git commit in version.h")

find_package(ZLIB REQUIRED)  # CRC-32 fingerprints of rendergt's inputs (file_hash.h)
add_library(c3reg_core SHARED ${C3REG_CORE_SOURCES})
add_dependencies(c3reg_core c3reg_version)
target_include_directories(c3reg_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(c3reg_core PUBLIC Eigen3::Eigen ${OpenCV_LIBS} yaml-cpp OpenMP::OpenMP_CXX Threads::Threads
                                 PRIVATE tinyobjloader::tinyobjloader meshoptimizer::meshoptimizer OpenEXR::OpenEXR Ceres::ceres ZLIB::ZLIB
                                         nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# Ceres refines the hand-eye calibration. Debian's libceres.a is static: keep its symbols inside the core, as the
# ceres plugin does, so neither binds to the other's copy.
target_link_options(c3reg_core PRIVATE "LINKER:--exclude-libs,libceres.a")
target_compile_definitions(c3reg_core PRIVATE
  C3REG_BUILD_PLUGIN_DIR="${C3REG_PLUGIN_DIR}"
  C3REG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The SDK: headers (with the generated version.h), the library as the imported target c3reg::core, and the CMake
# package (cmake/) that third-party plugins find with find_package(c3reg).
set_target_properties(c3reg_core PROPERTIES EXPORT_NAME core)
install(TARGETS c3reg_core EXPORT c3regTargets LIBRARY DESTINATION lib)
install(DIRECTORY include/c3reg DESTINATION include)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/c3reg/version.h DESTINATION include/c3reg)

file(GLOB C3REG_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_executable(c3reg ${C3REG_APP_SOURCES})
target_link_libraries(c3reg PRIVATE c3reg_core CLI11::CLI11)
set_target_properties(c3reg PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
                                       INSTALL_RPATH "$ORIGIN/../lib")  # a prefix may be moved
install(TARGETS c3reg RUNTIME DESTINATION bin)
