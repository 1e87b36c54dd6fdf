#include "cagebench/mesh/point_cloud.hpp"

#include "cagebench/base/error.hpp"
#include "cagebench/base/input_file.hpp"
#include "cagebench/base/number_range.hpp"
#include "cagebench/base/printable.hpp"
#include "cagebench/geometry/surface_queries.hpp"
#include "cagebench/mesh/check.hpp"
#include "cagebench/mesh/child_process.hpp"
#include "cagebench/mesh/io.hpp"
#include "cagebench/mesh/wrap.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Poisson_implicit_surface_3.h>
#include <CGAL/Poisson_reconstruction_function.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/jet_smooth_point_set.h>
#include <CGAL/make_surface_mesh.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/property_map.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <unordered_map>
#include <utility>

namespace cagebench {
namespace {

// ---------------------------------------------------------------------------------------------
// Messages

// ---------------------------------------------------------------------------------------------
// Reading

constexpr std::size_t kMaxLineBytes = 1 << 16;

// The memory one point takes once read: its position and, when the file has them, its normal.
constexpr std::uint64_t kPointMemory = 2 * sizeof(Vec3);

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  return ext;
}

// Reads a file line by line (a line ends at '\n', a trailing '\r' is dropped), each line at most
// kMaxLineBytes long, and gives the byte offset where the next line starts (for a binary body
// after a text header).
class LineReader {
 public:
  LineReader(std::istream& in, std::string name) : in_(in), name_(std::move(name)) {}

  // The next line; false at the end of the file.
  bool next(std::string& line) {
    line.clear();
    std::streambuf* buf = in_.rdbuf();
    bool any = false;
    for (int c = buf->sbumpc(); c != std::char_traits<char>::eof(); c = buf->sbumpc()) {
      any = true;
      ++offset_;
      if (c == '\n') break;
      if (line.size() == kMaxLineBytes)
        throw InputError(name_ + ":" + std::to_string(number_ + 1) + ": line longer than " +
                         std::to_string(kMaxLineBytes) + " bytes");
      line.push_back(static_cast<char>(c));
    }
    if (!any) return false;
    ++number_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }

  std::size_t number() const { return number_; }    // of the line last read (1-based)
  std::uint64_t offset() const { return offset_; }  // bytes consumed so far
  std::string where() const { return name_ + ":" + std::to_string(number_); }

