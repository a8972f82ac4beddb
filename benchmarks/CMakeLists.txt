# Speed and accuracy benchmarks: programs that print their figures with the machine; never asserted as tests.
file(GLOB C3REG_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${C3REG_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE c3reg_core)
  if(name MATCHES "^bench_cmaes")
    target_link_libraries(${name} PRIVATE c3reg_cmaes_algo)  # the CMA-ES algorithm itself, not its plugin
  endif()
  if(name STREQUAL "bench_ray_rate")
    # The renderer and camera algorithms themselves, beside bare Embree calls on the same rays.
    target_link_libraries(${name} PRIVATE c3reg_embree_algo c3reg_omni_algo embree)
  endif()
  if(name STREQUAL "bench_renderers")
    target_link_libraries(${name} PRIVATE c3reg_embree_algo c3reg_raster_algo c3reg_omni_algo)
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()
