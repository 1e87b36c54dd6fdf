#include "cagebench/mesh/io.hpp"

#include "cagebench/base/atomic_file.hpp"
#include "cagebench/base/error.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace cagebench {
namespace {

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
SurfaceMesh read_off(const std::string& path, MeshReadInfo& info) {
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
    throw InputError(path + ": not an OFF file (first word '" + magic + "')");
  if (magic.find('4') != std::string::npos || magic.find('n') != std::string::npos)
    throw InputError(path + ": OFF variant '" + magic + "' is not three-dimensional");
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
          throw InputError(where + ": '" + tok[k] + "' is not a number");
      mesh.vertices.emplace_back(c[0], c[1], c[2]);
    } else if (kind == "f") {
      std::vector<long long> idx;
      std::string tok;
      while (ls >> tok) {
        const std::string first = tok.substr(0, tok.find('/'));
        char* end = nullptr;
        const long long i = std::strtoll(first.c_str(), &end, 10);
        if (first.empty() || *end != '\0' || i == 0)
          throw InputError(where + ": bad face corner '" + tok + "'");
        const long long n = static_cast<long long>(mesh.vertices.size());
        const long long zero_based = i > 0 ? i - 1 : n + i;
        if (zero_based < 0 || zero_based >= n)
          throw InputError(where + ": face names vertex " + std::to_string(i) + " of " +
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

void validate_mesh(const SurfaceMesh& mesh, const std::string& what) {
  if (mesh.vertices.empty() || mesh.faces.empty())
    throw InputError(what + ": empty mesh (" + std::to_string(mesh.vertices.size()) +
                     " vertices, " + std::to_string(mesh.faces.size()) + " faces)");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      throw InputError(what + ": vertex " + std::to_string(i) +
                       " has a NaN or infinite coordinate");
  const int n = static_cast<int>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int v : mesh.faces[f])
      if (v < 0 || v >= n)
        throw InputError(what + ": face " + std::to_string(f) + " names vertex " +
                         std::to_string(v) + " of " + std::to_string(n));
}

SurfaceMesh read_mesh(const std::string& path, MeshReadInfo* info_out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": no such file");
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": not a regular file");
  const std::string ext = lower_extension(path);
  const auto format = known_formats().find(ext);
  if (format == known_formats().end())
    throw InputError(path + ": unknown mesh format '." + ext +
                     "' (known: .off .obj .stl .ply .gltf .glb .dae)");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (size == 0) throw InputError(path + ": empty file");

  MeshReadInfo info;
  info.format = format->second;
  SurfaceMesh mesh;
  if (info.format == "off") {
    mesh = read_off(path, info);
  } else if (info.format == "obj") {
    mesh = read_obj(path, info);
  } else {
    if (info.format == "stl") check_stl_size(path, size);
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