 private:
  std::istream& in_;
  std::string name_;
  std::size_t number_ = 0;
  std::uint64_t offset_ = 0;
};

// The whitespace- or comma-separated tokens of a line.
std::vector<std::string> tokens_of(const std::string& line) {
  std::vector<std::string> out;
  std::string current;
  for (const char c : line) {
    if (c == ' ' || c == '\t' || c == ',' || c == '\v' || c == '\f' || c == '\r') {
      if (!current.empty()) out.push_back(std::move(current));
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  if (!current.empty()) out.push_back(std::move(current));
  return out;
}

// Parses a decimal number token completely ("nan" and "inf" parse too; callers reject them).
bool parse_number(const std::string& token, double& value) {
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return !token.empty() && end != token.c_str() && *end == '\0';
}

bool parse_count(const std::string& token, std::uint64_t& value) {
  if (token.empty() || token.find_first_not_of("0123456789") != std::string::npos) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtoull(token.c_str(), &end, 10);
  return *end == '\0' && errno != ERANGE;
}

// A number read from a text line: a number, finite and at most kMaxCoordinate in magnitude, or an
// InputError at `where`.
double text_coordinate(const std::string& token, const std::string& where) {
  double value = 0;
  if (!parse_number(token, value))
    throw InputError(where + ": '" + printable_text(token, 40) + "' is not a number");
  if (!std::isfinite(value))
    throw InputError(where + ": '" + printable_text(token, 40) +
                     "' is a NaN or infinite coordinate");
  if (std::abs(value) > kMaxCoordinate)
    throw InputError(where + ": '" + printable_text(token, 40) + "' is beyond the " +
                     number_text(kMaxCoordinate) +
                     " this program computes with (areas and volumes would overflow): rescale "
                     "the object");
  return value;
}

// Refuses `count` declared items, each needing at least `file_bytes_each` bytes of the
// `file_bytes` the file has left (the last item may lack its separator) and, when `stored`,
// kPointMemory once read.
void check_declared_points(const std::string& name, const std::string& what, std::uint64_t count,
                           std::uint64_t file_bytes_each, std::uint64_t file_bytes,
                           bool stored = true) {
  if (file_bytes_each > 0 && count > (file_bytes + 1) / file_bytes_each)
    throw InputError(name + ": header declares " + std::to_string(count) + " " + what +
                     "; the file's remaining " + std::to_string(file_bytes) +
                     " bytes hold at most " + std::to_string((file_bytes + 1) / file_bytes_each));
  const std::uint64_t limit = max_reader_memory();
  if (stored && count > limit / kPointMemory)
    throw InputError(name + ": header declares " + std::to_string(count) + " " + what +
                     ", more than the " + std::to_string(limit / kPointMemory) +
                     " that fit in CAGEBENCH_MAX_MEMORY=" + std::to_string(limit) + " bytes");
}

void check_point_finite(const std::string& name, const std::string& what, std::uint64_t index,
                        const Vec3& p) {
  check_coordinates(p, name, what + " " + std::to_string(index));
}

// .xyz / .pts: one point per line.
PointCloud read_xyz(const std::string& path, const std::string& name, bool pts) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(name + ": cannot open file");
  LineReader lines(in, name);
  PointCloud cloud;
  const std::uint64_t max_points = max_reader_memory() / kPointMemory;
  std::size_t columns = 0;  // of the first point line
  std::size_t first_point_line = 0;
  std::string line;
  while (lines.next(line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    const std::vector<std::string> tok = tokens_of(line);
    if (tok.empty()) continue;
    std::uint64_t count = 0;
    if (cloud.points.empty() && columns == 0 && tok.size() == 1 && parse_count(tok[0], count)) {
      columns = 1;  // a leading point count: skipped (it only announces the lines that follow)
      continue;
    }
    if (columns <= 1) {
      columns = tok.size();
      first_point_line = lines.number();
      // x y z, x y z nx ny nz; a .pts may add intensity (4) or intensity and colour (7).
      const bool known = columns == 3 || columns == 6 || (pts && (columns == 4 || columns == 7));
      if (!known)
        throw InputError(lines.where() + ": expected 'x y z' or 'x y z nx ny nz', found " +
                         std::to_string(columns) + " values");
    } else if (tok.size() != columns) {
      throw InputError(lines.where() + ": " + std::to_string(tok.size()) + " values, but line " +
                       std::to_string(first_point_line) + " has " + std::to_string(columns));
    }
    if (cloud.points.size() == max_points)
      throw InputError(name + ": more than " + std::to_string(max_points) +
                       " points, the most that fit in CAGEBENCH_MAX_MEMORY=" +
                       std::to_string(max_reader_memory()) + " bytes");
    double v[6] = {};
    const std::size_t numbers = columns == 6 ? 6 : 3;
    for (std::size_t k = 0; k < numbers; ++k) v[k] = text_coordinate(tok[k], lines.where());
    for (std::size_t k = numbers; k < tok.size(); ++k) {
      double ignored = 0;
      if (!parse_number(tok[k], ignored))
        throw InputError(lines.where() + ": '" + printable_text(tok[k], 40) + "' is not a number");
    }
    cloud.points.emplace_back(v[0], v[1], v[2]);
    if (numbers == 6) cloud.normals.emplace_back(v[3], v[4], v[5]);
  }
  if (cloud.points.empty()) throw InputError(name + ": no points");
  return cloud;
}

// A PLY or PCD scalar type.
struct Scalar {
  enum Kind { kSigned, kUnsigned, kFloat } kind = kFloat;
  std::uint64_t size = 0;  // bytes; 0: unknown type
};

Scalar ply_scalar(const std::string& type) {
  static const std::map<std::string, Scalar> types = {
      {"char", {Scalar::kSigned, 1}},     {"int8", {Scalar::kSigned, 1}},
      {"uchar", {Scalar::kUnsigned, 1}},  {"uint8", {Scalar::kUnsigned, 1}},
      {"short", {Scalar::kSigned, 2}},    {"int16", {Scalar::kSigned, 2}},
      {"ushort", {Scalar::kUnsigned, 2}}, {"uint16", {Scalar::kUnsigned, 2}},
      {"int", {Scalar::kSigned, 4}},      {"int32", {Scalar::kSigned, 4}},
      {"uint", {Scalar::kUnsigned, 4}},   {"uint32", {Scalar::kUnsigned, 4}},
      {"float", {Scalar::kFloat, 4}},     {"float32", {Scalar::kFloat, 4}},
      {"double", {Scalar::kFloat, 8}},    {"float64", {Scalar::kFloat, 8}}};
  const auto it = types.find(type);
  return it == types.end() ? Scalar{} : it->second;
}

// A binary value of type `s` at `bytes`, stored little- or big-endian.
double decode(const unsigned char* bytes, const Scalar& s, bool big_endian) {
  std::uint64_t bits = 0;
  for (std::uint64_t k = 0; k < s.size; ++k) {
    const unsigned char byte = big_endian ? bytes[k] : bytes[s.size - 1 - k];
    bits = (bits << 8) | byte;
  }
  if (s.kind == Scalar::kFloat) {
    if (s.size == 4) {
      const auto narrow = static_cast<std::uint32_t>(bits);
      float f = 0;
      std::memcpy(&f, &narrow, 4);
      return f;
    }
    double d = 0;
    std::memcpy(&d, &bits, 8);
    return d;
  }
  if (s.kind == Scalar::kSigned && s.size < 8 && (bits >> (8 * s.size - 1)) != 0)
    return static_cast<double>(static_cast<std::int64_t>(bits) -
                               (static_cast<std::int64_t>(1) << (8 * s.size)));
  if (s.kind == Scalar::kSigned) return static_cast<double>(static_cast<std::int64_t>(bits));
  return static_cast<double>(bits);
}

struct PlyProperty {
  bool is_list = false;
  Scalar count_type;  // lists only
  Scalar type;
  std::string name;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

std::uintmax_t file_size_of(const std::string& path, const std::string& name) {
  const std::uintmax_t size = regular_file_size(path, name);
  if (size == 0) throw InputError(name + ": empty file");
  return size;
}

struct PlyHeader {
  std::string format;  // ascii, binary_little_endian, binary_big_endian
  std::vector<PlyElement> elements;
};

// Reads a PLY header up to end_header. Throws InputError for a file that is not PLY or has a
// malformed header.
PlyHeader read_ply_header(LineReader& lines, const std::string& name) {
  std::string line;
  if (!lines.next(line) || line != "ply")
    throw InputError(name + ": not a PLY file (first line '" + printable_text(line, 40) +
                     "', not 'ply')");
  PlyHeader header;
  while (lines.next(line)) {
    const std::vector<std::string> tok = tokens_of(line);
    if (tok.empty()) continue;
    const std::string& keyword = tok[0];
    if (keyword == "end_header") return header;
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      if (tok.size() < 2) throw InputError(lines.where() + ": format line without a format");
      header.format = tok[1];
      if (header.format != "ascii" && header.format != "binary_little_endian" &&
          header.format != "binary_big_endian")
        throw InputError(lines.where() + ": unknown PLY format '" +
                         printable_text(header.format, 40) + "'");
    } else if (keyword == "element") {
      PlyElement element;
      if (tok.size() != 3 || !parse_count(tok[2], element.count))
        throw InputError(lines.where() + ": malformed element line '" + printable_text(line, 40) +
                         "'");
      element.name = tok[1];
      header.elements.push_back(element);
    } else if (keyword == "property") {
      if (header.elements.empty())
        throw InputError(lines.where() + ": property before any element");
      PlyProperty property;
      std::size_t next = 1;
      if (tok.size() > 1 && tok[1] == "list") {
        property.is_list = true;
        if (tok.size() != 5)
          throw InputError(lines.where() + ": malformed list property '" +
                           printable_text(line, 40) + "'");
        property.count_type = ply_scalar(tok[2]);
        if (property.count_type.size == 0 || property.count_type.kind == Scalar::kFloat)
          throw InputError(lines.where() + ": bad list count type '" + printable_text(tok[2], 40) +
                           "'");
        next = 3;
      } else if (tok.size() != 3) {
        throw InputError(lines.where() + ": malformed property line '" + printable_text(line, 40) +
                         "'");
      }
      property.type = ply_scalar(tok[next]);
      if (property.type.size == 0)
        throw InputError(lines.where() + ": unknown property type '" +
                         printable_text(tok[next], 40) + "'");
      property.name = tok[next + 1];
      header.elements.back().properties.push_back(property);
    } else {
      throw InputError(lines.where() + ": unknown PLY header line '" + printable_text(line, 40) +
                       "'");
    }
  }
  throw InputError(name + ": PLY header has no end_header");
}

// Where x, y, z and the optional nx, ny, nz sit among the vertex properties (-1: absent).
struct VertexLayout {
  int coordinate[3] = {-1, -1, -1};
  int normal[3] = {-1, -1, -1};
  bool has_normals() const { return normal[0] >= 0; }
};

VertexLayout vertex_layout(const std::vector<std::string>& names, const std::string& name,
                           const char* const normal_names[3]) {
  VertexLayout layout;
  static const char* const xyz[3] = {"x", "y", "z"};
  for (std::size_t i = 0; i < names.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      if (names[i] == xyz[k]) layout.coordinate[k] = static_cast<int>(i);
      if (names[i] == normal_names[k]) layout.normal[k] = static_cast<int>(i);
    }
  for (int k = 0; k < 3; ++k)
    if (layout.coordinate[k] < 0)
      throw InputError(name + ": the points have no '" + xyz[k] + "' coordinate");
  const int normals = (layout.normal[0] >= 0) + (layout.normal[1] >= 0) + (layout.normal[2] >= 0);
  if (normals != 0 && normals != 3)
    throw InputError(name + ": the points have " + std::to_string(normals) +
                     " of the 3 normal components " + normal_names[0] + " " + normal_names[1] +
                     " " + normal_names[2]);
  return layout;
}

PointCloud read_ply_points(const std::string& path, const std::string& name, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(name + ": cannot open file");
  LineReader lines(in, name);
  const PlyHeader header = read_ply_header(lines, name);
  if (header.format.empty()) throw InputError(name + ": PLY header has no format line");
  const bool ascii = header.format == "ascii";
  const bool big_endian = header.format == "binary_big_endian";
  std::size_t vertex_element = header.elements.size();
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const PlyElement& element = header.elements[e];
    if (element.name == "vertex" && vertex_element == header.elements.size()) vertex_element = e;
    if (element.name == "face" && element.count > 0)
      throw InputError(name + ": declares " + std::to_string(element.count) +
                       " faces: a mesh, not a point cloud");
  }
  if (vertex_element == header.elements.size())
    throw InputError(name + ": PLY header declares no vertex element");
  const PlyElement& vertex = header.elements[vertex_element];
  if (vertex.count == 0) throw InputError(name + ": no points (0 vertices)");
  std::vector<std::string> names;
  for (const PlyProperty& p : vertex.properties) names.push_back(p.name);
  static const char* const normal_names[3] = {"nx", "ny", "nz"};
  const VertexLayout layout = vertex_layout(names, name, normal_names);
  for (int k = 0; k < 3; ++k)
    if (vertex.properties[layout.coordinate[k]].is_list)
      throw InputError(name + ": vertex coordinate '" + names[layout.coordinate[k]] +
                       "' is a list");

  const std::uint64_t body = size - std::min<std::uint64_t>(size, lines.offset());
  std::uint64_t used = 0;  // bytes of the body read so far (binary)
  std::vector<unsigned char> buffer;
  PointCloud cloud;
  for (std::size_t e = 0; e <= vertex_element; ++e) {
    const PlyElement& element = header.elements[e];
    if (element.properties.empty()) continue;  // nothing stored
    const bool is_vertex = e == vertex_element;
    std::uint64_t min_bytes = 0;
    for (const PlyProperty& p : element.properties)
      min_bytes += ascii ? 2 : (p.is_list ? p.count_type.size : p.type.size);
    check_declared_points(name, "'" + printable_text(element.name, 40) + "' elements",
                          element.count, min_bytes, ascii ? body : body - used, is_vertex);
    if (is_vertex) {
      cloud.points.reserve(element.count);
      if (layout.has_normals()) cloud.normals.reserve(element.count);
    }
    std::vector<double> values(element.properties.size());
    std::string line;
    for (std::uint64_t i = 0; i < element.count; ++i) {
      auto where = [&] {
        return name + ": " + printable_text(element.name, 40) + " " + std::to_string(i);
      };
      if (ascii) {
        if (!lines.next(line))
          throw InputError(where() + ": file ends (" + std::to_string(i) + " of " +
                           std::to_string(element.count) + " read)");
        const std::vector<std::string> tok = tokens_of(line);
        std::size_t t = 0;
        for (std::size_t k = 0; k < element.properties.size(); ++k) {
          const PlyProperty& p = element.properties[k];
          std::uint64_t n = 1;
          if (p.is_list) {
            if (t >= tok.size() || !parse_count(tok[t], n))
              throw InputError(lines.where() + ": bad list count for '" +
                               printable_text(p.name, 40) + "'");
            ++t;
          }
          if (n > tok.size() - t)
            throw InputError(lines.where() + ": expected more values ('" +
                             printable_text(line, 40) + "')");
          if (!p.is_list && is_vertex) {
            const bool kept = static_cast<int>(k) == layout.coordinate[0] ||
                              static_cast<int>(k) == layout.coordinate[1] ||
                              static_cast<int>(k) == layout.coordinate[2] ||
                              (layout.has_normals() && (static_cast<int>(k) == layout.normal[0] ||
                                                        static_cast<int>(k) == layout.normal[1] ||
                                                        static_cast<int>(k) == layout.normal[2]));
            if (kept) {
              values[k] = text_coordinate(tok[t], lines.where());
            } else if (!parse_number(tok[t], values[k])) {
              throw InputError(lines.where() + ": '" + printable_text(tok[t], 40) +
                               "' is not a number");
            }
          }
          t += n;
        }
        if (t != tok.size())
          throw InputError(lines.where() + ": " + std::to_string(tok.size()) +
                           " values, expected " + std::to_string(t));
      } else {
        for (std::size_t k = 0; k < element.properties.size(); ++k) {
          const PlyProperty& p = element.properties[k];
          std::uint64_t n = 1;
          unsigned char bytes[8] = {};
          if (p.is_list) {
            if (body - used < p.count_type.size ||
                !in.read(reinterpret_cast<char*>(bytes), p.count_type.size))
              throw InputError(where() + ": file ends inside it");
            used += p.count_type.size;
            const double count = decode(bytes, p.count_type, big_endian);
            if (count < 0) throw InputError(where() + ": negative list count");
            n = static_cast<std::uint64_t>(count);
          }
          if (n > (body - used) / p.type.size) throw InputError(where() + ": file ends inside it");
          if (p.is_list) {
            in.ignore(static_cast<std::streamsize>(n * p.type.size));
          } else if (!in.read(reinterpret_cast<char*>(bytes), p.type.size)) {
            throw InputError(where() + ": file ends inside it");
          } else {
            values[k] = decode(bytes, p.type, big_endian);
          }
          used += n * p.type.size;
        }
      }
      if (!is_vertex) continue;
      const Vec3 point(values[layout.coordinate[0]], values[layout.coordinate[1]],
                       values[layout.coordinate[2]]);
      check_point_finite(name, "vertex", i, point);
      cloud.points.push_back(point);
      if (layout.has_normals()) {
        const Vec3 normal(values[layout.normal[0]], values[layout.normal[1]],
                          values[layout.normal[2]]);
        if (!normal.allFinite())
          throw InputError(name + ": the normal of vertex " + std::to_string(i) +
                           " has a NaN or infinite component");
        cloud.normals.push_back(normal);
      }
    }
  }
  return cloud;
}

// .pcd (Point Cloud Library): a text header, then ASCII or binary points.
PointCloud read_pcd(const std::string& path, const std::string& name, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(name + ": cannot open file");
  LineReader lines(in, name);
  std::vector<std::string> fields, types;
  std::vector<std::uint64_t> sizes, counts;
  std::uint64_t width = 0, height = 1, points = 0;
  bool have_points = false, have_width = false;
  std::string data;
  std::string line;
  auto counts_of = [&](const std::vector<std::string>& tok) {
    std::vector<std::uint64_t> out;
    for (std::size_t k = 1; k < tok.size(); ++k) {
      std::uint64_t v = 0;
      if (!parse_count(tok[k], v))
        throw InputError(lines.where() + ": '" + printable_text(tok[k], 40) + "' is not a count");
      out.push_back(v);
    }
    return out;
  };
  while (data.empty()) {
    if (!lines.next(line)) throw InputError(name + ": PCD header has no DATA line");
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    const std::vector<std::string> tok = tokens_of(line);
    if (tok.empty()) continue;
    const std::string& key = tok[0];
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS") {
      fields.assign(tok.begin() + 1, tok.end());
    } else if (key == "TYPE") {
      types.assign(tok.begin() + 1, tok.end());
    } else if (key == "SIZE") {
      sizes = counts_of(tok);
    } else if (key == "COUNT") {
      counts = counts_of(tok);
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      const std::vector<std::uint64_t> v = counts_of(tok);
      if (v.size() != 1) throw InputError(lines.where() + ": " + key + " takes one count");
      if (key == "WIDTH") width = v[0], have_width = true;
      if (key == "HEIGHT") height = v[0];
      if (key == "POINTS") points = v[0], have_points = true;
    } else if (key == "DATA") {
      if (tok.size() != 2) throw InputError(lines.where() + ": DATA takes one word");
      data = tok[1];
    } else {
      throw InputError(lines.where() + ": unknown PCD header line '" + printable_text(line, 40) +
                       "'");
    }
  }
  if (fields.empty()) throw InputError(name + ": PCD header has no FIELDS line");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (sizes.size() != fields.size() || types.size() != fields.size() ||
      counts.size() != fields.size())
    throw InputError(name + ": PCD header has " + std::to_string(fields.size()) + " FIELDS, " +
                     std::to_string(sizes.size()) + " SIZE, " + std::to_string(types.size()) +
                     " TYPE and " + std::to_string(counts.size()) + " COUNT entries");
  std::vector<Scalar> scalars;
  std::uint64_t row_bytes = 0, row_values = 0;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    Scalar s;
    s.size = sizes[k];
    const bool int_size = s.size == 1 || s.size == 2 || s.size == 4 || s.size == 8;
    if (types[k] == "F" && (s.size == 4 || s.size == 8)) {
      s.kind = Scalar::kFloat;
    } else if ((types[k] == "I" || types[k] == "U") && int_size) {
      s.kind = types[k] == "I" ? Scalar::kSigned : Scalar::kUnsigned;
    } else {
      throw InputError(name + ": field '" + printable_text(fields[k], 40) + "' has TYPE '" +
                       printable_text(types[k], 40) + "' and SIZE " + std::to_string(sizes[k]) +
                       " (expected F 4/8, I or U 1/2/4/8)");
    }
    if (counts[k] == 0 || counts[k] > 1 << 20)
      throw InputError(name + ": field '" + printable_text(fields[k], 40) + "' has COUNT " +
                       std::to_string(counts[k]));
    scalars.push_back(s);
    row_bytes += s.size * counts[k];
    row_values += counts[k];
  }
  static const char* const normal_names[3] = {"normal_x", "normal_y", "normal_z"};
  const VertexLayout layout = vertex_layout(fields, name, normal_names);
  for (int k = 0; k < 3; ++k) {
    if (counts[layout.coordinate[k]] != 1 ||
        (layout.has_normals() && counts[layout.normal[k]] != 1))
      throw InputError(name + ": coordinate and normal fields must have COUNT 1");
  }
  if (!have_points) {
    if (!have_width) throw InputError(name + ": PCD header has neither POINTS nor WIDTH");
    if (height != 0 && width > UINT64_MAX / height)
      throw InputError(name + ": WIDTH x HEIGHT overflows");
    points = width * height;
  }
  if (points == 0) throw InputError(name + ": no points (POINTS 0)");
  // The value index of each field's first value in a row.
  std::vector<std::uint64_t> first_value(fields.size());
  std::vector<std::uint64_t> first_byte(fields.size());
  for (std::size_t k = 1; k < fields.size(); ++k) {
    first_value[k] = first_value[k - 1] + counts[k - 1];
    first_byte[k] = first_byte[k - 1] + counts[k - 1] * scalars[k - 1].size;
  }
  const std::uint64_t body = size - std::min<std::uint64_t>(size, lines.offset());
  PointCloud cloud;
  auto store = [&](std::uint64_t i, const double* c, const double* n) {
    const Vec3 point(c[0], c[1], c[2]);
    check_point_finite(name, "point", i, point);
    cloud.points.push_back(point);
    if (layout.has_normals()) {
      const Vec3 normal(n[0], n[1], n[2]);
      if (!normal.allFinite())
        throw InputError(name + ": the normal of point " + std::to_string(i) +
                         " has a NaN or infinite component");
      cloud.normals.push_back(normal);
    }
  };
  if (data == "ascii") {
    check_declared_points(name, "points", points, 2 * row_values, body);
    cloud.points.reserve(points);
    if (layout.has_normals()) cloud.normals.reserve(points);
    for (std::uint64_t i = 0; i < points;) {
      if (!lines.next(line))
        throw InputError(name + ": file ends after " + std::to_string(i) + " of " +
                         std::to_string(points) + " points");
      const std::vector<std::string> tok = tokens_of(line);
      if (tok.empty()) continue;
      if (tok.size() != row_values)
        throw InputError(lines.where() + ": " + std::to_string(tok.size()) + " values, expected " +
                         std::to_string(row_values));
      double c[3], n[3] = {};
      for (int k = 0; k < 3; ++k) {
        c[k] = text_coordinate(tok[first_value[layout.coordinate[k]]], lines.where());
        if (layout.has_normals())
          n[k] = text_coordinate(tok[first_value[layout.normal[k]]], lines.where());
      }
      store(i++, c, n);
    }
  } else if (data == "binary") {
    check_declared_points(name, "points", points, row_bytes, body == 0 ? 0 : body - 1);
    cloud.points.reserve(points);
    if (layout.has_normals()) cloud.normals.reserve(points);
    std::vector<unsigned char> row(row_bytes);
    for (std::uint64_t i = 0; i < points; ++i) {
      if (!in.read(reinterpret_cast<char*>(row.data()), static_cast<std::streamsize>(row_bytes)))
        throw InputError(name + ": file ends inside point " + std::to_string(i));
      double c[3], n[3] = {};
      for (int k = 0; k < 3; ++k) {
        c[k] = decode(row.data() + first_byte[layout.coordinate[k]], scalars[layout.coordinate[k]],
                      false);
        if (layout.has_normals())
          n[k] =
              decode(row.data() + first_byte[layout.normal[k]], scalars[layout.normal[k]], false);
      }
      store(i, c, n);
    }
  } else if (data == "binary_compressed") {
    throw InputError(name +
                     ": DATA binary_compressed is not supported (save the cloud with "
                     "DATA ascii or binary)");
  } else {
    throw InputError(name + ": unknown PCD DATA '" + printable_text(data, 40) + "'");
  }
  return cloud;
}

