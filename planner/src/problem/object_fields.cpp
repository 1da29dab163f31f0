#include "graspga/planner/problem/object_fields.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "graspga/core/parallel.hpp"

namespace graspga {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// 1D squared distance transform with argument tracking (Felzenszwalb & Huttenlocher 2012):
/// d[p] = min_q (p - q)^2 + f[q]; arg[p] = label of the minimising q.
void dt1d(const float* f, const std::int32_t* label, int n, float* d, std::int32_t* arg, std::vector<int>& v,
          std::vector<float>& z) {
  v.resize(static_cast<std::size_t>(n));
  z.resize(static_cast<std::size_t>(n) + 1);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;
    if (k < 0) {  // the first parabola covers everything
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    auto meet = [&](int r) { return ((f[q] + float(q) * q) - (f[r] + float(r) * r)) / (2.f * float(q - r)); };
    float s = meet(v[static_cast<std::size_t>(k)]);
    while (s <= z[static_cast<std::size_t>(k)]) {  // z[0] = -inf ends the loop at k = 0
      --k;
      s = meet(v[static_cast<std::size_t>(k)]);
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = s;
    z[static_cast<std::size_t>(k) + 1] = kInf;
  }
  if (k < 0) {
    for (int p = 0; p < n; ++p) {
      d[p] = kInf;
      arg[p] = -1;
    }
    return;
  }
  int j = 0;
  for (int p = 0; p < n; ++p) {
    while (z[static_cast<std::size_t>(j) + 1] < static_cast<float>(p)) ++j;
    const int q = v[static_cast<std::size_t>(j)];
    d[p] = float(p - q) * float(p - q) + f[q];
    arg[p] = label[q];
  }
}

/// Separable 3D transform: f holds 0 at seeded cells (label = seed id), inf elsewhere.
void edt3d(const GridSpec& g, std::vector<float>& f, std::vector<std::int32_t>& label, int threads) {
  for (int axis = 0; axis < 3; ++axis) {
    const int n = g.dims[axis];
    // The lines along `axis` are independent: those of each plane b on any worker, with
    // that worker's buffers (each line is computed alone: the same field for any split or
    // order). Within a plane the lines go along a; x (contiguous in memory) is never b, so
    // that neighbouring lines share cache lines: planes of z for the lines along x and y.
    const int a = axis == 0 ? 1 : 0, b = axis == 2 ? 1 : 2;
    struct Buffers {
      std::vector<int> v;
      std::vector<float> z, fin, dout;
      std::vector<std::int32_t> lin, lout;
    };
    std::vector<Buffers> buffers(worker_count(static_cast<std::size_t>(g.dims[b]), threads));
    for (Buffers& B : buffers) {
      B.fin.resize(static_cast<std::size_t>(n));
      B.dout.resize(static_cast<std::size_t>(n));
      B.lin.resize(static_cast<std::size_t>(n));
      B.lout.resize(static_cast<std::size_t>(n));
    }
    parallel_for(static_cast<std::size_t>(g.dims[b]), threads, [&](std::size_t plane, std::size_t w) {
      Buffers& B = buffers[w];
      Eigen::Vector3i c;
      c[b] = static_cast<int>(plane);
      for (int ia = 0; ia < g.dims[a]; ++ia) {
        c[a] = ia;
        for (int i = 0; i < n; ++i) {
          c[axis] = i;
          const std::size_t k = g.linear(c);
          B.fin[static_cast<std::size_t>(i)] = f[k];
          B.lin[static_cast<std::size_t>(i)] = label[k];
        }
        dt1d(B.fin.data(), B.lin.data(), n, B.dout.data(), B.lout.data(), B.v, B.z);
        for (int i = 0; i < n; ++i) {
          c[axis] = i;
          const std::size_t k = g.linear(c);
          f[k] = B.dout[static_cast<std::size_t>(i)];
          label[k] = B.lout[static_cast<std::size_t>(i)];
        }
      }
    });
  }
}

void bounds(const std::vector<Eigen::Vector3f>& pts, Eigen::Vector3f& lo, Eigen::Vector3f& hi) {
  lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  hi = -lo;
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
}

}  // namespace

GridSpec GridSpec::around(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, float margin, float h) {
  GridSpec g;
  g.cell_m = h;
  g.origin = lo - Eigen::Vector3f::Constant(margin);
  const Eigen::Vector3f span = hi - lo + Eigen::Vector3f::Constant(2 * margin);
  g.dims = (span / h).array().ceil().cast<int>() + 1;
  return g;
}

Eigen::Vector3i GridSpec::cell_of(const Eigen::Vector3f& p) const {
  Eigen::Vector3i c = ((p - origin) / cell_m).array().round().cast<int>();
  return c.cwiseMax(Eigen::Vector3i::Zero()).cwiseMin(dims - Eigen::Vector3i::Ones());
}

ClosestPointGrid::ClosestPointGrid(const std::vector<Eigen::Vector3f>& points, float margin, float h, float band,
                                   int threads)
    : points_(points), exact_band_m_(band) {
  if (points_.empty()) return;
  Eigen::Vector3f lo, hi;
  bounds(points_, lo, hi);
  // Buckets for the exact search: cell index from floor((p - origin) / bucket).
  buckets_ = GridSpec::around(lo, hi, bucket_m_, bucket_m_);
  bucket_start_.assign(buckets_.size() + 1, 0);
  std::vector<std::size_t> key(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const Eigen::Vector3i c = ((points_[i] - buckets_.origin) / bucket_m_).array().floor().cast<int>();
    key[i] = buckets_.linear(c.cwiseMax(0).cwiseMin(buckets_.dims - Eigen::Vector3i::Ones()));
    ++bucket_start_[key[i] + 1];
  }
  for (std::size_t k = 0; k < buckets_.size(); ++k) bucket_start_[k + 1] += bucket_start_[k];
  bucket_points_.resize(points_.size());
  std::vector<std::int32_t> fill(bucket_start_.begin(), bucket_start_.end() - 1);
  for (std::size_t i = 0; i < points_.size(); ++i)
    bucket_points_[static_cast<std::size_t>(fill[key[i]]++)] = static_cast<std::int32_t>(i);
  spec_ = GridSpec::around(lo, hi, margin, h);
  std::vector<float> f(spec_.size(), kInf);
  nearest_.assign(spec_.size(), -1);
  // Seed each occupied cell with the point nearest its centre.
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const Eigen::Vector3i c = spec_.cell_of(points_[i]);
    const std::size_t k = spec_.linear(c);
    const float d = (points_[i] - spec_.centre(c)).squaredNorm();
    if (nearest_[k] < 0 || d < (points_[static_cast<std::size_t>(nearest_[k])] - spec_.centre(c)).squaredNorm()) {
      nearest_[k] = static_cast<std::int32_t>(i);
      f[k] = 0;
    }
  }
  edt3d(spec_, f, nearest_, threads);
}

