# NCC of blurred edges: algorithm library c3reg_edge_ncc_algo and module libc3reg_edge_ncc.so.
c3reg_add_plugin(NAME edge_ncc ALGORITHM edge_ncc_loss.cpp ADAPTER plugin.cpp)
