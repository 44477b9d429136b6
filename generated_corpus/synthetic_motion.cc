#include <array>
#include <cmath>
#include <numbers>
#include <string_view>
#include <vector>

#include "generated_corpus/splitmix.h"
#include "generated_corpus/synthetic_corpus.h"

namespace mocapdb::synth {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDegree = std::numbers::pi / 180.0;

// How a CMU joint moves while walking, in degrees about its x, y, z axes, for
// the left side (or the middle); the right side mirrors it (y and z negated,
// half a gait cycle later). amp1 and amp2 are the first two gait harmonics;
// phase is in gait cycles.
struct JointStyle {
  std::string_view name;
  bool right = false;
  bool constant = false;
  double phase = 0.0;
  std::array<double, 3> base{};
  std::array<double, 3> amp1{};
  std::array<double, 3> amp2{};
};

constexpr JointStyle Left(std::string_view name, double phase, std::array<double, 3> base,
                          std::array<double, 3> amp1, std::array<double, 3> amp2 = {}) {
  return JointStyle{name, false, false, phase, base, amp1, amp2};
}
constexpr JointStyle Fixed(std::string_view name) {
  return JointStyle{name, false, true, 0.0, {}, {}, {}};
}

constexpr std::array kCmuStyles = {
    Fixed("HipJoint"),
    Left("UpLeg", 0.0, {-5, 0, -3}, {25, 3, 3}, {3, 0, 0}),
    Left("Leg", 0.2, {25, 0, 0}, {20, 0, 0}, {5, 0, 0}),
    Left("Foot", 0.3, {-5, 0, 0}, {10, 0, 2}),
    Left("ToeBase", 0.4, {5, 0, 0}, {8, 0, 0}),
    Left("LowerBack", 0.5, {3, 0, 0}, {0, 4, 0}, {1.5, 0, 0}),
    Left("Spine", 0.5, {0, 0, 0}, {0, 3, 0}, {1, 0, 0}),
    Left("Spine1", 0.5, {0, 0, 0}, {0, 2, 0}),
    Left("Neck", 0.0, {2, 0, 0}, {0, 0, 0}, {1, 0, 0}),
    Left("Neck1", 0.0, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}),
    Left("Head", 0.0, {-2, 0, 0}, {0, -2, 0}, {1.5, 0, 0}),
    Left("Shoulder", 0.0, {0, 0, 0}, {0, 0, 0}, {0, 0, 2}),
    Left("Arm", 0.5, {0, 0, -65}, {0, 18, 0}, {0, 0, 2}),
    Left("ForeArm", 0.6, {0, -20, 0}, {0, 8, 0}),
    Left("Hand", 0.6, {0, 0, -5}, {4, 0, 0}),
    Fixed("FingerBase"),
    Fixed("HandIndex1"),
    Fixed("Thumb"),
};

// The style of a CMU joint name ("LeftUpLeg", "RHipJoint", "LThumb", "Spine1"),
// or nullptr for a name CMU does not use.
const JointStyle* FindStyle(std::string_view name, bool* right) {
  *right = false;
  std::string_view part = name;
  if (part.starts_with("Left")) {
    part.remove_prefix(4);
  } else if (part.starts_with("Right")) {
    part.remove_prefix(5);
    *right = true;
  } else if (part == "LHipJoint" || part == "LThumb") {
    part.remove_prefix(1);
  } else if (part == "RHipJoint" || part == "RThumb") {
    part.remove_prefix(1);
    *right = true;
  }
  for (const JointStyle& style : kCmuStyles) {
    if (style.name == part) return &style;
  }
  return nullptr;
}

struct Wave {
  double amplitude;  // degrees
  double frequency;  // Hz
  double phase;      // cycles
};

// One joint axis: base + sum of waves, in degrees.
struct AxisCurve {
  double base = 0.0;
  std::vector<Wave> waves;
  double At(double t) const {
    double angle = base;
    for (const Wave& w : waves)
      angle += w.amplitude * std::sin(kTwoPi * (w.frequency * t + w.phase));
    return angle;
  }
};