// ---------------------------------------------------------------------------------------------
// Reconstruction

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using PointNormal = std::pair<Point, Vector>;
using PointMap = CGAL::First_of_pair_property_map<PointNormal>;
using NormalMap = CGAL::Second_of_pair_property_map<PointNormal>;
using Poisson = CGAL::Poisson_reconstruction_function<Kernel>;
// A triangulation element that carries its creation order: CGAL then orders handles (in the
// mesher's sets of bad vertices and edges) by that order rather than by memory address, so that
// the same cloud gives the same surface.
template <class Base>
class Stamped : public Base {
 public:
  using Base::Base;
  using Has_timestamp = CGAL::Tag_true;
  template <class Tds2>
  struct Rebind_TDS {
    using Other = Stamped<typename Base::template Rebind_TDS<Tds2>::Other>;
  };
  std::size_t time_stamp() const { return stamp_; }
  void set_time_stamp(const std::size_t& stamp) { stamp_ = stamp; }

 private:
  std::size_t stamp_ = std::size_t(-1);
};
// The surface mesher's triangulation (CGAL's default one, elements stamped).
using MesherTraits = CGAL::Robust_circumcenter_traits_3<Kernel>;
using Triangulation = CGAL::Delaunay_triangulation_3<
    MesherTraits, CGAL::Triangulation_data_structure_3<
                      Stamped<CGAL::Surface_mesh_vertex_base_3<MesherTraits>>,
                      Stamped<CGAL::Delaunay_triangulation_cell_base_with_circumcenter_3<
                          MesherTraits, CGAL::Surface_mesh_cell_base_3<MesherTraits>>>>>;