int ClosestPointGrid::nearest(const Eigen::Vector3f& p) const {
  const Eigen::Vector3i c = spec_.cell_of(p);
  int best = nearest_[spec_.linear(c)];
  float best_d = (points_[static_cast<std::size_t>(best)] - p).squaredNorm();
  static const int nb[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& o : nb) {  // the face neighbours' seeds are candidates too
    const Eigen::Vector3i n = c + Eigen::Vector3i(o[0], o[1], o[2]);
    if ((n.array() < 0).any() || (n.array() >= spec_.dims.array()).any()) continue;
    const int cand = nearest_[spec_.linear(n)];
    const float d = (points_[static_cast<std::size_t>(cand)] - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = cand;
    }
  }
  if (best_d > exact_band_m_ * exact_band_m_) return best;
  // Near the surface: every point within the current best distance, bucket by bucket.
  const float r = std::sqrt(best_d);
  const Eigen::Vector3i lo =
      ((p - buckets_.origin).array() - r).cwiseQuotient(Eigen::Array3f::Constant(bucket_m_)).floor().cast<int>().max(0);
  const Eigen::Vector3i hi = ((p - buckets_.origin).array() + r)
                                 .cwiseQuotient(Eigen::Array3f::Constant(bucket_m_))
                                 .floor()
                                 .cast<int>()
                                 .min((buckets_.dims - Eigen::Vector3i::Ones()).array());
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const std::size_t k = buckets_.linear({x, y, z});
        for (std::int32_t j = bucket_start_[k]; j < bucket_start_[k + 1]; ++j) {
          const int cand = bucket_points_[static_cast<std::size_t>(j)];
          const float d = (points_[static_cast<std::size_t>(cand)] - p).squaredNorm();
          if (d < best_d) {
            best_d = d;
            best = cand;
          }
        }
      }
  return best;
}

