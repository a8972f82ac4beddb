# The raster renderer plugin: algorithm library c3reg_raster_algo and module libc3reg_raster.so.
c3reg_add_plugin(NAME raster ALGORITHM pixel_bins.cpp raster_renderer.cpp ADAPTER plugin.cpp LIBS OpenMP::OpenMP_CXX)
# The edge test is watertight only if both triangles of a shared edge compute its plane bit for bit alike.
set_source_files_properties(raster_renderer.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
