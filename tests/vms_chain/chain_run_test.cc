// End to end: airgrain-chain on the paper's 11-bead scene writes the stress pictures, the
// displacement history and t_chain; an existing output directory is refused with exit code 2.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string cmd =
      std::string(AIRGRAIN_CHAIN_EXE) + " " + args + " --quiet > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ChainRun, PaperSceneWritesPicturesHistoryAndLifetime) {
  const fs::path out = fs::temp_directory_path() / "airgrain_chain_run_test";
  fs::remove_all(out);
  const std::string scene = std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_paper_11_beads.prm";
  // coarser contact cells and no second (Hertz) chain keep the test short
  ASSERT_EQ(run(scene + " --output " + out.string() +
                " --set \"Galerkin/cells per contact radius=8\"" +
                " --set \"Fine and coarse/compare with hertz chain=false\""),
            0);
  for (const char* f :
       {"run.json", "parameters.prm", "bead_prestress.vtu", "contacts.csv", "axis_stress.csv",
        "chain_von_mises.png", "chain_tau_xy.png", "chain_sigma_xx.png", "contact_von_mises.png",
        "displacement.csv", "displacement.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream j(out / "run.json");
  std::stringstream text;
  text << j.rdbuf();
  EXPECT_NE(text.str().find("\"chain_lifetime_s\""), std::string::npos);
  // a second run into the same directory is refused (bad input, exit code 2)
  EXPECT_EQ(run(scene + " --output " + out.string()), 2);
  EXPECT_EQ(run(scene + " --output " + out.string() + "_x --set \"Time/time step=1e-5\""), 2);
  // this scene has no checkpoints (only the 3D lifetime march has), so --restart is refused
  // (not silently ignored), with or without a case file, and the run directory is kept
  EXPECT_EQ(run(scene + " --restart " + out.string()), 2);
  EXPECT_EQ(run("--restart " + out.string()), 2);
  EXPECT_TRUE(fs::exists(out / "run.json"));
  fs::remove_all(out);
}

TEST(ChainRun, ThreeDimensionalSceneWritesVtuPicturesAndContacts) {
  const fs::path out = fs::temp_directory_path() / "airgrain_chain_run_3d_test";
  fs::remove_all(out);
  const std::string scene = std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_3d_paper_11_beads.prm";
  // three beads keep the test short (the 11-bead scene takes about 90 s here)
  ASSERT_EQ(run(scene + " --output " + out.string() + " --set \"Chain/number of beads=3\""), 0);
  for (const char* f : {"run.json", "chain_3d.vtu", "contacts_3d.csv", "chain_3d_von_mises.png",
                        "chain_3d_tau_xy.png", "chain_3d_sigma_xx.png", "contact_3d_von_mises.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream csv(out / "contacts_3d.csv");
  std::string line;
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 3); // header and two contacts
  std::ifstream j(out / "run.json");
  std::stringstream text;
  text << j.rdbuf();
  EXPECT_NE(text.str().find("\"3d_fe_tangential_stiffness_N_per_m\""), std::string::npos);
  EXPECT_EQ(run(scene + " --output " + out.string() + "_x --set \"Friction/law=none\""), 2);
  fs::remove_all(out);
}

// The 3D chain between rigid walls (Prestress/3D/end supports = walls, docs/chain.md §8): the
// wall contacts are two more rows of contacts_3d.csv, run.json says whether the walls hold it; an
// unknown support is refused (exit 2).
TEST(ChainRun, ThreeDimensionalSceneBetweenWalls) {
  const fs::path out = fs::temp_directory_path() / "airgrain_chain_run_3d_walls_test";
  fs::remove_all(out);
  const std::string scene = std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_3d_paper_11_beads.prm";
  // three beads at h = a/1.5 keep the test short
  ASSERT_EQ(run(scene + " --output " + out.string() + " --set \"Chain/number of beads=3\"" +
                " --set \"Prestress/3D/cells per contact radius=1\"" +
                " --set \"Prestress/3D/end supports=walls\""),
            0);
  std::ifstream csv(out / "contacts_3d.csv");
  std::string line;
  int rows = 0, wall_rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    if (line.rfind("-1,", 0) == 0 || line.rfind("2,", 0) == 0) ++wall_rows;
  }
  EXPECT_EQ(rows, 5); // header, two contacts, two walls
  EXPECT_EQ(wall_rows, 2);
  std::ifstream j(out / "run.json");
  std::stringstream text;
  text << j.rdbuf();
  EXPECT_NE(text.str().find("\"3d_walls_hold\": 1"), std::string::npos);
  EXPECT_EQ(
      run(scene + " --output " + out.string() + "_x --set \"Prestress/3D/end supports=hinged\""),
      2);
  EXPECT_FALSE(fs::exists(out.string() + "_x/run.json"));
  fs::remove_all(out);
}

namespace {
// the rows of a CSV file after its header, as numbers
std::vector<std::vector<double>> csv_rows(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}
// a number of run.json's figures
double json_figure(const fs::path& file, const std::string& key) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str(), quoted = "\"" + key + "\": ";
  const auto at = s.find(quoted);
  if (at == std::string::npos) throw std::runtime_error("no " + key + " in " + file.string());
  return std::stod(s.substr(at + quoted.size()));
}
// The 4-bead march at h = a/1.5, dt 1 us, checkpoints every 4 steps, of the checkpoint tests
std::string checkpointed_march() {
  return " --set \"Chain/number of beads=4\"" +
         std::string(" --set \"Prestress/3D/cells per contact radius=1\"") +
         " --set \"Prestress/3D/Lifetime/time step=1e-6\"" +
         " --set \"Prestress/3D/Lifetime/checkpoint interval=4\"" +
         " --set \"Prestress/3D/Lifetime/compare with rigid beads=false\"";
}
// Two lifetime_3d.csv of that march (a resumed or a 2-rank one against the serial one-piece
// march), column by column against the column's largest value: the CSV's 10 significant digits
// and the active set's CG tolerance 1e-10 with the AMG rebuilt on restart or partitioned
// (march_checkpoint_test, chain_3d_mpi_test). The middle contact's tangential force is 0 by
// symmetry: its 1e-14 N are CG noise, judged against the normal forces.
void expect_same_march(const std::vector<std::vector<double>>& a,
                       const std::vector<std::vector<double>>& b) {
  ASSERT_EQ(b.size(), a.size());
  // time; u_x, u_y, rotation of 4 beads; overlap, normal, tangential force ... of 3 contacts
  const std::size_t normal = 1 + 3 * 4 + 3, tangential = normal + 3;
  double normal_force = 0;
  for (const auto& row : a)
    for (std::size_t c = normal; c < tangential; ++c)
      normal_force = std::max(normal_force, std::abs(row[c]));
  for (std::size_t c = 0; c < a[0].size(); ++c) {
    double scale = 0;
    for (const auto& row : a) scale = std::max(scale, std::abs(row[c]));
    const double floor = c >= tangential && c < tangential + 3 ? 1e-10 * normal_force : 1e-300;
    for (std::size_t i = 0; i < a.size(); ++i)
      EXPECT_NEAR(b[i][c], a[i][c], 1e-8 * scale + floor) << "row " << i << ", column " << c;
  }
}
} // namespace

