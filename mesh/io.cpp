#include "cagebench/mesh/io.hpp"

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"
#include "cagebench/base/input_file.hpp"
#include "cagebench/base/number_range.hpp"
#include "cagebench/base/printable.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <vector>

namespace cagebench {
namespace {

// A word from a file, quoted and made printable for a message.
std::string quoted(const std::string& word) {
  std::string out(1, '\'');
  out += printable_text(word, 40);
  out.push_back('\'');
  return out;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  return ext;
}

const std::map<std::string, std::string>& known_formats() {
  static const std::map<std::string, std::string> formats = {
      {"off", "off"},   {"obj", "obj"},  {"stl", "stl"}, {"ply", "ply"},
      {"gltf", "gltf"}, {"glb", "gltf"}, {"dae", "dae"}};
  return formats;
}

// A binary STL is 84 header bytes plus 50 bytes per triangle; check that before assimp, which
// reads a truncated file without complaint.
void check_stl_size(const std::string& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  char header[84] = {};
  in.read(header, 84);
  const std::streamsize got = in.gcount();
  const bool ascii_header = got >= 5 && std::strncmp(header, "solid", 5) == 0;
  std::uint32_t count = 0;
  if (got == 84) std::memcpy(&count, header + 80, 4);
  const std::uintmax_t binary_size = 84 + 50 * static_cast<std::uintmax_t>(count);
  if (got == 84 && binary_size == size) {
    if (count > kMaxMeshFaces)
      throw InputError(path + ": " + std::to_string(count) + " triangles exceed the limit of " +
                       std::to_string(kMaxMeshFaces));
    return;
  }
  if (ascii_header) return;  // ASCII STL
  if (got < 84) throw InputError(path + ": truncated binary STL (shorter than its 84-byte header)");
  throw InputError(path + ": truncated binary STL (header announces " + std::to_string(count) +
                   " triangles = " + std::to_string(binary_size) + " bytes, file has " +
                   std::to_string(size) + ")");
}

// Refuses a declared count of items, each needing at least `file_bytes_each` bytes (counting one
// separator; 0: no bound from the file) of a file of `file_size` bytes, whose last item may lack
// its separator, and about `memory_bytes_each` bytes once read.
void check_declared_count(const std::string& path, const std::string& what, std::uint64_t count,
                          std::uint64_t file_bytes_each, std::uintmax_t file_size,
                          std::uint64_t memory_bytes_each) {
  if (file_bytes_each > 0 && count > (file_size + 1) / file_bytes_each)
    throw InputError(path + ": header declares " + std::to_string(count) + " " + what +
                     "; the file's " + std::to_string(file_size) + " bytes hold at most " +
                     std::to_string((file_size + 1) / file_bytes_each));
  const std::uint64_t limit = max_reader_memory();
  if (memory_bytes_each > 0 && count > limit / memory_bytes_each)
    throw InputError(path + ": header declares " + std::to_string(count) + " " + what +
                     ", more than the " + std::to_string(limit / memory_bytes_each) +
                     " that fit in CAGEBENCH_MAX_MEMORY=" + std::to_string(limit) + " bytes");
}

// The bytes one value of a PLY scalar type takes in a binary file; 0 for an unknown type.
std::uint64_t ply_type_size(const std::string& type) {
  static const std::map<std::string, std::uint64_t> sizes = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = sizes.find(type);
  return it == sizes.end() ? 0 : it->second;
}

bool ply_type_signed(const std::string& type) {
  return type == "char" || type == "int8" || type == "short" || type == "int16" || type == "int" ||
         type == "int32";
}

struct PlyProperty {
  bool is_list = false;
  std::string count_type;  // lists only
  std::string value_type;
  std::string name;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

// Memory assimp's PLY reader takes per element and per value read, roughly (its per-element
// and per-property vectors, and one 8-byte union per value).
constexpr std::uint64_t kPlyMemoryPerElement = 64;
constexpr std::uint64_t kPlyMemoryPerValue = 32;

// Reads one list count of a binary PLY at the stream's position; `where()` names the element in
// an error (built only then: this runs once per face).
template <class Where>
std::uint64_t read_ply_list_count(std::istream& in, const PlyProperty& property, bool big_endian,
                                  const std::string& path, const Where& where) {
  const std::uint64_t size = ply_type_size(property.count_type);
  unsigned char bytes[8] = {};
  if (!in.read(reinterpret_cast<char*>(bytes), static_cast<std::streamsize>(size)))
    throw InputError(path + ": file ends inside " + where());
  std::uint64_t value = 0;
  for (std::uint64_t k = 0; k < size; ++k) {
    const unsigned char byte = big_endian ? bytes[k] : bytes[size - 1 - k];
    value = (value << 8) | byte;
  }
  const bool negative = ply_type_signed(property.count_type) && (value >> (8 * size - 1)) != 0;
  if (negative) throw InputError(path + ": " + where() + " has a negative list count");
  return value;
}

// A PLY header's declared element counts, and every list count in the body, checked against
// the bytes left in the file and max_reader_memory() before assimp allocates for them.
void check_ply_counts(const std::string& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line.compare(0, 3, "ply") != 0)
    throw InputError(path + ": not a PLY file (no 'ply' on its first line)");
  std::string format;
  std::vector<PlyElement> elements;
  bool header_ended = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string keyword;
    ls >> keyword;
    if (keyword == "end_header") {
      header_ended = true;
      break;
    }
    if (keyword == "format") {
      ls >> format;
    } else if (keyword == "element") {
      PlyElement element;
      std::string count;
      ls >> element.name >> count;
      char* end = nullptr;
      errno = 0;
      element.count = std::strtoull(count.c_str(), &end, 10);
      if (count.empty() || count[0] == '-' || *end != '\0' || errno == ERANGE)
        throw InputError(path + ": element '" + printable_text(element.name, 40) +
                         "' has a bad count '" + printable_text(count, 40) + "'");
      elements.push_back(element);
    } else if (keyword == "property") {
      if (elements.empty()) throw InputError(path + ": property before any element");
      PlyProperty property;
      ls >> property.value_type;
      if (property.value_type == "list") {
        property.is_list = true;
        ls >> property.count_type >> property.value_type;
        if (ply_type_size(property.count_type) == 0)
          throw InputError(path + ": unknown list count type '" +
                           printable_text(property.count_type, 40) + "'");
      }
      ls >> property.name;
      if (ply_type_size(property.value_type) == 0)
        throw InputError(path + ": unknown property type '" +
                         printable_text(property.value_type, 40) + "'");
      elements.back().properties.push_back(property);
    } else if (!keyword.empty() && keyword != "comment" && keyword != "obj_info") {
      // A line assimp would read otherwise than this check ("prope\0rty ..."): refused.
      throw InputError(path + ": unknown PLY header line '" + printable_text(line, 40) + "'");
    }
  }
  if (!header_ended) throw InputError(path + ": PLY header has no end_header");
  const bool ascii = format == "ascii";
  const bool big_endian = format == "binary_big_endian";
  if (!ascii && !big_endian && format != "binary_little_endian")
    throw InputError(path + ": unknown PLY format '" + printable_text(format, 40) + "'");

