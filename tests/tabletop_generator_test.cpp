// Instance generators and the TRLB importer.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/trlb_import.h"

namespace rearrange::tabletop {
namespace {

constexpr double kPi = 3.14159265358979323846;

class GeneratorDensityTest : public ::testing::TestWithParam<double> {};

TEST_P(GeneratorDensityTest, ManySeedsGiveValidInstancesWithTheSpecifiedRadius) {
  const double density = GetParam();
  for (int n : {5, 12, 30, 60}) {
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      GeneratorDef def;
      def.objects = n;
      def.density = density;
      def.table = Table{1.0, 0.8};
      Rng rng(seed);
      const Instance inst = generateInstance(def, rng);  // create() re-checks validity
      ASSERT_EQ(inst.size(), static_cast<std::size_t>(n));
      const double r = std::sqrt(density * 0.8 / (kPi * n));
      double area = 0;
      for (const Disk& d : inst.disks()) {
        EXPECT_DOUBLE_EQ(d.radius, r);
        area += kPi * d.radius * d.radius;
        // the separation margin is kept from the edges too
        EXPECT_GE(d.start.x(), 1.04 * r - 1e-9);
        EXPECT_LE(d.goal.y(), 0.8 - 1.04 * r + 1e-9);
      }
      EXPECT_NEAR(area / 0.8, density, 1e-9);
      for (std::size_t i = 0; i < inst.size(); ++i)
        for (std::size_t j = i + 1; j < inst.size(); ++j) {
          EXPECT_GE((inst.disk(i).start - inst.disk(j).start).norm(), 2 * 1.04 * r - 1e-9);
          EXPECT_GE((inst.disk(i).goal - inst.disk(j).goal).norm(), 2 * 1.04 * r - 1e-9);
        }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Densities, GeneratorDensityTest, ::testing::Values(0.2, 0.3, 0.4, 0.5));

std::string generatedText(std::uint64_t seed, double density, RobotType robot) {
  GeneratorDef def;
  def.objects = 40;
  def.density = density;
  def.robot = robot;
  Rng rng(seed);
  return toText(instanceToJson(generateInstance(def, rng)));
}

TEST(GeneratorTest, SameSeedGivesTheSameBytes) {
  for (double d : {0.2, 0.5}) {
    EXPECT_EQ(generatedText(9, d, RobotType::kMobile), generatedText(9, d, RobotType::kMobile));
    EXPECT_NE(generatedText(9, d, RobotType::kMobile), generatedText(10, d, RobotType::kMobile));
  }
}

TEST(GeneratorTest, ReachesDensitySixAndRejectsNonsense) {
  GeneratorDef def;
  def.objects = 50;
  def.density = 0.6;
  Rng rng(3);
  EXPECT_EQ(generateInstance(def, rng).size(), 50u);
  def.density = 0.0;
  EXPECT_THROW(generateInstance(def, rng), InputError);
  def.density = 0.3;
  def.objects = 0;
  EXPECT_THROW(generateInstance(def, rng), InputError);
}

TEST(GeneratorTest, RobotStartDefaultsToTheMiddleOfTheNearSide) {
  GeneratorDef def;
  def.objects = 4;
  def.table = Table{1.2, 0.8};
  Rng rng(1);
  const Instance inst = generateInstance(def, rng);
  EXPECT_DOUBLE_EQ(inst.robot().start.x(), 0.6);
  EXPECT_DOUBLE_EQ(inst.robot().start.y(), 0.0);
}

// --- importer on the public TRLB suite (skipped where the data is absent) ---

std::string suiteFile(double d, int n, int id) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s/trlb-disks/D=%.1f/n=%d/%d_%d_%.1f.json", REARRANGE_SHARED_DATA, d, n, id,
                n, d);
  return buf;
}

TEST(TrlbImportTest, ImportsEveryPublicSettingAtOneMetre) {
  if (!std::filesystem::exists(std::string(REARRANGE_SHARED_DATA) + "/trlb-disks"))
    GTEST_SKIP() << "public TRLB suite not found at " << REARRANGE_SHARED_DATA;
  int imported = 0;
  for (double d : {0.2, 0.3, 0.4, 0.5, 0.6})
    for (int n : {10, 20, 30, 40, 50, 60, 80, 100}) {
      const std::string a = suiteFile(d, n, 0), b = suiteFile(d, n, 1);
      if (!std::filesystem::exists(a) || !std::filesystem::exists(b)) continue;
      const Instance inst = importTrlbPair(a, b, TrlbImportDef{});
      ASSERT_EQ(inst.size(), static_cast<std::size_t>(n));
      EXPECT_DOUBLE_EQ(inst.table().width, 1.0);
      EXPECT_NEAR(inst.radius(0), std::sqrt(d / (kPi * n)), 1e-9);
      EXPECT_DOUBLE_EQ(inst.manipulationCost(), 0.001);
      ++imported;
    }
  EXPECT_GT(imported, 10);
}

TEST(TrlbImportTest, ScaleAndRobotAreHonoured) {
  const std::string a = suiteFile(0.3, 20, 2), b = suiteFile(0.3, 20, 3);
  if (!std::filesystem::exists(a)) GTEST_SKIP() << "public TRLB suite not found";
  TrlbImportDef def;
  def.units_per_metre = 1.0;
  def.robot = RobotType::kMobile;
  const Instance inst = importTrlbPair(a, b, def);
  EXPECT_DOUBLE_EQ(inst.table().width, 1000.0);
  EXPECT_DOUBLE_EQ(inst.manipulationCost(), 1.0);
  EXPECT_EQ(inst.robot().type, RobotType::kMobile);
}

}  // namespace
}  // namespace rearrange::tabletop