struct Gait {
  double frequency;  // steps of one leg per second
  double speed;      // units per second along the heading
  double intensity;  // scales every gait amplitude
};

std::array<AxisCurve, 3> JointCurves(std::string_view name, const Gait& gait, SplitMix64& rng) {
  std::array<AxisCurve, 3> curves;
  bool right = false;
  const JointStyle* style = FindStyle(name, &right);
  JointStyle seeded;
  if (style == nullptr) {
    seeded.constant = rng.Chance(0.15);
    seeded.phase = rng.Unit();
    for (int a = 0; a < 3; ++a) {
      seeded.base[a] = rng.Uniform(-8, 8);
      seeded.amp1[a] = rng.Uniform(0, 10);
      seeded.amp2[a] = rng.Uniform(0, 3);
    }
    style = &seeded;
  }
  for (int a = 0; a < 3; ++a) {
    double mirror = right && a != 0 ? -1.0 : 1.0;
    AxisCurve& curve = curves[a];
    if (style->constant) {
      curve.base = style == &seeded ? style->base[a] : rng.Uniform(-6, 6) * (a == 0 ? 1 : 0.5);
      if (name.find("HipJoint") != std::string_view::npos) curve.base = 0.0;
      continue;
    }
    curve.base = mirror * style->base[a] + rng.Uniform(-2, 2);
    double phase = style->phase + (right ? 0.5 : 0.0) + rng.Uniform(-0.05, 0.05);
    double amplitudes[2] = {style->amp1[a], style->amp2[a]};
    for (int k = 0; k < 2; ++k) {
      if (amplitudes[k] == 0.0) continue;
      double amplitude = mirror * amplitudes[k] * gait.intensity * rng.Uniform(0.8, 1.2);
      curve.waves.push_back(Wave{amplitude, gait.frequency * (k + 1), phase * (k + 1)});
    }
    curve.waves.push_back(Wave{rng.Uniform(0, 2.5), rng.Uniform(0.1, 0.5), rng.Unit()});
  }
  return curves;
}

// The rotation of channels c1 c2 c3 as R_c1 * R_c2 * R_c3 (include/mocapdb/quaternion.h),
// from angles in degrees indexed by axis.
Quat ComposeChannels(const std::vector<Channel>& channels, const std::array<double, 3>& degrees) {
  double w = 1, x = 0, y = 0, z = 0;
  for (Channel channel : channels) {
    if (!IsRotation(channel)) continue;
    int axis = AxisOf(channel);
    double half = 0.5 * degrees[axis] * kDegree;
    double c = std::cos(half), s = std::sin(half);
    double bx = axis == 0 ? s : 0, by = axis == 1 ? s : 0, bz = axis == 2 ? s : 0;
    double nw = w * c - x * bx - y * by - z * bz;
    double nx = w * bx + x * c + y * bz - z * by;
    double ny = w * by - x * bz + y * c + z * bx;
    double nz = w * bz + x * by - y * bx + z * c;
    w = nw, x = nx, y = ny, z = nz;
  }
  double n = std::sqrt(w * w + x * x + y * y + z * z);
  return Canonical(Quat{static_cast<float>(w / n), static_cast<float>(x / n),
                        static_cast<float>(y / n), static_cast<float>(z / n)});
}

// The height of the root above the lowest node of the bind pose (identity
// rotations), so that the feet touch the ground plane y = 0.
double HipHeight(const Skeleton& skeleton) {
  std::vector<double> height(skeleton.joint_count(), 0.0);
  double lowest = 0.0;
  for (size_t j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joint(j);
    height[j] = (joint.parent >= 0 ? height[joint.parent] : 0.0) + joint.offset.y;
    lowest = std::min(lowest, height[j]);
  }
  for (const EndSite& site : skeleton.end_sites()) {
    lowest = std::min(lowest, height[site.parent] + site.offset.y);
  }
  return -lowest + 0.6;
}

}  // namespace