  const std::uintmax_t header_size = static_cast<std::uintmax_t>(in.tellg());
  const std::uintmax_t body_size = size > header_size ? size - header_size : 0;
  // Each element needs at least its fixed bytes (binary) or a digit and a separator per
  // property (ASCII) of the body; a list needs at least its count.
  for (const PlyElement& element : elements) {
    std::uint64_t bytes_each = 0;
    for (const PlyProperty& property : element.properties)
      bytes_each +=
          ascii ? 2 : ply_type_size(property.is_list ? property.count_type : property.value_type);
    check_declared_count(path, quoted(element.name) + " elements", element.count, bytes_each,
                         body_size,
                         kPlyMemoryPerElement + kPlyMemoryPerValue * element.properties.size());
  }

  // The list counts are in the body: walk it, checking each count against the bytes left
  // (binary) or against the tokens on its element's line (ASCII: assimp reads one element per
  // line, so a count must be checked against that line, not against the rest of the file).
  std::uint64_t values_read = 0;
  std::uintmax_t body_used = 0;  // bytes consumed so far (binary)
  const std::uint64_t memory_limit = max_reader_memory();
  auto count_values = [&](std::uint64_t values) {
    values_read += values;
    if (values_read > memory_limit / kPlyMemoryPerValue)
      throw InputError(path + ": more than " + std::to_string(memory_limit / kPlyMemoryPerValue) +
                       " values, the most that fit in CAGEBENCH_MAX_MEMORY=" +
                       std::to_string(memory_limit) + " bytes");
  };
  for (const PlyElement& element : elements) {
    const bool has_list = std::any_of(element.properties.begin(), element.properties.end(),
                                      [](const PlyProperty& p) { return p.is_list; });
    if (!ascii && !has_list) {
      std::uint64_t bytes_each = 0;
      for (const PlyProperty& property : element.properties)
        bytes_each += ply_type_size(property.value_type);
      body_used += bytes_each * element.count;  // bounded by the body size, checked above
      in.seekg(static_cast<std::streamoff>(bytes_each * element.count), std::ios::cur);
      continue;
    }
    for (std::uint64_t i = 0; i < element.count; ++i) {
      auto where = [&] { return quoted(element.name) + " " + std::to_string(i); };
      if (ascii) {
        std::string row;
        do {
          if (!std::getline(in, row)) throw InputError(path + ": file ends inside " + where());
        } while (row.find_first_not_of(" \t\r") == std::string::npos);
        std::istringstream row_in(row);
        const std::vector<std::string> tokens{std::istream_iterator<std::string>(row_in),
                                              std::istream_iterator<std::string>()};
        std::size_t t = 0;
        for (const PlyProperty& property : element.properties) {
          std::uint64_t values = 1;
          if (property.is_list) {
            if (t == tokens.size())
              throw InputError(path + ": " + where() + ": its line ends before list '" +
                               printable_text(property.name, 40) + "'");
            const std::string& token = tokens[t++];
            char* end = nullptr;
            errno = 0;
            values = std::strtoull(token.c_str(), &end, 10);
            if (token[0] == '-' || *end != '\0' || errno == ERANGE)
              throw InputError(path + ": " + where() + ": bad list count " + quoted(token));
          }
          if (values > tokens.size() - t)
            throw InputError(path + ": " + where() + (property.is_list ? " declares " : " needs ") +
                             std::to_string(values) + " value(s) for '" +
                             printable_text(property.name, 40) + "'; its line holds " +
                             std::to_string(tokens.size() - t) + " more");
          count_values(values);
          t += values;
        }
        continue;
      }
      for (const PlyProperty& property : element.properties) {
        std::uint64_t values = 1;
        if (property.is_list) {
          values = read_ply_list_count(in, property, big_endian, path, where);
          body_used += ply_type_size(property.count_type);
        }
        const std::uintmax_t left = body_used < body_size ? body_size - body_used : 0;
        const std::uint64_t units_each = ply_type_size(property.value_type);
        if (values > left / units_each)
          throw InputError(path + ": " + where() + " declares " + std::to_string(values) +
                           " values in list '" + printable_text(property.name, 40) +
                           "'; the rest of the file holds at most " +
                           std::to_string(left / units_each));
        count_values(values);
        body_used += values * units_each;
        in.ignore(static_cast<std::streamsize>(values * units_each));
      }
    }
  }
}

std::uint32_t little_endian_u32(const unsigned char* bytes) {
  return static_cast<std::uint32_t>(bytes[0]) | static_cast<std::uint32_t>(bytes[1]) << 8 |
         static_cast<std::uint32_t>(bytes[2]) << 16 | static_cast<std::uint32_t>(bytes[3]) << 24;
}

// A GLB is a 12-byte header ("glTF", version, total length) and chunks of an 8-byte header
// (length, type) and that many bytes: every length must lie inside the file.
void check_glb_lengths(const std::string& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  unsigned char header[12] = {};
  in.read(reinterpret_cast<char*>(header), 12);
  if (in.gcount() < 4 || std::memcmp(header, "glTF", 4) != 0) return;  // JSON glTF
  if (in.gcount() < 12)
    throw InputError(path + ": truncated GLB (shorter than its 12-byte header)");
  const std::uint32_t total = little_endian_u32(header + 8);
  if (total > size || total < 12)
    throw InputError(path + ": GLB header declares " + std::to_string(total) +
                     " bytes; the file has " + std::to_string(size));
  std::uintmax_t offset = 12;
  for (int chunk = 0; offset < total; ++chunk) {
    unsigned char chunk_header[8] = {};
    in.seekg(static_cast<std::streamoff>(offset));
    if (offset + 8 > total || !in.read(reinterpret_cast<char*>(chunk_header), 8))
      throw InputError(path + ": GLB chunk " + std::to_string(chunk) +
                       " is cut inside its 8-byte header");
    const std::uint32_t length = little_endian_u32(chunk_header);
    const std::uintmax_t left = total - offset - 8;
    if (length > left)
      throw InputError(path + ": GLB chunk " + std::to_string(chunk) + " declares " +
                       std::to_string(length) + " bytes; the file has " + std::to_string(left) +
                       " left of the " + std::to_string(total) + " its header declares");
    offset += 8 + length;
  }
}

// The numeric element contents of a COLLADA file (index lists, arrays, transforms) hold only
// numbers, and an array's declared count fits in the file, checked before assimp: its parser
// takes a stray character in an index list ("3]7") as an endless list, and reserves a declared
// count before reading it.
void check_collada_numbers(const std::string& path, std::uintmax_t size) {
  const std::string text = read_file(path);
  static const char* const numeric_elements[] = {"p",           "vcount",    "v",      "h",
                                                 "float_array", "int_array", "matrix", "translate",
                                                 "rotate",      "scale"};
  for (const char* element : numeric_elements) {
    const std::string open = std::string("<") + element;
    for (std::size_t at = text.find(open); at != std::string::npos;
         at = text.find(open, at + open.size())) {
      const std::size_t after = at + open.size();
      if (after >= text.size() || !(text[after] == '>' || text[after] == '/' ||
                                    std::isspace(static_cast<unsigned char>(text[after]))))
        continue;  // another element whose name begins alike (<param>, <polylist>)
      const std::size_t tag_end = text.find('>', after);
      if (tag_end == std::string::npos) break;
      const std::string tag = text.substr(at, tag_end - at);
      if (const std::size_t count_at = tag.find(" count=\""); count_at != std::string::npos) {
        const unsigned long long count = std::strtoull(tag.c_str() + count_at + 8, nullptr, 10);
        // Each value takes at least one digit and one separator.
        if (count > (size + 1) / 2)
          throw InputError(path + ": <" + element + "> declares " + std::to_string(count) +
                           " values; the file's " + std::to_string(size) + " bytes hold at most " +
                           std::to_string((size + 1) / 2));
      }
      if (text[tag_end - 1] == '/') continue;  // empty element
      const std::size_t content_end = text.find('<', tag_end);
      const std::size_t end = content_end == std::string::npos ? text.size() : content_end;
      for (std::size_t k = tag_end + 1; k < end; ++k) {
        const unsigned char c = static_cast<unsigned char>(text[k]);
        if (!(std::isdigit(c) || std::isspace(c) || c == '-' || c == '+' || c == '.' || c == 'e' ||
              c == 'E'))
          throw InputError(path + ": <" + element + "> holds " +
                           quoted(text.substr(k, std::min<std::size_t>(end - k, 20))) +
                           ", not a number");
      }
    }
  }
}

// Merges corners with identical positions into one vertex.
std::size_t weld_identical_positions(SurfaceMesh& mesh) {
  std::map<std::array<double, 3>, int> index;
  std::vector<Vec3> welded;
  std::vector<int> remap(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& p = mesh.vertices[i];
    auto [it, inserted] =
        index.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, static_cast<int>(welded.size()));
    if (inserted) welded.push_back(p);
    remap[i] = it->second;
  }
  const std::size_t merged = mesh.vertices.size() - welded.size();
  for (auto& f : mesh.faces)
    for (int& v : f) v = remap[v];
  mesh.vertices = std::move(welded);
  return merged;
}

