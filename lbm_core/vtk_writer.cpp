#include "vtk_writer.h"

#include <cstdint>
#include <fstream>
#include <sstream>

namespace lbfs {

namespace {

std::string extent_string(Int3 o, Int3 e)
{
  std::ostringstream s;
  s << o.x << ' ' << o.x + e.x << ' ' << o.y << ' ' << o.y + e.y << ' ' << o.z << ' ' << o.z + e.z;
  return s.str();
}

std::string base_name(const std::string &path)
{
  const auto p = path.find_last_of('/');
  return p == std::string::npos ? path : path.substr(p + 1);
}

struct Array {
  const char *name;
  const char *type;
  int ncomp;
  std::vector<unsigned char> bytes;
};

template <class T> void append(std::vector<unsigned char> &v, T x)
{
  const auto *p = reinterpret_cast<const unsigned char *>(&x);
  v.insert(v.end(), p, p + sizeof(T));
}

std::string geometry(const VtkUnits &u)
{
  std::ostringstream s;
  s.precision(17);
  s << "Origin=\"" << u.origin[0] << ' ' << u.origin[1] << ' ' << u.origin[2] << "\" Spacing=\""
    << u.spacing << ' ' << u.spacing << ' ' << u.spacing << '"';
  return s.str();
}

void write_block(const Fluid &fluid, const Block &b, const std::string &file, const VtkUnits &u)
{
  const Int3 e = b.extent(), o = b.offset();
  const double rho_gas = fluid.params().rho_gas;
  Array arrays[] = {{"fill", "Float64", 1, {}},     {"density", "Float64", 1, {}},
                    {"pressure", "Float64", 1, {}}, {"velocity", "Float64", 3, {}},
                    {"cell_type", "UInt8", 1, {}}};
  for (int z = 0; z < e.z; ++z)
    for (int y = 0; y < e.y; ++y)
      for (int x = 0; x < e.x; ++x) {
        const CellSample s = fluid.sample(b, b.index(x, y, z));
        const bool fl = is_fluid(s.type);
        append(arrays[0].bytes, s.fill);
        append(arrays[1].bytes, fl ? s.rho * u.density : 0.0);
        append(arrays[2].bytes, fl ? (s.rho - rho_gas) / 3.0 * u.pressure : 0.0);
        for (int d = 0; d < 3; ++d) append(arrays[3].bytes, s.u[d] * u.velocity);
        append(arrays[4].bytes, static_cast<std::uint8_t>(s.type));
      }
  std::ofstream out(file, std::ios::binary);
  if (!out) throw Error("lbfs::write_vti: cannot open '" + file + "' for writing");
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <ImageData WholeExtent=\"" << extent_string(o, e)
      << "\" " << geometry(u) << ">\n"
      << "    <Piece Extent=\"" << extent_string(o, e) << "\">\n"
      << "      <CellData Scalars=\"fill\" Vectors=\"velocity\">\n";
  std::uint64_t offset = 0;
  for (const Array &a : arrays) {
    out << "        <DataArray type=\"" << a.type << "\" Name=\"" << a.name
        << "\" NumberOfComponents=\"" << a.ncomp << "\" format=\"appended\" offset=\"" << offset
        << "\"/>\n";
    offset += sizeof(std::uint64_t) + a.bytes.size();
  }
  out << "      </CellData>\n    </Piece>\n  </ImageData>\n  <AppendedData encoding=\"raw\">\n   _";
  for (const Array &a : arrays) {
    const std::uint64_t n = a.bytes.size();
    out.write(reinterpret_cast<const char *>(&n), sizeof(n));
    out.write(reinterpret_cast<const char *>(a.bytes.data()), static_cast<std::streamsize>(n));
  }
  out << "\n  </AppendedData>\n</VTKFile>\n";
  if (!out) throw Error("lbfs::write_vti: write to '" + file + "' failed");
}

}    // namespace

std::vector<std::string> write_vti(Fluid &fluid, const std::string &basename, const VtkUnits &units)
{
  const std::vector<std::array<Int3, 2>> boxes = fluid.halo().all_boxes();
  std::vector<std::string> written;
  auto piece_name = [&](std::size_t k) { return basename + "_b" + std::to_string(k) + ".vti"; };
  for (const Block &b : fluid.blocks()) {
    std::size_t k = 0;
    while (k < boxes.size() && !(boxes[k][0] == b.offset())) ++k;
    if (k == boxes.size()) throw Error("lbfs::write_vti: block not listed by the halo exchange");
    write_block(fluid, b, piece_name(k), units);
    written.push_back(piece_name(k));
  }
  if (boxes.size() > 1 && fluid.halo().rank() == 0) {
    const std::string file = basename + ".pvti";
    std::ofstream out(file);
    if (!out) throw Error("lbfs::write_vti: cannot open '" + file + "' for writing");
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"PImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        << "  <PImageData WholeExtent=\"" << extent_string({0, 0, 0}, fluid.domain().size)
        << "\" GhostLevel=\"0\" " << geometry(units) << ">\n"
        << "    <PCellData Scalars=\"fill\" Vectors=\"velocity\">\n"
        << "      <PDataArray type=\"Float64\" Name=\"fill\" NumberOfComponents=\"1\"/>\n"
        << "      <PDataArray type=\"Float64\" Name=\"density\" NumberOfComponents=\"1\"/>\n"
        << "      <PDataArray type=\"Float64\" Name=\"pressure\" NumberOfComponents=\"1\"/>\n"
        << "      <PDataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"/>\n"
        << "      <PDataArray type=\"UInt8\" Name=\"cell_type\" NumberOfComponents=\"1\"/>\n"
        << "    </PCellData>\n";
    for (std::size_t k = 0; k < boxes.size(); ++k)
      out << "    <Piece Extent=\"" << extent_string(boxes[k][0], boxes[k][1]) << "\" Source=\""
          << base_name(piece_name(k)) << "\"/>\n";
    out << "  </PImageData>\n</VTKFile>\n";
    if (!out) throw Error("lbfs::write_vti: write to '" + file + "' failed");
    written.push_back(file);
  }
  return written;
}

}    // namespace lbfs
