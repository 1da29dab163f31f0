#include "graspga/core/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "graspga/core/atomic_file.hpp"
#include "graspga/core/error.hpp"

namespace graspga {

double TriangleMesh::surface_area() const {
  double a = 0;
  for (const auto& t : triangles)
    a += 0.5 * (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).cast<double>().norm();
  return a;
}

double TriangleMesh::signed_volume() const {
  double v = 0;
  for (const auto& t : triangles)
    v += vertices[t[0]].cast<double>().dot(vertices[t[1]].cast<double>().cross(vertices[t[2]].cast<double>())) / 6.0;
  return v;
}

std::size_t TriangleMesh::open_edge_count() const {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      int a = t[k], b = t[(k + 1) % 3];
      if (a > b) std::swap(a, b);
      ++uses[{a, b}];
    }
  std::size_t open = 0;
  for (const auto& [e, n] : uses) open += n != 2;
  return open;
}

void TriangleMesh::transform(const Eigen::Isometry3f& X) {
  for (auto& v : vertices) v = X * v;
}

void TriangleMesh::append(const TriangleMesh& o) {
  const int base = static_cast<int>(vertices.size());
  const bool colours = vertex_colors.size() == vertices.size() && o.vertex_colors.size() == o.vertices.size();
  vertices.insert(vertices.end(), o.vertices.begin(), o.vertices.end());
  if (colours)
    vertex_colors.insert(vertex_colors.end(), o.vertex_colors.begin(), o.vertex_colors.end());
  else
    vertex_colors.clear();
  for (const auto& t : o.triangles) triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

TriangleMesh make_revolution(const std::vector<Eigen::Vector2f>& profile, int segments) {
  TriangleMesh m;
  std::vector<std::vector<int>> ring(profile.size());
  for (std::size_t j = 0; j < profile.size(); ++j) {
    const float r = profile[j].x(), z = profile[j].y();
    if (r <= 0) {  // on the axis: one vertex
      ring[j].assign(static_cast<std::size_t>(segments), static_cast<int>(m.vertices.size()));
      m.vertices.emplace_back(0.f, 0.f, z);
      continue;
    }
    for (int i = 0; i < segments; ++i) {
      const float a = 2.f * static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(segments);
      ring[j].push_back(static_cast<int>(m.vertices.size()));
      m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  }
  for (std::size_t j = 0; j + 1 < profile.size(); ++j)
    for (int i = 0; i < segments; ++i) {
      const int i1 = (i + 1) % segments;
      const int a = ring[j][i], b = ring[j][i1], c = ring[j + 1][i1], d = ring[j + 1][i];
      if (a != b) m.triangles.push_back({a, b, c});
      if (c != d) m.triangles.push_back({a, c, d});
    }
  if (m.signed_volume() < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

TriangleMesh make_box(float sx, float sy, float sz) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.emplace_back((k & 1 ? 0.5f : -0.5f) * sx, (k & 2 ? 0.5f : -0.5f) * sy, k & 4 ? sz : 0.f);
  // Outward counter-clockwise faces.
  const int f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : f) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

void save_obj(const std::string& path, const TriangleMesh& m) {
  AtomicFile file(path);
  std::ofstream out(file.temp_path());
  if (!out) throw Error(ErrorKind::kOutput, path + ": cannot write OBJ file");
  out << "# graspga mesh, metres\n";
  out.precision(7);
  for (const auto& v : m.vertices) out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& t : m.triangles) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  out.close();
  if (!out) throw Error(ErrorKind::kOutput, path + ": cannot write (writing failed: is the disk full?)");
  file.commit();
}

void save_ply(const std::string& path, const TriangleMesh& m) {
  AtomicFile file(path);
  std::ofstream out(file.temp_path(), std::ios::binary);
  if (!out) throw Error(ErrorKind::kOutput, path + ": cannot write PLY file");
  const bool colours = m.vertex_colors.size() == m.vertices.size() && !m.vertices.empty();
  out << "ply\nformat binary_little_endian 1.0\ncomment graspga mesh, metres\nelement vertex " << m.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (colours) out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out << "element face " << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  // The body gathered in memory and written at once (one stream write per field cost
  // 30 ms on a 640 x 480 scene).
  const std::size_t vertex_bytes = 3 * sizeof(float) + (colours ? 3 : 0), face_bytes = 1 + 3 * sizeof(int);
  std::string body(m.vertices.size() * vertex_bytes + m.triangles.size() * face_bytes, '\0');
  char* at = body.data();
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    std::memcpy(at, m.vertices[i].data(), 3 * sizeof(float));
    at += 3 * sizeof(float);
    if (colours) {
      std::memcpy(at, m.vertex_colors[i].data(), 3);
      at += 3;
    }
  }
  for (const auto& t : m.triangles) {
    *at++ = 3;
    std::memcpy(at, t.data(), 3 * sizeof(int));
    at += 3 * sizeof(int);
  }
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
  out.close();
  if (!out) throw Error(ErrorKind::kOutput, path + ": cannot write (writing failed: is the disk full?)");
  file.commit();
}

TriangleMesh load_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorKind::kBadInput, path + ": cannot open OBJ file");
  TriangleMesh m;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.size() < 2) continue;
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "v") {
      Eigen::Vector3f v;
      if (!(ss >> v.x() >> v.y() >> v.z()))
        throw Error(ErrorKind::kBadInput, path + ":" + std::to_string(lineno) + ": expected 'v x y z'");
      m.vertices.push_back(v);
    } else if (tag == "f") {
      std::vector<int> idx;
      std::string tok;
      while (ss >> tok) {
        const int i = std::atoi(tok.c_str());  // "7/3/2" -> 7
        if (i == 0)
          throw Error(ErrorKind::kBadInput, path + ":" + std::to_string(lineno) + ": bad face index '" + tok + "'");
        idx.push_back(i > 0 ? i - 1 : static_cast<int>(m.vertices.size()) + i);
      }
      for (int i : idx)
        if (i < 0 || i >= static_cast<int>(m.vertices.size()))
          throw Error(ErrorKind::kBadInput, path + ":" + std::to_string(lineno) + ": face index out of range");
      for (std::size_t k = 2; k < idx.size(); ++k) m.triangles.push_back({idx[0], idx[k - 1], idx[k]});
    }
  }
  if (m.triangles.empty()) throw Error(ErrorKind::kBadInput, path + ": no faces in OBJ file");
  return m;
}