using Complex = CGAL::Surface_mesh_complex_2_in_triangulation_3<Triangulation>;
// The Poisson oracle seeds its initial points with a fixed generator (the plain implicit surface
// draws them from CGAL's default generator, seeded from the clock): same cloud, same surface.
using ImplicitSurface = CGAL::Poisson_implicit_surface_3<Kernel, Poisson>;

// Neighbours for the average spacing (CGAL's customary 6), for smoothing (enough to average out
// scanner noise of the order of the spacing) and for normal fitting and orientation.
constexpr unsigned kSpacingNeighbours = 6;
constexpr unsigned kSmoothingNeighbours = 48;
constexpr unsigned kNormalNeighbours = 18;

// A cloud whose points move by more than this many spacings (root mean square) when smoothed is
// noisy, and is reconstructed from the smoothed points; a cleaner one from the points as given
// (smoothing would only round its sharp edges).
constexpr double kNoiseSpacings = 0.1;

// The most points Poisson reconstruction is given: a denser cloud is averaged per cell of a grid
// just coarse enough. Its time grows with the points (about 0.1 ms each on one core); 15000 keep
// the finest detail of a 20k-point scan and a 50k-point cloud under 5 s.
constexpr std::size_t kPoissonPoints = 15000;

// A surface point farther than this many spacings from every input point is invented (no point
// supports it); a cloud is refused when more than kMaxInventedArea of the surface is. A closed
// object sampled on all sides has none (every surface point is within about a spacing of a
// point); a single view leaves the far side unseen: at least the disc spanning the silhouette,
// a third of a sphere's surface for a view of half of it.
constexpr double kInventedSpacings = 3;
constexpr double kMaxInventedArea = 0.2;

