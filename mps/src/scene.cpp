#include "slosh/mps/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "slosh/framework/error.hpp"
#include "slosh/framework/hdf5.hpp"

namespace slosh::mps {

using framework::ConfigError;
using framework::FileError;
using framework::Json;

namespace {

std::string text_of(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// Cells of size l0 along [a, b): count, warning when (b - a) is not a whole number of cells.
long cells(double a, double b, double l0, const std::string& what, std::vector<std::string>& warn,
           bool* whole = nullptr) {
  const double c = (b - a) / l0;
  const long n = std::lround(c);
  const bool is_whole = std::abs(c - static_cast<double>(n)) <= 1e-6 * std::max(1.0, c);
  if (whole != nullptr) *whole = is_whole;
  if (!is_whole) {
    std::ostringstream os;
    os << what << ": " << (b - a) << " m is " << c << " particle spacings, not a whole number; "
       << std::floor(c) << " cells are filled";
    warn.push_back(os.str());
    return static_cast<long>(std::floor(c + 1e-9));
  }
  return n;
}

void add_tank(Scene& sc, const Json& tank, double l0) {
  const double L = tank.at("length").get<double>(), H = tank.at("height").get<double>();
  const int W = tank.at("wall_layers").get<int>(), D = tank.at("dummy_layers").get<int>();
  const int T = W + D;
  sc.has_tank = true;
  bool whole_x = true, whole_y = true;
  const long nx = cells(0.0, L, l0, "scene.tank.length", sc.warnings, &whole_x);
  const long ny = cells(0.0, H, l0, "scene.tank.height", sc.warnings, &whole_y);
  // The far wall and the roof stand on the filled cells, at nx l0 and ny l0: placed at a length
  // or height that is not a whole number of spacings (the warning above), they left a gap of up
  // to one spacing in the walls' lattice at the corners (at H = 0.51 m and l0 = 4 mm the side
  // walls had 1.5 l0 between their last two particles under the roof, and a particle of a jet
  // that reached the roof left the tank there).
  // (A whole number of spacings keeps the given value itself, not n l0, which may differ from it
  // in the last bit.)
  auto wall_at = [&](double given, long n, bool whole, const char* what) {
    if (whole) return given;
    const double edge = static_cast<double>(n) * l0;
    std::ostringstream os;
    os << "scene.tank." << what << ": the wall stands at " << edge << " m, the filled cells' edge, not at " << given
       << " m";
    sc.warnings.push_back(os.str());
    return edge;
  };
  const double Lw = wall_at(L, nx, whole_x, "length"), Hw = wall_at(H, ny, whole_y, "height");
  sc.interior = {0.0, Lw, 0.0, Hw};
  auto kind_of = [&](int depth) { return depth < W ? Kind::wall : Kind::dummy; };
  // Positions along one side: outside layers below 0, interior cells, outside layers above the top.
  auto axis = [&](long n, double top) {
    std::vector<std::pair<double, int>> v;  // position, layer depth (-1 interior)
    for (int k = T - 1; k >= 0; --k) v.emplace_back(-(k + 0.5) * l0, k);
    for (long i = 0; i < n; ++i) v.emplace_back((static_cast<double>(i) + 0.5) * l0, -1);
    for (int k = 0; k < T; ++k) v.emplace_back(top + (k + 0.5) * l0, k);
    return v;
  };
  const auto xs = axis(nx, Lw), ys = axis(ny, Hw);
  for (const auto& [y, ly] : ys)
    for (const auto& [x, lx] : xs) {
      if (lx < 0 && ly < 0) continue;  // interior
      sc.particles.add(x, y, kind_of(std::max(lx, ly)));
    }
}

void add_obstacle(Scene& sc, const Rect& r, double l0, int W) {
  // Cells of the tank-frame lattice whose centres lie inside the rectangle.
  const long i0 = std::lround(std::ceil(r.x0 / l0 - 0.5)), i1 = std::lround(std::floor(r.x1 / l0 - 0.5));
  const long j0 = std::lround(std::ceil(r.y0 / l0 - 0.5)), j1 = std::lround(std::floor(r.y1 / l0 - 0.5));
  for (long j = j0; j <= j1; ++j)
    for (long i = i0; i <= i1; ++i) {
      const double x = (static_cast<double>(i) + 0.5) * l0, y = (static_cast<double>(j) + 0.5) * l0;
      const double depth = std::min({x - r.x0, r.x1 - x, y - r.y0, r.y1 - y}) / l0;  // >= 0.5
      sc.particles.add(x, y, depth < W ? Kind::wall : Kind::dummy);
    }
  sc.obstacles.push_back(r);
}

void add_fluid_block(Scene& sc, const Json& b, double l0, double gravity, const std::string& path,
                     double u0, double v0) {
  const double x0 = b.at("x")[0].get<double>(), x1 = b.at("x")[1].get<double>();
  const double y0 = b.at("y")[0].get<double>(), y1 = b.at("y")[1].get<double>();
  const long nx = cells(x0, x1, l0, path + ".x", sc.warnings);
  const double amp = b.at("surface_wave").at("amplitude").get<double>();
  const double wl = b.at("surface_wave").at("wavelength").get<double>();
  if (amp != 0.0 && !(wl > 0.0))
    throw ConfigError(path + ".surface_wave.wavelength", "a positive wavelength when amplitude is set", "0");
  const double k = amp != 0.0 ? 2.0 * M_PI / wl : 0.0;
  const double ytop = y1 + std::abs(amp);
  const long ny = static_cast<long>(std::ceil((ytop - y0) / l0)) + 1;
  {
    // Rows are the cells whose centres lie below the top: the filled depth is the nearest whole
    // number of spacings, not the floor that cells() reports for a width.
    const double c = (y1 - y0) / l0;
    if (std::abs(c - static_cast<double>(std::lround(c))) > 1e-6 * std::max(1.0, c)) {
      const long rows = static_cast<long>(std::ceil(c - 0.5 - 1e-9));
      std::ostringstream os;
      os << path << ".y: " << (y1 - y0) << " m is " << c
         << " particle spacings, not a whole number; " << rows << " rows (centres below y1) fill "
         << static_cast<double>(rows) * l0 << " m";
      sc.warnings.push_back(os.str());
    }
  }
  // Linear standing wave eta = a cos(kw (x - x0)) sin(omega t) at t = 0: flat surface, velocity
  // potential phi = (a omega / (kw sinh(kw h))) cosh(kw (y - y0)) cos(kw (x - x0)) cos(omega t).
  const double sa = b.at("standing_wave").at("amplitude").get<double>();
  const int mode = b.at("standing_wave").at("mode").get<int>();
  const double kw = mode * M_PI / (x1 - x0), depth = y1 - y0;
  const double omega = std::sqrt(gravity * kw * std::tanh(kw * depth));
  const double vs = sa != 0.0 ? sa * omega / std::sinh(kw * depth) : 0.0;
  BlockVelocity field{{x0, x1, y0, ytop}, u0, v0, vs, kw};
  sc.blocks.push_back(field);
  for (long j = 0; j < ny; ++j)
    for (long i = 0; i < nx; ++i) {
      const double x = x0 + (static_cast<double>(i) + 0.5) * l0, y = y0 + (static_cast<double>(j) + 0.5) * l0;
      const double top = y1 + (amp != 0.0 ? amp * std::cos(k * (x - x0)) : 0.0);
      if (y >= top) continue;
      sc.particles.add(x, y, Kind::fluid, 0.0, 0.0);
    }
}

void block_velocity(const BlockVelocity& b, double x, double y, double& u, double& v) {
  u = b.u0;
  v = b.v0;
  if (b.wave_speed != 0.0) {
    u += -b.wave_speed * std::cosh(b.k * (y - b.rect.y0)) * std::sin(b.k * (x - b.rect.x0));
    v += b.wave_speed * std::sinh(b.k * (y - b.rect.y0)) * std::cos(b.k * (x - b.rect.x0));
  }
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

Kind parse_kind(const std::string& s, const std::string& where) {
  const auto t = lower(s);
  if (t == "fluid" || t == "0") return Kind::fluid;
  if (t == "wall" || t == "1") return Kind::wall;
  if (t == "dummy" || t == "2") return Kind::dummy;
  throw FileError(where, "particle kind must be fluid, wall or dummy (or 0, 1, 2), found \"" + s + "\"");
}

}  // namespace

void read_particle_file(const std::string& file, ParticleSet& ps) {
  namespace fs = std::filesystem;
  if (!fs::exists(file)) throw FileError(file, "no such particle file");
  const auto ext = lower(fs::path(file).extension().string());
  if (ext == ".h5" || ext == ".hdf5") {
    auto f = framework::h5::open_file_read(file);
    for (const char* need : {"position", "kind"})
      if (H5Lexists(f, need, H5P_DEFAULT) <= 0)
        throw FileError(file, std::string("no dataset `") + need + "` (position: N x 2 or N x 3; kind: N of 0 fluid, 1 wall, 2 dummy)");
    const auto shape = framework::h5::dataset_shape(f, "position");
    if (shape.size() != 2 || (shape[1] != 2 && shape[1] != 3))
      throw FileError(file, "dataset `position` must be N x 2 or N x 3");
    const auto pos = framework::h5::read_doubles(f, "position");
    const auto kinds = framework::h5::read_int32(f, "kind");
    const std::size_t n = shape[0], c = shape[1];
    if (kinds.size() != n) throw FileError(file, "`kind` must have one value per position");
    std::vector<double> vel, pres;
    if (H5Lexists(f, "velocity", H5P_DEFAULT) > 0) vel = framework::h5::read_doubles(f, "velocity");
    if (H5Lexists(f, "pressure", H5P_DEFAULT) > 0) pres = framework::h5::read_doubles(f, "pressure");
    if (!vel.empty() && vel.size() != 2 * n && vel.size() != 3 * n)
      throw FileError(file, "dataset `velocity` must be N x 2 or N x 3, as `position`");
    if (!pres.empty() && pres.size() != n) throw FileError(file, "`pressure` must have one value per position");
    const std::size_t vc = vel.empty() ? 0 : vel.size() / n;
    for (std::size_t i = 0; i < n; ++i) {
      const std::string where = file + ": row " + std::to_string(i);
      const double x = pos[i * c], y = pos[i * c + 1];
      const double u = vc ? vel[i * vc] : 0.0, v = vc ? vel[i * vc + 1] : 0.0, p = pres.empty() ? 0.0 : pres[i];
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(u) || !std::isfinite(v) || !std::isfinite(p))
        throw FileError(where, "position, velocity or pressure not finite");
      ps.add(x, y, parse_kind(std::to_string(kinds[i]), where), u, v, p);
    }
    return;
  }
  std::ifstream in(file);
  if (!in) throw FileError(file, "cannot be read");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string h;
    while (std::getline(ss, h, ',')) {
      h.erase(0, h.find_first_not_of(" \t"));
      h.erase(h.find_last_not_of(" \t\r") + 1);
      head.push_back(lower(h.substr(0, h.find(' '))));
    }
  }
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < head.size(); ++i) col[head[i]] = i;
  for (const char* need : {"x", "y", "kind"})
    if (!col.count(need))
      throw FileError(file, std::string("CSV header needs a column \"") + need + "\" (found: " + line + ")");
  long row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string t;
    while (std::getline(ss, t, ',')) f.push_back(t);
    const std::string where = file + ":" + std::to_string(row);
    auto num = [&](const char* k, double def) {
      if (!col.count(k)) return def;
      if (col[k] >= f.size()) throw FileError(where, std::string("missing column ") + k);
      try {
        std::size_t used = 0;
        const double v = std::stod(f[col[k]], &used);
        // The whole cell must be the number: "0.3abc" is not 0.3.
        if (!std::isfinite(v) || f[col[k]].find_first_not_of(" \t\r", used) != std::string::npos)
          throw std::invalid_argument("not finite");
        return v;
      } catch (const std::exception&) {
        throw FileError(where, std::string("column ") + k + ": not a finite number: \"" + f[col[k]] + "\"");
      }
    };
    if (col["kind"] >= f.size()) throw FileError(where, "missing column kind");
    std::string ks = f[col["kind"]];
    ks.erase(ks.find_last_not_of(" \t\r") + 1);
    ks.erase(0, ks.find_first_not_of(" \t"));
    ps.add(num("x", 0), num("y", 0), parse_kind(ks, where), num("u", 0), num("v", 0), num("p", 0));
  }
}