SignedDistanceGrid::SignedDistanceGrid(const TriangleMesh& mesh, float margin, float h, int threads) {
  if (mesh.empty()) return;
  Eigen::Vector3f lo, hi;
  bounds(mesh.vertices, lo, hi);
  spec_ = GridSpec::around(lo, hi, margin, h);
  // Unsigned distance: to dense surface samples (spacing about h / 2).
  const std::size_t n =
      static_cast<std::size_t>(std::clamp(mesh.surface_area() / (0.25 * double(h) * h), 1000.0, 400000.0));
  std::vector<Eigen::Vector3f> samples = sample_surface(mesh, n, 7);
  for (const auto& v : mesh.vertices) samples.push_back(v);
  std::vector<float> f(spec_.size(), kInf);
  std::vector<std::int32_t> label(spec_.size(), -1);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector3i c = spec_.cell_of(samples[i]);
    const std::size_t k = spec_.linear(c);
    if (label[k] < 0 || (samples[i] - spec_.centre(c)).squaredNorm() <
                            (samples[static_cast<std::size_t>(label[k])] - spec_.centre(c)).squaredNorm()) {
      label[k] = static_cast<std::int32_t>(i);
      f[k] = 0;
    }
  }
  edt3d(spec_, f, label, threads);
  sdf_.resize(spec_.size());
  for (int z = 0; z < spec_.dims.z(); ++z)
    for (int y = 0; y < spec_.dims.y(); ++y)
      for (int x = 0; x < spec_.dims.x(); ++x) {
        const Eigen::Vector3i c(x, y, z);
        const std::size_t k = spec_.linear(c);
        sdf_[k] = (samples[static_cast<std::size_t>(label[k])] - spec_.centre(c)).norm();
      }
  // Sign: parity of crossings along +z through each column's centre.
  std::vector<std::vector<int>> column_tris(static_cast<std::size_t>(spec_.dims.x()) * spec_.dims.y());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    Eigen::Vector3f tlo = mesh.vertices[tri[0]], thi = tlo;
    for (int k = 1; k < 3; ++k) {
      tlo = tlo.cwiseMin(mesh.vertices[tri[k]]);
      thi = thi.cwiseMax(mesh.vertices[tri[k]]);
    }
    const int x0 = std::max(0, static_cast<int>(std::floor((tlo.x() - spec_.origin.x()) / h)));
    const int x1 = std::min(spec_.dims.x() - 1, static_cast<int>(std::ceil((thi.x() - spec_.origin.x()) / h)));
    const int y0 = std::max(0, static_cast<int>(std::floor((tlo.y() - spec_.origin.y()) / h)));
    const int y1 = std::min(spec_.dims.y() - 1, static_cast<int>(std::ceil((thi.y() - spec_.origin.y()) / h)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        column_tris[static_cast<std::size_t>(y) * spec_.dims.x() + x].push_back(static_cast<int>(t));
  }
  std::vector<float> hits;
  for (int y = 0; y < spec_.dims.y(); ++y)
    for (int x = 0; x < spec_.dims.x(); ++x) {
      const auto& tris = column_tris[static_cast<std::size_t>(y) * spec_.dims.x() + x];
      if (tris.empty()) continue;
      // A tiny offset keeps rays off shared edges and vertices.
      const float px = spec_.origin.x() + h * x + 1.3e-6f, py = spec_.origin.y() + h * y + 0.7e-6f;
      hits.clear();
      for (int t : tris) {
        const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
        const Eigen::Vector3f& a = mesh.vertices[tri[0]];
        const Eigen::Vector3f& b = mesh.vertices[tri[1]];
        const Eigen::Vector3f& c = mesh.vertices[tri[2]];
        const float det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
        if (std::abs(det) < 1e-14f) continue;
        const float w1 = ((px - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (py - a.y())) / det;
        const float w2 = ((b.x() - a.x()) * (py - a.y()) - (px - a.x()) * (b.y() - a.y())) / det;
        const float w0 = 1 - w1 - w2;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        hits.push_back(w0 * a.z() + w1 * b.z() + w2 * c.z());
      }
      std::sort(hits.begin(), hits.end());
      for (std::size_t k = 0; k + 1 < hits.size(); k += 2)
        for (int z = 0; z < spec_.dims.z(); ++z) {
          const float pz = spec_.origin.z() + h * z;
          if (pz > hits[k] && pz < hits[k + 1]) sdf_[spec_.linear({x, y, z})] *= -1.f;
        }
    }
  update_slope_bound();
}

void SignedDistanceGrid::refine(const SurfaceClosestPoint& surface, float band) {
  if (surface.empty() || sdf_.empty()) return;
  for (int z = 0; z < spec_.dims.z(); ++z)
    for (int y = 0; y < spec_.dims.y(); ++y)
      for (int x = 0; x < spec_.dims.x(); ++x) {
        float& v = sdf_[spec_.linear({x, y, z})];
        if (std::abs(v) > band) continue;
        const Eigen::Vector3f c = spec_.centre({x, y, z});
        const float d = (surface.nearest(c) - c).norm();
        v = v < 0 ? -d : d;
      }
  update_slope_bound();
}

void SignedDistanceGrid::update_slope_bound() {
  // In a cell, d/dx of the trilinear interpolant is a bilinear blend of the cell's four
  // x-edge differences (over h), so it is at most the largest of them; the same for y and z.
  const Eigen::Vector3i& n = spec_.dims;
  float worst2 = 0;
  for (int z = 0; z + 1 < n.z(); ++z)
    for (int y = 0; y + 1 < n.y(); ++y)
      for (int x = 0; x + 1 < n.x(); ++x) {
        float m[3] = {0, 0, 0};
        for (int b = 0; b < 2; ++b)
          for (int a = 0; a < 2; ++a) {
            m[0] = std::max(
                m[0], std::abs(sdf_[spec_.linear({x + 1, y + a, z + b})] - sdf_[spec_.linear({x, y + a, z + b})]));
            m[1] = std::max(
                m[1], std::abs(sdf_[spec_.linear({x + a, y + 1, z + b})] - sdf_[spec_.linear({x + a, y, z + b})]));
            m[2] = std::max(
                m[2], std::abs(sdf_[spec_.linear({x + a, y + b, z + 1})] - sdf_[spec_.linear({x + a, y + b, z})]));
          }
        worst2 = std::max(worst2, m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
      }
  // Outside the grid distance() adds the (1-Lipschitz) distance to the box to the value at
  // the clamped point; a little extra for float rounding.
  slope_bound_ = 1.001f * (1.0f + std::sqrt(worst2) / spec_.cell_m);
}

Eigen::Vector3f SignedDistanceGrid::normal(const Eigen::Vector3f& p, float step_m) const {
  const float h = step_m > 0 ? step_m : 0.5f * spec_.cell_m;
  Eigen::Vector3f g;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3f e = Eigen::Vector3f::Zero();
    e[i] = h;
    g[i] = distance(p + e) - distance(p - e);
  }
  const float n = g.norm();
  return n > 0 ? Eigen::Vector3f(g / n) : Eigen::Vector3f::UnitZ();
}

float SignedDistanceGrid::distance(const Eigen::Vector3f& p) const {
  const Eigen::Vector3f u = (p - spec_.origin) / spec_.cell_m;
  const Eigen::Vector3f top = (spec_.dims - Eigen::Vector3i::Ones()).cast<float>();
  const Eigen::Vector3f q = u.cwiseMax(Eigen::Vector3f::Zero()).cwiseMin(top);
  const float outside = (u - q).norm() * spec_.cell_m;
  const Eigen::Vector3i c0 =
      q.array().floor().cast<int>().min((spec_.dims - 2 * Eigen::Vector3i::Ones()).array()).max(0);
  const Eigen::Vector3f t = q - c0.cast<float>();
  auto at = [&](int dx, int dy, int dz) { return sdf_[spec_.linear(c0 + Eigen::Vector3i(dx, dy, dz))]; };
  const float c00 = at(0, 0, 0) * (1 - t.x()) + at(1, 0, 0) * t.x();
  const float c10 = at(0, 1, 0) * (1 - t.x()) + at(1, 1, 0) * t.x();
  const float c01 = at(0, 0, 1) * (1 - t.x()) + at(1, 0, 1) * t.x();
  const float c11 = at(0, 1, 1) * (1 - t.x()) + at(1, 1, 1) * t.x();
  const float v = (c00 * (1 - t.y()) + c10 * t.y()) * (1 - t.z()) + (c01 * (1 - t.y()) + c11 * t.y()) * t.z();
  return outside > 0 ? outside + std::abs(v) : v;
}

}  // namespace graspga

