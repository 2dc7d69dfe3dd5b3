#include "core/command_line.h"

#include "core/input_error.h"

namespace airgrain {

CommandLine parse_command_line(int argc, const char* const* argv) {
  CommandLine cl;
  cl.program = argc > 0 ? argv[0] : "airgrain";
  auto value_of = [&](int& i, const std::string& opt) -> std::string {
    if (i + 1 >= argc) throw InputError("command line", opt, "(missing)", "a value after " + opt);
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--output" || a == "-o")
      cl.output_dir = value_of(i, a);
    else if (a == "--set")
      cl.overrides.push_back(value_of(i, a));
    else if (a == "--restart")
      cl.restart_dir = value_of(i, a);
    else if (a == "--overwrite")
      cl.overwrite = true;
    else if (a == "--quiet" || a == "-q")
      cl.quiet = true;
    else if (a == "--print-parameters")
      cl.print_parameters = true;
    else if (a == "--help" || a == "-h")
      cl.help = true;
    else if (!a.empty() && a[0] == '-')
      throw InputError("command line", "option", a,
                       "--output DIR, --set section/entry=value, --restart DIR, --overwrite, "
                       "--quiet, --print-parameters, --help");
    else if (cl.case_file.empty())
      cl.case_file = a;
    else
      throw InputError("command line", "case file", a, "exactly one parameter file");
  }
  return cl;
}

std::string command_line_usage(const std::string& program) {
  return "usage: " + program +
         " CASE.prm [--output DIR] [--set section/entry=value ...] [--restart DIR]\n"
         "          [--overwrite] [--quiet] [--print-parameters]\n"
         "  --output DIR        run directory (default: runs/<case name>)\n"
         "  --set s/e=v         override one parameter (repeatable)\n"
         "  --restart DIR       continue from the newest checkpoint in run directory DIR\n"
         "  --overwrite         replace an existing run directory\n"
         "  --quiet             no progress display\n"
         "  --print-parameters  print every parameter with default, range and meaning\n"
         "exit codes: 0 done, 1 failure, 2 bad input, 3 numerical instability, 130/143 "
         "interrupted\n";
}

} // namespace airgrain
