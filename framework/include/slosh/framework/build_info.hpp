#pragma once
// Which build of slosh produced a result: the version, the commit the sources were built from,
// the build type, the compiler and its flags, and the versions of the libraries linked. `slosh
// version` prints it; every run writes it into summary.json ("build"), the first line of
// run.log, and an attribute of each checkpoint and snapshot file ("slosh_build"), so that a
// figure can be traced to the code that made it (docs/running.md, "Outputs").
#include <nlohmann/json.hpp>
#include <string>

namespace slosh::framework {

struct BuildInfo {
  std::string version;      ///< the project's version (CMakeLists.txt)
  std::string commit;       ///< 40 hexadecimal digits, or "unknown" outside a git checkout
  std::string commit_date;  ///< the commit's date, ISO 8601 ("" if unknown)
  bool dirty = false;       ///< tracked files differed from the commit when it was built
  std::string build_type;   ///< CMAKE_BUILD_TYPE
  std::string compiler;     ///< compiler and version
  std::string cxx_flags;    ///< the flags of the build type, and -march=native or sanitizers if on
  // the libraries' versions, and whether HDF5 was linked "static" or "shared"
  std::string eigen, sundials, hdf5, hdf5_link, nlohmann_json, openmp;
};

/// The name of the string attribute, holding build_info_json(), at the root of every checkpoint
/// and snapshot file.
inline constexpr const char* kBuildAttribute = "slosh_build";

/// This executable's build, fixed when it was compiled.
[[nodiscard]] const BuildInfo& build_info();
/// The same as a JSON object (summary.json's "build", `slosh version --json`).
[[nodiscard]] nlohmann::json build_info_json();
/// build_info_json() as compact text, made once: the kBuildAttribute of the HDF5 files.
[[nodiscard]] const std::string& build_info_text();
/// One line for the log: "slosh 0.1.0, commit 30dabb0cf5c5 (2026-12-25), Release, GNU 12.2.0".
[[nodiscard]] std::string build_info_line();
/// A short name of the commit: its first 12 digits, "+dirty" if tracked files had changed.
[[nodiscard]] std::string build_commit_label(const BuildInfo& b);

}  // namespace slosh::framework
