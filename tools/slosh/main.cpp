// The slosh command line: run, check, schema. Every user error ends with a short message and a
// specific exit code (docs/running.md).
#include <malloc.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "slosh/framework/build_info.hpp"
#include "slosh/framework/case.hpp"
#include "slosh/framework/error.hpp"
#include "slosh/framework/kernel.hpp"

namespace fw = slosh::framework;

namespace {

const char* kUsage = R"(usage:
  slosh run CASE.json [--set PATH=VALUE]... [--out DIR] [--restart CHECKPOINT.h5] [--quiet]
  slosh check CASE.json [--set PATH=VALUE]...   validate and print the resolved configuration
  slosh schema                                  print the parameter reference (markdown)
  slosh version [--json]                        this build: version, commit, compiler, libraries

PATH uses dots and [i] indices, e.g. --set modules[0].fluid.density=1000; modules[NAME]
selects a module by name, e.g. --set modules[fluid].ppe.tolerance=1e-8.
Exit codes: 0 completed, 2 bad input, 3 file error, 4 numerical trouble, 5 interrupted, 1 internal.
)";

struct Args {
  std::string command, case_file, out, restart;
  std::vector<std::string> sets;
  bool quiet = false, json = false;
};

Args parse(int argc, char** argv) {
  Args a;
  if (argc < 2) throw fw::UsageError("missing command");
  a.command = argv[1];
  if (a.command == "--help" || a.command == "-h") a.command = "help";
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&](const char* opt) -> std::string {
      if (i + 1 >= argc) throw fw::UsageError(std::string(opt) + " needs a value");
      return argv[++i];
    };
    if (s == "--set") a.sets.push_back(value("--set"));
    else if (s.rfind("--set=", 0) == 0) a.sets.push_back(s.substr(6));
    else if (s == "--out") a.out = value("--out");
    else if (s == "--restart") a.restart = value("--restart");
    else if (s == "--quiet" || s == "-q") a.quiet = true;
    else if (s == "--json" && a.command == "version") a.json = true;
    else if (s == "--help" || s == "-h") a.command = "help";
    else if (!s.empty() && s[0] == '-') throw fw::UsageError("unknown option " + s);
    else if (a.case_file.empty()) a.case_file = s;
    else throw fw::UsageError("unexpected argument " + s);
  }
  return a;
}

fw::RunOptions options_for(const Args& a) {
  fw::RunOptions o;
  const std::filesystem::path p(a.case_file);
  o.case_name = p.stem().string();
  o.case_dir = p.parent_path().string();
  o.output_dir = a.out;
  o.restart_file = a.restart;
  o.quiet = a.quiet;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  // glibc gives an array above its mapping threshold pages of its own and unmaps them when it is
  // freed, and returns the top of the heap above the trim threshold. A step frees and allocates
  // the same transient arrays every time (the AMG setup's A P product), so those pages were fresh
  // at every step: 4.7 times the page faults of keeping them. Kept in the heap up to 32 MB an
  // array (glibc's largest threshold) and never trimmed, they are reused, and what the step frees
  // is there for the next allocation (a checkpoint's copies), which does not raise the peak
  // (docs/mps-method.md, section 6).
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  try {
    const Args a = parse(argc, argv);
    if (a.command == "help") {
      std::cout << kUsage;
      return 0;
    }
    if (a.command == "version") {
      if (a.json) {
        std::cout << fw::build_info_json().dump(2) << '\n';
        return 0;
      }
      const auto& b = fw::build_info();
      std::cout << fw::build_info_line() << '\n'
                << "  commit      " << b.commit << (b.dirty ? " (tracked files changed since)" : "") << '\n'
                << "  flags       " << b.cxx_flags << '\n'
                << "  Eigen " << b.eigen << ", SUNDIALS " << b.sundials << ", HDF5 " << b.hdf5 << " (" << b.hdf5_link
                << "), nlohmann-json " << b.nlohmann_json << ", OpenMP " << b.openmp << '\n';
      return 0;
    }
    if (a.command == "schema") {
      fw::write_schema_reference(std::cout);
      return 0;
    }
    if (a.command != "run" && a.command != "check") throw fw::UsageError("unknown command \"" + a.command + "\"");
    if (a.case_file.empty()) throw fw::UsageError(a.command + " needs a case file");
    const auto cfg = fw::load_case(a.case_file, a.sets);
    auto opts = options_for(a);
    if (a.command == "check") {
      opts.dry = true;
      fw::Simulation sim(cfg, opts);  // builds every module: cross-references and input files checked
      std::cout << cfg.dump(2) << '\n';
      std::cerr << "slosh: " << a.case_file << " is valid\n";
      return 0;
    }
    fw::Simulation sim(cfg, opts);
    return static_cast<int>(sim.run());
  } catch (const fw::UsageError& e) {
    std::cerr << "slosh: " << e.what() << "\n\n" << kUsage;
    return static_cast<int>(e.exit_code());
  } catch (const fw::Error& e) {
    std::cerr << "slosh: error: " << e.what() << '\n';
    return static_cast<int>(e.exit_code());
  } catch (const std::exception& e) {
    std::cerr << "slosh: internal error: " << e.what() << '\n';
    return static_cast<int>(fw::ExitCode::internal_error);
  }
}
