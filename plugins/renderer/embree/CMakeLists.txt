# The Embree renderer plugin: algorithm library c3reg_embree_algo and module libc3reg_embree.so.
c3reg_add_plugin(NAME embree ALGORITHM embree_renderer.cpp ADAPTER plugin.cpp LIBS embree OpenMP::OpenMP_CXX)
