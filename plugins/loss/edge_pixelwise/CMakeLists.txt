# Pixelwise edge losses (L1, L2 of blurred edges; DICE of binarized edges): algorithm library
# c3reg_edge_pixelwise_algo and module libc3reg_edge_pixelwise.so.
c3reg_add_plugin(NAME edge_pixelwise ALGORITHM edge_pixelwise_losses.cpp ADAPTER plugin.cpp LIBS ${OpenCV_LIBS})
