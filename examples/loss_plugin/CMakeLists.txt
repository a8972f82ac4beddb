# An out-of-tree c3reg plugin: builds against an installed c3reg SDK only.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/c3reg/is/installed && cmake --build build
# then list build/ under `plugin_paths:` in a config (or in $C3REG_PLUGIN_PATH) and choose `loss: edge_chamfer`.
cmake_minimum_required(VERSION 3.16)
project(c3reg_example_loss LANGUAGES CXX)

find_package(c3reg 0.1 REQUIRED)

# Makes the loadable module libc3reg_edge_chamfer.so, with the compiler settings the plugin ABI needs.
c3reg_add_plugin(NAME edge_chamfer SOURCES chamfer_loss.cpp)
