// airgrain-meshfree: the mesh-free VMS air-grain solver (DESIGN.md §3.5). A case with
// `subsection Assembly` is a scene (grains moving in air, meshfree/scene_run.h); otherwise the
// accuracy-vs-cost study on a periodic sphere array (meshfree/study_run.h).
#include <iostream>

#include "core/command_line.h"
#include "core/exit_codes.h"
#include "core/input_error.h"
#include "meshfree/scene_run.h"
#include "meshfree/study_run.h"

int main(int argc, char** argv) {
  using namespace airgrain;
  try {
    const CommandLine cl = parse_command_line(argc, argv);
    if (cl.help) {
      std::cout << command_line_usage("airgrain-meshfree");
      return exit_done;
    }
    // --restart DIR without a case file: the scene's parameters are DIR/parameters.prm
    const std::string file = !cl.case_file.empty() || cl.restart_dir.empty()
                                 ? cl.case_file
                                 : cl.restart_dir + "/parameters.prm";
    if (!file.empty() && meshfree::is_scene_case(file)) return meshfree::run_scene(cl);
    if (!cl.restart_dir.empty())
      throw InputError("command line", "--restart", cl.restart_dir,
                       "the run directory of a mesh-free scene (subsection Assembly); the "
                       "accuracy study has no checkpoints");
    return meshfree::run_study(cl);
  } catch (const InputError& e) {
    std::cerr << "airgrain-meshfree: " << e.what() << "\n"
              << command_line_usage("airgrain-meshfree");
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "airgrain-meshfree: " << e.what() << "\n";
    return exit_failure;
  }
}
