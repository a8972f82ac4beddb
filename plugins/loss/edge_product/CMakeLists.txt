# The paper's edge-overlap loss: algorithm library c3reg_edge_product_algo and module libc3reg_edge_product.so.
c3reg_add_plugin(NAME edge_product ALGORITHM edge_product_loss.cpp ADAPTER plugin.cpp)