void append_node(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent,
                 SurfaceMesh& out, MeshReadInfo& info, const std::string& path) {
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) &&
        !(mesh->mPrimitiveTypes & aiPrimitiveType_POLYGON))
      continue;  // points and lines carry no surface
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = transform * mesh->mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices < 3) continue;
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= mesh->mNumVertices)
          throw InputError(path + ": face " + std::to_string(f) + " names vertex " +
                           std::to_string(face.mIndices[k]) + " of " +
                           std::to_string(mesh->mNumVertices));
      if (face.mNumIndices > 3) ++info.polygons_split;
      for (unsigned k = 1; k + 1 < face.mNumIndices; ++k)
        out.faces.push_back({base + static_cast<int>(face.mIndices[0]),
                             base + static_cast<int>(face.mIndices[k]),
                             base + static_cast<int>(face.mIndices[k + 1])});
      if (out.faces.size() > kMaxMeshFaces)
        throw InputError(path + ": more than " + std::to_string(kMaxMeshFaces) +
                         " faces (the limit)");
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    append_node(scene, node->mChildren[c], transform, out, info, path);
}

// Parses a decimal number token completely; "nan" and "inf" parse too and are rejected later.
bool parse_number(const std::string& token, double& value) {
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return end != token.c_str() && *end == '\0';
}

