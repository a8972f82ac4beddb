# Depth estimator `onnx`: a depth network run in-process through OpenCV DNN (libopencv-dnn-dev).
find_package(OpenCV REQUIRED COMPONENTS dnn)
c3reg_add_plugin(NAME onnx ALGORITHM onnx_depth.cpp ADAPTER plugin.cpp LIBS opencv_dnn)