Scene build_scene(const Json& block, double l0, double density, double gravity,
                  const std::string& path, const std::string& file_path) {
  Scene sc;
  const auto& scene = block.at("scene");
  const std::string sp = path + ".scene";
  int W = 2;
  if (!scene.at("tank").is_null()) {
    add_tank(sc, scene.at("tank"), l0);
    W = scene.at("tank").at("wall_layers").get<int>();
  }
  for (std::size_t i = 0; i < scene.at("obstacles").size(); ++i) {
    const auto& o = scene["obstacles"][i];
    Rect r{o.at("x")[0].get<double>(), o.at("x")[1].get<double>(), o.at("y")[0].get<double>(),
           o.at("y")[1].get<double>()};
    const std::string op = sp + ".obstacles[" + std::to_string(i) + "]";
    if (!(r.x1 > r.x0)) throw ConfigError(op + ".x", "[low, high] with high > low", o.at("x").dump());
    if (!(r.y1 > r.y0)) throw ConfigError(op + ".y", "[low, high] with high > low", o.at("y").dump());
    if (r.x1 - r.x0 < l0 || r.y1 - r.y0 < l0)
      throw ConfigError(op, "a rectangle at least one particle spacing (" + std::to_string(l0) + " m) thick",
                        o.dump());
    // Solid cells are filled once: an obstacle reaching into the tank's walls or into another
    // obstacle would put two particles in one place (an infinite weight, a NaN pressure solve).
    const auto& in = sc.interior;
    if (sc.has_tank && (r.x0 < in.x0 || r.x1 > in.x1 || r.y0 < in.y0 || r.y1 > in.y1))
      throw ConfigError(op, "a rectangle inside the tank, [" + text_of(in.x0) + ", " + text_of(in.x1) + "] x [" +
                                text_of(in.y0) + ", " + text_of(in.y1) + "] m (an obstacle may touch the walls)",
                        o.dump());
    for (std::size_t k = 0; k < sc.obstacles.size(); ++k) {
      const auto& q = sc.obstacles[k];
      if (r.x0 < q.x1 && q.x0 < r.x1 && r.y0 < q.y1 && q.y0 < r.y1)
        throw ConfigError(op, "a rectangle that does not overlap obstacles[" + std::to_string(k) + "] (they may touch)",
                          o.dump());
    }
    add_obstacle(sc, r, l0, W);
  }
  const auto& v0 = scene.at("initial_velocity");
  const double u0 = v0[0].get<double>(), vv0 = v0[1].get<double>();
  const std::size_t first_block = sc.particles.size();
  std::vector<std::size_t> block_end;  // particles [block_end[b-1], block_end[b]) are block b's
  for (std::size_t i = 0; i < scene.at("fluid_blocks").size(); ++i) {
    add_fluid_block(sc, scene["fluid_blocks"][i], l0, gravity, sp + ".fluid_blocks[" + std::to_string(i) + "]",
                    u0, vv0);
    block_end.push_back(sc.particles.size());
  }
  const std::size_t generated = sc.particles.size();
  if (!file_path.empty()) read_particle_file(file_path, sc.particles);
  // Particles from a file are tagged through their (so far unused) pressure slot sign: keep a mask.
  std::vector<std::uint8_t> from_file(sc.particles.size(), 0);
  for (std::size_t i = generated; i < sc.particles.size(); ++i) from_file[i] = 1;

  auto& ps = sc.particles;
  // Fluid must lie inside the tank and outside obstacles (a block may be given larger than the tank).
  {
    ParticleSet kept;
    std::vector<std::uint8_t> kept_file;
    std::size_t dropped = 0;
    std::vector<std::size_t> kept_of_block(block_end.size(), 0);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      bool ok = true;
      if (ps.kind[i] == Kind::fluid) {
        if (sc.has_tank && !sc.interior.contains(ps.x[i], ps.y[i])) ok = false;
        for (const auto& r : sc.obstacles)
          if (r.contains(ps.x[i], ps.y[i], -0.25 * l0)) ok = false;
      }
      if (ok && i >= first_block && i < generated) {
        const auto b = static_cast<std::size_t>(std::upper_bound(block_end.begin(), block_end.end(), i) - block_end.begin());
        ++kept_of_block[b];
      }
      if (ok) {
        kept.add(ps.x[i], ps.y[i], ps.kind[i], ps.u[i], ps.v[i], ps.p[i]);
        kept_file.push_back(from_file[i]);
      } else {
        ++dropped;
      }
    }
    // A block that holds no particle (thinner than l0, or wholly outside the tank or inside an
    // obstacle) is a mistake in the case, not something to drop silently.
    for (std::size_t b = 0; b < block_end.size(); ++b)
      if (kept_of_block[b] == 0) {
        const auto& blk = scene["fluid_blocks"][b];
        throw ConfigError(sp + ".fluid_blocks[" + std::to_string(b) + "]",
                          "a block that holds at least one particle inside the tank and outside the obstacles "
                          "(particles sit at cell centres, l0 = " + text_of(l0) + " m)",
                          "x " + blk.at("x").dump() + ", y " + blk.at("y").dump());
      }
    from_file = std::move(kept_file);
    if (dropped) sc.warnings.push_back(std::to_string(dropped) + " fluid particle(s) outside the tank or inside an obstacle were dropped");
    ps = std::move(kept);
  }
  {
    // group_by_kind is a stable sort by kind: apply the same permutation to the file mask.
    std::vector<std::size_t> order(ps.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ps.kind[a] < ps.kind[b]; });
    std::vector<std::uint8_t> mask(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) mask[i] = from_file[order[i]];
    from_file = std::move(mask);
  }
  ps.group_by_kind(true);
  if (ps.fluid == 0) throw ConfigError(sp + ".fluid_blocks", "at least one fluid particle", "none");

  // Block membership of generated fluid (the first block containing the lattice position).
  sc.block_of.assign(ps.fluid, -1);
  for (std::size_t i = 0; i < ps.fluid; ++i) {
    if (from_file[i]) continue;
    for (std::size_t b = 0; b < sc.blocks.size(); ++b) {
      const auto& r = sc.blocks[b].rect;
      if (ps.x[i] > r.x0 && ps.x[i] < r.x1 && ps.y[i] > r.y0 && ps.y[i] < r.y1) {
        sc.block_of[i] = static_cast<int>(b);
        break;
      }
    }
  }
  for (std::size_t i = 0; i < ps.fluid; ++i) {
    if (sc.block_of[i] >= 0) sc.initial_velocity(i, ps.x[i], ps.y[i], ps.u[i], ps.v[i]);
    else if (ps.u[i] == 0.0 && ps.v[i] == 0.0) {
      ps.u[i] = u0;
      ps.v[i] = vv0;
    }
  }
  if (scene.at("initial_pressure") == "hydrostatic") {
    // p = rho g (top of the column + l0/2 - y), columns of width l0.
    std::map<long, double> top;
    for (std::size_t i = 0; i < ps.fluid; ++i) {
      const long c = std::lround(std::floor(ps.x[i] / l0));
      auto it = top.find(c);
      if (it == top.end() || ps.y[i] > it->second) top[c] = ps.y[i];
    }
    for (std::size_t i = 0; i < ps.fluid; ++i) {
      const double t = top[std::lround(std::floor(ps.x[i] / l0))] + 0.5 * l0;
      ps.p[i] = density * gravity * std::max(0.0, t - ps.y[i]);
    }
  } else {
    std::fill(ps.p.begin(), ps.p.begin() + static_cast<long>(ps.fluid), 0.0);
  }
  double bx0 = 1e300, bx1 = -1e300, by0 = 1e300, by1 = -1e300;
  for (std::size_t i = ps.fluid; i < ps.size(); ++i) {
    bx0 = std::min(bx0, ps.x[i]); bx1 = std::max(bx1, ps.x[i]);
    by0 = std::min(by0, ps.y[i]); by1 = std::max(by1, ps.y[i]);
  }
  sc.bounds = {bx0, bx1, by0, by1};
  return sc;
}

bool Scene::initial_velocity(std::size_t i, double x, double y, double& u, double& v) const {
  if (i >= block_of.size() || block_of[i] < 0) return false;
  block_velocity(blocks[static_cast<std::size_t>(block_of[i])], x, y, u, v);
  return true;
}

}  // namespace slosh::mps