// OFF through our own reader: assimp's drops faces with colours and accepts bad indices.
SurfaceMesh read_off(const std::string& path, std::uintmax_t size, MeshReadInfo& info) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  auto next_line = [&](std::string& line) {
    while (std::getline(in, line)) {
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
    }
    return false;
  };
  std::string line;
  if (!next_line(line)) throw InputError(path + ": empty file");
  std::istringstream head(line);
  std::string magic;
  head >> magic;
  if (magic.size() < 3 || magic.compare(magic.size() - 3, 3, "OFF") != 0)
    throw InputError(path + ": not an OFF file (first word '" + printable_text(magic, 40) + "')");
  if (magic.find('4') != std::string::npos || magic.find('n') != std::string::npos)
    throw InputError(path + ": OFF variant '" + printable_text(magic, 40) +
                     "' is not three-dimensional");
  long long nv = -1, nf = -1;
  if (!(head >> nv)) {
    if (!next_line(line)) throw InputError(path + ": missing vertex and face counts");
    std::istringstream counts(line);
    counts >> nv >> nf;
  } else {
    head >> nf;
  }
  if (nv < 0 || nf < 0) throw InputError(path + ": bad vertex or face count");
  if (static_cast<unsigned long long>(nf) > kMaxMeshFaces)
    throw InputError(path + ": " + std::to_string(nf) + " faces exceed the limit of " +
                     std::to_string(kMaxMeshFaces));
  // A vertex line takes at least 6 bytes ("0 0 0\n"), a face line 2 ("0\n"; the last line may
  // lack its newline); checked before reserving, so memory stays bounded by the file.
  check_declared_count(path, "vertices", static_cast<std::uint64_t>(nv), 6, size, sizeof(Vec3));
  check_declared_count(path, "faces", static_cast<std::uint64_t>(nf), 2, size,
                       sizeof(std::array<int, 3>));
  if (static_cast<std::uint64_t>(nv) * 6 + static_cast<std::uint64_t>(nf) * 2 > size + 1)
    throw InputError(path + ": header declares " + std::to_string(nv) + " vertices and " +
                     std::to_string(nf) + " faces; the file's " + std::to_string(size) +
                     " bytes cannot hold them");
  SurfaceMesh mesh;
  mesh.vertices.reserve(static_cast<std::size_t>(nv));
  for (long long i = 0; i < nv; ++i) {
    if (!next_line(line))
      throw InputError(path + ": file ends after " + std::to_string(i) + " of " +
                       std::to_string(nv) + " vertices");
    std::istringstream ls(line);
    std::string tok[3];
    if (!(ls >> tok[0] >> tok[1] >> tok[2]))
      throw InputError(path + ": vertex " + std::to_string(i) + " has fewer than 3 coordinates");
    double c[3];
    for (int k = 0; k < 3; ++k) {
      if (!parse_number(tok[k], c[k]))
        throw InputError(path + ": vertex " + std::to_string(i) + ": '" + tok[k] +
                         "' is not a number");
    }
    mesh.vertices.emplace_back(c[0], c[1], c[2]);
  }
  mesh.faces.reserve(static_cast<std::size_t>(nf));
  for (long long f = 0; f < nf; ++f) {
    if (!next_line(line))
      throw InputError(path + ": file ends after " + std::to_string(f) + " of " +
                       std::to_string(nf) + " faces");
    std::istringstream ls(line);
    long long n = 0;
    if (!(ls >> n) || n < 0)
      throw InputError(path + ": face " + std::to_string(f) + " has no corner count");
    // Each corner takes at least 2 bytes of the line (" 7").
    if (static_cast<unsigned long long>(n) > line.size() / 2)
      throw InputError(path + ": face " + std::to_string(f) + " declares " + std::to_string(n) +
                       " corners; its " + std::to_string(line.size()) +
                       "-byte line holds at most " + std::to_string(line.size() / 2));
    std::vector<long long> idx(static_cast<std::size_t>(n));
    for (auto& i : idx) {
      if (!(ls >> i))
        throw InputError(path + ": face " + std::to_string(f) + " has fewer than " +
                         std::to_string(n) + " indices");
      if (i < 0 || i >= nv)
        throw InputError(path + ": face " + std::to_string(f) + " names vertex " +
                         std::to_string(i) + " of " + std::to_string(nv));
    }
    if (n < 3) continue;
    if (n > 3) ++info.polygons_split;
    for (long long k = 1; k + 1 < n; ++k)
      mesh.faces.push_back(
          {static_cast<int>(idx[0]), static_cast<int>(idx[k]), static_cast<int>(idx[k + 1])});
  }
  return mesh;
}

