// Bad input in a chain scene stops with InputError naming the file and the entry (exit code 2).
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "core/parameters.h"
#include "vms_chain/chain_parameters.h"

namespace airgrain::chain {
namespace {

const std::string scene = std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_paper_11_beads.prm";

ChainParameters parse(const std::vector<std::string>& overrides, const std::string& file = scene) {
  dealii::ParameterHandler prm;
  ChainParameters::declare(prm);
  parse_parameters(prm, file, overrides);
  ChainParameters p;
  p.parse(prm, file);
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

TEST(ChainParameters, CrossFlowScene) {
  const ChainParameters p = parse({"Air load/model=cross flow"});
  EXPECT_EQ(p.air_load, AirLoadModel::cross_flow);
  const CrossFlowGeometry& g = p.cross_flow.geometry;
  ASSERT_EQ(g.centres.size(), 11u);
  EXPECT_NEAR(g.centres[1][0] - g.centres[0][0], 330e-6 - 6.6e-8, 1e-15);
  EXPECT_DOUBLE_EQ(g.y_lo, -2 * 330e-6);
  EXPECT_DOUBLE_EQ(g.z_hi, 330e-6);
  EXPECT_DOUBLE_EQ(p.cross_flow.inlet_pressure, 20);
  EXPECT_TRUE(p.cross_flow.stokes); // Navier-Stokes converges only up to ~1 Pa (docs/chain.md)
  // geometries the mesher cannot make are bad input (exit 2), not a failed run
  EXPECT_THROW(parse({"Air load/model=cross flow", "Air load/Cross flow/half width=0.6"}),
               InputError);
  EXPECT_THROW(parse({"Air load/model=cross flow", "Air load/Cross flow/end gap=0.12"}),
               InputError);
  EXPECT_THROW(parse({"Air load/model=cross flow", "Chain/number of beads=250"}), InputError);
  EXPECT_TRUE(p.cross_flow.slip_side_walls);
  EXPECT_THROW(parse({"Air load/model=cross flow", "Air load/Cross flow/neck radius=0.01"}),
               InputError);
  EXPECT_THROW(parse({"Air load/Cross flow/far cell size=0.1"}), InputError);
  EXPECT_THROW(parse({"Air load/Cross flow/side walls=periodic"}), InputError);
  // the 3D chain takes the cross flow's per-bead forces, not the axial flow's nor a history
  EXPECT_EQ(parse({"Prestress/model=3d", "Air load/model=cross flow"}).air_load,
            AirLoadModel::cross_flow);
  EXPECT_THROW(parse({"Prestress/model=3d", "Air load/model=flow"}), InputError);
  EXPECT_THROW(
      parse({"Prestress/model=3d", "Air load/model=cross flow",
             "Air load/Cross flow/time scheme=bdf2", "Air load/Cross flow/load in time=history"}),
      InputError);
  EXPECT_EQ(p.cross_flow.time_scheme, CrossFlowTimeScheme::steady);
}

TEST(ChainParameters, TimeDependentCrossFlow) {
  const ChainParameters p = parse(
      {"Air load/model=cross flow", "Air load/Cross flow/equations=navier-stokes",
       "Air load/Cross flow/time scheme=bdf2", "Air load/Cross flow/time step=5e-6",
       "Air load/Cross flow/end time=2e-4", "Air load/Cross flow/average from=0.25",
       "Air load/Cross flow/stabilization=none", "Air load/Cross flow/initial state=stokes",
       "Air load/Cross flow/backflow stabilization=0.5", "Air load/Cross flow/blow-up speed=0",
       "Air load/Cross flow/advection form=skew-symmetric"});
  const CrossFlowSettings& c = p.cross_flow;
  EXPECT_DOUBLE_EQ(c.backflow_stabilization, 0.5);
  EXPECT_DOUBLE_EQ(c.blow_up_speed, 0);
  EXPECT_TRUE(c.skew_symmetric_advection);
  EXPECT_THROW(parse({"Air load/Cross flow/advection form=rotational"}), InputError);
  EXPECT_THROW(parse({"Air load/Cross flow/backflow stabilization=-1"}), InputError);
  EXPECT_THROW(parse({"Air load/Cross flow/blow-up speed=-2"}), InputError);
  EXPECT_EQ(c.time_scheme, CrossFlowTimeScheme::bdf2);
  EXPECT_FALSE(c.stokes);
  EXPECT_DOUBLE_EQ(c.time_step, 5e-6);
  EXPECT_DOUBLE_EQ(c.end_time, 2e-4);
  EXPECT_DOUBLE_EQ(c.average_from, 0.25);
  EXPECT_FALSE(c.supg);
  EXPECT_TRUE(c.start_from_stokes);
  // a step longer than the simulated time is bad input
  EXPECT_THROW(parse({"Air load/model=cross flow", "Air load/Cross flow/time scheme=bdf2",
                      "Air load/Cross flow/time step=2e-3", "Air load/Cross flow/end time=1e-3"}),
               InputError);
  EXPECT_THROW(parse({"Air load/Cross flow/average from=1.5"}), InputError);
  EXPECT_THROW(parse({"Air load/Cross flow/time scheme=crank-nicolson"}), InputError);
  // the case file of docs/chain.md §7c
  const ChainParameters ns =
      parse({}, std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_cross_flow_navier_stokes.prm");
  EXPECT_EQ(ns.air_load, AirLoadModel::cross_flow);
  EXPECT_EQ(ns.cross_flow.time_scheme, CrossFlowTimeScheme::bdf2);
  EXPECT_FALSE(ns.cross_flow.stokes);
  EXPECT_DOUBLE_EQ(ns.cross_flow.inlet_pressure, 20);
  EXPECT_DOUBLE_EQ(ns.cross_flow.backflow_stabilization, 1); // the default: energy-stable
}

TEST(ChainParameters, PseudoTransientSteadyCrossFlow) {
  const std::string cf = "Air load/Cross flow/";
  const ChainParameters p = parse({"Air load/model=cross flow", cf + "equations=navier-stokes",
                                   cf + "steady method=pseudo-transient", cf + "time step=8e-6",
                                   cf + "steady tolerance=1e-10", cf + "pseudo steps=77",
                                   cf + "largest pseudo time step=5e-3"});
  const CrossFlowSettings& c = p.cross_flow;
  EXPECT_EQ(c.time_scheme, CrossFlowTimeScheme::steady);
  EXPECT_EQ(c.steady_method, CrossFlowSteadyMethod::pseudo_transient);
  EXPECT_DOUBLE_EQ(c.time_step, 8e-6);
  EXPECT_DOUBLE_EQ(c.steady_tolerance, 1e-10);
  EXPECT_EQ(c.max_pseudo_steps, 77u);
  EXPECT_DOUBLE_EQ(c.max_pseudo_time_step, 5e-3);
  EXPECT_EQ(parse({}).cross_flow.steady_method, CrossFlowSteadyMethod::continuation);
  EXPECT_THROW(parse({cf + "steady method=newton-krylov"}), InputError);
  EXPECT_THROW(parse({cf + "steady tolerance=0"}), InputError);
  EXPECT_THROW(parse({cf + "pseudo steps=0"}), InputError);
  EXPECT_THROW(parse({cf + "largest pseudo time step=-1"}), InputError);
  // the first pseudo time step above the largest is bad input, naming the entry
  try {
    parse({"Air load/model=cross flow", cf + "equations=navier-stokes",
           cf + "steady method=pseudo-transient", cf + "time step=1e-2",
           cf + "largest pseudo time step=1e-3"});
    FAIL() << "accepted a first pseudo time step above the largest";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Air load/Cross flow/time step"), std::string::npos)
        << e.what();
  }
  // the case file of docs/chain.md §7d
  const ChainParameters st = parse({}, std::string(AIRGRAIN_SOURCE_DIR) +
                                           "/cases/chain_cross_flow_steady_navier_stokes.prm");
  EXPECT_EQ(st.air_load, AirLoadModel::cross_flow);
  EXPECT_EQ(st.cross_flow.time_scheme, CrossFlowTimeScheme::steady);
  EXPECT_EQ(st.cross_flow.steady_method, CrossFlowSteadyMethod::pseudo_transient);
  EXPECT_FALSE(st.cross_flow.stokes);
  EXPECT_DOUBLE_EQ(st.cross_flow.inlet_pressure, 20);
  // the history load needs the time-dependent flow
  EXPECT_THROW(parse({"Air load/model=cross flow", cf + "equations=navier-stokes",
                      cf + "steady method=pseudo-transient", cf + "load in time=history"}),
               InputError);
}

TEST(ChainParameters, ThreeDimensionalScene) {
  const ChainParameters p = parse({"Prestress/model=3d", "Friction/law=coulomb"});
  EXPECT_EQ(p.prestress, PrestressModel::three_d);
  EXPECT_EQ(p.chain3d.n_beads, 11u);
  EXPECT_DOUBLE_EQ(p.chain3d.overlap, 6.6e-8);
  EXPECT_DOUBLE_EQ(p.chain3d.friction, 0.6);
  EXPECT_DOUBLE_EQ(p.chain3d.air_pressure, 20);
  ASSERT_EQ(p.study_3d.size(), 5u);
  // 11 frictionless beads in 3D are a mechanism; the flow solver is axisymmetric only
  try {
    parse({"Prestress/model=3d", "Friction/law=none"});
    FAIL() << "accepted 11 frictionless beads in 3D";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Friction/law"), std::string::npos);
  }
  // two frictionless beads: only without an air load (nothing would carry it)
  EXPECT_THROW(parse({"Prestress/model=3d", "Friction/law=none", "Chain/number of beads=2"}),
               InputError);
  EXPECT_NO_THROW(parse({"Prestress/model=3d", "Friction/law=none", "Chain/number of beads=2",
                         "Air load/pressure difference=0"}));
  EXPECT_THROW(parse({"Prestress/model=3d", "Air load/model=flow"}), InputError);
  EXPECT_THROW(parse({"Prestress/3D/study resolutions=3:2"}), InputError);
  EXPECT_THROW(parse({"Prestress/3D/study resolutions=1-2"}), InputError);
  EXPECT_THROW(parse({"Prestress/3D/degree=3"}), InputError);
  // the friction model and the cross flow's load on the 3D chain
  EXPECT_FALSE(p.chain3d.friction_cone);
  EXPECT_TRUE(
      parse({"Prestress/model=3d", "Prestress/3D/friction=isotropic cone"}).chain3d.friction_cone);
  EXPECT_THROW(parse({"Prestress/3D/friction=cone"}), InputError);
  EXPECT_FALSE(p.cross_flow_traction_3d);
  EXPECT_TRUE(parse({"Prestress/model=3d", "Air load/model=cross flow",
                     "Prestress/3D/cross-flow load=traction"})
                  .cross_flow_traction_3d);
  // the traction is the cross flow's: refused with the prescribed load
  EXPECT_THROW(parse({"Prestress/model=3d", "Prestress/3D/cross-flow load=traction"}), InputError);
}

// The 3D chain's lifetime march (Prestress/3D/Lifetime): its settings, and what it refuses.
TEST(ChainParameters, ThreeDimensionalLifetimeMarch) {
  const std::string lifetime = std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_3d_lifetime.prm";
  const ChainParameters p = parse({}, lifetime);
  EXPECT_TRUE(p.lifetime_3d);
  EXPECT_DOUBLE_EQ(p.march_3d.time_step, 5e-6);
  EXPECT_DOUBLE_EQ(p.march_3d.end_time, 1e-3);
  EXPECT_DOUBLE_EQ(p.march_3d.newmark_gamma, 0.6);
  EXPECT_TRUE(p.march_3d.geometric_stiffness);
  EXPECT_TRUE(p.compare_march_with_rigid_beads);
  EXPECT_EQ(p.march_3d.contacts, MarchContacts::active_set); // the default
  EXPECT_EQ(p.march_3d.max_contact_iterations, 100u);
  EXPECT_EQ(parse({"Prestress/3D/Lifetime/contacts=frozen"}, lifetime).march_3d.contacts,
            MarchContacts::frozen);
  EXPECT_THROW(parse({"Prestress/3D/Lifetime/contacts=tied"}, lifetime), InputError);
  EXPECT_THROW(parse({"Prestress/3D/Lifetime/contact iterations=0"}, lifetime), InputError);
  // the cutback: 3 halvings by default, 0 (none) to 10
  EXPECT_EQ(p.march_3d.max_step_cuts, 3u);
  EXPECT_EQ(parse({"Prestress/3D/Lifetime/step cuts=0"}, lifetime).march_3d.max_step_cuts, 0u);
  EXPECT_THROW(parse({"Prestress/3D/Lifetime/step cuts=11"}, lifetime), InputError);
  EXPECT_THROW(parse({"Prestress/3D/Lifetime/step cuts=-1"}, lifetime), InputError);
  // finite rotations by default; linear on request; the frozen ties are always linear
  EXPECT_EQ(p.march_3d.kinematics, ContactKinematics::finite_rotations);
  EXPECT_EQ(
      parse({"Prestress/3D/Lifetime/contact kinematics=linear"}, lifetime).march_3d.kinematics,
      ContactKinematics::linear);
  EXPECT_EQ(parse({"Prestress/3D/Lifetime/contacts=frozen"}, lifetime).march_3d.kinematics,
            ContactKinematics::linear);
  EXPECT_THROW(parse({"Prestress/3D/Lifetime/contact kinematics=exact"}, lifetime), InputError);
  EXPECT_EQ(p.march_3d.checkpoint_every, 10u);
  EXPECT_EQ(
      parse({"Prestress/3D/Lifetime/checkpoint interval=0"}, lifetime).march_3d.checkpoint_every,
      0u);
  EXPECT_THROW(parse({"Prestress/3D/Lifetime/checkpoint interval=-1"}, lifetime), InputError);
  // the contact candidates reach 4 a_Hertz in the lifetime case (2.5 by default)
  EXPECT_DOUBLE_EQ(p.chain3d.candidate_radius, 4);
  EXPECT_DOUBLE_EQ(parse({"Prestress/model=3d"}).chain3d.candidate_radius, 2.5);
  EXPECT_THROW(parse({"Prestress/3D/candidate radius=1"}, lifetime), InputError);
  EXPECT_FALSE(parse({"Prestress/model=3d", "Friction/law=coulomb"}).lifetime_3d); // off by default
  const auto refused = [&](const std::vector<std::string>& o, const std::string& entry) {
    try {
      parse(o, lifetime);
      ADD_FAILURE() << "accepted " << o.front();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(entry), std::string::npos) << e.what();
    }
  };
  refused({"Prestress/3D/end supports=walls"}, "Prestress/3D/Lifetime/march");
  refused({"Prestress/model=axisymmetric"}, "Prestress/3D/Lifetime/march");
  refused({"Chain/number of beads=2"}, "Prestress/3D/Lifetime/march");
  refused({"Prestress/3D/Lifetime/end time=1e-7"}, "Prestress/3D/Lifetime/end time");
  refused({"Prestress/3D/Lifetime/end time=10"}, "Prestress/3D/Lifetime/end time");
  EXPECT_THROW(parse({"Prestress/3D/Lifetime/newmark gamma=0.4"}, lifetime), InputError);
  EXPECT_THROW(parse({"Prestress/3D/Lifetime/time step=-1"}, lifetime), InputError);
}

} // namespace
} // namespace airgrain::chain
