// Parallel HDF5 field and restart files and the XDMF sidecar (see io.h). Every rank writes its
// block as a hyperslab of a global (nz, ny, nx) dataset, collectively.
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "movbed/fluid/io.h"

namespace movbed::fluid::io {
namespace {

// An HDF5 file opened collectively. A new file is written under `path.part` and renamed to
// `path` by close() once every rank has finished, so that a crash or a full disk never leaves a
// truncated file under the final name; a file not closed (an error on the way) is removed.
class File {
 public:
  File(const std::string& path, HaloExchange& comm, bool create)
      : path_(path), comm_(comm), create_(create) {
    const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_mpio(fapl, comm.comm(), MPI_INFO_NULL);
    id_ = create ? H5Fcreate(part().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl)
                 : H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
    H5Pclose(fapl);
    if (id_ < 0)
      throw std::runtime_error("fluid: cannot " + std::string(create ? "create" : "open") +
                               " HDF5 file '" + (create ? part() : path) + "'");
  }
  ~File() {
    if (id_ < 0) return;
    H5Fclose(id_);
    if (create_ && comm_.rank() == 0) std::remove(part().c_str());
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  // Closes (collectively) and gives the file its final name; throws on any rank's failure.
  void close() {
    const herr_t status = H5Fclose(id_);
    id_ = -1;
    bool bad = status < 0;
    if (create_ && !bad && comm_.rank() == 0) bad = std::rename(part().c_str(), path_.c_str()) != 0;
    check(bad, "cannot close and rename '" + part() + "' (disk full?)");
  }
  // Throws the same error on every rank if `bad` on any.
  void check(bool bad, const std::string& what) const {
    if (comm_.max(bad ? 1.0 : 0.0) > 0) throw std::runtime_error("fluid: " + what);
  }
  hid_t id() const { return id_; }
  const std::string& path() const { return path_; }

 private:
  std::string part() const { return path_ + ".part"; }
  std::string path_;
  HaloExchange& comm_;
  bool create_;
  hid_t id_ = -1;
};

// The index range [0, hi) of the block's part of a dataset: its cells, or for the faces normal
// to `face_axis` also the last face of the domain when the block ends there.
Index3 extent(const BlockGeometry& g, int face_axis) {
  Index3 hi = g.n;
  if (face_axis >= 0 && g.block.hi[face_axis] == g.grid.cells[face_axis]) hi[face_axis] += 1;
  return hi;
}

// Writes (or reads) this block's part of the global dataset `name`; `data` is x-fastest.
// With face_axis >= 0 the dataset holds the N + 1 faces along that axis.
void transfer(const File& file, const char* name, const BlockGeometry& g, std::vector<double>& data,
              bool write, int face_axis = -1) {
  const Index3 hi = extent(g, face_axis);
  hsize_t global[3], start[3], count[3];
  for (int a = 0; a < 3; ++a) {  // HDF5 order (z, y, x)
    global[2 - a] = static_cast<hsize_t>(g.grid.cells[a] + (a == face_axis ? 1 : 0));
    start[2 - a] = static_cast<hsize_t>(g.block.lo[a]);
    count[2 - a] = static_cast<hsize_t>(hi[a]);
  }
  hid_t space = H5Screate_simple(3, global, nullptr);
  hid_t set = write ? H5Dcreate2(file.id(), name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT)
                    : H5Dopen2(file.id(), name, H5P_DEFAULT);
  if (set < 0) H5Sclose(space);
  file.check(set < 0, "dataset '" + std::string(name) + "' " +
                          (write ? "cannot be created" : "missing") + " in '" + file.path() + "'");
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  hid_t memory = H5Screate_simple(3, count, nullptr);
  hid_t xfer = H5Pcreate(H5P_DATASET_XFER);
  H5Pset_dxpl_mpio(xfer, H5FD_MPIO_COLLECTIVE);
  const herr_t status = write ? H5Dwrite(set, H5T_NATIVE_DOUBLE, memory, space, xfer, data.data())
                              : H5Dread(set, H5T_NATIVE_DOUBLE, memory, space, xfer, data.data());
  H5Pclose(xfer);
  H5Sclose(memory);
  H5Sclose(space);
  const herr_t closed = H5Dclose(set);
  file.check(status < 0 || closed < 0, "HDF5 " + std::string(write ? "write" : "read") + " of '" +
                                           name + "' failed in '" + file.path() +
                                           (write ? "' (disk full?)" : "'"));
}

void attribute(const File& file, const char* name, double* value, bool write) {
  if (write) {
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t attr = H5Acreate2(file.id(), name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
    const bool bad = attr < 0 || H5Awrite(attr, H5T_NATIVE_DOUBLE, value) < 0;
    if (attr >= 0) H5Aclose(attr);
    H5Sclose(space);
    file.check(bad, "cannot write attribute '" + std::string(name) + "' to '" + file.path() + "'");
    return;
  }
  file.check(H5Aexists(file.id(), name) <= 0,
             "attribute '" + std::string(name) + "' missing in '" + file.path() + "'");
  hid_t attr = H5Aopen(file.id(), name, H5P_DEFAULT);
  const bool bad = attr < 0 || H5Aread(attr, H5T_NATIVE_DOUBLE, value) < 0;
  if (attr >= 0) H5Aclose(attr);
  file.check(bad, "cannot read attribute '" + std::string(name) + "' of '" + file.path() + "'");
}

// The fields of a restart file, the three staggered velocities first.
std::array<std::pair<const char*, Field*>, 7> restart_fields(State& s) {
  return {{{"u_x", &s.u[0]},
           {"u_y", &s.u[1]},
           {"u_z", &s.u[2]},
           {"p", &s.p},
           {"f", &s.f},
           {"alpha_s", &s.alpha_s},
           {"nu_t", &s.nu_t}}};
}

std::vector<double> gather(const BlockGeometry& g, const Field& q, int face_axis = -1) {
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(g.block.count()));
  for_each(q, {0, 0, 0}, extent(g, face_axis),
           [&](int, int, int, std::ptrdiff_t c) { out.push_back(q[c]); });
  return out;
}

void scatter(const BlockGeometry& g, const std::vector<double>& in, Field& q, int face_axis = -1) {
  std::size_t m = 0;
  for_each(q, {0, 0, 0}, extent(g, face_axis),
           [&](int, int, int, std::ptrdiff_t c) { q[c] = in[m++]; });
}

}  // namespace

void write_fields(const std::string& path, Solver& solver) {
  const BlockGeometry& g = solver.geometry();
  State& s = solver.state();
  File file(path, solver.comm(), true);
  static const char* const kVelocity[3] = {"u", "v", "w"};
  for (int a = 0; a < 3; ++a) {
    std::vector<double> data;
    data.reserve(static_cast<std::size_t>(g.block.count()));
    const std::ptrdiff_t sa = s.u[a].stride(a);
    for_each(s.u[a], {0, 0, 0}, g.n, [&](int, int, int, std::ptrdiff_t c) {
      data.push_back(0.5 * (s.u[a][c] + s.u[a][c + sa]));
    });
    transfer(file, kVelocity[a], g, data, true);
  }
  const std::pair<const char*, Field*> scalars[4] = {
      {"p", &s.p}, {"f", &s.f}, {"alpha_s", &s.alpha_s}, {"nu_t", &s.nu_t}};
  for (const auto& [name, field] : scalars) {
    std::vector<double> data = gather(g, *field);
    transfer(file, name, g, data, true);
  }
  double time = s.time, step = static_cast<double>(s.step);
  attribute(file, "time", &time, true);
  attribute(file, "step", &step, true);
  // where the grid lies (it may cover only part of the particle box: fix movbed/fluid zrange)
  static const char* const kLower[3] = {"lower_x", "lower_y", "lower_z"};
  static const char* const kSpacing[3] = {"spacing_x", "spacing_y", "spacing_z"};
  for (int a = 0; a < 3; ++a) {
    double lower = g.grid.lower[a], spacing = g.grid.spacing[a];
    attribute(file, kLower[a], &lower, true);
    attribute(file, kSpacing[a], &spacing, true);
  }
  file.close();
}

void write_xdmf(const std::string& xdmf_path, const Grid& grid,
                const std::vector<std::pair<std::string, double>>& entries) {
  // NOTE: written under a temporary name and renamed, so the index is never left half written
  const std::string part = xdmf_path + ".part";
  std::ofstream out(part);
  if (!out) throw std::runtime_error("fluid: cannot write '" + part + "'");
  const int nx = grid.cells[0], ny = grid.cells[1], nz = grid.cells[2];
  out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      << "<Grid Name=\"fluid\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& [file, time] : entries) {
    out << "<Grid Name=\"t\" GridType=\"Uniform\">\n<Time Value=\"" << time << "\"/>\n"
        << "<Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << nz + 1 << ' ' << ny + 1 << ' '
        << nx + 1 << "\"/>\n<Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
        << "<DataItem Dimensions=\"3\" Format=\"XML\">" << grid.lower[2] << ' ' << grid.lower[1]
        << ' ' << grid.lower[0] << "</DataItem>\n<DataItem Dimensions=\"3\" Format=\"XML\">"
        << grid.spacing[2] << ' ' << grid.spacing[1] << ' ' << grid.spacing[0]
        << "</DataItem>\n</Geometry>\n";
    auto item = [&](const char* name) {
      out << "<DataItem Dimensions=\"" << nz << ' ' << ny << ' ' << nx
          << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << file << ":/" << name
          << "</DataItem>\n";
    };
    out << "<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Cell\">\n"
        << "<DataItem ItemType=\"Function\" Function=\"JOIN($0, $1, $2)\" Dimensions=\"" << nz
        << ' ' << ny << ' ' << nx << " 3\">\n";
    item("u");
    item("v");
    item("w");
    out << "</DataItem>\n</Attribute>\n";
    for (const char* name : {"p", "f", "alpha_s", "nu_t"}) {
      out << "<Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n";
      item(name);
      out << "</Attribute>\n";
    }
    out << "</Grid>\n";
  }
  out << "</Grid>\n</Domain>\n</Xdmf>\n";
  out.close();
  if (!out || std::rename(part.c_str(), xdmf_path.c_str()) != 0) {
    std::remove(part.c_str());
    throw std::runtime_error("fluid: cannot write '" + xdmf_path + "' (disk full?)");
  }
}

void write_restart(const std::string& path, Solver& solver) {
  const BlockGeometry& g = solver.geometry();
  State& s = solver.state();
  File file(path, solver.comm(), true);
  const auto fields = restart_fields(s);
  for (int q = 0; q < 7; ++q) {  // the velocities with the domain's last face (open faces)
    const int axis = q < 3 ? q : -1;
    std::vector<double> data = gather(g, *fields[q].second, axis);
    transfer(file, fields[q].first, g, data, true, axis);
  }
  double values[6] = {s.time,
                      static_cast<double>(s.step),
                      solver.previous_dt(),
                      static_cast<double>(g.grid.cells[0]),
                      static_cast<double>(g.grid.cells[1]),
                      static_cast<double>(g.grid.cells[2])};
  const char* names[6] = {"time", "step", "dt_previous", "nx", "ny", "nz"};
  for (int q = 0; q < 6; ++q) attribute(file, names[q], &values[q], true);
  file.close();
}

void read_restart(const std::string& path, Solver& solver) {
  const BlockGeometry& g = solver.geometry();
  State& s = solver.state();
  bool missing = true;
  if (std::FILE* probe = std::fopen(path.c_str(), "rb")) missing = false, std::fclose(probe);
  if (solver.comm().max(missing ? 1.0 : 0.0) > 0)  // the same verdict on every rank
    throw std::runtime_error("fluid: restart file '" + path + "' does not exist");
  File file(path, solver.comm(), false);
  double values[6] = {};
  const char* names[6] = {"time", "step", "dt_previous", "nx", "ny", "nz"};
  for (int q = 0; q < 6; ++q) attribute(file, names[q], &values[q], false);
  for (int a = 0; a < 3; ++a)
    if (static_cast<int>(values[3 + a]) != g.grid.cells[a])
      throw std::runtime_error("fluid: restart file '" + path + "' has a grid of " +
                               std::to_string(static_cast<int>(values[3])) + " x " +
                               std::to_string(static_cast<int>(values[4])) + " x " +
                               std::to_string(static_cast<int>(values[5])) + " cells, this run " +
                               std::to_string(g.grid.cells[0]) + " x " +
                               std::to_string(g.grid.cells[1]) + " x " +
                               std::to_string(g.grid.cells[2]));
  const auto fields = restart_fields(s);
  for (int q = 0; q < 7; ++q) {
    const int axis = q < 3 ? q : -1;
    const Index3 hi = extent(g, axis);
    std::vector<double> data(static_cast<std::size_t>(hi[0]) * hi[1] * hi[2]);
    transfer(file, fields[q].first, g, data, false, axis);
    scatter(g, data, *fields[q].second, axis);
  }
  // a damaged or foreign file: water fractions outside [0, 1] (NaN included)
  double worst = 0;
  for_each(s.f, {0, 0, 0}, g.n, [&](int, int, int, std::ptrdiff_t c) {
    const double f = s.f[c];
    if (!(f >= -1e-12 && f <= 1 + 1e-12))
      worst = std::max(worst, std::isnan(f) ? 1e300 : std::fabs(f));
  });
  file.check(worst > 0, "restart file '" + path + "' holds water fractions outside [0, 1] (up to " +
                            std::to_string(solver.comm().max(worst)) + "): the file is damaged");
  s.time = values[0];
  s.step = static_cast<std::int64_t>(values[1]);
  solver.set_previous_dt(values[2]);
}

}  // namespace movbed::fluid::io