// The surface mesher's criteria: smallest facet angle (degrees), largest surface Delaunay ball
// radius and largest facet-centre-to-surface distance, in spacings. CGAL's defaults but for the
// distance (0.375 there): flat facets cut inside a curved surface by up to that distance, which
// shows as a narrower neck; 0.15 keeps the cut under a few percent of a neck a dozen spacings
// wide at little cost (the mesher takes a third of the time of the Poisson solve).
constexpr double kMesherAngle = 20;
// The most the Poisson solver and mesher may take (a 50 000-point cloud takes about 3 s).
constexpr int kPoissonSeconds = 30;
constexpr double kMesherRadius = 30;
constexpr double kMesherDistance = 0.15;

// Orients the faces of a closed manifold triangle soup consistently (by walking across shared
// edges), each component outward (positive volume). Returns false when an edge does not join
// exactly two faces.
bool orient_closed(SurfaceMesh& mesh) {
  std::unordered_map<std::uint64_t, std::vector<int>> edge_faces;
  auto key = [](int a, int b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
           static_cast<std::uint64_t>(std::max(a, b));
  };
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      edge_faces[key(mesh.faces[f][k], mesh.faces[f][(k + 1) % 3])].push_back(static_cast<int>(f));
  for (const auto& [edge, faces] : edge_faces)
    if (faces.size() != 2) return false;
  auto runs = [](const std::array<int, 3>& f, int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (f[k] == a && f[(k + 1) % 3] == b) return true;
    return false;
  };
  std::vector<int> component(mesh.faces.size(), -1);
  int components = 0;
  for (std::size_t seed = 0; seed < mesh.faces.size(); ++seed) {
    if (component[seed] >= 0) continue;
    std::vector<int> stack{static_cast<int>(seed)};
    component[seed] = components;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int a = mesh.faces[f][k], b = mesh.faces[f][(k + 1) % 3];
        for (const int g : edge_faces[key(a, b)]) {
          if (g == f || component[g] >= 0) continue;
          if (runs(mesh.faces[g], a, b)) std::swap(mesh.faces[g][1], mesh.faces[g][2]);
          component[g] = components;
          stack.push_back(g);
        }
      }
    }
    ++components;
  }
  std::vector<double> volume(components, 0.0);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Vec3 &a = mesh.vertices[mesh.faces[f][0]], &b = mesh.vertices[mesh.faces[f][1]],
               &c = mesh.vertices[mesh.faces[f][2]];
    volume[component[f]] += a.dot(b.cross(c)) / 6;
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    if (volume[component[f]] < 0) std::swap(mesh.faces[f][1], mesh.faces[f][2]);
  return true;
}