// OBJ through our own reader: assimp reads "nan" as 0 and un-indexes the vertices.
SurfaceMesh read_obj(const std::string& path, MeshReadInfo& info) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  SurfaceMesh mesh;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string where = path + ":" + std::to_string(line_number);
    std::istringstream ls(line);
    std::string kind;
    if (!(ls >> kind)) continue;
    if (kind == "v") {
      std::string tok[3];
      if (!(ls >> tok[0] >> tok[1] >> tok[2]))
        throw InputError(where + ": vertex has fewer than 3 coordinates");
      double c[3];
      for (int k = 0; k < 3; ++k)
        if (!parse_number(tok[k], c[k]))
          throw InputError(where + ": '" + printable_text(tok[k], 40) + "' is not a number");
      mesh.vertices.emplace_back(c[0], c[1], c[2]);
    } else if (kind == "f") {
      std::vector<long long> idx;
      std::string tok;
      while (ls >> tok) {
        const std::string first = tok.substr(0, tok.find('/'));
        char* end = nullptr;
        const long long i = std::strtoll(first.c_str(), &end, 10);
        if (first.empty() || *end != '\0' || i == 0)
          throw InputError(where + ": bad face corner '" + printable_text(tok, 40) + "'");
        const long long n = static_cast<long long>(mesh.vertices.size());
        const long long zero_based = i > 0 ? i - 1 : n + i;
        if (zero_based < 0 || zero_based >= n)
          throw InputError(where + ": face names vertex " + printable_text(first, 40) + " of " +
                           std::to_string(n));
        idx.push_back(zero_based);
      }
      if (idx.size() < 3) continue;
      if (idx.size() > 3) ++info.polygons_split;
      for (std::size_t k = 1; k + 1 < idx.size(); ++k)
        mesh.faces.push_back(
            {static_cast<int>(idx[0]), static_cast<int>(idx[k]), static_cast<int>(idx[k + 1])});
      if (mesh.faces.size() > kMaxMeshFaces)
        throw InputError(path + ": more than " + std::to_string(kMaxMeshFaces) +
                         " faces (the limit)");
    }
  }
  return mesh;
}

