#include "aerobat/model/airframe.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "aerobat/core/config.hpp"

namespace aerobat::model {
namespace {

std::filesystem::path sourceDir() {
  if (const char* env = std::getenv("AEROBAT_SOURCE_DIR")) return env;
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
}

std::filesystem::path edgePath() {
  return sourceDir() / "config/airframes/edge540.yaml";
}

const FlatPlateSurface& surface(const AirframeParams& a, const std::string& name) {
  for (const auto& s : a.surfaces) {
    if (s.name == name) return s;
  }
  throw std::runtime_error("no surface " + name);
}

TEST(Airframe, LoadsTheEdge540WithTheFr23Figures) {
  const AirframeParams a = loadAirframe(edgePath());
  EXPECT_EQ(a.name, "edge540");
  EXPECT_DOUBLE_EQ(a.mass_kg, 0.120);
  EXPECT_DOUBLE_EQ(a.propeller.disk_area_m2, 0.0248);
  EXPECT_DOUBLE_EQ(a.propeller.a_t_per_s, -4.9167);
  EXPECT_DOUBLE_EQ(a.propeller.b_t_N_per_s, 9.6466);
  EXPECT_NEAR(a.propeller.maxThrust_N(), 1.962, 1e-3);
  EXPECT_DOUBLE_EQ(a.profile_drag_area_m2, 0.0);
  EXPECT_NEAR(a.collision_radius_m, 0.3, 0.05);
  EXPECT_EQ(a.surfaces.size(), 10u);
  // Identified area scales applied on load.
  EXPECT_NEAR(surface(a, "wing_left").area_m2, 0.02615 * 1.7, 1e-12);
  EXPECT_NEAR(surface(a, "horizontal_fuselage").area_m2, 0.008 * 1.7, 1e-12);
  EXPECT_NEAR(surface(a, "rudder").area_m2, 0.01246 * 0.75, 1e-12);
  // Backwash gammas and the aileron pairing.
  EXPECT_DOUBLE_EQ(surface(a, "elevator").backwash_gain, 0.3);
  EXPECT_DOUBLE_EQ(surface(a, "aileron_left").backwash_gain, 0.1);
  EXPECT_DOUBLE_EQ(surface(a, "rudder").backwash_gain, 0.1);
  EXPECT_EQ(surface(a, "aileron_left").channel, DeflectionChannel::kAileron);
  EXPECT_DOUBLE_EQ(surface(a, "aileron_left").deflection_sign, -1.0);
  EXPECT_DOUBLE_EQ(surface(a, "aileron_right").deflection_sign, 1.0);
  // Plate frames are orthonormal with the chord forward.
  for (const auto& s : a.surfaces) {
    EXPECT_NEAR(s.normal_B.norm(), 1.0, 1e-12) << s.name;
    EXPECT_NEAR(s.normal_B.dot(s.chord_B), 0.0, 1e-12) << s.name;
    EXPECT_GT(s.chord_B.x(), 0.9) << s.name;
  }
  // Symmetric airframe: mirrored surfaces.
  EXPECT_DOUBLE_EQ(surface(a, "wing_left").r_hinge_B.y(), -surface(a, "wing_right").r_hinge_B.y());
  EXPECT_DOUBLE_EQ(a.inertia_B_kg_m2(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(a.inertia_B_kg_m2(1, 2), 0.0);
  const std::string d = a.describe();
  for (const char* word : {"edge540", "0.12 kg", "elevator", "gamma 0.3", "max thrust"}) {
    EXPECT_NE(d.find(word), std::string::npos) << word << " missing in\n" << d;
  }
}

TEST(Airframe, LoadsTheMcFoamy) {
  const AirframeParams a = loadAirframe(sourceDir() / "config/airframes/mcfoamy.yaml");
  EXPECT_DOUBLE_EQ(a.mass_kg, 0.484);
  EXPECT_DOUBLE_EQ(a.inertia_B_kg_m2(1, 1), 0.015940);
  EXPECT_NEAR(a.limits.deflection_max_rad[0], 30.0 * M_PI / 180.0, 1e-4);
}

/// The Edge 540 document with one edit applied, parsed as if it came from "edit.yaml".
AirframeParams loadEdited(const std::function<void(YAML::Node&)>& edit) {
  YAML::Node root = YAML::LoadFile(edgePath().string());
  edit(root);
  YAML::Emitter out;
  out << root;
  const core::ConfigNode node = core::ConfigNode::parse(out.c_str(), "edit.yaml");
  AirframeParams a = AirframeParams::fromConfig(node);
  node.rejectUnknownKeys();
  return a;
}

/// Expect a ConfigError whose message names the file and `key`.
void expectErrorNaming(const std::function<void(YAML::Node&)>& edit, const std::string& key) {
  try {
    (void)loadEdited(edit);
    ADD_FAILURE() << "no error for " << key;
  } catch (const core::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("edit.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << "expected '" << key << "' in: " << msg;
  }
}

TEST(Airframe, UneditedDocumentLoads) {
  EXPECT_NO_THROW((void)loadEdited([](YAML::Node&) {}));
}

TEST(Airframe, BadValuesNameTheirKey) {
  expectErrorNaming([](YAML::Node& r) { r["mass_kg"] = -1.0; }, "mass_kg");
  expectErrorNaming([](YAML::Node& r) { r.remove("mass_kg"); }, "mass_kg");
  expectErrorNaming([](YAML::Node& r) { r["mass_kg"] = "heavy"; }, "mass_kg");
  expectErrorNaming([](YAML::Node& r) { r["inertia_kg_m2"]["iyy"] = 0.0; }, "inertia_kg_m2.iyy");
  expectErrorNaming([](YAML::Node& r) { r["inertia_kg_m2"]["ixz"] = 0.01; }, "inertia_kg_m2");
  expectErrorNaming([](YAML::Node& r) { r["inertia_kg_m2"]["izz"] = 0.01; }, "inertia_kg_m2");  // I1+I2 < I3
  expectErrorNaming([](YAML::Node& r) { r["propeller"]["a_t"] = 4.9; }, "propeller.a_t");
  expectErrorNaming([](YAML::Node& r) { r["propeller"].remove("disk_area_m2"); }, "propeller.disk_area_m2");
  expectErrorNaming(
      [](YAML::Node& r) {
        r["propeller"]["position_m"] = std::vector<double>{1, 2};
      },
      "propeller.position_m");
  expectErrorNaming([](YAML::Node& r) { r["limits"]["deflection_max_rad"][1] = 2.0; },
                    "limits.deflection_max_rad");
  expectErrorNaming(
      [](YAML::Node& r) {
        r["limits"]["speed_range_mps"] = std::vector<double>{8, 4};
      },
      "limits.speed_range_mps");
  expectErrorNaming([](YAML::Node& r) { r["collision_radius_m"] = 0.0; }, "collision_radius_m");
  expectErrorNaming([](YAML::Node& r) { r["surfaces"]["elevator"]["deflection"] = "flap"; },
                    "surfaces.elevator.deflection");
  expectErrorNaming([](YAML::Node& r) { r["surfaces"]["elevator"]["sign"] = 0.5; }, "surfaces.elevator.sign");
  expectErrorNaming([](YAML::Node& r) { r["surfaces"]["fin"]["area_m2"] = -0.1; }, "surfaces.fin.area_m2");
  expectErrorNaming(
      [](YAML::Node& r) {
        r["surfaces"]["fin"]["normal"] = std::vector<double>{0, 0, 0};
      },
      "surfaces.fin.normal");
  expectErrorNaming(
      [](YAML::Node& r) {
        r["surfaces"]["rudder"]["normal"] = std::vector<double>{1, 0, 0};
      },
      "surfaces.rudder.normal");
  expectErrorNaming([](YAML::Node& r) { r["surfaces"]["fin"]["hinge_to_cp_m"] = 0.02; },
                    "surfaces.fin.hinge_to_cp_m");
  expectErrorNaming([](YAML::Node& r) { r["surfaces"]["fin"]["backwash"] = -0.1; }, "surfaces.fin.backwash");
  expectErrorNaming([](YAML::Node& r) { r["surfaces"] = std::vector<double>{1, 2}; }, "surfaces");
  expectErrorNaming([](YAML::Node& r) { r["surfaces"]["elevator"]["hinge"] = 0.1; },
                    "surfaces.elevator.hinge");
  expectErrorNaming([](YAML::Node& r) { r["propeller"]["diameter"] = 0.2; }, "propeller.diameter");
  // The bug class the fuzz targets found in missions and worlds: a list as a surface's name.
  expectErrorNaming([](YAML::Node& r) { r["surfaces"][YAML::Node(std::vector<double>{1, 2})] = 0.5; },
                    "surfaces: a list is used as a key");
}

TEST(Airframe, LoadAirframeRejectsUnknownKeysAndMissingFiles) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "aerobat_airframe_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "typo.yaml";
  {
    std::ifstream in(edgePath());
    std::ofstream out(file);
    out << in.rdbuf() << "\nmas_kg: 0.1\n";
  }
  try {
    (void)loadAirframe(file);
    ADD_FAILURE() << "unknown key accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mas_kg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("typo.yaml"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
  EXPECT_THROW((void)loadAirframe(dir / "missing.yaml"), core::ConfigError);
}

TEST(Airframe, ValidateCatchesParametersBuiltInCode) {
  AirframeParams a = loadAirframe(edgePath());
  a.validate();
  AirframeParams bad = a;
  bad.mass_kg = 0.0;
  EXPECT_THROW(bad.validate(), core::ConfigError);
  bad = a;
  bad.surfaces[0].normal_B = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROW(bad.validate(), core::ConfigError);
  bad = a;
  bad.propeller.a_t_per_s = 1.0;
  EXPECT_THROW(bad.validate(), core::ConfigError);
  bad = a;
  bad.inertia_B_kg_m2(0, 0) = -1.0;
  EXPECT_THROW(bad.validate(), core::ConfigError);
}

}  // namespace
}  // namespace aerobat::model
