#include "slosh/framework/build_info.hpp"

// Written at configure time (framework/CMakeLists.txt) and at every build (cmake/git_info.cmake,
// the target slosh_git_info).
#include "slosh/framework/build_config.hpp"
#include "slosh/framework/git_info.hpp"

namespace slosh::framework {

const BuildInfo& build_info() {
  static const BuildInfo b = [] {
    BuildInfo i;
    i.version = SLOSH_VERSION;
    i.commit = SLOSH_GIT_COMMIT;
    i.commit_date = SLOSH_GIT_COMMIT_DATE;
    i.dirty = SLOSH_GIT_DIRTY != 0;
    i.build_type = SLOSH_BUILD_TYPE;
    i.compiler = SLOSH_COMPILER;
    i.cxx_flags = SLOSH_CXX_FLAGS;
    i.eigen = SLOSH_EIGEN_VERSION;
    i.sundials = SLOSH_SUNDIALS_VERSION;
    i.hdf5 = SLOSH_HDF5_VERSION;
    i.hdf5_link = SLOSH_HDF5_LINK;
    i.nlohmann_json = SLOSH_JSON_VERSION;
    i.openmp = SLOSH_OPENMP_VERSION;
    return i;
  }();
  return b;
}

nlohmann::json build_info_json() {
  const auto& b = build_info();
  return {{"version", b.version},
          {"commit", b.commit},
          {"commit_date", b.commit_date},
          {"dirty", b.dirty},
          {"build_type", b.build_type},
          {"compiler", b.compiler},
          {"cxx_flags", b.cxx_flags},
          {"libraries",
           {{"eigen", b.eigen},
            {"sundials", b.sundials},
            {"hdf5", b.hdf5 + " (" + b.hdf5_link + ")"},
            {"nlohmann_json", b.nlohmann_json},
            {"openmp", b.openmp}}}};
}

const std::string& build_info_text() {
  static const std::string s = build_info_json().dump();
  return s;
}

std::string build_commit_label(const BuildInfo& b) {
  if (b.commit == "unknown") return b.commit;
  return b.commit.substr(0, 12) + (b.dirty ? "+dirty" : "");
}

std::string build_info_line() {
  const auto& b = build_info();
  std::string s = "slosh " + b.version + ", commit " + build_commit_label(b);
  if (!b.commit_date.empty()) s += " (" + b.commit_date.substr(0, 10) + ")";
  return s + ", " + b.build_type + ", " + b.compiler;
}

}  // namespace slosh::framework
