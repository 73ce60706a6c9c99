#pragma once
// Particle snapshots: one HDF5 file per snapshot (a run that stops keeps every earlier snapshot
// readable) and an XDMF temporal collection of Polyvertex grids that ParaView opens, rewritten
// atomically after each snapshot. One XDMF file per frame: `<grid>.xdmf` (tank frame) and, when
// the tank moves, `<grid>_inertial.xdmf`.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "slosh/framework/state.hpp"

namespace slosh::framework {

namespace h5 {
class Handle;
}

/// The point data of one snapshot, assembled by a module.
class Snapshot {
 public:
  explicit Snapshot(std::size_t points) : points_(points) {}
  /// Positions (x, y, z per point) in a named frame: "tank" or "inertial".
  void geometry(const std::string& frame, std::vector<double> xyz);
  void scalar(const std::string& name, std::vector<double> values);
  void vector3(const std::string& name, std::vector<double> xyz);
  void integer(const std::string& name, std::vector<std::int32_t> values);

  struct Field {
    std::string name;
    int kind;  // 0 scalar double, 1 vector double, 2 int32
    std::vector<double> real;
    std::vector<std::int32_t> whole;
  };
  [[nodiscard]] std::size_t points() const noexcept { return points_; }
  [[nodiscard]] const std::vector<std::pair<std::string, std::vector<double>>>& geometries() const {
    return geometry_;
  }
  [[nodiscard]] const std::vector<Field>& fields() const { return fields_; }

 private:
  std::size_t points_;
  std::vector<std::pair<std::string, std::vector<double>>> geometry_;
  std::vector<Field> fields_;
};

class SnapshotWriter {
 public:
  class File;
  /// `directory` is the run's output folder; files go to `snapshots/` inside it.
  SnapshotWriter(std::string directory, std::string grid);
  void write(const Snapshot& s, double time, std::int64_t step);
  /// Starts a snapshot of `points` points that is handed over one array at a time (File).
  File begin(double time, std::int64_t step, std::size_t points);
  void save_state(State& s) const;
  /// Restores the snapshots written so far. Those whose file is not in this writer's folder (a
  /// restart into another folder) are dropped, so that the XDMF names only files that exist;
  /// returns how many were dropped.
  std::size_t restore_state(const State& s);
  [[nodiscard]] std::size_t count() const noexcept { return entries_.size(); }
  [[nodiscard]] const std::string& grid() const noexcept { return grid_; }

 private:
  struct Entry {
    double time;
    std::int64_t step;
    std::string file;  ///< relative to the output folder
    std::size_t points;
    std::vector<std::string> frames;
    std::vector<std::pair<std::string, int>> fields;  ///< name, kind
  };
  void write_xdmf(const std::string& frame) const;
  std::string dir_, grid_;
  std::vector<Entry> entries_;
  std::size_t next_index_ = 0;  ///< number of the next file (entries may have been dropped)
};

/// One snapshot being written, array by array: each array is written when it is handed over and
/// not kept, so a module can assemble its arrays one at a time in one buffer (a Snapshot holds
/// them all at once: 6-8 MB at 85,000 particles). finish() moves the file into place and adds it
/// to the XDMF files; a File dropped unfinished removes its temporary file.
class SnapshotWriter::File {
 public:
  File(File&&) noexcept;
  File& operator=(File&&) = delete;
  ~File();
  void geometry(const std::string& frame, const double* xyz);  ///< x, y, z per point
  void scalar(const std::string& name, const double* values);
  void vector3(const std::string& name, const double* xyz);
  void integer(const std::string& name, const std::int32_t* values);
  void finish();

 private:
  friend class SnapshotWriter;
  File(SnapshotWriter& w, Entry e, std::string path);
  SnapshotWriter* w_;
  Entry e_;
  std::string path_, tmp_;
  std::unique_ptr<h5::Handle> f_;
  bool done_ = false;
};

}  // namespace slosh::framework
