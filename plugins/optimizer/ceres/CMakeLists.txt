# Ceres Solver's line-search minimizers as the `ceres` optimizer: algorithm library c3reg_ceres_algo and module
# libc3reg_ceres.so. Debian 12's CeresConfig gives the target Ceres::ceres (plus a non-namespaced `ceres` alias)
# and it is the static libceres.a (built -fPIC), so the module carries its own copy of Ceres.
c3reg_add_plugin(NAME ceres ALGORITHM ceres_optimizer.cpp ADAPTER plugin.cpp LIBS Ceres::ceres)
# Keep that copy's symbols inside the module: a host or another plugin with a different Ceres cannot bind to them.
target_link_options(c3reg_ceres PRIVATE "LINKER:--exclude-libs,libceres.a")