// Five beads past their buckling load (docs/chain.md §8i): the static response stops at CG's
// first negative curvature, and Lifetime/unstable mode = true finds the fastest unstable mode by
// LOBPCG. The chain is symmetric about its middle bead, so a mode of a simple eigenvalue is a
// bow or an S: its symmetry figure is +1 or -1 (to LOBPCG's residual), and unstable_mode_3d.csv
// holds one row per bead with the largest |u_y| = 1.
std::string unstable_mode_scene(unsigned modes) {
  return std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_3d_lifetime.prm" +
         " --set \"Chain/number of beads=5\"" +
         " --set \"Prestress/3D/cells per contact radius=1\"" +
         " --set \"Prestress/3D/Lifetime/time step=1e-6\"" +
         " --set \"Prestress/3D/Lifetime/end time=2e-6\"" +
         " --set \"Prestress/3D/Lifetime/compare with rigid beads=false\"" +
         " --set \"Prestress/3D/Lifetime/unstable mode=true\"" +
         " --set \"Prestress/3D/Lifetime/unstable modes=" + std::to_string(modes) + "\"";
}

TEST(ChainRun, ThreeDimensionalUnstableModeOfAChainPastBuckling) {
  const fs::path out = fs::temp_directory_path() / "airgrain_chain_run_3d_unstable_mode_test";
  fs::remove_all(out);
  ASSERT_EQ(run(unstable_mode_scene(1) + " --output " + out.string()), 0);
  const fs::path json = out / "run.json";
  EXPECT_EQ(json_figure(json, "3d_lifetime_static_negative_curvature"), 1);
  EXPECT_EQ(json_figure(json, "3d_lifetime_static_positive_definite"), 0);
  EXPECT_EQ(json_figure(json, "3d_lifetime_unstable_mode_converged"), 1);
  // of the order of the 5-bead chain's breakage (growth near 1.5e4 1/s, §8g)
  EXPECT_GT(json_figure(json, "3d_lifetime_unstable_mode_growth_rate_per_s"), 1e3);
  EXPECT_LT(json_figure(json, "3d_lifetime_unstable_mode_growth_rate_per_s"), 1e6);
  EXPECT_NEAR(std::abs(json_figure(json, "3d_lifetime_unstable_mode_symmetry")), 1.0, 1e-3);
  const auto rows = csv_rows(out / "unstable_mode_3d.csv");
  ASSERT_EQ(rows.size(), 5u);
  double largest = 0;
  for (const auto& row : rows) largest = std::max(largest, std::abs(row[1]));
  EXPECT_DOUBLE_EQ(largest, 1.0);
  // the clamped end beads hardly move (their free hemispheres deform: 1e-6 of the largest at 7
  // beads)
  EXPECT_LT(std::abs(rows[0][1]), 1e-3);
  EXPECT_LT(std::abs(rows[4][1]), 1e-3);
}