Motion GenerateMotion(std::shared_ptr<const Skeleton> skeleton, uint32_t frames, uint64_t seed,
                      double frame_time) {
  SplitMix64 rng(DeriveSeed(seed, 0x6D6F74696F6Eull));
  Gait gait{rng.Uniform(0.8, 1.1), 0.0, 0.1};
  if (!rng.Chance(0.15)) {
    gait.speed = rng.Uniform(8, 24);
    gait.intensity = 0.35 + 0.65 * (gait.speed - 8) / 16;
  }
  AxisCurve heading{rng.Uniform(0, 360), {}};
  for (int k = 0; k < 2; ++k) {
    heading.waves.push_back(Wave{rng.Uniform(0, 50), rng.Uniform(0.03, 0.15), rng.Unit()});
  }
  AxisCurve bob{HipHeight(*skeleton), {{0.25 * gait.intensity, 2 * gait.frequency, 0.1}}};
  AxisCurve sway{0.0, {{0.4 * gait.intensity, gait.frequency, 0.25}}};
  AxisCurve pitch{3.0, {{2.0 * gait.intensity, 2 * gait.frequency, 0.0}}};
  AxisCurve roll{0.0, {{3.0 * gait.intensity, gait.frequency, 0.25}}};
  double x = rng.Uniform(-30, 30);
  double z = rng.Uniform(-30, 30);

  const size_t joints = skeleton->joint_count();
  std::vector<std::array<AxisCurve, 3>> curves(joints);
  for (size_t j = 1; j < joints; ++j) curves[j] = JointCurves(skeleton->joint(j).name, gait, rng);

  Motion motion;
  motion.frame_time = frame_time;
  motion.frame_count = frames;
  motion.rotations.resize(size_t{frames} * joints);
  motion.translations.resize(size_t{frames} * skeleton->translated_joints().size());
  const Joint& root = skeleton->joint(0);
  for (uint32_t f = 0; f < frames; ++f) {
    double t = f * frame_time;
    double h = heading.At(t);
    Quat* pose = &motion.rotations[size_t{f} * joints];
    pose[0] = ComposeChannels(root.channels, {pitch.At(t), h, roll.At(t)});
    for (size_t j = 1; j < joints; ++j) {
      const auto& c = curves[j];
      pose[j] = ComposeChannels(skeleton->joint(j).channels, {c[0].At(t), c[1].At(t), c[2].At(t)});
    }
    Vec3* positions = motion.translations.data() + size_t{f} * skeleton->translated_joints().size();
    for (uint32_t slot = 0; slot < skeleton->translated_joints().size(); ++slot) {
      uint32_t j = skeleton->translated_joints()[slot];
      double s = sway.At(t);
      Vec3 value = j == 0 ? Vec3{static_cast<float>(x + s * std::cos(h * kDegree)),
                                 static_cast<float>(bob.At(t)),
                                 static_cast<float>(z - s * std::sin(h * kDegree))}
                          : skeleton->joint(j).offset;
      const Joint& joint = skeleton->joint(j);
      float axes[3] = {0, 0, 0};
      for (Channel channel : joint.channels) {
        if (IsPosition(channel)) axes[AxisOf(channel)] = 1;
      }
      positions[slot] = Vec3{value.x * axes[0], value.y * axes[1], value.z * axes[2]};
    }
    double step = gait.speed * frame_time * (1.0 + 0.1 * std::sin(kTwoPi * 2 * gait.frequency * t));
    x += step * std::sin(h * kDegree);
    z += step * std::cos(h * kDegree);
  }
  motion.skeleton = std::move(skeleton);
  return motion;
}

Motion GenerateMotion(const Skeleton& skeleton, uint32_t frames, uint64_t seed, double frame_time) {
  return GenerateMotion(std::make_shared<const Skeleton>(skeleton), frames, seed, frame_time);
}

}  // namespace mocapdb::synth