namespace graspga {

SurfaceClosestPoint::SurfaceClosestPoint(const TriangleMesh& mesh, float margin, float h, float band, int threads)
    : exact_band_m_(band) {
  if (mesh.empty()) return;
  tri_.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tri_.push_back({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]});
  Eigen::Vector3f lo, hi;
  bounds(mesh.vertices, lo, hi);
  spec_ = GridSpec::around(lo, hi, margin, h);
  // Surface samples at about h / 2 (a barycentric lattice on each triangle), labelled with
  // their triangle; each cell seeded with the sample nearest its centre.
  // While seeding, f holds the seed's squared distance to its cell's centre (infinite in
  // cells without one); then 0 at the seeds, as the transform wants. The transform carries
  // the seeds' triangles themselves as its labels: each cell gets the triangle of its
  // nearest seed cell.
  const float spacing = 0.5f * h;
  std::vector<float> f(spec_.size(), kInf);
  cell_tri_.assign(spec_.size(), -1);
  for (std::size_t t = 0; t < tri_.size(); ++t) {
    const Tri& T = tri_[t];
    const float edge = std::max({(T.b - T.a).norm(), (T.c - T.b).norm(), (T.a - T.c).norm()});
    const int n = std::clamp(static_cast<int>(std::ceil(edge / spacing)), 1, 4096);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const Eigen::Vector3f q = T.a + (T.b - T.a) * (float(i) / n) + (T.c - T.a) * (float(j) / n);
        const Eigen::Vector3i c = spec_.cell_of(q);
        const std::size_t k = spec_.linear(c);
        const float d2 = (q - spec_.centre(c)).squaredNorm();
        if (cell_tri_[k] < 0 || d2 < f[k]) {
          cell_tri_[k] = static_cast<std::int32_t>(t);
          f[k] = d2;
        }
      }
  }
  for (std::size_t k = 0; k < spec_.size(); ++k)
    if (cell_tri_[k] >= 0) f[k] = 0;
  edt3d(spec_, f, cell_tri_, threads);

  // Triangles bucketed by their boxes, for gathering the candidates of band cells.
  const float bucket = 4 * h;
  const GridSpec buckets = GridSpec::around(lo, hi, bucket, bucket);
  auto bucket_of = [&](const Eigen::Vector3f& p) {
    return ((p - buckets.origin) / bucket)
        .array()
        .floor()
        .cast<int>()
        .max(0)
        .min((buckets.dims - Eigen::Vector3i::Ones()).array());
  };
  std::vector<std::int32_t> b_start(buckets.size() + 1, 0), b_tri;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::int32_t> fill(b_start.begin(), b_start.end() - 1);
    for (std::size_t t = 0; t < tri_.size(); ++t) {
      const Tri& T = tri_[t];
      const Eigen::Vector3i a = bucket_of(T.a.cwiseMin(T.b).cwiseMin(T.c));
      const Eigen::Vector3i b = bucket_of(T.a.cwiseMax(T.b).cwiseMax(T.c));
      for (int z = a.z(); z <= b.z(); ++z)
        for (int y = a.y(); y <= b.y(); ++y)
          for (int x = a.x(); x <= b.x(); ++x) {
            const std::size_t k = buckets.linear({x, y, z});
            if (pass == 0)
              ++b_start[k + 1];
            else
              b_tri[static_cast<std::size_t>(fill[k]++)] = static_cast<std::int32_t>(t);
          }
    }
    if (pass == 0) {
      for (std::size_t k = 0; k < buckets.size(); ++k) b_start[k + 1] += b_start[k];
      b_tri.resize(static_cast<std::size_t>(b_start.back()));
    }
  }
  // Band cells: every triangle within d(centre) + sqrt(3) h of the centre can be the nearest
  // to some point of the cell (|p - centre| <= sqrt(3) h / 2), and no other can.
  const float slack = std::sqrt(3.f) * h;
  // The cells in contiguous parts, one per worker: each part's candidates are its own,
  // concatenated in cell order afterwards (the same field as one pass over the cells).
  auto near_surface = [&](std::size_t k) { return std::sqrt(f[k]) * h <= band + 2 * h; };
  // Each cell's candidate count goes to cand_start_[k + 1] (the parts' cells are disjoint),
  // made offsets afterwards.
  cand_start_.assign(spec_.size() + 1, 0);
  struct Part {
    std::vector<std::int32_t> cand;
    std::vector<float> cand_d;
  };
  auto band_cells = [&](std::size_t k0, std::size_t k1, Part& out) {
    std::vector<std::int32_t> stamp(tri_.size(), -1);
    std::vector<std::pair<float, std::int32_t>> found;
    for (std::size_t k = k0; k < k1; ++k) {
      const Eigen::Vector3i c(static_cast<int>(k % static_cast<std::size_t>(spec_.dims.x())),
                              static_cast<int>((k / static_cast<std::size_t>(spec_.dims.x())) % spec_.dims.y()),
                              static_cast<int>(k / (static_cast<std::size_t>(spec_.dims.x()) * spec_.dims.y())));
      // The transform's distance (to the nearest seed cell, in cells) is within a cell of the
      // centre's distance to its seed: far cells are skipped without a triangle test.
      if (!near_surface(k)) continue;
      const Eigen::Vector3f centre = spec_.centre(c);
      float d2 = 0;
      on_triangle(centre, cell_tri_[k], d2);
      const float upper = std::sqrt(d2);  // a triangle's distance: at least the nearest one's
      if (upper > band) continue;
      const float r = upper + slack;
      const Eigen::Vector3i a = bucket_of(centre - Eigen::Vector3f::Constant(r));
      const Eigen::Vector3i b = bucket_of(centre + Eigen::Vector3f::Constant(r));
      found.clear();
      float best = kInf;
      for (int z = a.z(); z <= b.z(); ++z)
        for (int y = a.y(); y <= b.y(); ++y)
          for (int x = a.x(); x <= b.x(); ++x) {
            const std::size_t bk = buckets.linear({x, y, z});
            for (std::int32_t j = b_start[bk]; j < b_start[bk + 1]; ++j) {
              const std::int32_t t = b_tri[static_cast<std::size_t>(j)];
              if (stamp[static_cast<std::size_t>(t)] == static_cast<std::int32_t>(k)) continue;
              stamp[static_cast<std::size_t>(t)] = static_cast<std::int32_t>(k);
              float td2 = 0;
              on_triangle(centre, t, td2);
              const float d = std::sqrt(td2);
              if (d > r) continue;
              found.emplace_back(d, t);
              best = std::min(best, d);
            }
          }
      std::sort(found.begin(), found.end());  // nearest first: a query's search ends sooner
      for (const auto& [d, t] : found) {
        if (d > best + slack + 1e-6f) break;
        out.cand.push_back(t);
        out.cand_d.push_back(d);
        ++cand_start_[k + 1];
      }
    }
  };
  // One part per worker, split where equal shares of the cells near the surface (those the
  // loop does not skip) lie before.
  const std::size_t cells = spec_.size();
  std::size_t near = 0;
  for (std::size_t k = 0; k < cells; ++k) near += near_surface(k);
  const std::size_t parts = worker_count(std::max<std::size_t>(near, 1), threads);
  std::vector<std::size_t> split(parts + 1, cells);
  split[0] = 0;
  for (std::size_t k = 0, seen = 0, p = 1; k < cells && p < parts; ++k) {
    seen += near_surface(k);
    if (seen * parts >= p * near) split[p++] = k + 1;
  }
  std::vector<Part> part(parts);
  parallel_for(parts, threads, [&](std::size_t i, std::size_t) { band_cells(split[i], split[i + 1], part[i]); });
  for (std::size_t k = 0; k < cells; ++k) cand_start_[k + 1] += cand_start_[k];
  cand_.reserve(static_cast<std::size_t>(cand_start_.back()));
  cand_d_.reserve(cand_.capacity());
  for (const Part& p : part) {
    cand_.insert(cand_.end(), p.cand.begin(), p.cand.end());
    cand_d_.insert(cand_d_.end(), p.cand_d.begin(), p.cand_d.end());
  }
}