// The Poisson surface of oriented points as a triangle mesh (empty when the solver or the
// mesher fails), vertices and faces in the mesher's order.
SurfaceMesh poisson_surface(const std::vector<PointNormal>& points, double spacing) {
  Poisson function(points.begin(), points.end(), PointMap(), NormalMap());
  if (!function.compute_implicit_function()) return {};
  const Point inner = function.get_inner_point();
  const Kernel::Sphere_3 bounding = function.bounding_sphere();
  const double radius = 5 * std::sqrt(CGAL::to_double(bounding.squared_radius()));
  const double dichotomy = kMesherDistance * spacing / 1000;
  ImplicitSurface surface(function, Kernel::Sphere_3(inner, radius * radius), dichotomy / radius);
  const CGAL::Surface_mesh_default_criteria_3<Triangulation> criteria(
      kMesherAngle, kMesherRadius * spacing, kMesherDistance * spacing);
  Triangulation triangulation;
  Complex complex(triangulation);
  CGAL::make_surface_mesh(complex, surface, criteria, CGAL::Manifold_tag());
  SurfaceMesh mesh;
  std::unordered_map<Triangulation::Vertex_handle, int> index;
  for (auto facet = complex.facets_begin(); facet != complex.facets_end(); ++facet) {
    std::array<int, 3> face{};
    for (int k = 0; k < 3; ++k) {
      const auto v = facet->first->vertex(triangulation.vertex_triple_index(facet->second, k));
      const auto [it, inserted] = index.emplace(v, static_cast<int>(mesh.vertices.size()));
      if (inserted) {
        const Point& p = v->point();
        mesh.vertices.emplace_back(p.x(), p.y(), p.z());
      }
      face[k] = it->second;
    }
    mesh.faces.push_back(face);
  }
  return mesh;
}

struct CellKey {
  std::int64_t i, j, k;
  bool operator==(const CellKey& o) const { return i == o.i && j == o.j && k == o.k; }
};
struct CellKeyHash {
  std::size_t operator()(const CellKey& c) const {
    return static_cast<std::size_t>(c.i * 73856093 ^ c.j * 19349663 ^ c.k * 83492791);
  }
};

CellKey cell_of(const Point& p, double cell) {
  return {static_cast<std::int64_t>(std::floor(p.x() / cell)),
          static_cast<std::int64_t>(std::floor(p.y() / cell)),
          static_cast<std::int64_t>(std::floor(p.z() / cell))};
}

std::size_t occupied_cells(const std::vector<PointNormal>& points, double cell) {
  std::unordered_map<CellKey, int, CellKeyHash> cells;
  for (const PointNormal& p : points) cells.emplace(cell_of(p.first, cell), 0);
  return cells.size();
}

