#include "aerobat/sim/world.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "aerobat/core/random.hpp"
#include "aerobat/sim/pgm.hpp"
#include "test_worlds.hpp"

namespace aerobat::sim {
namespace {

using testing::BoxWorld;
using testing::TempDir;

std::string boxYaml(const std::string& extra = "", const std::string& image = "box.pgm") {
  return "image: " + image +
         "\nresolution: 0.1\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n" +
         extra;
}

/// Write the box world's PGM and a YAML (with `yaml` text) into dir; returns the YAML path.
std::filesystem::path writeBoxWorld(const TempDir& dir, const std::string& yaml) {
  const BoxWorld box;
  writePgm(dir.path() / "box.pgm", BoxWorld::kWidth, BoxWorld::kHeight, box.picture());
  return dir.write("box.yaml", yaml);
}

/// Expect loading to throw a ConfigError whose message contains every fragment.
void expectLoadError(const std::filesystem::path& yaml, const std::vector<std::string>& fragments) {
  try {
    (void)World::loadFile(yaml);
    ADD_FAILURE() << "no error loading " << yaml;
  } catch (const core::ConfigError& e) {
    const std::string msg = e.what();
    for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

TEST(World, ShippedWorldsLoad) {
  for (const auto& w : testing::shippedWorlds()) {
    SCOPED_TRACE(w.name);
    const World world = World::loadFile(testing::shippedWorld(w.name));
    EXPECT_DOUBLE_EQ(world.resolution(), 0.1);
    EXPECT_DOUBLE_EQ(world.wallHeight(), 3.0);
    EXPECT_FALSE(world.landmarks().empty());
    // Closed border.
    for (int ix = 0; ix < world.width(); ++ix) {
      EXPECT_TRUE(world.cellOccupied(ix, 0));
      EXPECT_TRUE(world.cellOccupied(ix, world.height() - 1));
    }
    for (int iy = 0; iy < world.height(); ++iy) {
      EXPECT_TRUE(world.cellOccupied(0, iy));
      EXPECT_TRUE(world.cellOccupied(world.width() - 1, iy));
    }
    // Start mid-corridor: the corridor across the heading is as wide as documented, and
    // start and goal are well clear of walls, floor and ceiling.
    const Eigen::Vector3d start = w.start.head<3>();
    const double yaw = w.start[3];
    const Eigen::Vector2d left(-std::sin(yaw), std::cos(yaw));
    const double to_left = world.raycast2D(start.head<2>(), left, 100.0).distance;
    const double to_right = world.raycast2D(start.head<2>(), -left, 100.0).distance;
    EXPECT_NEAR(to_left + to_right, w.corridor_width, 1e-9);
    EXPECT_NEAR(to_left, to_right, 1e-9);
    EXPECT_GT(world.signedDistance(start), 1.4);
    EXPECT_GT(world.signedDistance(w.goal), 1.4);
    // Every landmark lies on a wall face.
    for (const auto& p : world.landmarks()) {
      EXPECT_NEAR(world.signedDistance(p.x(), p.y()), 0.0, 1e-9) << p.transpose();
      EXPECT_GT(p.z(), 0.0);
      EXPECT_LT(p.z(), world.wallHeight());
    }
  }
}

TEST(World, LoadsBoxWorldFromYamlAndPgm) {
  TempDir dir;
  const auto yaml = writeBoxWorld(dir, boxYaml("wall_height: 3.0\nlandmarks:\n  - [1.0, 1.9, 1.5]\n"));
  const World world = World::loadFile(yaml);
  const World ref = BoxWorld().world();
  EXPECT_EQ(world.width(), BoxWorld::kWidth);
  EXPECT_EQ(world.height(), BoxWorld::kHeight);
  EXPECT_EQ(world.occupancy(), ref.occupancy());
  EXPECT_EQ(world.origin(), ref.origin());
  ASSERT_EQ(world.landmarks().size(), 1U);
  EXPECT_EQ(world.landmarks()[0], Eigen::Vector3d(1.0, 1.9, 1.5));
}

TEST(World, PlainPgmAndNegateAndThresholds) {
  TempDir dir;
  // 3x2 plain PGM, maxval 100: top row 100 (white), 50 (unknown), 0 (black);
  // bottom row 90, 30, 10.
  dir.write("m.pgm", "P2\n# comment\n3 2\n100\n100 50 0\n90 30 10\n");
  dir.write("a.yaml", "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 0\n"
                      "occupied_thresh: 0.65\nfree_thresh: 0.196\nwall_height: 2\n");
  const World a = World::loadFile(dir.path() / "a.yaml");
  // p = (100 - v) / 100: 0 free, 0.5 unknown -> occupied, 1 occupied; 0.1 free, 0.7 occ, 0.9 occ.
  EXPECT_EQ(a.occupancy(), (std::vector<std::uint8_t>{0, 1, 1, 0, 1, 1}));  // row 0 = bottom row
  dir.write("b.yaml", "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 1\n"
                      "occupied_thresh: 0.65\nfree_thresh: 0.196\nwall_height: 2\n");
  const World b = World::loadFile(dir.path() / "b.yaml");
  // p = v / 100: 0.9 occ, 0.3 unknown, 0.1 free; 1 occ, 0.5 unknown, 0 free.
  EXPECT_EQ(b.occupancy(), (std::vector<std::uint8_t>{1, 1, 0, 1, 1, 0}));
}

TEST(World, BinaryAndPlainPgmAgree) {
  const BoxWorld box;
  const auto pic = box.picture();
  std::string plain = "P2\n60 40\n255\n";
  for (const auto v : pic) plain += std::to_string(v) + " ";
  TempDir dir;
  writePgm(dir.path() / "bin.pgm", BoxWorld::kWidth, BoxWorld::kHeight, pic);
  const PgmImage a = readPgm(dir.path() / "bin.pgm");
  const PgmImage b = parsePgm(plain, "plain");
  EXPECT_EQ(a.width, 60);
  EXPECT_EQ(a.height, 40);
  EXPECT_EQ(a.pixels, b.pixels);
}

TEST(World, ConfigErrorsNameFileAndKey) {
  TempDir dir;
  const std::string file = "box.yaml";
  expectLoadError(writeBoxWorld(dir, boxYaml("wall_height: 3\n", "nowhere.pgm")), {file, "image", "nowhere.pgm", "not found"});
  // Found by the world fuzz target (tests/fuzz/regressions/world/image_name_too_long.bin): a
  // name the OS refuses threw std::filesystem's "File name too long" (exit 1, no file named).
  expectLoadError(writeBoxWorld(dir, boxYaml("wall_height: 3\n", std::string(300, 'm') + ".pgm")),
                  {file, "image", "mmm.pgm", "not found"});
  expectLoadError(writeBoxWorld(dir, "image: box.pgm\norigin: [0, 0, 0]\nwall_height: 3\n"),
                  {file, "resolution", "missing"});
  {
    std::string y = boxYaml("wall_height: 3\n");
    y.replace(y.find("resolution: 0.1"), 15, "resolution: -0.1");
    expectLoadError(writeBoxWorld(dir, y), {file, "resolution", "out of range"});
    y.replace(y.find("resolution: -0.1"), 16, "resolution: abc");
    expectLoadError(writeBoxWorld(dir, y), {file, "resolution", "not a number"});
  }
  expectLoadError(writeBoxWorld(dir, boxYaml()), {file, "wall_height", "missing"});
  expectLoadError(writeBoxWorld(dir, boxYaml("wall_height: 3\nlandmarks:\n  - [1, 2]\n")),
                  {file, "landmarks", "entry 0", "[x, y, z]"});
  expectLoadError(writeBoxWorld(dir, boxYaml("wall_height: 3\nlandmarks:\n  - [100, 0, 1]\n")),
                  {file, "landmarks", "outside the world"});
  expectLoadError(writeBoxWorld(dir, boxYaml("wall_height: 3\nlandmarks: 5\n")), {file, "landmarks"});
  expectLoadError(writeBoxWorld(dir, boxYaml("wall_height: 3\nwall_hieght: 3\n")), {file, "wall_hieght", "unknown key"});
  // Found by the world fuzz target (tests/fuzz/regressions/world/sequence_as_key.bin): a list
  // as a key threw yaml-cpp's bad conversion (exit 1, no file).
  expectLoadError(writeBoxWorld(dir, boxYaml("wall_height: 3\n? - [1, 2, 1]\n: 0\n")),
                  {file + ":8", "a list is used as a key"});
  expectLoadError(writeBoxWorld(dir, boxYaml("wall_height: 3\nwall_texture: {[1, 2]: 0.5}\n")),
                  {file + ":8", "wall_texture: a list is used as a key"});
  {
    std::string y = boxYaml("wall_height: 3\n");
    y.replace(y.find("negate: 0"), 9, "negate: 2");
    expectLoadError(writeBoxWorld(dir, y), {file, "negate", "not allowed"});
  }
  {
    std::string y = boxYaml("wall_height: 3\n");
    y.replace(y.find("[-1.0, -2.0, 0.0]"), 17, "[-1.0, -2.0, 0.5]");
    expectLoadError(writeBoxWorld(dir, y), {file, "origin", "yaw"});
  }
}

TEST(World, PgmErrorsNameTheImage) {
  TempDir dir;
  const auto yaml = dir.write("w.yaml", boxYaml("wall_height: 3\n", "bad.pgm"));
  // Truncated raster.
  dir.write("bad.pgm", std::string("P5\n60 40\n255\n") + std::string(100, '\xfe'));
  expectLoadError(yaml, {"w.yaml", "image", "bad.pgm", "truncated", "2400 bytes", "has 100"});
  // Not a PGM.
  dir.write("bad.pgm", "\x89PNG....");
  expectLoadError(yaml, {"w.yaml", "image", "bad.pgm", "not a PGM"});
  // Header cut short.
  dir.write("bad.pgm", "P5\n60");
  expectLoadError(yaml, {"bad.pgm", "truncated", "height"});
  // Plain PGM with a value above maxval.
  dir.write("bad.pgm", "P2\n2 1\n10\n3 11\n");
  expectLoadError(yaml, {"bad.pgm", "exceeds maxval"});
  // Unreadable: a directory where the image should be.
  std::filesystem::create_directories(dir.path() / "dir.pgm");
  expectLoadError(dir.write("d.yaml", boxYaml("wall_height: 3\n", "dir.pgm")), {"d.yaml", "image", "not found"});
}

TEST(World, OccupancyMatchesBoxGeometry) {
  const BoxWorld box;
  const World world = box.world();
  core::Rng rng(7);
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector2d p(rng.uniform(-2.0, 6.0), rng.uniform(-3.0, 3.0));
    EXPECT_EQ(world.occupied(p.x(), p.y()), !box.isFree(p)) << p.transpose();
    const double z = rng.uniform(-0.5, 3.5);
    EXPECT_EQ(world.occupied(Eigen::Vector3d(p.x(), p.y(), z)), !box.isFree(p) || z <= 0.0 || z >= 3.0);
  }
  EXPECT_TRUE(world.cellOccupied(-1, 5));
  EXPECT_TRUE(world.cellOccupied(5, 40));
  EXPECT_FALSE(world.cellOccupied(5, 5));
}

TEST(World, SignedDistanceIsExact) {
  const BoxWorld box;
  const World world = box.world();
  core::Rng rng(11);
  int free_points = 0, wall_points = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector2d p(rng.uniform(-2.5, 6.5), rng.uniform(-3.5, 3.5));
    const double expected = box.signedDistance(p);
    ASSERT_NEAR(world.signedDistance(p.x(), p.y()), expected, 1e-12) << p.transpose();
    (expected > 0 ? free_points : wall_points)++;
  }
  EXPECT_GT(free_points, 5000);
  EXPECT_GT(wall_points, 5000);
  // Known points: 0.3 m from the pillar's corner diagonally, the middle of the pillar.
  EXPECT_NEAR(world.signedDistance(1.5 + 0.3, 0.0 + 0.4), 0.5, 1e-12);
  EXPECT_NEAR(world.signedDistance(1.25, -0.25), -0.25, 1e-12);
}

TEST(World, SignedDistance3DAndCollision) {
  const BoxWorld box;
  const World world = box.world();
  const Eigen::Vector3d p(3.0, 1.0, 1.5);  // 0.9 m below the +y wall, far from the rest
  EXPECT_NEAR(world.signedDistance(p), 0.9, 1e-12);
  EXPECT_NEAR(world.signedDistance(Eigen::Vector3d(3.0, 1.0, 0.4)), 0.4, 1e-12);   // floor nearest
  EXPECT_NEAR(world.signedDistance(Eigen::Vector3d(3.0, 1.0, 2.75)), 0.25, 1e-12);  // ceiling nearest
  EXPECT_NEAR(world.signedDistance(Eigen::Vector3d(3.0, 1.0, -0.3)), -0.3, 1e-12);
  // Inside the pillar and below the floor: both gaps combine.
  EXPECT_NEAR(world.signedDistance(Eigen::Vector3d(1.25, -0.1, -0.2)), -std::hypot(0.1, 0.2), 1e-12);
  EXPECT_FALSE(world.collides(p, 0.85));
  EXPECT_TRUE(world.collides(p, 0.95));
  EXPECT_TRUE(world.collides(Eigen::Vector3d(3.0, 1.0, 0.2), 0.25));  // floor
  EXPECT_TRUE(world.collides(Eigen::Vector3d(3.0, 1.0, 2.8), 0.25));  // ceiling
  EXPECT_FALSE(world.collides(Eigen::Vector3d(3.0, 0.0, 1.5), 0.5));
  // Sphere near the pillar corner: distance to the corner (1.5, 0.0) is 0.5.
  EXPECT_FALSE(world.collides(Eigen::Vector3d(1.8, 0.4, 1.5), 0.49));
  EXPECT_TRUE(world.collides(Eigen::Vector3d(1.8, 0.4, 1.5), 0.51));
  EXPECT_TRUE(world.collides(Eigen::Vector3d(1.25, -0.25, 1.5), 0.01));  // inside the pillar
}

TEST(World, Raycast2DIsExact) {
  const BoxWorld box;
  const World world = box.world();
  core::Rng rng(13);
  int pillar_hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector2d o(rng.uniform(-0.85, 4.85), rng.uniform(-1.85, 1.85));
    if (!box.isFree(o)) continue;
    const double angle = rng.uniform(-std::numbers::pi, std::numbers::pi);
    const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
    const double expected = box.rayDistance(o, d);
    const RayHit2D hit = world.raycast2D(o, angle, 100.0);
    ASSERT_TRUE(hit.hit);
    ASSERT_NEAR(hit.distance, expected, 1e-9 * expected) << o.transpose() << " angle " << angle;
    EXPECT_NEAR((hit.point_W - (o + expected * d)).norm(), 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(hit.normal_W.norm(), 1.0);
    EXPECT_LT(hit.normal_W.dot(d), 0.0);
    EXPECT_TRUE(world.cellOccupied(hit.cell_x, hit.cell_y));
    if (expected < rayExit(o, d, box.interior) - 1e-9) ++pillar_hits;
    // Short max range: no hit, distance = max range.
    const RayHit2D miss = world.raycast2D(o, angle, 0.5 * expected);
    EXPECT_FALSE(miss.hit);
    EXPECT_DOUBLE_EQ(miss.distance, 0.5 * expected);
  }
  EXPECT_GT(pillar_hits, 100);
  // Axis-aligned rays, and a ray from inside a wall.
  EXPECT_NEAR(world.raycast2D({0.0, 1.0}, 0.0, 100.0).distance, 4.9, 1e-12);
  EXPECT_NEAR(world.raycast2D({0.0, -0.25}, 0.0, 100.0).distance, 1.0, 1e-12);  // pillar face x = 1.0
  EXPECT_NEAR(world.raycast2D({1.25, 1.0}, -std::numbers::pi / 2, 100.0).distance, 1.0, 1e-12);
  const RayHit2D inside = world.raycast2D({1.25, -0.25}, 0.3, 100.0);
  EXPECT_TRUE(inside.hit);
  EXPECT_EQ(inside.distance, 0.0);
}

TEST(World, WallCoordinateRunsToTheViewersRight) {
  const World world = BoxWorld().world();
  // Facing +x at the x = 4.9 wall (normal -x): right is -y, so u grows as y falls.
  const RayHit2D a = world.raycast2D({3.0, 0.5}, 0.0, 10.0);
  const RayHit2D b = world.raycast2D({3.0, 0.0}, 0.0, 10.0);
  EXPECT_NEAR(b.wall_u - a.wall_u, 0.5, 1e-12);
  EXPECT_EQ(a.face_key, b.face_key);
  // Facing +y at the y = 1.9 wall (normal -y): right is +x.
  const RayHit2D c = world.raycast2D({3.0, 0.5}, std::numbers::pi / 2, 10.0);
  const RayHit2D e = world.raycast2D({3.5, 0.5}, std::numbers::pi / 2, 10.0);
  EXPECT_NEAR(e.wall_u - c.wall_u, 0.5, 1e-12);
  EXPECT_NE(a.face_key, c.face_key);
}

TEST(World, Raycast3DIsExact) {
  const BoxWorld box;
  const World world = box.world();
  core::Rng rng(17);
  int walls = 0, floors = 0, ceilings = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d o(rng.uniform(-0.85, 4.85), rng.uniform(-1.85, 1.85), rng.uniform(0.1, 2.9));
    if (!box.isFree(o.head<2>())) continue;
    const Eigen::Vector3d dir(rng.normal(), rng.normal(), 0.5 * rng.normal());
    const Eigen::Vector3d d = dir.normalized();
    const double horiz = d.head<2>().norm();
    const double t_wall = box.rayDistance(o.head<2>(), d.head<2>() / horiz) / horiz;
    const double t_plane = d.z() < 0 ? -o.z() / d.z() : (3.0 - o.z()) / d.z();
    const RayHit3D hit = world.raycast3D(o, dir, 100.0);
    const double expected = std::min(t_wall, t_plane);
    ASSERT_NEAR(hit.distance, expected, 1e-9 * expected);
    if (t_wall < t_plane) {
      EXPECT_EQ(hit.surface, Surface::kWall);
      ++walls;
    } else {
      EXPECT_EQ(hit.surface, d.z() < 0 ? Surface::kFloor : Surface::kCeiling);
      (d.z() < 0 ? floors : ceilings)++;
    }
    EXPECT_NEAR((hit.point_W - (o + expected * d)).norm(), 0.0, 1e-9);
  }
  EXPECT_GT(walls, 1000);
  EXPECT_GT(floors, 1000);
  EXPECT_GT(ceilings, 1000);
  // Straight down and up.
  EXPECT_NEAR(world.raycast3D({3, 1, 1.2}, {0, 0, -1}, 10).distance, 1.2, 1e-12);
  EXPECT_EQ(world.raycast3D({3, 1, 1.2}, {0, 0, 1}, 10).surface, Surface::kCeiling);
  EXPECT_EQ(world.raycast3D({3, 1, 1.2}, {0, 0, 1}, 1.0).surface, Surface::kNone);
}

TEST(World, FromOccupancyRejectsBadInput) {
  EXPECT_THROW((void)World::fromOccupancy(2, 2, 0.1, {0, 0}, {0, 0, 0}, 3.0), core::ConfigError);
  EXPECT_THROW((void)World::fromOccupancy(2, 2, 0.0, {0, 0}, {0, 0, 0, 0}, 3.0), core::ConfigError);
  EXPECT_THROW((void)World::fromOccupancy(2, 2, 0.1, {0, 0}, {1, 1, 1, 1}, 3.0), core::ConfigError);
  EXPECT_THROW((void)World::fromOccupancy(2, 2, 0.1, {0, 0}, {0, 0, 0, 0}, -1.0), core::ConfigError);
}

}  // namespace
}  // namespace aerobat::sim