Eigen::Vector3f SurfaceClosestPoint::on_triangle(const Eigen::Vector3f& p, std::int32_t t, float& d2) const {
  const Tri& T = tri_[static_cast<std::size_t>(t)];
  const Eigen::Vector3f q = closest_point_on_triangle(p, T.a, T.b, T.c);
  d2 = (q - p).squaredNorm();
  return q;
}

double SurfaceClosestPoint::mean_candidates() const {
  std::size_t cells = 0;
  for (std::size_t k = 0; k + 1 < cand_start_.size(); ++k) cells += cand_start_[k + 1] > cand_start_[k];
  return cells ? static_cast<double>(cand_.size()) / static_cast<double>(cells) : 0.0;
}

Eigen::Vector3f SurfaceClosestPoint::nearest(const Eigen::Vector3f& p) const {
  const Eigen::Vector3f u = (p - spec_.origin) / spec_.cell_m;
  const bool inside = (u.array() >= -0.5f).all() && (u.array() <= spec_.dims.cast<float>().array() - 0.5f).all();
  const Eigen::Vector3i c = spec_.cell_of(p);
  const std::size_t k = spec_.linear(c);
  Eigen::Vector3f best_q = Eigen::Vector3f::Zero();
  float best = kInf;
  if (inside && cand_start_[k] < cand_start_[k + 1]) {
    // Candidates by their distance to the centre, ascending: a triangle at d from the centre
    // is at least d - |p - centre| from p, so the search ends once that exceeds the best.
    const float off = (p - spec_.centre(c)).norm();
    for (std::int32_t j = cand_start_[k]; j < cand_start_[k + 1]; ++j) {
      const float lower = cand_d_[static_cast<std::size_t>(j)] - off;
      if (lower > 0 && lower * lower > best) break;
      float d2 = 0;
      const Eigen::Vector3f q = on_triangle(p, cand_[static_cast<std::size_t>(j)], d2);
      if (d2 < best) {
        best = d2;
        best_q = q;
      }
    }
    return best_q;
  }
  best_q = on_triangle(p, cell_tri_[k], best);
  static const int nb[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& o : nb) {
    const Eigen::Vector3i n = c + Eigen::Vector3i(o[0], o[1], o[2]);
    if ((n.array() < 0).any() || (n.array() >= spec_.dims.array()).any()) continue;
    const std::int32_t t = cell_tri_[spec_.linear(n)];
    if (t == cell_tri_[k]) continue;
    float d2 = 0;
    const Eigen::Vector3f q = on_triangle(p, t, d2);
    if (d2 < best) {
      best = d2;
      best_q = q;
    }
  }
  return best_q;
}

}  // namespace graspga