// The points averaged per cell of a grid of cells of size `cell` (normals summed), in the order of
// each cell's first point.
std::vector<PointNormal> cell_averages(const std::vector<PointNormal>& points, double cell) {
  std::unordered_map<CellKey, std::size_t, CellKeyHash> index;
  std::vector<Vec3> position, normal;
  std::vector<int> count;
  for (const PointNormal& p : points) {
    const auto [it, inserted] = index.emplace(cell_of(p.first, cell), position.size());
    if (inserted) {
      position.push_back(Vec3::Zero());
      normal.push_back(Vec3::Zero());
      count.push_back(0);
    }
    position[it->second] += Vec3(p.first.x(), p.first.y(), p.first.z());
    normal[it->second] += Vec3(p.second.x(), p.second.y(), p.second.z());
    ++count[it->second];
  }
  std::vector<PointNormal> out;
  out.reserve(position.size());
  for (std::size_t c = 0; c < position.size(); ++c) {
    const Vec3 p = position[c] / count[c];
    const Vec3 n = normal[c].norm() > 0 ? Vec3(normal[c].normalized()) : Vec3::Zero();
    out.emplace_back(Point(p.x(), p.y(), p.z()), Vector(n.x(), n.y(), n.z()));
  }
  return out;
}

// The fraction of the surface's area farther than `far` from every point (sampled on a grid of
// sub-triangles no longer than `step` on each face).
double invented_area_fraction(const SurfaceMesh& mesh, const std::vector<PointNormal>& points,
                              double far, double step) {
  using Traits = CGAL::Search_traits_3<Kernel>;
  using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
  std::vector<Point> positions;
  positions.reserve(points.size());
  for (const PointNormal& p : points) positions.push_back(p.first);
  const Search::Tree tree(positions.begin(), positions.end());
  double total = 0, invented = 0;
  for (const auto& f : mesh.faces) {
    const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    total += area;
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int m = std::clamp(static_cast<int>(std::ceil(longest / step)), 1, 64);
    const double piece = area / (m * m);
    auto far_from_points = [&](double u, double v) {
      const Vec3 p = a + (u / m) * (b - a) + (v / m) * (c - a);
      const Search search(tree, Point(p.x(), p.y(), p.z()), 1);
      return search.begin() == search.end() || search.begin()->second > far * far;
    };
    // The m * m sub-triangles of the face: m(m+1)/2 upright, m(m-1)/2 upside down.
    for (int i = 0; i < m; ++i)
      for (int j = 0; i + j < m; ++j) {
        if (far_from_points(i + 1.0 / 3, j + 1.0 / 3)) invented += piece;
        if (i + j + 1 < m && far_from_points(i + 2.0 / 3, j + 2.0 / 3)) invented += piece;
      }
  }
  return total > 0 ? invented / total : 1;
}

}  // namespace