// assimp reads "nan" and "inf" in ASCII STL and PLY as 0: find such tokens first.
void reject_non_finite_tokens(const std::string& path, const std::string& format) {
  std::ifstream in(path, std::ios::binary);
  std::string head(5, '\0');
  in.read(head.data(), 5);
  const bool ascii =
      (format == "stl" && head == "solid") || (format == "ply" && head.compare(0, 3, "ply") == 0);
  if (!ascii) return;
  in.seekg(0);
  std::string line;
  bool in_body = format == "stl";
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!in_body) {
      if (line.rfind("format", 0) == 0 && line.find("ascii") == std::string::npos) return;
      in_body = line.rfind("end_header", 0) == 0;
      continue;
    }
    std::istringstream ls(line);
    std::string tok;
    while (ls >> tok) {
      std::string t = tok;
      std::transform(t.begin(), t.end(), t.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.erase(0, 1);
      if (t == "nan" || t == "inf" || t == "infinity")
        throw InputError(path + ":" + std::to_string(line_number) + ": '" + tok +
                         "' is a NaN or infinite coordinate");
    }
  }
}

SurfaceMesh read_with_assimp(const std::string& path, MeshReadInfo& info) {
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (!scene || !scene->mRootNode) {
    std::string why = importer.GetErrorString();
    std::replace(why.begin(), why.end(), '\n', ' ');
    throw InputError(path + ": cannot read (" + (why.empty() ? "unknown reason" : why) + ")");
  }
  SurfaceMesh mesh;
  append_node(scene, scene->mRootNode, aiMatrix4x4(), mesh, info, path);
  return mesh;
}

}  // namespace

