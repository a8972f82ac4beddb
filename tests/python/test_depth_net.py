"""The depth network's whole loop at a tiny size (issue 14): make_dataset.py makes training and test pairs with the
c3reg program, train.py trains a few steps twice with one seed (same weights: reproducible) and exports ONNX,
evaluate.py scores it through OpenCV DNN, and `c3reg depth` runs the exported file in C++ (the onnx plugin).
A model that is not ONNX is refused by evaluate.py and by c3reg, each naming the file. Run by ctest with C3REG_BIN
and C3REG_TEST_SCRATCH."""
import os
import shutil
import subprocess
import sys
import unittest

try:
    import numpy as np
    import torch
    import yaml
except ImportError as e:
    sys.exit(f"test_depth_net: {e}: install python3-torch python3-numpy python3-yaml (scripts/install-deps.sh)")

HERE = os.path.dirname(os.path.abspath(__file__))
DEPTH_NET = os.path.join(HERE, "..", "..", "python", "depth_net")
CT_DIR = os.path.join(HERE, "..", "..", "data", "gca-colon")


def run(*args):
    r = subprocess.run(list(args), capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


class DepthNetLoop(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.bin = os.environ["C3REG_BIN"]
        cls.scratch = os.environ["C3REG_TEST_SCRATCH"]
        shutil.rmtree(cls.scratch, ignore_errors=True)
        os.makedirs(cls.scratch)
        cls.data = os.path.join(cls.scratch, "data")
        # The CT colons only: a phantom of the recipe's length takes longer to make than the whole test should.
        code, out = run(sys.executable, os.path.join(DEPTH_NET, "make_dataset.py"), cls.bin, cls.data, "--ct-dir",
                        CT_DIR, "--only", "train-transverse-mucosa_a-0", "test-mesh-ascending", "--frames", "3")
        assert code == 0, out
        cls.runs = []
        for name in ("a", "b"):
            folder = os.path.join(cls.scratch, name)
            code, out = run(sys.executable, os.path.join(DEPTH_NET, "train.py"), cls.data, folder, "--steps", "3",
                            "--batch", "2", "--seed", "5", "--threads", "1", "--width", "8")
            assert code == 0, out
            cls.runs.append(folder)

    def test_pairs_are_the_network_input_size_with_true_depth(self):
        z = np.load(os.path.join(self.data, "train.npz"))
        self.assertEqual(z["rgb"].shape, (3, 256, 320, 3))
        self.assertEqual(z["depth_mm"].shape, (3, 256, 320))
        valid = z["valid"] > 0
        self.assertGreater(valid.mean(), 0.5)
        d = z["depth_mm"][valid]
        self.assertTrue(np.all((d > 0) & (d <= 100)))
        self.assertTrue(os.path.isfile(os.path.join(self.data, "unseen_mesh.npz")))

    def test_training_is_seeded_and_recorded(self):
        a = torch.load(os.path.join(self.runs[0], "depth_pix2pix.pt"))["generator"]
        b = torch.load(os.path.join(self.runs[1], "depth_pix2pix.pt"))["generator"]
        for key in a:
            self.assertTrue(torch.equal(a[key], b[key]), key)
        with open(os.path.join(self.runs[0], "training.yaml")) as f:
            record = yaml.safe_load(f)
        self.assertEqual(record["seed"], 5)
        self.assertEqual(record["steps"], 3)
        self.assertEqual(record["input"], {"width_px": 320, "height_px": 256, "normalize": "unit", "output": "depth",
                                           "output_scale_mm": 100.0})
        self.assertTrue(np.isfinite(record["curve"][-1]["l1_log"]))

    def test_exported_model_runs_in_opencv_and_in_c3reg(self):
        model = os.path.join(self.runs[0], "depth_pix2pix.onnx")
        metrics = os.path.join(self.scratch, "metrics.yaml")
        code, out = run(sys.executable, os.path.join(DEPTH_NET, "evaluate.py"), model, self.data, "--splits",
                        "unseen_mesh", "--threads", "1", "--out", metrics)
        self.assertEqual(code, 0, out)
        with open(metrics) as f:
            split = yaml.safe_load(f)["splits"]["unseen_mesh"]
        self.assertEqual(split["frames"], 3)
        self.assertTrue(0 <= split["abs_rel"] < 10 and 0 <= split["delta_1.25"] <= 1)
        seq = os.path.join(self.data, "sequences", "test-mesh-ascending")
        out_dir = os.path.join(self.scratch, "depth")
        code, out = run(self.bin, "depth", os.path.join(seq, "config.yaml"), "--last", "1", "--out", out_dir, "--set",
                        "depth_estimator.plugin=onnx", "--set", f"depth_estimator.model={model}")
        self.assertEqual(code, 0, out)
        self.assertTrue(os.path.isfile(os.path.join(out_dir, "0001_depth.tiff")))

    def test_a_file_that_is_not_onnx_is_refused_by_name(self):
        bad = os.path.join(self.scratch, "bad.onnx")
        with open(bad, "w") as f:
            f.write("not a network\n")
        code, out = run(sys.executable, os.path.join(DEPTH_NET, "evaluate.py"), bad, self.data)
        self.assertNotEqual(code, 0)
        self.assertIn(bad, out)
        seq = os.path.join(self.data, "sequences", "test-mesh-ascending")
        out_dir = os.path.join(self.scratch, "bad-depth")
        code, out = run(self.bin, "depth", os.path.join(seq, "config.yaml"), "--last", "0", "--out", out_dir, "--set",
                        "depth_estimator.plugin=onnx", "--set", f"depth_estimator.model={bad}")
        self.assertNotEqual(code, 0)
        self.assertIn(bad, out)
        self.assertFalse(os.path.exists(out_dir))


if __name__ == "__main__":
    unittest.main()
