#include "coupling/io/trajectory_writer.hpp"

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "coupling/io/checkpoint.hpp"
#include "coupling/io/hdf5_io.hpp"
#include "coupling/io/version.hpp"

namespace gouge::io {

namespace {

/// An extensible dataset of shape (frames, inner...) of doubles or int64.
H5Handle create_series(hid_t group, const char* name, hid_t type, const std::vector<hsize_t>& inner) {
  std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk{16};
  for (hsize_t d : inner) {
    dims.push_back(d);
    max.push_back(d);
    chunk.push_back(d);
  }
  H5Handle space(check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max.data()), "H5Screate_simple"));
  H5Handle plist(check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate"));
  check(H5Pset_chunk(plist, static_cast<int>(chunk.size()), chunk.data()), "H5Pset_chunk");
  return H5Handle(check(H5Dcreate2(group, name, type, space, H5P_DEFAULT, plist, H5P_DEFAULT), name));
}

void append_row(hid_t set, const void* row, hid_t memtype, const std::vector<hsize_t>& inner, hsize_t frame) {
  std::vector<hsize_t> size{frame + 1}, start{frame}, count{1};
  for (hsize_t d : inner) {
    size.push_back(d);
    start.push_back(0);
    count.push_back(d);
  }
  check(H5Dset_extent(set, size.data()), "H5Dset_extent");
  H5Handle file_space(check(H5Dget_space(set), "H5Dget_space"));
  check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
        "H5Sselect_hyperslab");
  H5Handle mem_space(
      check(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), "H5Screate_simple"));
  check(H5Dwrite(set, memtype, mem_space, file_space, H5P_DEFAULT, row), "H5Dwrite");
  check(H5Dflush(set), "H5Dflush");
}

void string_array_attribute(hid_t object, const char* name, const std::vector<std::string>& values) {
  H5Handle type(check(H5Tcopy(H5T_C_S1), "H5Tcopy"));
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size() + 1);
  H5Tset_size(type, width);
  std::string flat(values.size() * width, '\0');
  for (std::size_t k = 0; k < values.size(); ++k) flat.replace(k * width, values[k].size(), values[k]);
  const hsize_t dims[1] = {values.size()};
  H5Handle space(check(H5Screate_simple(1, dims, nullptr), "H5Screate_simple"));
  H5Handle attr(check(H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT), name));
  check(H5Awrite(attr, type, flat.data()), "H5Awrite");
}

}  // namespace

struct TrajectoryWriter::Impl {
  std::string path, xdmf_path;
  H5Handle file;
  H5Handle position, position_step, position_time, velocity, velocity_step, velocity_time, omega, omega_step,
      omega_time, edges, edges_step, edges_time;
  hsize_t particles = 0;
  std::uint64_t frames = 0;
  std::vector<double> times;

  void write_xdmf() const {
    std::ostringstream x;
    const std::string h5 = std::filesystem::path(path).filename().string();
    x << "<?xml version=\"1.0\"?>\n<Xdmf Version=\"3.0\">\n<Domain>\n<Grid Name=\"grains\" GridType=\"Collection\" "
         "CollectionType=\"Temporal\">\n";
    for (std::uint64_t f = 0; f < frames; ++f) {
      x << "<Grid Name=\"frame" << f << "\"><Time Value=\"" << times[f] << "\"/>\n"
        << "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << particles << "\"/>\n"
        << "<Geometry GeometryType=\"XYZ\"><DataItem ItemType=\"HyperSlab\" Dimensions=\"" << particles << " 3\">"
        << "<DataItem Dimensions=\"3 3\" Format=\"XML\">" << f << " 0 0 1 1 1 1 " << particles << " 3</DataItem>"
        << "<DataItem Dimensions=\"" << frames << " " << particles << " 3\" Format=\"HDF\">" << h5
        << ":/particles/all/position/value</DataItem></DataItem></Geometry>\n"
        << "<Attribute Name=\"radius\" Center=\"Node\"><DataItem Dimensions=\"" << particles << "\" Format=\"HDF\">"
        << h5 << ":/particles/all/radius</DataItem></Attribute>\n"
        << "<Attribute Name=\"velocity\" Center=\"Node\" AttributeType=\"Vector\"><DataItem ItemType=\"HyperSlab\" "
           "Dimensions=\""
        << particles << " 3\"><DataItem Dimensions=\"3 3\" Format=\"XML\">" << f << " 0 0 1 1 1 1 " << particles
        << " 3</DataItem><DataItem Dimensions=\"" << frames << " " << particles << " 3\" Format=\"HDF\">" << h5
        << ":/particles/all/velocity/value</DataItem></DataItem></Attribute>\n</Grid>\n";
    }
    x << "</Grid>\n</Domain>\n</Xdmf>\n";
    write_file_atomically(xdmf_path, x.str());
  }
};

