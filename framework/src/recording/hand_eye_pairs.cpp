// Reading and writing hand-eye pose pairs files, and seeded synthetic pairs (format in hand_eye_pairs.h).
#include "c3reg/recording/hand_eye_pairs.h"

#include "../synth/rng.h"
#include "../text_fields.h"
#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/transform.h"

namespace c3reg {
namespace {

constexpr int kValuesPerLine = 32;  // A then B, 16 column-major entries each

Eigen::Isometry3d pose(const Eigen::Vector3d& rotation_vector_rad, const Eigen::Vector3d& translation_mm) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (rotation_vector_rad.norm() > 0)
    T.linear() = Eigen::AngleAxisd(rotation_vector_rad.norm(), rotation_vector_rad.normalized()).toRotationMatrix();
  T.translation() = translation_mm;
  return T;
}

Eigen::Vector3d uniform3(synth::Rng& rng, double range) {
  return {rng.uniform(-range, range), rng.uniform(-range, range), rng.uniform(-range, range)};
}
Eigen::Vector3d normal3(synth::Rng& rng, double sigma) { return {sigma * rng.normal(), sigma * rng.normal(), sigma * rng.normal()}; }

Eigen::Isometry3d random_rotation(synth::Rng& rng) {
  const Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());  // uniform on SO(3)
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  return T;
}

}  // namespace

std::vector<HandEyePair> read_hand_eye_pairs(const std::string& path) {
  std::vector<HandEyePair> pairs;
  read_number_lines(path, "hand-eye pose pairs file", kValuesPerLine,
                    "A = T_base_ee then B = T_target_cam, 16 values column-major each",
                    [&](int line_number, const std::vector<double>& values) {
                      HandEyePair p;
                      p.A = isometry_from_column_major(std::vector<double>(values.begin(), values.begin() + 16),
                                                       located(path, line_number, "A (robot pose, values 1-16)"));
                      p.B = isometry_from_column_major(std::vector<double>(values.begin() + 16, values.end()),
                                                       located(path, line_number, "B (camera pose, values 17-32)"));
                      p.line = line_number;
                      pairs.push_back(p);
                    });
  return pairs;
}

void write_hand_eye_pairs(const std::string& path, const std::vector<HandEyePair>& pairs,
                          const std::vector<std::string>& comment) {
  AtomicFile file(path);
  for (const auto& line : comment) file.write("# " + line + "\n");
  for (const auto& p : pairs) {
    std::string line;
    for (const Eigen::Isometry3d* T : {&p.A, &p.B})
      for (double v : matrix_column_major(*T)) line += (line.empty() ? "" : ",") + number_text(v, 17);
    file.write(line + "\n");
  }
  file.commit();
}

HandEyeSynth synthesize_hand_eye_pairs(const HandEyeSynthSettings& s) {
  synth::Rng rng(s.seed);
  HandEyeSynth out;
  out.X = random_rotation(rng);
  out.X.translation() = uniform3(rng, 100);
  out.T_target_base = random_rotation(rng);
  out.T_target_base.translation() = uniform3(rng, 500);
  // A working pose 400 mm out from the base, pointing down; each pose turns about the end-effector's axes.
  const Eigen::Isometry3d A_work = pose(Eigen::Vector3d(M_PI, 0, 0), Eigen::Vector3d(400, 0, 300));
  const double rotation_range_rad = s.rotation_range_deg * M_PI / 180;
  const double noise_rad = s.noise_rotation_deg * M_PI / 180;
  for (int i = 0; i < s.count; ++i) {
    HandEyePair p;
    const Eigen::Vector3d turn = uniform3(rng, rotation_range_rad);
    const Eigen::Vector3d move = uniform3(rng, s.translation_range_mm);
    p.A = pose(Eigen::Vector3d::Zero(), move) * A_work * pose(turn, Eigen::Vector3d::Zero());
    const Eigen::Vector3d noise_rotation = normal3(rng, noise_rad);
    const Eigen::Vector3d noise_translation = normal3(rng, s.noise_translation_mm);
    p.B = out.T_target_base * p.A * out.X * pose(noise_rotation, Eigen::Vector3d::Zero());
    p.B.translation() += noise_translation;
    out.pairs.push_back(p);
  }
  return out;
}

}  // namespace c3reg
