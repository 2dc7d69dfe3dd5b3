// Bad input in a chain scene stops with InputError naming the file and the entry (exit code 2).
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "core/parameters.h"
#include "vms_chain/chain_parameters.h"

namespace airgrain::chain {
namespace {

const std::string scene = std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_paper_11_beads.prm";

ChainParameters parse(const std::vector<std::string>& overrides) {
  dealii::ParameterHandler prm;
  ChainParameters::declare(prm);
  parse_parameters(prm, scene, overrides);
  ChainParameters p;
  p.parse(prm, scene);
  return p;
}

TEST(ChainParameters, PaperSceneParses) {
  const ChainParameters p = parse({});
  EXPECT_EQ(p.dynamics.n_beads, 11);
  EXPECT_DOUBLE_EQ(p.dynamics.pressure_difference, 20);
  EXPECT_DOUBLE_EQ(p.dynamics.dt, 5e-8);
  EXPECT_DOUBLE_EQ(p.bead.approach, 0.5 * p.dynamics.overlap);
}

TEST(ChainParameters, RejectsOverlapBeyondHertz) {
  try {
    parse({"Chain/overlap=1e-5"});
    FAIL() << "accepted an overlap of 3 % sigma";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Chain/overlap"), std::string::npos);
  }
  EXPECT_THROW(parse({"Chain/end supports=glue"}), InputError);
  EXPECT_THROW(parse({"Friction/dynamic friction=0.9"}), InputError);
}

TEST(ChainParameters, AirFlowScene) {
  const ChainParameters p = parse({"Air load/model=flow"});
  EXPECT_EQ(p.air_load, AirLoadModel::flow);
  ASSERT_EQ(p.flow.bead_centres.size(), 11u);
  EXPECT_NEAR(p.flow.bead_centres[1] - p.flow.bead_centres[0], 330e-6 - 6.6e-8, 1e-15);
  EXPECT_DOUBLE_EQ(p.flow.inlet_pressure, 20);
  EXPECT_EQ(p.flow.drive, FlowDrive::pressure_drop);
  // the neck must be wider than the overlap's contact radius (0.02 R here)
  EXPECT_THROW(parse({"Air load/model=flow", "Air load/Flow/neck radius=0.01"}), InputError);
  EXPECT_THROW(parse({"Air load/Flow/cells per half circle=30"}), InputError);
}

} // namespace
} // namespace airgrain::chain