// The 3D chain's own lifetime (Prestress/3D/Lifetime, docs/chain.md §8b): four beads at h = a/1.5
// marched for 20 us write lifetime_3d.csv (one row per output, the prestress's overlap at t = 0)
// and displacement_3d.png, run.json the march's and the rigid-bead chains' figures; the march is
// refused between walls (exit 2, nothing written).
TEST(ChainRun, ThreeDimensionalChainLifetimeMarch) {
  const fs::path out = fs::temp_directory_path() / "airgrain_chain_run_3d_lifetime_test";
  fs::remove_all(out);
  const std::string scene = std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_3d_lifetime.prm";
  const std::string small = " --set \"Chain/number of beads=4\"" +
                            std::string(" --set \"Prestress/3D/cells per contact radius=1\"") +
                            " --set \"Prestress/3D/Lifetime/end time=2e-5\"" +
                            " --set \"Prestress/3D/Lifetime/time step=1e-6\"";
  ASSERT_EQ(run(scene + " --output " + out.string() + small), 0);
  for (const char* f : {"lifetime_3d.csv", "displacement_3d.png", "run.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto rows = csv_rows(out / "lifetime_3d.csv");
  ASSERT_EQ(rows.size(), 5u); // t = 0 and every 5 us
  // time; u_x, u_y, rotation per bead; overlap, forces, moment, pairs in contact and slipping
  // per contact
  ASSERT_EQ(rows[0].size(), 1u + 3 * 4 + 6 * 3);
  // the prestress keeps the overlap of the bead centres, within the compression of the clamped
  // end bead's free hemisphere, which moves its centre (0.2 %)
  EXPECT_NEAR(rows[0][1 + 3 * 4], 6.6e-8, 1e-2 * 6.6e-8);
  EXPECT_DOUBLE_EQ(rows[4][0], 2e-5);
  EXPECT_EQ(json_figure(out / "run.json", "3d_lifetime_steps"), 20);
  // the contacts by active set (the default): every step settles, and the prestress's pairs in
  // contact (6 per contact at this mesh) are the first row's
  EXPECT_EQ(json_figure(out / "run.json", "3d_lifetime_contacts_active_set"), 1);
  // finite rotations in the gaps (the case file's, and the default): run.json says so and gives
  // the largest rigid-motion part of a gap and the largest normal force
  EXPECT_EQ(json_figure(out / "run.json", "3d_lifetime_contact_kinematics_finite_rotations"), 1);
  EXPECT_GE(json_figure(out / "run.json", "3d_lifetime_max_gap_correction_over_overlap"), 0);
  EXPECT_GE(json_figure(out / "run.json", "3d_lifetime_max_normal_force_over_prestress"), 0.99);
  EXPECT_EQ(json_figure(out / "run.json", "3d_lifetime_unconverged_steps"), 0);
  EXPECT_GE(json_figure(out / "run.json", "3d_lifetime_contact_iterations_per_step"), 1);
  EXPECT_EQ(rows[0][1 + 3 * 4 + 4 * 3], 6);
  EXPECT_NEAR(json_figure(out / "run.json", "3d_rotation_geometric_stiffness_over_virial"), 1.0,
              1e-3);
  EXPECT_GT(json_figure(out / "run.json", "3d_lifetime_rigid_free_wall_seconds"), 0);
  // the prestress softens the chain against the air load (P-Delta): four beads stay below their
  // buckling load (K + K_G positive definite), at 0.89 of it in the bow (amplification 8.9)
  const double amplification = json_figure(out / "run.json", "3d_lifetime_static_amplification");
  EXPECT_EQ(json_figure(out / "run.json", "3d_lifetime_static_positive_definite"), 1);
  EXPECT_EQ(json_figure(out / "run.json", "3d_lifetime_static_negative_curvature"), 0);
  EXPECT_GT(amplification, 1.0);
  EXPECT_EQ(run(scene + " --output " + out.string() + "_x" + small +
                " --set \"Prestress/3D/end supports=walls\""),
            2);
  EXPECT_FALSE(fs::exists(out.string() + "_x/run.json"));
  fs::remove_all(out);
}

// The march's checkpoints (Prestress/3D/Lifetime/checkpoint interval, docs/chain.md §8d): the
// march of the test above to 20 us in one piece, and in two (to 10 us, then --restart DIR with
// the end time set to 20 us), write the same lifetime_3d.csv; run.json says where it resumed;
// the newest two checkpoints are kept. A restart that would change anything else, names a case
// file or finds no checkpoint is refused (exit 2) and leaves the directory as it was.
TEST(ChainRun, ThreeDimensionalLifetimeMarchResumesFromItsCheckpoint) {
  const fs::path whole = fs::temp_directory_path() / "airgrain_chain_run_3d_whole_test";
  const fs::path piece = fs::temp_directory_path() / "airgrain_chain_run_3d_piece_test";
  fs::remove_all(whole);
  fs::remove_all(piece);
  const std::string scene = std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_3d_lifetime.prm";
  const std::string small = checkpointed_march();
  ASSERT_EQ(run(scene + " --output " + whole.string() + small +
                " --set \"Prestress/3D/Lifetime/end time=2e-5\""),
            0);
  ASSERT_EQ(run(scene + " --output " + piece.string() + small +
                " --set \"Prestress/3D/Lifetime/end time=1e-5\""),
            0);
  ASSERT_EQ(csv_rows(piece / "lifetime_3d.csv").size(), 3u);
  // refused, the directory as it was: another chain, a case file, a directory without checkpoints
  const std::string before = [&] {
    std::ifstream in(piece / "lifetime_3d.csv");
    std::stringstream t;
    t << in.rdbuf();
    return t.str();
  }();
  EXPECT_EQ(run("--restart " + piece.string() + " --set \"Chain/number of beads=5\""), 2);
  EXPECT_EQ(run(scene + " --restart " + piece.string()), 2);
  EXPECT_EQ(run("--restart " + whole.string() + "_missing"), 2);
  EXPECT_EQ(csv_rows(piece / "lifetime_3d.csv").size(), 3u);
  {
    std::ifstream in(piece / "lifetime_3d.csv");
    std::stringstream t;
    t << in.rdbuf();
    EXPECT_EQ(t.str(), before);
  }
  ASSERT_EQ(run("--restart " + piece.string() + " --set \"Prestress/3D/Lifetime/end time=2e-5\""),
            0);
  EXPECT_EQ(json_figure(piece / "run.json", "3d_lifetime_resumed_from_step"), 10);
  EXPECT_EQ(json_figure(piece / "run.json", "3d_lifetime_steps"), 20);
  EXPECT_EQ(json_figure(whole / "run.json", "3d_lifetime_resumed_from_step"), 0);
  const auto a = csv_rows(whole / "lifetime_3d.csv"), b = csv_rows(piece / "lifetime_3d.csv");
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(b.size(), a.size());
  expect_same_march(a, b);
  // checkpoints at steps 4, 8, 10 (the end) and, resumed, 12 ... 20: the newest two kept
  std::vector<std::string> kept;
  for (const auto& e : fs::directory_iterator(piece / "checkpoints"))
    kept.push_back(e.path().filename().string());
  std::sort(kept.begin(), kept.end());
  EXPECT_EQ(kept, (std::vector<std::string>{"checkpoint_000000016.h5", "checkpoint_000000020.h5"}));
  fs::remove_all(whole);
  fs::remove_all(piece);
}

// A march whose contacts run away (dt = t_chain / 4 without the cutback, docs/chain.md Sec. 8f:
// the third step's fixed point does not settle and its gaps' rigid-motion part grows without
// bound) ends with exit code 3 (numerical instability) and no t_chain, and keeps the outputs
// before the runaway: t = 0, 80 and 160 us.
TEST(ChainRun, ThreeDimensionalLifetimeMarchThatRunsAwayStopsWithExitCodeThree) {
  const fs::path out = fs::temp_directory_path() / "airgrain_chain_run_3d_runaway_test";
  fs::remove_all(out);
  const std::string scene = std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_3d_lifetime.prm";
  EXPECT_EQ(run(scene + " --output " + out.string() + " --set \"Chain/number of beads=5\"" +
                " --set \"Prestress/3D/cells per contact radius=1\"" +
                " --set \"Prestress/3D/Lifetime/time step=8e-5\"" +
                " --set \"Prestress/3D/Lifetime/step cuts=0\"" +
                " --set \"Prestress/3D/Lifetime/contact iterations=40\"" +
                " --set \"Prestress/3D/Lifetime/compare with rigid beads=false\""),
            3);
  EXPECT_EQ(csv_rows(out / "lifetime_3d.csv").size(), 3u);
  fs::remove_all(out);
}

// The 3D chain under the forces of the air flow across it (Air load/model = cross flow with
// Prestress/model = 3d, docs/chain.md §8): the FE chain carries exactly the flow's per-bead
// forces (bead_air_force.csv), and the middle bead of three is held by its two contacts (static
// equilibrium); the axial flow and a load history are refused for the static 3D chain (exit 2).
TEST(ChainRun, ThreeDimensionalSceneUnderTheCrossFlowForces) {
  const fs::path out = fs::temp_directory_path() / "airgrain_chain_run_3d_cross_flow_test";
  fs::remove_all(out);
  const std::string scene = std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_3d_paper_11_beads.prm";
  // the Stokes cross flow of cases/chain_cross_flow.prm (slip walls), three beads, h = a
  const std::string flow =
      " --set \"Air load/model=cross flow\" --set \"Air load/Cross flow/equations=stokes\""
      " --set \"Air load/Cross flow/inlet length=2\" --set \"Air load/Cross flow/outlet length=2\""
      " --set \"Air load/Cross flow/half width=1\" --set \"Air load/Cross flow/end gap=0.5\""
      " --set \"Air load/Cross flow/side walls=slip\" --set \"Air load/Cross flow/end walls=slip\""
      " --set \"Air load/Cross flow/neck radius=0.3\""
      " --set \"Air load/Cross flow/bead cell size=0.3\""
      " --set \"Air load/Cross flow/far cell size=1.5\"";
  const std::string small =
      " --set \"Chain/number of beads=3\" --set \"Prestress/3D/cells per contact radius=1\"";
  ASSERT_EQ(run(scene + " --output " + out.string() + small + flow), 0);
  const auto beads = csv_rows(out / "bead_air_force.csv");
  const auto contacts = csv_rows(out / "contacts_3d.csv");
  ASSERT_EQ(beads.size(), 3u);
  ASSERT_EQ(contacts.size(), 2u);
  double flow_total = 0;
  for (const auto& b : beads) flow_total += b[3]; // F_y
  // the assembled load is the flow's: each bead's pressure is set on the discrete surface
  // (rounding only)
  EXPECT_NEAR(json_figure(out / "run.json", "3d_air_force_N") / flow_total, 1.0, 1e-9);
  // the flow loads the beads several times Delta p pi R^2 (slip walls: 2.8-3.7, docs/chain.md
  // §7b), not the prescribed load
  EXPECT_GT(flow_total / (3 * beads[0][7]), 2.0);
  // the middle bead: its air force against the tangential forces of its contacts (column 5: on
  // bead k+1, so contact 0 acts on bead 1 with T_0, contact 1 with -T_1); the active set stops
  // at a force change of 1e-6 of the largest contact force, far below T
  const double f_mid = beads[1][3], t0 = contacts[0][5], t1 = contacts[1][5];
  EXPECT_NEAR((f_mid + t0 - t1) / f_mid, 0.0, 1e-4);
  // the flow's traction over the whole bead instead (Prestress/3D/cross-flow load = traction)
  const fs::path out_t = out.string() + "_t";
  fs::remove_all(out_t);
  ASSERT_EQ(run(scene + " --output " + out_t.string() + small + flow +
                " --set \"Prestress/3D/cross-flow load=traction\""),
            0);
  const auto traction = csv_rows(out_t / "air_traction_3d.csv");
  const auto contacts_t = csv_rows(out_t / "contacts_3d.csv");
  ASSERT_EQ(traction.size(), 3u);
  ASSERT_EQ(contacts_t.size(), 2u);
  // the net force is the flow's (the uniform correction), as with the uniform pressure
  EXPECT_NEAR(json_figure(out_t / "run.json", "3d_air_force_N") / flow_total, 1.0, 1e-9);
  for (unsigned k = 0; k < 3; ++k) {
    EXPECT_EQ(traction[k][3], beads[k][3]); // the same flow, the same force
    // the interpolated traction over the chain's surface against the flow's own surface
    // integral: the two meshes differ (Q1 faces inside the sphere; the flow's necks), measured
    // within 3 % on the 11-bead case (docs/chain.md §8); 8 % at this coarse h = a
    EXPECT_NEAR(traction[k][5] / traction[k][4], 1.0, 0.08) << "bead " << k;
    // the correction: that, and the flow's surface integral short of its consistent reaction
    // (5 %, 9 % at the end beads of the 11-bead case)
    EXPECT_LT(traction[k][7], 0.15) << "bead " << k;
  }
  // the contacts carry each bead's net force: the distribution over the bead changes their
  // tangential forces by 1e-4 on the 11-bead case; 1 % here
  for (unsigned c = 0; c < 2; ++c)
    EXPECT_NEAR(contacts_t[c][5] / contacts[c][5], 1.0, 0.01) << "contact " << c;
  EXPECT_TRUE(fs::exists(out_t / "beads_3d.csv"));
  fs::remove_all(out_t);
  // the traction is the cross flow's: refused with a prescribed load
  EXPECT_EQ(run(scene + " --output " + out.string() + "_z" + small +
                " --set \"Prestress/3D/cross-flow load=traction\""),
            2);
  EXPECT_FALSE(fs::exists(out.string() + "_z/run.json"));
  EXPECT_EQ(
      run(scene + " --output " + out.string() + "_x" + small + " --set \"Air load/model=flow\""),
      2);
  EXPECT_EQ(run(scene + " --output " + out.string() + "_y" + small + flow +
                " --set \"Air load/Cross flow/time scheme=bdf2\""
                " --set \"Air load/Cross flow/load in time=history\""),
            2);
  EXPECT_FALSE(fs::exists(out.string() + "_x/run.json"));
  EXPECT_FALSE(fs::exists(out.string() + "_y/run.json"));
  fs::remove_all(out);
}

#ifdef AIRGRAIN_MPIEXEC
namespace {
// airgrain-chain on two MPI ranks (as root, OpenMPI needs its run-as-root switches)
int mpi_run(const std::string& args) {
  const std::string cmd =
      std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ") + AIRGRAIN_MPIEXEC +
      " --oversubscribe -np 2 " + AIRGRAIN_CHAIN_EXE + " " + args + " --quiet > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
} // namespace

// The 3D scene on two MPI ranks (docs/chain.md §8): rank 0 writes the results, run.json records
// the ranks, the other rank's scratch directory is gone afterwards, and bad input still exits 2.
TEST(ChainRun, ThreeDimensionalSceneOnTwoMpiRanks) {
  const fs::path out = fs::temp_directory_path() / "airgrain_chain_run_3d_mpi_test";
  fs::remove_all(out);
  const std::string scene = std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_3d_paper_11_beads.prm";
  const auto scratch_dirs = [] {
    int n = 0;
    for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
      if (e.path().filename().string().rfind("airgrain-chain-rank", 0) == 0) ++n;
    return n;
  };
  const int scratch_before = scratch_dirs();
  ASSERT_EQ(mpi_run(scene + " --output " + out.string() + " --set \"Chain/number of beads=3\""), 0);
  for (const char* f : {"run.json", "chain_3d.vtu", "contacts_3d.csv", "chain_3d_von_mises.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream j(out / "run.json");
  std::stringstream text;
  text << j.rdbuf();
  EXPECT_NE(text.str().find("\"3d_mpi_ranks\": 2"), std::string::npos);
  EXPECT_EQ(scratch_dirs(), scratch_before);
  // the output directory exists now: refused on every rank, exit code 2, nothing overwritten
  EXPECT_EQ(mpi_run(scene + " --output " + out.string()), 2);
  EXPECT_TRUE(fs::exists(out / "run.json"));
  fs::remove_all(out);
}

// The lifetime march on two MPI ranks (docs/chain.md §8h), to 10 us and then --restart on two
// ranks to 20 us, writes the lifetime_3d.csv of the serial march in one piece (the march test
// above), and rank 0 keeps the checkpoints.
TEST(ChainRun, ThreeDimensionalLifetimeMarchOnTwoMpiRanksResumes) {
  const fs::path serial = fs::temp_directory_path() / "airgrain_chain_run_3d_mpi_serial_test";
  const fs::path piece = fs::temp_directory_path() / "airgrain_chain_run_3d_mpi_piece_test";
  fs::remove_all(serial);
  fs::remove_all(piece);
  const std::string scene = std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_3d_lifetime.prm";
  const std::string small = checkpointed_march();
  ASSERT_EQ(run(scene + " --output " + serial.string() + small +
                " --set \"Prestress/3D/Lifetime/end time=2e-5\""),
            0);
  ASSERT_EQ(mpi_run(scene + " --output " + piece.string() + small +
                    " --set \"Prestress/3D/Lifetime/end time=1e-5\""),
            0);
  ASSERT_EQ(
      mpi_run("--restart " + piece.string() + " --set \"Prestress/3D/Lifetime/end time=2e-5\""), 0);
  EXPECT_EQ(json_figure(piece / "run.json", "3d_mpi_ranks"), 2);
  EXPECT_EQ(json_figure(piece / "run.json", "3d_lifetime_resumed_from_step"), 10);
  EXPECT_EQ(json_figure(piece / "run.json", "3d_lifetime_steps"), 20);
  EXPECT_TRUE(fs::exists(piece / "checkpoints" / "checkpoint_000000020.h5"));
  const auto a = csv_rows(serial / "lifetime_3d.csv"), b = csv_rows(piece / "lifetime_3d.csv");
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(b.size(), a.size());
  expect_same_march(a, b);
  fs::remove_all(serial);
  fs::remove_all(piece);
}

// The unstable modes (LOBPCG, docs/chain.md §8j) on two MPI ranks: the products are distributed
// by rows and the vectors replicated, so every rank runs the same iteration and rank 0 reports
// the serial run's modes. Only the order of the sums in the distributed products differs, so the
// eigenvalues agree to far below LOBPCG's residual (1e-6; the eigenvalue's error is of the order
// of its square).
TEST(ChainRun, ThreeDimensionalUnstableModesOnTwoMpiRanks) {
  const fs::path serial = fs::temp_directory_path() / "airgrain_chain_run_3d_modes_serial_test";
  const fs::path ranks = fs::temp_directory_path() / "airgrain_chain_run_3d_modes_mpi_test";
  fs::remove_all(serial);
  fs::remove_all(ranks);
  ASSERT_EQ(run(unstable_mode_scene(2) + " --output " + serial.string()), 0);
  ASSERT_EQ(mpi_run(unstable_mode_scene(2) + " --output " + ranks.string()), 0);
  EXPECT_EQ(json_figure(ranks / "run.json", "3d_mpi_ranks"), 2);
  EXPECT_EQ(json_figure(ranks / "run.json", "3d_lifetime_unstable_modes_converged"), 1);
  for (const char* key : {"3d_lifetime_unstable_mode_eigenvalue_per_s2",
                          "3d_lifetime_unstable_mode_2_eigenvalue_per_s2"}) {
    const double a = json_figure(serial / "run.json", key),
                 b = json_figure(ranks / "run.json", key);
    EXPECT_NEAR(b, a, 1e-8 * std::abs(a)) << key;
  }
  const auto a = csv_rows(serial / "unstable_mode_3d.csv"),
             b = csv_rows(ranks / "unstable_mode_3d.csv");
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(b.size(), a.size());
  // a mode's sign is arbitrary: compare up to it (the shape to LOBPCG's residual)
  for (std::size_t c = 1; c < 3; ++c) {
    double dot = 0;
    for (std::size_t i = 0; i < a.size(); ++i) dot += a[i][c] * b[i][c];
    const double sign = dot < 0 ? -1.0 : 1.0;
    for (std::size_t i = 0; i < a.size(); ++i)
      EXPECT_NEAR(sign * b[i][c], a[i][c], 1e-5) << "bead " << i + 1 << ", column " << c;
  }
  fs::remove_all(serial);
  fs::remove_all(ranks);
}
#endif

TEST(ChainRun, AirFlowSceneWritesFlowFieldAndBeadForces) {
  const fs::path out = fs::temp_directory_path() / "airgrain_chain_run_flow_test";
  fs::remove_all(out);
  const std::string scene = std::string(AIRGRAIN_SOURCE_DIR) + "/cases/chain_air_flow.prm";
  // coarse contact cells, a coarse Q1 air mesh and a short breakage run keep the test short
  ASSERT_EQ(run(scene + " --output " + out.string() +
                " --set \"Galerkin/cells per contact radius=8\"" +
                " --set \"Air load/Flow/cells per half circle=16\"" +
                " --set \"Air load/Flow/degree=1\" --set \"Time/end time=1e-4\"" +
                " --set \"Fine and coarse/compare with hertz chain=false\""),
            0);
  for (const char* f : {"run.json", "flow.vtu", "flow_speed.png", "flow_pressure.png",
                        "bead_air_force.csv", "displacement.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream j(out / "run.json");
  std::stringstream text;
  text << j.rdbuf();
  EXPECT_NE(text.str().find("\"flow_mean_bead_force_N\""), std::string::npos);
  // 11 beads, one row each (plus the header)
  std::ifstream csv(out / "bead_air_force.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);)
    if (!l.empty() && l[0] != '#') ++lines;
  EXPECT_EQ(lines, 12);
  fs::remove_all(out);
}

} // namespace
