#!/usr/bin/env python3
"""Tiny ONNX models with closed-form outputs, for the `onnx` depth estimator's tests (tests/test_onnx_depth.cpp).

  grey.onnx            1x3xHxW -> 1x1xHxW, the mean of the three channels (a 1x1 convolution), any H and W
  grey_fixed_16x20.onnx  the same, then reshaped to 1x1x16x20: runs only on a 16x20 input
  three_channels.onnx  1x3xHxW -> 1x3xHxW (identity): not a depth network

Usage: make_test_models.py OUT_DIR. Written with onnx.helper (Debian's python3-onnx), opset 11, which OpenCV 4.6's
importer reads.
"""
import os
import sys

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper


def save(graph, path):
    model = helper.make_model(graph, producer_name="c3reg tests", opset_imports=[helper.make_opsetid("", 11)])
    model.ir_version = 7
    onnx.checker.check_model(model)
    onnx.save(model, path)


def grey_graph(name, fixed=None):
    h, w = ("H", "W") if fixed is None else fixed
    x = helper.make_tensor_value_info("rgb", TensorProto.FLOAT, [1, 3, h, w])
    weight = numpy_helper.from_array(np.full((1, 3, 1, 1), 1.0 / 3.0, dtype=np.float32), "weight")
    nodes = [helper.make_node("Conv", ["rgb", "weight"], ["grey"], kernel_shape=[1, 1])]
    inits = [weight]
    out_name = "grey"
    if fixed is not None:
        shape = numpy_helper.from_array(np.array([1, 1, fixed[0], fixed[1]], dtype=np.int64), "shape")
        nodes.append(helper.make_node("Reshape", ["grey", "shape"], ["depth"]))
        inits.append(shape)
        out_name = "depth"
    y = helper.make_tensor_value_info(out_name, TensorProto.FLOAT, [1, 1, h, w])
    return helper.make_graph(nodes, name, [x], [y], inits)


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    save(grey_graph("grey"), os.path.join(out, "grey.onnx"))
    save(grey_graph("grey_fixed", (16, 20)), os.path.join(out, "grey_fixed_16x20.onnx"))
    x = helper.make_tensor_value_info("rgb", TensorProto.FLOAT, [1, 3, "H", "W"])
    y = helper.make_tensor_value_info("same", TensorProto.FLOAT, [1, 3, "H", "W"])
    save(helper.make_graph([helper.make_node("Identity", ["rgb"], ["same"])], "three", [x], [y]),
         os.path.join(out, "three_channels.onnx"))


if __name__ == "__main__":
    main()
