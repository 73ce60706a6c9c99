// Which build made a result (framework/build_info.hpp): the record is that of the sources and
// libraries it was built from, and every run carries it in summary.json, run.log, and the
// checkpoint's and snapshots' attributes; a restart from another build's checkpoint is warned of.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sundials/sundials_config.h>

#include <Eigen/Core>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "slosh/framework/build_info.hpp"
#include "slosh/framework/hdf5.hpp"
#include "slosh/framework/state.hpp"
#include "test_support.hpp"

namespace fw = slosh::framework;
namespace h5 = slosh::framework::h5;
using slosh::test::Json;
using slosh::test::TempDir;

namespace {

/// The first line `command` prints, "" if it fails.
std::string first_line_of(const std::string& command) {
  FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) return "";
  char buf[256] = {};
  const bool got = std::fgets(buf, sizeof(buf), p) != nullptr;
  const int status = pclose(p);
  if (!got || status != 0) return "";
  std::string s(buf);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

Json small_case() { return slosh::test::oscillator_case(0.2); }

/// The root attribute `slosh_build` of an HDF5 file, parsed.
Json build_attribute(const std::string& file) {
  auto f = h5::open_file_read(file);
  return Json::parse(h5::read_string_attribute(f, fw::kBuildAttribute));
}

}  // namespace

TEST(BuildInfo, VersionIsTheProjectsInCMakeLists) {
  const auto cmake = slosh::test::read_text(slosh::test::source_path("CMakeLists.txt"));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(cmake, m, std::regex(R"(project\(slosh VERSION ([0-9.]+))")));
  EXPECT_EQ(fw::build_info().version, m[1].str());
}

TEST(BuildInfo, CommitIsTheSourcesHead) {
  const auto& b = fw::build_info();
  EXPECT_TRUE(std::regex_match(b.commit, std::regex("[0-9a-f]{40}")) || b.commit == "unknown")
      << b.commit;
  // Where git can read the source tree, the build's commit is its HEAD; where it cannot (a
  // tarball, no git), the build could not either and says "unknown".
  const auto head =
      first_line_of("git -C '" + slosh::test::source_path("") + "' rev-parse HEAD 2>/dev/null");
  if (std::regex_match(head, std::regex("[0-9a-f]{40}"))) {
    EXPECT_EQ(b.commit, head) << "this build is of commit " << b.commit << ", the sources are at "
                              << head << ": rebuild (cmake --build) before testing";
    EXPECT_TRUE(std::regex_match(b.commit_date, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d.*)")))
        << b.commit_date;
  } else {
    EXPECT_EQ(b.commit, "unknown");
  }
  EXPECT_NE(fw::build_info_line().find("commit " + fw::build_commit_label(b)), std::string::npos);
  fw::BuildInfo dirty = b;
  dirty.commit = std::string(40, 'a');
  dirty.dirty = true;
  EXPECT_EQ(fw::build_commit_label(dirty), "aaaaaaaaaaaa+dirty");
}

TEST(BuildInfo, LibraryVersionsAreTheHeadersAndTheLinkedHdf5) {
  const auto& b = fw::build_info();
  EXPECT_EQ(b.eigen, std::to_string(EIGEN_WORLD_VERSION) + "." +
                         std::to_string(EIGEN_MAJOR_VERSION) + "." +
                         std::to_string(EIGEN_MINOR_VERSION));
  EXPECT_EQ(b.nlohmann_json, std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                                 std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                                 std::to_string(NLOHMANN_JSON_VERSION_PATCH));
  EXPECT_EQ(b.sundials, SUNDIALS_VERSION);
  unsigned maj = 0, min = 0, rel = 0;
  ASSERT_GE(H5get_libversion(&maj, &min, &rel), 0);
  EXPECT_EQ(b.hdf5, std::to_string(maj) + "." + std::to_string(min) + "." + std::to_string(rel));
  EXPECT_TRUE(b.hdf5_link == "static" || b.hdf5_link == "shared") << b.hdf5_link;
  EXPECT_FALSE(b.build_type.empty());
  EXPECT_FALSE(b.compiler.empty());
}

TEST(BuildInfo, EveryRunRecordsItsBuild) {
  TempDir d("build-record");
  const auto r = slosh::test::run_case(small_case(), d.path().string());
  ASSERT_EQ(r.code, fw::ExitCode::completed);
  const Json expected = fw::build_info_json();
  EXPECT_EQ(r.summary.at("build"), expected);
  EXPECT_EQ(slosh::test::read_json(d / "summary.json").at("build"), expected);
  // run.log opens with it
  const auto log = slosh::test::read_text(d / "run.log");
  const auto eol = log.find('\n');
  ASSERT_NE(eol, std::string::npos);
  EXPECT_NE(log.substr(0, eol).find(fw::build_info_line()), std::string::npos)
      << log.substr(0, eol);
  EXPECT_EQ(build_attribute(d / "checkpoint.h5"), expected);
  int snapshots = 0;
  for (const auto& e : std::filesystem::directory_iterator(d.path() / "snapshots")) {
    EXPECT_EQ(build_attribute(e.path().string()), expected) << e.path();
    ++snapshots;
  }
  EXPECT_GE(snapshots, 4);  // t = 0, 0.05, ..., 0.2
}

TEST(BuildInfo, ARestartFromAnotherBuildsCheckpointIsWarnedOf) {
  TempDir d("build-restart");
  Json first = small_case();
  first["simulation"]["end_time"] = 0.1;
  ASSERT_EQ(slosh::test::run_case(first, d.path().string()).code, fw::ExitCode::completed);
  const std::string warning = "restart: the checkpoint was written by ";
  // The same build: no warning, if the build knows its commit and its tree was clean.
  {
    ASSERT_EQ(slosh::test::run_case(small_case(), (d / "same"), d / "checkpoint.h5").code,
              fw::ExitCode::completed);
    const bool known = fw::build_info().commit != "unknown" && !fw::build_info().dirty;
    EXPECT_EQ(slosh::test::read_text(d / "same/run.log").find(warning) == std::string::npos, known);
  }
  // Another commit's checkpoint: the run goes on, and the log says whose it was.
  {
    Json other = fw::build_info_json();
    other["commit"] = std::string(40, '0');
    other["dirty"] = false;
    const hid_t f = H5Fopen((d / "checkpoint.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Adelete(f, fw::kBuildAttribute), 0);
    h5::write_string_attribute(f, fw::kBuildAttribute, other.dump());
    ASSERT_GE(H5Fclose(f), 0);
  }
  const auto r = slosh::test::run_case(small_case(), (d / "other"), d / "checkpoint.h5");
  ASSERT_EQ(r.code, fw::ExitCode::completed);
  EXPECT_NE(slosh::test::read_text(d / "other/run.log")
                .find(warning + "commit 000000000000, this is commit " +
                      fw::build_commit_label(fw::build_info())),
            std::string::npos);
  // A checkpoint without the record (written before it existed): said so.
  {
    const hid_t f = H5Fopen((d / "checkpoint.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Adelete(f, fw::kBuildAttribute), 0);
    ASSERT_GE(H5Fclose(f), 0);
  }
  ASSERT_EQ(slosh::test::run_case(small_case(), (d / "old"), d / "checkpoint.h5").code,
            fw::ExitCode::completed);
  EXPECT_NE(slosh::test::read_text(d / "old/run.log")
                .find(warning + "a build that did not record its commit"),
            std::string::npos);
}
