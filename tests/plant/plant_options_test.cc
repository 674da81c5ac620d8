// Plant options check themselves before a plant is built: a zero RK4 substep (the
// twin would divide by it) or an accuracy Simbody asserts on is a one-line error.
#include <gtest/gtest.h>

#include "biped/core/error.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/plant.h"

namespace biped {
namespace {

TEST(PlantOptions, OutOfRangeOptionsAreRefusedByName) {
  const BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  auto error = [&](const std::string& kind, PlantOptions o) {
    try {
      makePlant(plantKindFrom(kind), m, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  PlantOptions o;
  EXPECT_EQ(error("analytic", o), "");
  o.substep = 0.0;
  EXPECT_NE(error("analytic", o).find("substep"), std::string::npos);
  o = {};
  o.accuracy = 1.0;
  EXPECT_NE(error("simbody", o).find("accuracy"), std::string::npos);
  o = {};
  o.integrator = "euler";
  EXPECT_NE(error("simbody", o).find("integrator"), std::string::npos);
  o = {};
  o.fixed_step = -0.01;
  EXPECT_NE(error("simbody", o).find("fixed_step"), std::string::npos);
  EXPECT_NE(error("mujoco", {}).find("unknown plant 'mujoco'"), std::string::npos);
  EXPECT_EQ(plantKindFrom(plantKindName(PlantKind::kSimbody)), PlantKind::kSimbody);
  EXPECT_EQ(plantKindFrom(plantKindName(PlantKind::kAnalytic)), PlantKind::kAnalytic);
}

}  // namespace
}  // namespace biped
