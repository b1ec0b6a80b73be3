#include "sim/world/procedural_textures.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "absl/strings/str_cat.h"
#include "opencv2/imgproc.hpp"

namespace uavrecon::world {
namespace {

// SplitMix64: a stateless hash for lattice noise, so the noise needs no tables.
uint64_t Mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double LatticeValue(uint64_t seed, int ix, int iy) {
  const uint64_t h = Mix(seed ^ Mix(static_cast<uint64_t>(static_cast<uint32_t>(ix)) << 32 |
                                    static_cast<uint32_t>(iy)));
  return (h >> 11) * (1.0 / 9007199254740992.0);
}

// Value noise in [0, 1] with `cells_x` x `cells_y` lattice cells across the tile, periodic.
double PeriodicNoise(uint64_t seed, double x01, double y01, int cells_x, int cells_y) {
  const double x = x01 * cells_x, y = y01 * cells_y;
  const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
  const double fx = x - ix, fy = y - iy;
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  auto at = [&](int i, int j) {
    return LatticeValue(seed, ((i % cells_x) + cells_x) % cells_x, ((j % cells_y) + cells_y) % cells_y);
  };
  const double a = at(ix, iy), b = at(ix + 1, iy), c = at(ix, iy + 1), d = at(ix + 1, iy + 1);
  return (a + sx * (b - a)) + sy * ((c + sx * (d - c)) - (a + sx * (b - a)));
}

// Fractal sum of `octaves` noise layers, each twice as fine, normalised to [0, 1].
double PeriodicFbm(uint64_t seed, double x01, double y01, int cells_x, int cells_y, int octaves) {
  double sum = 0, amplitude = 1, total = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * PeriodicNoise(seed + o * 7919, x01, y01, cells_x << o, cells_y << o);
    total += amplitude;
    amplitude *= 0.5;
  }
  return sum / total;
}

using Canvas = cv::Mat;  // CV_32F, size x size, albedo

template <typename Fn>
void FillPerTexel(Canvas& canvas, Fn fn) {
  const int size = canvas.rows;
  for (int y = 0; y < size; ++y) {
    float* row = canvas.ptr<float>(y);
    for (int x = 0; x < size; ++x) row[x] = static_cast<float>(fn((x + 0.5) / size, (y + 0.5) / size));
  }
}

// Draws with the nine periodic copies so primitives crossing the tile border wrap seamlessly.
template <typename DrawFn>
void DrawWrapped(Canvas& canvas, DrawFn draw) {
  const int size = canvas.rows;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) draw(cv::Point2d(dx * size, dy * size));
  }
}

// Line in sub-pixel coordinates (cv::line with 4 fractional bits).
void WrappedLine(Canvas& canvas, cv::Point2d a, cv::Point2d b, double value, int thickness) {
  constexpr int kShift = 4;
  constexpr double kScale = 1 << kShift;
  DrawWrapped(canvas, [&](cv::Point2d offset) {
    const cv::Point pa((a.x + offset.x) * kScale, (a.y + offset.y) * kScale);
    const cv::Point pb((b.x + offset.x) * kScale, (b.y + offset.y) * kScale);
    cv::line(canvas, pa, pb, cv::Scalar(value), thickness, cv::LINE_AA, kShift);
  });
}

void WrappedEllipse(Canvas& canvas, cv::Point2d centre, cv::Size2d axes, double angle_deg,
                    double value) {
  DrawWrapped(canvas, [&](cv::Point2d offset) {
    cv::ellipse(canvas, cv::RotatedRect(cv::Point2f(centre.x + offset.x, centre.y + offset.y),
                                        cv::Size2f(2 * axes.width, 2 * axes.height), angle_deg),
                cv::Scalar(value), cv::FILLED, cv::LINE_AA);
  });
}