std::uint64_t max_reader_memory() {
  const char* text = std::getenv("CAGEBENCH_MAX_MEMORY");
  if (!text || !*text) return kDefaultMaxReaderMemory;
  char* end = nullptr;
  errno = 0;
  const unsigned long long value = std::strtoull(text, &end, 10);
  if (text[0] == '-' || *end != '\0' || errno == ERANGE || value == 0)
    throw InputError(
        std::string("CAGEBENCH_MAX_MEMORY: expected a positive number of bytes (got '") + text +
        "')");
  return value;
}

void check_coordinates(const Vec3& p, const std::string& what, const std::string& point) {
  if (!p.allFinite()) throw InputError(what + ": " + point + " has a NaN or infinite coordinate");
  if (p.cwiseAbs().maxCoeff() > kMaxCoordinate)
    throw InputError(what + ": " + point + " has a coordinate of magnitude " +
                     number_text(p.cwiseAbs().maxCoeff()) + ", beyond the " +
                     number_text(kMaxCoordinate) +
                     " this program computes with (areas and volumes would overflow): rescale "
                     "the object");
}

void validate_mesh(const SurfaceMesh& mesh, const std::string& what) {
  if (mesh.vertices.empty() || mesh.faces.empty())
    throw InputError(what + ": empty mesh (" + std::to_string(mesh.vertices.size()) +
                     " vertices, " + std::to_string(mesh.faces.size()) + " faces)");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    check_coordinates(mesh.vertices[i], what, "vertex " + std::to_string(i));
  const int n = static_cast<int>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int v : mesh.faces[f])
      if (v < 0 || v >= n)
        throw InputError(what + ": face " + std::to_string(f) + " names vertex " +
                         std::to_string(v) + " of " + std::to_string(n));
}