bool is_point_cloud_file(const std::string& path) {
  const std::string ext = lower_extension(path);
  try {
    regular_file_size(path);  // never open a FIFO or a device: read_mesh reports them
  } catch (const InputError&) {
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  if (ext == "xyz" || ext == "pts" || ext == "pcd") return true;
  if (ext != "ply") return false;
  LineReader lines(in, printable_text(path));
  try {
    const PlyHeader header = read_ply_header(lines, printable_text(path));
    bool vertices = false;
    for (const PlyElement& element : header.elements) {
      if (element.name == "face" && element.count > 0) return false;
      if (element.name == "vertex" && element.count > 0) vertices = true;
    }
    return vertices;
  } catch (const InputError&) {
    return false;  // not a readable PLY header: read_mesh reports it
  }
}

PointCloud read_point_cloud(const std::string& path) {
  const std::string name = printable_text(path);
  const std::uintmax_t size = file_size_of(path, name);
  const std::string ext = lower_extension(path);
  if (ext == "xyz" || ext == "pts") return read_xyz(path, name, ext == "pts");
  if (ext == "ply") return read_ply_points(path, name, size);
  if (ext == "pcd") return read_pcd(path, name, size);
  throw InputError(name + ": unknown point cloud format '." + printable_text(ext, 40) +
                   "' (known: .xyz .pts .ply .pcd)");
}

SurfaceReconstruction reconstruct_surface(const PointCloud& cloud, const std::string& what) {
  const std::size_t n = cloud.points.size();
  if (n < kMinCloudPoints)
    throw InputError(what + ": " + std::to_string(n) + " points; a surface needs at least " +
                     std::to_string(kMinCloudPoints));
  for (std::size_t i = 0; i < n; ++i)
    check_coordinates(cloud.points[i], what, "point " + std::to_string(i));
  const bool given_normals = !cloud.normals.empty();
  if (given_normals && cloud.normals.size() != n)
    throw InputError(what + ": " + std::to_string(cloud.normals.size()) + " normals for " +
                     std::to_string(n) + " points");
  for (std::size_t i = 0; given_normals && i < n; ++i)
    if (!cloud.normals[i].allFinite() || cloud.normals[i].norm() == 0)
      throw InputError(what + ": the normal of point " + std::to_string(i) +
                       " is zero, NaN or infinite");

  // Points on a plane or a line bound no volume: the spread across the thinnest direction
  // (principal component analysis) vanishes next to the widest.
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : cloud.points) centroid += p;
  centroid /= static_cast<double>(n);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Vec3& p : cloud.points) covariance += (p - centroid) * (p - centroid).transpose();
  covariance /= static_cast<double>(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(covariance, Eigen::EigenvaluesOnly);
  const Vec3 spread = pca.eigenvalues();  // ascending variances
  constexpr double kFlat = 1e-6;          // variance ratio: thickness below 1e-3 of the extent
  if (!(spread[2] > 0)) throw InputError(what + ": all points coincide");
  if (spread[1] <= kFlat * spread[2])
    throw InputError(what + ": all points lie on one line; they bound no volume");
  if (spread[0] <= kFlat * spread[2])
    throw InputError(what + ": all points lie on one plane; they bound no volume");

  std::vector<PointNormal> points;
  points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = cloud.points[i];
    const Vec3 normal = given_normals ? cloud.normals[i].normalized() : Vec3::Zero();
    points.emplace_back(Point(p.x(), p.y(), p.z()), Vector(normal.x(), normal.y(), normal.z()));
  }
  const auto params = CGAL::parameters::point_map(PointMap()).normal_map(NormalMap());
  const double spacing = CGAL::compute_average_spacing<CGAL::Sequential_tag>(
      points, kSpacingNeighbours, CGAL::parameters::point_map(PointMap()));
  if (!(spacing > 0)) throw InputError(what + ": the points have no spacing (all duplicates?)");

  // More points than Poisson needs: averaged per cell of a grid just coarse enough.
  double fit_spacing = spacing;
  std::string preparation;
  if (points.size() > kPoissonPoints) {
    double cell = spacing * std::sqrt(static_cast<double>(points.size()) / kPoissonPoints) / 2;
    while (occupied_cells(points, cell) > kPoissonPoints) cell *= 1.1;
    points = cell_averages(points, cell);
    fit_spacing = CGAL::compute_average_spacing<CGAL::Sequential_tag>(
        points, kSpacingNeighbours, CGAL::parameters::point_map(PointMap()));
    preparation += ", averaged to " + std::to_string(points.size()) + " points";
  }
  // Noise: each point projected onto a quadric (jet) fitted to its neighbours.
  {
    std::vector<PointNormal> smoothed = points;
    CGAL::jet_smooth_point_set<CGAL::Sequential_tag>(smoothed, kSmoothingNeighbours,
                                                     CGAL::parameters::point_map(PointMap()));
    double moved = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
      moved += CGAL::squared_distance(points[i].first, smoothed[i].first);
    if (std::sqrt(moved / static_cast<double>(points.size())) > kNoiseSpacings * fit_spacing) {
      points = std::move(smoothed);
      preparation += ", smoothed (noisy)";
    }
  }

  SurfaceReconstruction result;
  result.spacing = spacing;
  result.normals_estimated = !given_normals;
  // Normals from local quadric (jet) fits, oriented consistently by propagation along a minimum
  // spanning tree of the neighbour graph; points it cannot reach are dropped.
  auto estimate_normals = [&]() {
    CGAL::jet_estimate_normals<CGAL::Sequential_tag>(points, kNormalNeighbours, params);
    const auto unoriented = CGAL::mst_orient_normals(points, kNormalNeighbours, params);
    points.erase(unoriented, points.end());
    if (points.size() < kMinCloudPoints)
      throw InputError(what + ": the normals of only " + std::to_string(points.size()) +
                       " points could be oriented consistently");
  };
  // Outward: for outward normals of a closed surface, the sum of n . (p - c) over evenly spread
  // points is about 3 * volume / area-per-point (divergence theorem), so positive.
  auto orient_outward = [&]() {
    double outwardness = 0;
    for (const PointNormal& p : points)
      outwardness +=
          CGAL::to_double(p.second * (p.first - Point(centroid.x(), centroid.y(), centroid.z())));
    if (outwardness < 0)
      for (PointNormal& p : points) p.second = -p.second;
  };
  // Poisson reconstruction: of CGAL's methods (Poisson, advancing front, scale space) the only
  // one whose surface is closed by construction (a level set of an implicit function, meshed as
  // a manifold without boundary), and it averages out noise instead of interpolating it. The
  // other two interpolate the points and leave holes where the sampling is sparse. With normals
  // that do not fit the points the mesher may refine without end: it runs apart, time-limited.
  auto poisson = [&]() {
    return compute_in_child_process(
        [&]() -> std::optional<SurfaceMesh> {
          SurfaceMesh surface = poisson_surface(points, fit_spacing);
          if (surface.faces.empty()) return std::nullopt;
          return surface;
        },
        kPoissonSeconds);
  };
  if (!given_normals) estimate_normals();
  orient_outward();
  std::optional<SurfaceMesh> poisson_mesh = poisson();
  if (!poisson_mesh && given_normals) {
    estimate_normals();
    orient_outward();
    poisson_mesh = poisson();
    result.normals_estimated = true;
    preparation += ", normals estimated (the file's gave no surface)";
  }
  SurfaceMesh mesh = poisson_mesh ? std::move(*poisson_mesh) : SurfaceMesh{};
  result.method = std::string(given_normals && !result.normals_estimated
                                  ? "Poisson (given normals)"
                                  : "Poisson (normals estimated by jet fitting, "
                                    "oriented along a minimum spanning tree)") +
                  preparation;
  std::string why;
  bool solid = false;
  if (mesh.faces.empty()) {
    why = "the Poisson solver and mesher found no surface within " +
          std::to_string(kPoissonSeconds) + " s";
  } else if (!orient_closed(mesh)) {
    why = "the Poisson surface is not closed and manifold";
  } else {
    const MeshReport report = analyze_mesh(mesh);
    solid = is_solid_surface(report);
    if (!solid) why = report.self_intersecting ? "self-intersecting" : "not solid";
  }
  if (!solid && !mesh.faces.empty()) {
    // A wrap a few spacings coarse, just outside the Poisson surface, is solid by construction.
    mesh = alpha_wrap(mesh, 4 * fit_spacing, fit_spacing / 4);
    solid = is_solid_surface(analyze_mesh(mesh));
    result.method += ", alpha wrapped (the Poisson surface was " + why + ")";
  }
  if (!solid) throw InputError(what + ": no solid surface could be reconstructed (" + why + ")");

  const double invented =
      invented_area_fraction(mesh, points, kInventedSpacings * fit_spacing, fit_spacing);
  if (invented > kMaxInventedArea)
    throw InputError(what + ": the points do not enclose a volume: " + percent_text(invented, 3) +
                     " of the reconstructed surface lies farther than " +
                     number_text(kInventedSpacings, 3) +
                     " point spacings from every point (a single view of the object? the "
                     "cloud needs points on all sides)");

  // One query after another: the parallel batch query may differ in the last bits.
  const SurfaceQueries queries(mesh);
  double sum = 0;
  for (const Vec3& p : cloud.points) {
    const double d = queries.distance(p);
    sum += d;
    result.max_distance = std::max(result.max_distance, d);
  }
  result.mean_distance = sum / static_cast<double>(n);
  result.mesh = std::move(mesh);
  return result;
}

}  // namespace cagebench