void ScratchedMetal(Canvas& c, uint64_t seed) {
  const int size = c.rows;
  FillPerTexel(c, [&](double x, double y) {
    const double blotches = PeriodicFbm(seed, x, y, 4, 4, 5);
    const double stains = PeriodicFbm(seed + 1, x, y, 12, 12, 3);
    return 0.30 + 0.45 * blotches + 0.25 * (stains - 0.5);
  });
  std::mt19937_64 rng(seed * 31 + 7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Rust and corrosion spots at several scales: dark blobs with sharp rims (corners).
  for (int i = 0; i < 260; ++i) {
    const double r = size * (0.002 + 0.018 * std::pow(unit(rng), 2.0));
    WrappedEllipse(c, {unit(rng) * size, unit(rng) * size}, {r * (0.6 + 0.8 * unit(rng)), r},
                   unit(rng) * 180, 0.08 + 0.22 * unit(rng));
  }
  // Scratches: mostly along a dominant direction, some across; bright and dark, many lengths.
  const double dominant = unit(rng) * std::numbers::pi;
  for (int i = 0; i < 1800; ++i) {
    const double angle = unit(rng) < 0.6 ? dominant + (unit(rng) - 0.5) * 0.6 : unit(rng) * std::numbers::pi;
    const double length = size * (0.004 + 0.09 * std::pow(unit(rng), 2.5));
    const cv::Point2d a(unit(rng) * size, unit(rng) * size);
    const cv::Point2d b = a + cv::Point2d(std::cos(angle), std::sin(angle)) * length;
    const double value = unit(rng) < 0.55 ? 0.75 + 0.25 * unit(rng) : 0.05 + 0.2 * unit(rng);
    WrappedLine(c, a, b, value, unit(rng) < 0.8 ? 1 : 2);
  }
  // Pits.
  for (int i = 0; i < 2500; ++i) {
    WrappedEllipse(c, {unit(rng) * size, unit(rng) * size}, {1.0, 1.0}, 0, unit(rng) < 0.5 ? 0.1 : 0.9);
  }
}

void Bark(Canvas& c, uint64_t seed) {
  FillPerTexel(c, [&](double x, double y) {
    // Plates elongated along the trunk (v), separated by dark ridged crevices.
    const double plates = PeriodicFbm(seed, x, y, 10, 3, 4);
    const double ridge = 1.0 - std::abs(2.0 * PeriodicFbm(seed + 2, x, y, 14, 4, 3) - 1.0);
    const double fine = PeriodicFbm(seed + 3, x, y, 64, 64, 2);
    double value = 0.22 + 0.5 * plates + 0.18 * (fine - 0.5);
    if (ridge > 0.82) value *= 0.25;
    return value;
  });
  std::mt19937_64 rng(seed * 17 + 3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int size = c.rows;
  // Cross cracks and lichen spots.
  for (int i = 0; i < 700; ++i) {
    const cv::Point2d a(unit(rng) * size, unit(rng) * size);
    const double length = size * (0.005 + 0.04 * unit(rng));
    const double angle = (unit(rng) - 0.5) * 0.8;
    WrappedLine(c, a, a + cv::Point2d(std::cos(angle), std::sin(angle)) * length, 0.05, 2);
  }
  for (int i = 0; i < 350; ++i) {
    const double r = size * (0.002 + 0.01 * unit(rng));
    WrappedEllipse(c, {unit(rng) * size, unit(rng) * size}, {r, r * (0.5 + unit(rng))},
                   unit(rng) * 180, 0.7 + 0.25 * unit(rng));
  }
}

void Brick(Canvas& c, uint64_t seed) {
  // 4 bricks across and 12 courses per tile; stretcher bond. All bricks alike: repetitive.
  const int size = c.rows;
  const double course = size / 12.0, brick = size / 4.0, mortar = size * 0.008;
  FillPerTexel(c, [&](double x01, double y01) {
    const double x = x01 * size, y = y01 * size;
    const int row = static_cast<int>(y / course);
    const double shifted = x + (row % 2 ? brick / 2 : 0.0);
    const double in_x = std::fmod(shifted, brick), in_y = std::fmod(y, course);
    const bool is_mortar = in_x < mortar || in_y < mortar;
    const double grain = 0.02 * (PeriodicNoise(seed, x01, y01, 128, 128) - 0.5);
    return (is_mortar ? 0.70 : 0.42) + grain;
  });
}

void Plywood(Canvas& c, uint64_t seed) {
  FillPerTexel(c, [&](double x, double y) {
    const double warp = PeriodicFbm(seed, x, y, 4, 2, 3);
    const double rings = std::sin(2 * std::numbers::pi * (14 * y + 2.0 * warp));
    return 0.62 + 0.035 * rings + 0.03 * (PeriodicFbm(seed + 5, x, y, 64, 8, 2) - 0.5);
  });
}

void Glass(Canvas& c, uint64_t seed) {
  FillPerTexel(c, [&](double x, double y) {
    const double sky = PeriodicFbm(seed, x, y, 2, 2, 2);
    const double sheen = 0.5 + 0.5 * std::sin(2 * std::numbers::pi * (x + y));
    return 0.50 + 0.06 * (sky - 0.5) + 0.05 * sheen;
  });
}

void Checker(Canvas& c) {
  const int size = c.rows, squares = 8;
  FillPerTexel(c, [&](double x, double y) {
    const int i = static_cast<int>(x * squares), j = static_cast<int>(y * squares);
    (void)size;
    return (i + j) % 2 ? 0.9 : 0.1;
  });
}

void Gravel(Canvas& c, uint64_t seed) {
  FillPerTexel(c, [&](double x, double y) { return 0.35 + 0.2 * PeriodicFbm(seed, x, y, 32, 32, 3); });
  std::mt19937_64 rng(seed * 13 + 11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int size = c.rows;
  for (int i = 0; i < 5000; ++i) {
    const double r = size * (0.002 + 0.008 * unit(rng));
    WrappedEllipse(c, {unit(rng) * size, unit(rng) * size}, {r, r * (0.6 + 0.4 * unit(rng))},
                   unit(rng) * 180, 0.15 + 0.6 * unit(rng));
  }
}

}  // namespace

absl::StatusOr<std::vector<float>> GenerateProceduralTexture(uavrecon::v1::TextureKind kind,
                                                             int size, uint64_t seed) {
  if (size < 64 || (size & (size - 1)) != 0) {
    return absl::InvalidArgumentError(absl::StrCat("texture size must be a power of two >= 64, got ", size));
  }
  Canvas canvas(size, size, CV_32F, cv::Scalar(0));
  const uint64_t texture_seed = Mix(seed ^ (static_cast<uint64_t>(kind) << 40));
  switch (kind) {
    case uavrecon::v1::SCRATCHED_METAL: ScratchedMetal(canvas, texture_seed); break;
    case uavrecon::v1::BARK: Bark(canvas, texture_seed); break;
    case uavrecon::v1::BRICK: Brick(canvas, texture_seed); break;
    case uavrecon::v1::PLYWOOD: Plywood(canvas, texture_seed); break;
    case uavrecon::v1::GLASS: Glass(canvas, texture_seed); break;
    case uavrecon::v1::CHECKER: Checker(canvas); break;
    case uavrecon::v1::GRAVEL: Gravel(canvas, texture_seed); break;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("no procedural texture for kind ", uavrecon::v1::TextureKind_Name(kind)));
  }
  std::vector<float> texels(static_cast<size_t>(size) * size);
  for (int y = 0; y < size; ++y) {
    const float* row = canvas.ptr<float>(y);
    for (int x = 0; x < size; ++x) texels[y * size + x] = std::clamp(row[x], 0.02f, 0.98f);
  }
  return texels;
}

}  // namespace uavrecon::world
