#include "slosh/framework/snapshot.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "slosh/framework/build_info.hpp"
#include "slosh/framework/error.hpp"
#include "slosh/framework/hdf5.hpp"
#include "slosh/framework/series.hpp"

namespace slosh::framework {

void Snapshot::geometry(const std::string& frame, std::vector<double> xyz) {
  if (xyz.size() != 3 * points_) throw std::logic_error("snapshot geometry size");
  geometry_.emplace_back(frame, std::move(xyz));
}
void Snapshot::scalar(const std::string& name, std::vector<double> values) {
  if (values.size() != points_) throw std::logic_error("snapshot scalar size: " + name);
  fields_.push_back({name, 0, std::move(values), {}});
}
void Snapshot::vector3(const std::string& name, std::vector<double> xyz) {
  if (xyz.size() != 3 * points_) throw std::logic_error("snapshot vector size: " + name);
  fields_.push_back({name, 1, std::move(xyz), {}});
}
void Snapshot::integer(const std::string& name, std::vector<std::int32_t> values) {
  if (values.size() != points_) throw std::logic_error("snapshot integer size: " + name);
  fields_.push_back({name, 2, {}, std::move(values)});
}

SnapshotWriter::SnapshotWriter(std::string directory, std::string grid)
    : dir_(std::move(directory)), grid_(std::move(grid)) {
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(dir_) / "snapshots", ec);
  if (ec) throw FileError(dir_ + "/snapshots", "cannot create folder: " + ec.message());
}

void SnapshotWriter::write(const Snapshot& s, double time, std::int64_t step) {
  File f = begin(time, step, s.points());
  for (const auto& [frame, xyz] : s.geometries()) f.geometry(frame, xyz.data());
  for (const auto& field : s.fields()) {
    if (field.kind == 0) f.scalar(field.name, field.real.data());
    else if (field.kind == 1) f.vector3(field.name, field.real.data());
    else f.integer(field.name, field.whole.data());
  }
  f.finish();
}

SnapshotWriter::File SnapshotWriter::begin(double time, std::int64_t step, std::size_t points) {
  char name[64];
  std::snprintf(name, sizeof(name), "%06zu", next_index_++);
  Entry e{time, step, "snapshots/" + grid_ + "_" + name + ".h5", points, {}, {}};
  auto path = (std::filesystem::path(dir_) / e.file).string();
  return {*this, std::move(e), std::move(path)};
}

SnapshotWriter::File::File(SnapshotWriter& w, Entry e, std::string path)
    : w_(&w), e_(std::move(e)), path_(std::move(path)), tmp_(path_ + ".tmp") {
  f_ = std::make_unique<h5::Handle>(h5::create_file(tmp_));
  h5::write_string_attribute(*f_, kBuildAttribute, build_info_text());
  h5::write_doubles(*f_, "time", &e_.time, 1);
  h5::write_int64(*f_, "step", &e_.step, 1);
}

SnapshotWriter::File::File(File&&) noexcept = default;

SnapshotWriter::File::~File() {
  if (done_ || !f_) return;
  f_.reset();
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
}

void SnapshotWriter::File::geometry(const std::string& frame, const double* xyz) {
  h5::write_doubles(*f_, frame == "tank" ? "position" : "position_" + frame, xyz, e_.points, 3);
  e_.frames.push_back(frame);
}
void SnapshotWriter::File::scalar(const std::string& name, const double* values) {
  h5::write_doubles(*f_, name, values, e_.points);
  e_.fields.emplace_back(name, 0);
}
void SnapshotWriter::File::vector3(const std::string& name, const double* xyz) {
  h5::write_doubles(*f_, name, xyz, e_.points, 3);
  e_.fields.emplace_back(name, 1);
}
void SnapshotWriter::File::integer(const std::string& name, const std::int32_t* values) {
  h5::write_int32(*f_, name, values, e_.points);
  e_.fields.emplace_back(name, 2);
}

void SnapshotWriter::File::finish() {
  f_.reset();  // closes the file
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw FileError(path_, "cannot move the snapshot into place: " + ec.message());
  done_ = true;
  w_->entries_.push_back(std::move(e_));
  for (const auto& frame : w_->entries_.back().frames) w_->write_xdmf(frame);
}

void SnapshotWriter::write_xdmf(const std::string& frame) const {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    << "<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"" << grid_ << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  const std::string pos = frame == "tank" ? "position" : "position_" + frame;
  for (const auto& e : entries_) {
    bool has = false;
    for (const auto& f : e.frames) has = has || f == frame;
    if (!has) continue;
    const std::string file = std::filesystem::path(e.file).generic_string();
    x << "   <Grid Name=\"step_" << e.step << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << format_number(e.time) << "\"/>\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << e.points
      << "\" NodesPerElement=\"1\"/>\n"
      << "    <Geometry GeometryType=\"XYZ\">\n"
      << "     <DataItem Dimensions=\"" << e.points << " 3\" NumberType=\"Float\" Precision=\"8\" "
      << "Format=\"HDF\">" << file << ":/" << pos << "</DataItem>\n    </Geometry>\n";
    for (const auto& [name, kind] : e.fields) {
      const bool vec = kind == 1;
      x << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << (vec ? "Vector" : "Scalar")
        << "\" Center=\"Node\">\n     <DataItem Dimensions=\"" << e.points << (vec ? " 3" : "")
        << "\" NumberType=\"" << (kind == 2 ? "Int" : "Float") << "\" Precision=\""
        << (kind == 2 ? 4 : 8) << "\" Format=\"HDF\">" << file << ":/" << name
        << "</DataItem>\n    </Attribute>\n";
    }
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  const std::string name = frame == "tank" ? grid_ + ".xdmf" : grid_ + "_" + frame + ".xdmf";
  const auto path = (std::filesystem::path(dir_) / name).string();
  {
    std::ofstream out(path + ".tmp", std::ios::trunc);
    out << x.str();
    if (!out) throw FileError(path, "cannot write");
  }
  std::error_code ec;
  std::filesystem::rename(path + ".tmp", path, ec);
  if (ec) throw FileError(path, "cannot move into place: " + ec.message());
}

void SnapshotWriter::save_state(State& s) const {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& e : entries_) {
    nlohmann::json fields = nlohmann::json::array();
    for (const auto& [n, k] : e.fields) fields.push_back({n, k});
    j.push_back({{"time", e.time}, {"step", e.step}, {"file", e.file}, {"points", e.points},
                 {"frames", e.frames}, {"fields", fields}});
  }
  s.set("entries", j.dump());
}

std::size_t SnapshotWriter::restore_state(const State& s) {
  entries_.clear();
  const auto j = nlohmann::json::parse(s.get<std::string>("entries"));
  next_index_ = j.size();
  std::size_t dropped = 0;
  for (const auto& e : j) {
    if (!std::filesystem::exists(std::filesystem::path(dir_) / e.at("file").get<std::string>())) {
      ++dropped;
      continue;
    }
    Entry en{e.at("time").get<double>(), e.at("step").get<std::int64_t>(),
             e.at("file").get<std::string>(), e.at("points").get<std::size_t>(),
             e.at("frames").get<std::vector<std::string>>(), {}};
    for (const auto& f : e.at("fields")) en.fields.emplace_back(f[0].get<std::string>(), f[1].get<int>());
    entries_.push_back(std::move(en));
  }
  return dropped;
}

}  // namespace slosh::framework