TrajectoryWriter::TrajectoryWriter(const std::string& path, const dem::ShearRun& run, std::uint64_t keep_frames)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.xdmf_path = std::filesystem::path(path).replace_extension(".xdmf").string();
  m.particles = run.system.grains.size();
  const hsize_t n = m.particles;
  quiet_hdf5_errors();
  H5Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate"));
  check(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "H5Pset_libver_bounds");
  check(H5Pset_file_locking(fapl, false, true), "H5Pset_file_locking");
  const bool reopen = keep_frames > 0 && std::filesystem::exists(path);
  if (reopen) {
    m.file = H5Handle(check(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl), "H5Fopen(" + path + ")"));
    auto open = [&](const char* name) { return H5Handle(check(H5Dopen2(m.file, name, H5P_DEFAULT), name)); };
    m.position = open("/particles/all/position/value");
    m.position_step = open("/particles/all/position/step");
    m.position_time = open("/particles/all/position/time");
    m.velocity = open("/particles/all/velocity/value");
    m.velocity_step = open("/particles/all/velocity/step");
    m.velocity_time = open("/particles/all/velocity/time");
    m.omega = open("/particles/all/angular_velocity/value");
    m.omega_step = open("/particles/all/angular_velocity/step");
    m.omega_time = open("/particles/all/angular_velocity/time");
    m.edges = open("/particles/all/box/edges/value");
    m.edges_step = open("/particles/all/box/edges/step");
    m.edges_time = open("/particles/all/box/edges/time");
    // Cut frames written after the checkpoint.
    std::vector<double> times = read_dataset(m.file, "/particles/all/position/time");
    m.frames = std::min<std::uint64_t>(keep_frames, times.size());
    m.times.assign(times.begin(), times.begin() + static_cast<long>(m.frames));
    const hsize_t vec[3] = {m.frames, n, 3}, scal[2] = {m.frames, n}, one[1] = {m.frames}, box[3] = {m.frames, 3, 3};
    for (hid_t set : {m.position.get(), m.velocity.get()}) check(H5Dset_extent(set, vec), "H5Dset_extent");
    check(H5Dset_extent(m.omega, scal), "H5Dset_extent");
    check(H5Dset_extent(m.edges, box), "H5Dset_extent");
    for (hid_t set : {m.position_step.get(), m.position_time.get(), m.velocity_step.get(), m.velocity_time.get(),
                      m.omega_step.get(), m.omega_time.get(), m.edges_step.get(), m.edges_time.get()})
      check(H5Dset_extent(set, one), "H5Dset_extent");
  } else {
    m.file = H5Handle(check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), "H5Fcreate(" + path + ")"));
    H5Handle h5md = create_group(m.file, "h5md");
    {
      const int v[2] = {1, 1};
      const hsize_t d[1] = {2};
      H5Handle space(check(H5Screate_simple(1, d, nullptr), "H5Screate_simple"));
      H5Handle attr(check(H5Acreate2(h5md, "version", H5T_STD_I32LE, space, H5P_DEFAULT, H5P_DEFAULT), "version"));
      check(H5Awrite(attr, H5T_NATIVE_INT, v), "H5Awrite");
      H5Handle author = create_group(h5md, "author");
      write_attribute(author, "name", std::string("gouge"));
      H5Handle creator = create_group(h5md, "creator");
      write_attribute(creator, "name", std::string("gouge"));
      write_attribute(creator, "version", version());
    }
    H5Handle particles = create_group(m.file, "particles");
    H5Handle all = create_group(particles, "all");
    {
      H5Handle box = create_group(all, "box");
      // The 2D layer as a z = 0 slab of a 3D box, one grain diameter deep: H5MD's clients
      // (MDAnalysis' reader among them) take three-dimensional boxes only.
      const int dim = 3;
      H5Handle s(check(H5Screate(H5S_SCALAR), "H5Screate"));
      H5Handle a(check(H5Acreate2(box, "dimension", H5T_STD_I32LE, s, H5P_DEFAULT, H5P_DEFAULT), "dimension"));
      check(H5Awrite(a, H5T_NATIVE_INT, &dim), "H5Awrite");
      string_array_attribute(box, "boundary", {"periodic", "none", "none"});
      // Edges, a time-dependent element of 3 x 3 box matrices (as MDAnalysis reads them):
      // diag(L, the layer's thickness at the frame (y is not periodic), 1 d in z).
      H5Handle edges = create_group(box, "edges");
      m.edges = create_series(edges, "value", H5T_IEEE_F64LE, {3, 3});
      m.edges_step = create_series(edges, "step", H5T_STD_I64LE, {});
      m.edges_time = create_series(edges, "time", H5T_IEEE_F64LE, {});
    }
    // Rows in grain-id order (the engine re-sorts free grains in space now and then).
    std::vector<double> radius(n);
    for (hsize_t i = 0; i < n; ++i) radius[run.system.grains.id[i]] = run.system.grains.radius[i];
    write_dataset(all, "radius", radius);
    std::vector<double> species(n);
    for (hsize_t i = 0; i < n; ++i)
      species[i] = run.system.grains.is_wall(i) ? (i < run.system.grains.top_begin() ? 1 : 2) : 0;
    write_dataset(all, "species", species);  // 0 free, 1 bottom wall, 2 top wall
    auto element = [&](const char* name, const std::vector<hsize_t>& inner, H5Handle& value, H5Handle& step,
                       H5Handle& time) {
      H5Handle g = create_group(all, name);
      value = create_series(g, "value", H5T_IEEE_F64LE, inner);
      step = create_series(g, "step", H5T_STD_I64LE, {});
      time = create_series(g, "time", H5T_IEEE_F64LE, {});
    };
    element("position", {n, 3}, m.position, m.position_step, m.position_time);
    element("velocity", {n, 3}, m.velocity, m.velocity_step, m.velocity_time);
    element("angular_velocity", {n}, m.omega, m.omega_step, m.omega_time);
  }
  check(H5Fstart_swmr_write(m.file), "H5Fstart_swmr_write");
}