std::vector<Eigen::Vector3f> sample_surface(const TriangleMesh& m, std::size_t n, std::uint64_t seed) {
  std::vector<double> cum;
  cum.reserve(m.triangles.size());
  double total = 0;
  for (const auto& t : m.triangles) {
    total += 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
    cum.push_back(total);
  }
  std::vector<Eigen::Vector3f> out;
  if (total <= 0) return out;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = U(rng) * total;
    const std::size_t k =
        std::min<std::size_t>(std::lower_bound(cum.begin(), cum.end(), r) - cum.begin(), cum.size() - 1);
    const auto& t = m.triangles[k];
    double a = U(rng), b = U(rng);
    if (a + b > 1) {
      a = 1 - a;
      b = 1 - b;
    }
    out.push_back(m.vertices[t[0]] + static_cast<float>(a) * (m.vertices[t[1]] - m.vertices[t[0]]) +
                  static_cast<float>(b) * (m.vertices[t[2]] - m.vertices[t[0]]));
  }
  return out;
}

Eigen::Vector3f closest_point_on_triangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                          const Eigen::Vector3f& c) {
  // Voronoi regions of the vertices, edges and face (Ericson, Real-Time Collision Detection, 5.1.5).
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const float denom = 1.f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

float point_triangle_distance2(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                               const Eigen::Vector3f& c) {
  return (p - closest_point_on_triangle(p, a, b, c)).squaredNorm();
}

Eigen::Vector3f closest_point_on_mesh(const Eigen::Vector3f& p, const TriangleMesh& m) {
  Eigen::Vector3f best = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  float best2 = std::numeric_limits<float>::infinity();
  for (const auto& t : m.triangles) {
    const Eigen::Vector3f q = closest_point_on_triangle(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
    const float d2 = (q - p).squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      best = q;
    }
  }
  return best;
}

std::vector<float> distances_to_mesh(const std::vector<Eigen::Vector3f>& queries, const TriangleMesh& m) {
  struct Sphere {
    Eigen::Vector3f c;
    float r;
  };
  std::vector<Sphere> spheres;
  spheres.reserve(m.triangles.size());
  for (const auto& t : m.triangles) {
    const Eigen::Vector3f c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.f;
    float r = 0;
    for (int k = 0; k < 3; ++k) r = std::max(r, (m.vertices[t[k]] - c).norm());
    spheres.push_back({c, r});
  }
  std::vector<float> out(queries.size(), std::numeric_limits<float>::infinity());
  for (std::size_t q = 0; q < queries.size(); ++q) {
    float best2 = std::numeric_limits<float>::infinity();
    float best = best2;
    for (std::size_t k = 0; k < m.triangles.size(); ++k) {
      const float lower = (queries[q] - spheres[k].c).norm() - spheres[k].r;
      if (lower > 0 && lower > best) continue;
      const auto& t = m.triangles[k];
      const float d2 = point_triangle_distance2(queries[q], m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
      if (d2 < best2) {
        best2 = d2;
        best = std::sqrt(d2);
      }
    }
    out[q] = best;
  }
  return out;
}

DistanceStats summarize(std::vector<float> d) {
  DistanceStats s;
  s.count = d.size();
  if (d.empty()) return s;
  std::sort(d.begin(), d.end());
  double sum = 0;
  for (float x : d) sum += x;
  s.mean = sum / static_cast<double>(d.size());
  s.median = d[d.size() / 2];
  s.p90 = d[std::min(d.size() - 1, static_cast<std::size_t>(0.9 * static_cast<double>(d.size())))];
  s.max = d.back();
  return s;
}

}  // namespace graspga
