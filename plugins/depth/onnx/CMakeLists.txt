# Depth estimator `onnx`: a depth network run in-process through OpenCV DNN (libopencv-dnn-dev).
find_package(OpenCV REQUIRED COMPONENTS dnn)
c3reg_add_plugin(NAME onnx ALGORITHM onnx_depth.cpp ADAPTER plugin.cpp LIBS opencv_dnn)
# The network c3reg trained (python/depth_net, models/README.md), beside the plugin's library in the build tree and
# in the install: the plugin's default model.
set(C3REG_ONNX_SHIPPED_MODEL ${CMAKE_CURRENT_SOURCE_DIR}/models/depth_pix2pix.onnx)
configure_file(${C3REG_ONNX_SHIPPED_MODEL} ${C3REG_PLUGIN_DIR}/onnx_models/depth_pix2pix.onnx COPYONLY)
install(FILES ${C3REG_ONNX_SHIPPED_MODEL} DESTINATION lib/c3reg/plugins/onnx_models)