TrajectoryWriter::~TrajectoryWriter() = default;

std::uint64_t TrajectoryWriter::frames() const { return impl_->frames; }

void TrajectoryWriter::append(const dem::ShearRun& run) {
  try {
    append_frame(run);
  } catch (const std::runtime_error& e) {
    // The frames are appended in place: name the file (the checkpoint holds how many frames
    // count; a resume cuts the rest). The XDMF index is written atomically and names itself.
    if (std::string(e.what()).find(": cannot be written") != std::string::npos) throw;
    throw std::runtime_error(impl_->path + ": cannot be written (" + e.what() + "; disk full?)");
  }
}

void TrajectoryWriter::append_frame(const dem::ShearRun& run) {
  Impl& m = *impl_;
  const auto& g = run.system.grains;
  const hsize_t n = m.particles;
  std::vector<double> xyz(3 * n, 0.0), v(3 * n, 0.0), omega(n);  // z = 0
  for (hsize_t i = 0; i < n; ++i) {                              // row = grain id
    const hsize_t row = g.id[i];
    xyz[3 * row] = g.x[i];
    xyz[3 * row + 1] = g.y[i];
    v[3 * row] = g.vx[i];
    v[3 * row + 1] = g.vy[i];
    omega[row] = g.omega[i];
  }
  const long long step = static_cast<long long>(run.system.step);
  const double time = run.system.time;
  append_row(m.position, xyz.data(), H5T_NATIVE_DOUBLE, {n, 3}, m.frames);
  append_row(m.velocity, v.data(), H5T_NATIVE_DOUBLE, {n, 3}, m.frames);
  append_row(m.omega, omega.data(), H5T_NATIVE_DOUBLE, {n}, m.frames);
  for (hid_t set : {m.position_step.get(), m.velocity_step.get(), m.omega_step.get()})
    append_row(set, &step, H5T_NATIVE_LLONG, {}, m.frames);
  for (hid_t set : {m.position_time.get(), m.velocity_time.get(), m.omega_time.get()})
    append_row(set, &time, H5T_NATIVE_DOUBLE, {}, m.frames);
  const double box[9] = {run.system.box.length, 0, 0, 0, run.system.thickness(), 0, 0, 0, 1.0};
  append_row(m.edges, box, H5T_NATIVE_DOUBLE, {3, 3}, m.frames);
  append_row(m.edges_step, &step, H5T_NATIVE_LLONG, {}, m.frames);
  append_row(m.edges_time, &time, H5T_NATIVE_DOUBLE, {}, m.frames);
  ++m.frames;
  m.times.push_back(time);
  check(H5Fflush(m.file, H5F_SCOPE_GLOBAL), "H5Fflush");
  m.write_xdmf();
}

}  // namespace gouge::io
