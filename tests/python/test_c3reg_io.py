"""python/c3reg_io against the C++ writers: a tiny synthetic sequence made by the c3reg program (synth phantom,
synth sequence), its ground truth (rendergt --exr) and a short registration, every output read back with the
package and checked against an independent truth: the 16-bit frames against the lossless EXR floats, pose.txt
against gt.yaml's camera poses and transform, the coverage PLY against the OBJ and coverage.yaml, result.yaml's
matrices against their own Euler parameters. Run by ctest (tests/CMakeLists.txt) with C3REG_BIN, the program, and
C3REG_TEST_SCRATCH, a folder it may fill."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

os.environ.setdefault("OPENCV_IO_ENABLE_OPENEXR", "1")  # for the cross-check of the EXR reader against cv2's
try:
    import cv2
    import numpy as np

    import c3reg_io
except ImportError as e:  # one clear line instead of a traceback per test
    sys.exit(f"test_c3reg_io: {e}: install python3-numpy python3-opencv python3-yaml (scripts/install-deps.sh) and "
             "run with the Python that has them (CMake's C3REG_PYTHON)")

FRAMES = 5
DEPTH_HALF_QUANTUM_MM = 0.5 * 100.0 / 65535
NORMAL_QUANTUM = 2.0 / 65535
FLOW_QUANTUM_PX = 40.0 / 65535


def c3reg(*args):
    binary = os.environ.get("C3REG_BIN")
    if not binary:
        raise RuntimeError("C3REG_BIN is not set: run ctest -R python_reader, or set it to build/bin/c3reg")
    r = subprocess.run([binary, *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"c3reg {' '.join(args)} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
    return r.stdout


class Fixture:
    """Made once for the module: phantom, sequence, rendergt --exr, a registration of 2 keyframes at 1/4."""
    root = None

    @classmethod
    def make(cls):
        if cls.root:
            return
        parent = os.environ.get("C3REG_TEST_SCRATCH") or tempfile.gettempdir()
        os.makedirs(parent, exist_ok=True)
        cls.root = tempfile.mkdtemp(prefix="python_reader.", dir=parent)
        cls.phantom = os.path.join(cls.root, "phantom.obj")
        cls.seq = os.path.join(cls.root, "seq")
        cls.gt_dir = os.path.join(cls.root, "rendergt")
        cls.reg = os.path.join(cls.root, "registration")
        c3reg("synth", "phantom", "--out", cls.phantom, "--seed", "7", "--length", "130")
        c3reg("synth", "sequence", "--mesh", cls.phantom, "--trajectory", "moderate", "--frames", str(FRAMES),
              "--scale", "0.25", "--seed", "7", "--out", cls.seq)
        config = os.path.join(cls.seq, "config.yaml")
        c3reg("rendergt", config, "--transform", os.path.join(cls.seq, "gt.yaml"), "--out", cls.gt_dir, "--exr",
              "--quiet")
        c3reg("register", config, "--out", cls.reg, "--quiet", "--set", "keyframes.K=2", "--set",
              "registration.scales=[0.25]", "--set", "optimizer={plugin: cmaes, population: 12, max_generations: 8}")

    @classmethod
    def remove(cls):
        if cls.root:
            shutil.rmtree(cls.root, ignore_errors=True)
            cls.root = None


def setUpModule():
    try:
        Fixture.make()
    except BaseException:  # unittest skips tearDownModule when setUpModule fails: leave no half-made folder
        Fixture.remove()
        raise


def tearDownModule():
    Fixture.remove()


def frame_file(frame, suffix):
    return os.path.join(Fixture.gt_dir, f"{frame:04d}_{suffix}")


class Frames(unittest.TestCase):
    def test_depth_is_the_exr_depth_within_half_a_16_bit_step(self):
        for f in range(FRAMES):
            depth = c3reg_io.read_depth(frame_file(f, "depth.tiff"))
            exact = c3reg_io.read_depth_exr(frame_file(f, "depth.exr"))
            self.assertEqual(depth.dtype, np.float32)
            self.assertEqual(depth.shape, exact.shape)
            in_range = (exact > 0) & (exact < 100)
            self.assertGreater(in_range.mean(), 0.5, f"frame {f}: the camera sees mostly surface")
            err = np.abs(depth[in_range] - exact[in_range])
            self.assertLessEqual(err.max(), DEPTH_HALF_QUANTUM_MM + 1e-5, f"frame {f}")
            # No surface (and the scope's masked corners): NaN, or 0 on request, as C3VD stores it.
            np.testing.assert_array_equal(np.isnan(depth), exact == 0)
            self.assertTrue(np.all(depth[exact >= 100] == 100))  # clamped at the full scale
            zero_invalid = c3reg_io.read_depth(frame_file(f, "depth.tiff"), invalid=0)
            self.assertTrue(np.all(zero_invalid[exact == 0] == 0))

    def test_normals_are_unit_and_the_exr_normals_within_a_step(self):
        for f in range(FRAMES):
            normals = c3reg_io.read_normals(frame_file(f, "normals.tiff"))
            exact = c3reg_io.read_normals_exr(frame_file(f, "normals.exr"))
            depth = c3reg_io.read_depth_exr(frame_file(f, "depth.exr"))
            self.assertEqual(normals.shape, exact.shape)
            self.assertEqual(normals.shape[2], 3)
            surface = depth > 0
            np.testing.assert_array_equal(np.isnan(normals).any(axis=2), ~surface)
            norm = np.linalg.norm(normals[surface], axis=1)
            self.assertLess(np.abs(norm - 1).max(), 2e-4, f"frame {f}")
            # Channel order: x from R, z from B. A BGR slip would swap x and z, off by far more than a step.
            self.assertLessEqual(np.abs(normals[surface] - exact[surface]).max(), NORMAL_QUANTUM / 2 + 1e-6)
            # Facing the camera: the ray goes along +z, so the normal's z is negative near the image centre.
            h, w = depth.shape
            centre = normals[h // 2 - 5:h // 2 + 5, w // 2 - 5:w // 2 + 5, 2]
            self.assertTrue(np.all(centre[np.isfinite(centre)] < 0))

    def test_flow_is_the_exr_flow_where_unclamped_and_has_no_value_at_the_same_pixels(self):
        self.assertFalse(os.path.exists(frame_file(0, "flow.tiff")))  # C3VD: the first frame has no flow
        for f in range(1, FRAMES):
            flow = c3reg_io.read_flow(frame_file(f, "flow.tiff"))
            exact = c3reg_io.read_flow_exr(frame_file(f, "flow.exr"))
            self.assertEqual(flow.dtype, np.float32)
            self.assertEqual(flow.shape[2], 2)
            np.testing.assert_array_equal(np.isnan(flow), np.isnan(exact))
            has_value = ~np.isnan(exact).any(axis=2)
            self.assertGreater(has_value.mean(), 0.5, f"frame {f}")
            unclamped = has_value & (np.abs(exact) < 20).all(axis=2)
            self.assertLessEqual(np.abs(flow[unclamped] - exact[unclamped]).max(), FLOW_QUANTUM_PX / 2 + 1e-5)
            clamped = has_value & ~unclamped
            np.testing.assert_allclose(flow[clamped], np.clip(exact[clamped], -20, 20), atol=FLOW_QUANTUM_PX)
            # (u, v) order: the camera moves, so both components vary; a swap would show against the EXR above.
            self.assertGreater(np.abs(exact[unclamped]).max(), 0.05)

    def test_the_exr_reader_agrees_with_opencvs_on_the_rgb_files(self):
        # cv2 reads R, G, B channels (as B, G, R) but not the depth file's Z: a second decoder for the ZIP path.
        normals = cv2.imread(frame_file(2, "normals.exr"), cv2.IMREAD_UNCHANGED)
        np.testing.assert_array_equal(c3reg_io.read_normals_exr(frame_file(2, "normals.exr")), normals[:, :, ::-1])
        flow = cv2.imread(frame_file(2, "flow.exr"), cv2.IMREAD_UNCHANGED)  # R, G only: B comes back 0
        np.testing.assert_array_equal(c3reg_io.read_flow_exr(frame_file(2, "flow.exr")), flow[:, :, [2, 1]])

    def test_occlusion_is_boolean_and_only_on_surface(self):
        for f in range(FRAMES):
            occlusion = c3reg_io.read_occlusion(frame_file(f, "occlusion.png"))
            raw = cv2.imread(frame_file(f, "occlusion.png"), cv2.IMREAD_UNCHANGED)
            self.assertEqual(occlusion.dtype, np.bool_)
            np.testing.assert_array_equal(occlusion, raw == 255)
            self.assertTrue(np.all(np.isin(raw, [0, 255])))
            depth = c3reg_io.read_depth(frame_file(f, "depth.tiff"))
            self.assertFalse(np.any(occlusion & np.isnan(depth)), f"frame {f}: occlusion where there is no surface")

    def test_diffuse_is_shading_in_0_1(self):
        diffuse = c3reg_io.read_diffuse(frame_file(0, "diffuse.png"))
        depth = c3reg_io.read_depth_exr(frame_file(0, "depth.exr"))
        self.assertTrue(np.all(diffuse[depth == 0] == 0))
        self.assertGreaterEqual(diffuse[depth > 0].min(), 0.1 - 1 / 255)  # 0.1 + 0.9 |cos|
        self.assertLessEqual(diffuse.max(), 1.0)


class Poses(unittest.TestCase):
    def test_pose_txt_is_the_ground_truth_cameras_in_the_mesh_frame(self):
        poses = c3reg_io.read_poses(os.path.join(Fixture.gt_dir, "pose.txt"))
        gt = c3reg_io.read_gt(os.path.join(Fixture.seq, "gt.yaml"))
        self.assertEqual(poses.shape, (FRAMES, 4, 4))
        T_world_model = gt["ground_truth_transform"]
        # synth writes the true cameras in the robot's world; rendergt, from the robot log through equation 2 and the
        # hand-eye calibration, writes them in the mesh's frame: T_world_model^-1 @ T_world_camera.
        expected = np.linalg.inv(T_world_model) @ gt["camera_poses"]
        np.testing.assert_allclose(poses[:, :3, :3], expected[:, :3, :3], atol=1e-6)
        # The log is sampled between video frames and interpolated (0.43 um off at most on this sequence); a wrong
        # convention (a transpose, a missing inverse) is off by millimetres to tens of millimetres.
        np.testing.assert_allclose(poses[:, :3, 3], expected[:, :3, 3], atol=2e-3)  # mm
        record = c3reg_io.read_rendergt_record(os.path.join(Fixture.gt_dir, "rendergt.yaml"))
        np.testing.assert_allclose(record["T_world_model"], T_world_model, atol=1e-12)

    def test_the_first_four_values_of_a_line_are_the_first_column(self):
        with open(os.path.join(Fixture.gt_dir, "pose.txt")) as f:
            values = [float(x) for x in f.readline().split(",")]
        pose = c3reg_io.read_poses(os.path.join(Fixture.gt_dir, "pose.txt"))[0]
        np.testing.assert_array_equal(pose[:, 0], values[:4])
        np.testing.assert_array_equal(pose[:3, 3], values[12:15])  # the camera's position


class Coverage(unittest.TestCase):
    def test_ply_labels_match_the_obj_and_the_summary(self):
        coverage = c3reg_io.read_coverage(Fixture.gt_dir)
        obj_labels = []
        with open(os.path.join(Fixture.gt_dir, "coverage_mesh.obj")) as f:
            for line in f:
                if line.startswith("f "):
                    obj_labels.append(int(line.split()[1].split("/")[1]))
        np.testing.assert_array_equal(coverage.observed, np.array(obj_labels) == 1)
        with open(Fixture.phantom) as f:
            self.assertEqual(len(coverage.faces), sum(line.startswith("f ") for line in f))
        s = coverage.summary
        self.assertEqual(s["faces_total"], len(coverage.faces))
        self.assertEqual(s["faces_observed"], int(coverage.observed.sum()))
        areas = coverage.face_areas_mm2()
        self.assertAlmostEqual(areas.sum() / s["area_total_mm2"], 1, places=5)
        self.assertAlmostEqual(areas[coverage.observed].sum() / s["area_observed_mm2"], 1, places=5)
        self.assertTrue(0.02 < s["observed_fraction_area"] < 0.98)


class Results(unittest.TestCase):
    def test_result_yaml_transforms_are_rigid_and_match_their_euler_parameters(self):
        result = c3reg_io.read_result(os.path.join(Fixture.reg, "result.yaml"))
        gt = c3reg_io.read_gt(os.path.join(Fixture.seq, "gt.yaml"))
        for key in ("final_transform", "initial_transform"):
            T = result[key]
            self.assertEqual(T.shape, (4, 4))
            self.assertEqual(c3reg_io.rigidity_problem(T), "")
            params = result[key.replace("transform", "params")]
            np.testing.assert_allclose(c3reg_io.transform_from_params(params), T, atol=1e-9)
        # The registration started at the config's initial transform, which synth recorded in gt.yaml.
        np.testing.assert_allclose(result["initial_transform"], gt["initial_transform"], atol=1e-9)
        self.assertLessEqual(result["loss_final"], result["loss_initial"])
        np.testing.assert_allclose(c3reg_io.transform_from_params(gt["ground_truth_params"]),
                                   gt["ground_truth_transform"], atol=1e-9)

    def test_generations_and_frame_scores(self):
        result = c3reg_io.read_result(os.path.join(Fixture.reg, "result.yaml"))
        gens = c3reg_io.read_generations(os.path.join(Fixture.reg, "generations.csv"))
        self.assertTrue(np.all(gens["stage"] == 1))  # one stage
        self.assertTrue(np.all(np.diff(gens["evaluations"]) > 0))
        self.assertTrue(np.all(np.diff(gens["best_loss"]) <= 0))  # the best so far
        self.assertAlmostEqual(gens["best_loss"][-1], result["stages"][0]["best_loss"], places=6)
        scores = c3reg_io.read_frame_scores(os.path.join(Fixture.reg, "frame_scores.csv"))
        np.testing.assert_array_equal(scores["frame"], np.arange(FRAMES))
        np.testing.assert_array_equal(scores["frame"][scores["is_keyframe"]], result["keyframes"])
        self.assertEqual(scores["shift"].shape, (FRAMES, 6))
        np.testing.assert_array_equal(scores["suspect"], scores["own_drop"] > 0.1)


class Sequence(unittest.TestCase):
    def test_read_sequence_gives_the_same_as_the_file_readers(self):
        seq = c3reg_io.read_sequence(Fixture.gt_dir)
        self.assertEqual(list(seq.frames), list(range(FRAMES)))
        np.testing.assert_array_equal(seq.poses, c3reg_io.read_poses(os.path.join(Fixture.gt_dir, "pose.txt")))
        np.testing.assert_array_equal(seq.depth(2), c3reg_io.read_depth(frame_file(2, "depth.tiff")))
        np.testing.assert_array_equal(seq.flow_exr(3), c3reg_io.read_flow_exr(frame_file(3, "flow.exr")))
        self.assertIsNone(seq.flow(0))
        self.assertIsNone(seq.flow_exr(0))
        self.assertEqual(seq.occlusion(1).dtype, np.bool_)
        self.assertEqual(len(seq.coverage().observed), seq.coverage().summary["faces_total"])
        with self.assertRaises(IndexError):
            seq.depth(FRAMES)


class BadInput(unittest.TestCase):
    """A file that is not what c3reg writes: FormatError naming the file (and line) and what was expected."""

    def setUp(self):
        self.dir = tempfile.mkdtemp(dir=Fixture.root)

    def path(self, name):
        return os.path.join(self.dir, name)

    def assertFails(self, message, reader, *args):
        with self.assertRaises(c3reg_io.FormatError) as caught:
            reader(*args)
        self.assertEqual(str(caught.exception), message)

    def test_pose_file_row_major_or_short(self):
        T = np.eye(4)
        T[:3, 3] = [1, 2, 3]
        with open(self.path("row_major.txt"), "w") as f:
            f.write("# a comment\n\n" + ",".join(f"{v:g}" for v in T.reshape(-1)) + "\n")  # row-major: wrong
        self.assertFails(self.path("row_major.txt") + ":3: pose matrix (column-major) is not rigid: bottom row is "
                         "1 2 3 1, expected 0 0 0 1", c3reg_io.read_poses, self.path("row_major.txt"))
        with open(self.path("short.txt"), "w") as f:
            f.write(",".join("1" for _ in range(15)) + "\n")
        self.assertFails(self.path("short.txt") + ":1: expected 16 values (a 4x4 matrix, column-major), found 15",
                         c3reg_io.read_poses, self.path("short.txt"))
        open(self.path("empty.txt"), "w").close()
        self.assertFails(self.path("empty.txt") + ": the pose file holds no pose (expected lines of 16 "
                         "comma-separated values)", c3reg_io.read_poses, self.path("empty.txt"))

    def test_frames_of_the_wrong_kind(self):
        cv2.imwrite(self.path("8bit.png"), np.zeros((4, 5), np.uint8))
        self.assertFails(self.path("8bit.png") + ": is 8-bit uint8, expected 16-bit uint16", c3reg_io.read_depth,
                         self.path("8bit.png"))
        self.assertFails(frame_file(0, "depth.tiff") + ": has 1 channel(s), expected 3", c3reg_io.read_normals,
                         frame_file(0, "depth.tiff"))
        bad_flow = np.zeros((4, 5, 3), np.uint16)
        bad_flow[2, 3, 0] = 7
        cv2.imwrite(self.path("flow.tiff"), bad_flow)
        self.assertFails(self.path("flow.tiff") + ": pixel (u=3, v=2) has blue 7, expected 0 (a value) or 65535 "
                         "(no value): not a c3reg flow file", c3reg_io.read_flow, self.path("flow.tiff"))
        grey = np.zeros((4, 5), np.uint8)
        grey[1, 4] = 128
        cv2.imwrite(self.path("occlusion.png"), grey)
        self.assertFails(self.path("occlusion.png") + ": pixel (u=4, v=1) is 128, expected 0 or 255",
                         c3reg_io.read_occlusion, self.path("occlusion.png"))
        self.assertFails(self.path("missing.tiff") + ": no such file", c3reg_io.read_depth, self.path("missing.tiff"))

    def test_exr_without_the_channel_or_truncated(self):
        self.assertFails(frame_file(1, "flow.exr") + ": has no channel 'Z' (it has G, R)", c3reg_io.read_depth_exr,
                         frame_file(1, "flow.exr"))
        with open(frame_file(1, "depth.exr"), "rb") as f:
            data = f.read()
        with open(self.path("cut.exr"), "wb") as f:
            f.write(data[:len(data) // 2])
        with self.assertRaises(c3reg_io.FormatError) as caught:
            c3reg_io.read_depth_exr(self.path("cut.exr"))
        self.assertTrue(str(caught.exception).startswith(self.path("cut.exr") + ": "))
        self.assertFails(frame_file(0, "depth.tiff") + ": not an OpenEXR file (no magic number 20000630)",
                         c3reg_io.read_exr, frame_file(0, "depth.tiff"))

    def test_result_without_a_transform(self):
        with open(self.path("result.yaml"), "w") as f:
            f.write("final_transform: {matrix_row_major: [1, 0, 0]}\n")
        self.assertFails(self.path("result.yaml") + ": final_transform.matrix_row_major: expected 16 numbers",
                         c3reg_io.read_result, self.path("result.yaml"))
        with open(self.path("other.yaml"), "w") as f:
            f.write("loss_final: 0.5\n")
        self.assertFails(self.path("other.yaml") + ": has no 'final_transform' (expected a c3reg result.yaml)",
                         c3reg_io.read_result, self.path("other.yaml"))


if __name__ == "__main__":
    unittest.main()
