# The depth-domain losses (L1, L2, NCC, GC of depth): algorithm library c3reg_depth_domain_algo and module
# libc3reg_depth_domain.so.
c3reg_add_plugin(NAME depth_domain ALGORITHM depth_losses.cpp ADAPTER plugin.cpp LIBS ${OpenCV_LIBS})