SurfaceMesh read_mesh(const std::string& path, MeshReadInfo* info_out) {
  const std::uintmax_t size = regular_file_size(path);
  const std::string ext = lower_extension(path);
  const auto format = known_formats().find(ext);
  if (format == known_formats().end())
    throw InputError(path + ": unknown mesh format '." + printable_text(ext, 40) +
                     "' (known: .off .obj .stl .ply .gltf .glb .dae; point clouds .xyz .pts .ply "
                     ".pcd)");
  if (size == 0) throw InputError(path + ": empty file");

  MeshReadInfo info;
  info.format = format->second;
  SurfaceMesh mesh;
  if (info.format == "off") {
    mesh = read_off(path, size, info);
  } else if (info.format == "obj") {
    mesh = read_obj(path, info);
  } else {
    if (info.format == "stl") check_stl_size(path, size);
    if (info.format == "ply") check_ply_counts(path, size);
    if (info.format == "gltf") check_glb_lengths(path, size);
    if (info.format == "dae") check_collada_numbers(path, size);
    reject_non_finite_tokens(path, info.format);
    mesh = read_with_assimp(path, info);
    // assimp splits vertices per face (and STL stores every triangle apart): re-index them.
    info.welded_vertices = weld_identical_positions(mesh);
  }
  validate_mesh(mesh, path);
  if (info_out) *info_out = info;
  return mesh;
}

void write_mesh(const std::string& path, const SurfaceMesh& mesh) {
  const std::string ext = lower_extension(path);
  std::ostringstream out;
  out.precision(17);
  if (ext == "off") {
    out << "OFF\n" << mesh.vertices.size() << ' ' << mesh.faces.size() << " 0\n";
    for (const Vec3& p : mesh.vertices) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    for (const auto& f : mesh.faces) out << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  } else if (ext == "obj") {
    for (const Vec3& p : mesh.vertices)
      out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    for (const auto& f : mesh.faces)
      out << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
  } else if (ext == "stl") {
    std::string header(80, ' ');
    header.replace(0, 9, "cagebench");
    out.write(header.data(), 80);
    const std::uint32_t n = static_cast<std::uint32_t>(mesh.faces.size());
    out.write(reinterpret_cast<const char*>(&n), 4);
    for (const auto& f : mesh.faces) {
      const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
      Vec3 normal = (b - a).cross(c - a);
      if (normal.norm() > 0) normal.normalize();
      float values[12];
      for (int k = 0; k < 3; ++k) {
        values[k] = static_cast<float>(normal[k]);
        values[3 + k] = static_cast<float>(a[k]);
        values[6 + k] = static_cast<float>(b[k]);
        values[9 + k] = static_cast<float>(c[k]);
      }
      out.write(reinterpret_cast<const char*>(values), sizeof(values));
      const std::uint16_t attribute = 0;
      out.write(reinterpret_cast<const char*>(&attribute), 2);
    }
  } else {
    throw InputError(path + ": cannot write meshes as '." + ext + "' (use .off, .obj or .stl)");
  }
  write_file_atomic(path, out.str());
}

}  // namespace cagebench
