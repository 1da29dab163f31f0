#include "graspga/reconstruction/object_model.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "graspga/core/error.hpp"
#include "graspga/core/random.hpp"
#include "meshing.hpp"

namespace graspga {
namespace {

/// Integer cell key of a 3D or 2D grid, hashed.
struct CellHash {
  std::size_t operator()(const Eigen::Vector3i& k) const {
    return static_cast<std::size_t>(k.x()) * 73856093u ^ static_cast<std::size_t>(k.y()) * 19349663u ^
           static_cast<std::size_t>(k.z()) * 83492791u;
  }
};
struct CellEq {
  bool operator()(const Eigen::Vector3i& a, const Eigen::Vector3i& b) const { return a == b; }
};

Eigen::Vector3i cell_of(const Eigen::Vector3f& p, float h) {
  return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / h)), static_cast<int>(std::floor(p.y() / h)),
                         static_cast<int>(std::floor(p.z() / h)));
}

/// Occlusion test for mirrored points: the nearest observed range per viewing-direction bin.
class RangeMap {
 public:
  RangeMap(const std::vector<Eigen::Vector3f>& pts, float bin_rad) : bin_(bin_rad) {
    for (const auto& p : pts) {
      const auto k = key(p);
      auto it = min_range_.find(k);
      const float r = p.norm();
      if (it == min_range_.end() || r < it->second) min_range_[k] = r;
    }
  }
  /// True when `p` would be seen in front of the observed surface by more than `tol`.
  bool occludes_observed(const Eigen::Vector3f& p, float tol) const {
    auto it = min_range_.find(key(p));
    return it != min_range_.end() && p.norm() < it->second - tol;
  }

 private:
  Eigen::Vector3i key(const Eigen::Vector3f& p) const {
    return Eigen::Vector3i(static_cast<int>(std::floor(std::atan2(p.x(), p.z()) / bin_)),
                           static_cast<int>(std::floor(std::atan2(p.y(), p.z()) / bin_)), 0);
  }
  float bin_;
  std::unordered_map<Eigen::Vector3i, float, CellHash, CellEq> min_range_;
};

Eigen::Vector3f rotate_half_turn(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& n) {
  const Eigen::Vector3f q = a + n * n.dot(p - a);  // foot on the axis
  return 2.f * q - p;
}

/// A round object's axis from its visible arc: the observed points in horizontal bands of
/// `band_m` (heights along `n`), a circle fitted to each band's projection (Kasa's algebraic
/// fit) in the plane spanned by `e1` (from the camera, horizontal) and `e2`, relative to `c`.
/// A band counts when its fit is tight (RMS residual under 1.5 mm + 3% of the radius), its
/// radius is 8 to 150 mm, its centre lies behind its points and its points span at least
/// 70 degrees of the circle. Returns true, with the centre (along e1, e2), when the bands that
/// count hold at least half the points and their centres agree within 3 mm of their
/// weighted median: the object is round and this is where its axis is.
bool fit_round_axis(const std::vector<Eigen::Vector3f>& pts, std::size_t n_obs, const Eigen::Vector3f& c,
                    const Eigen::Vector3f& n, const Eigen::Vector3f& e1, const Eigen::Vector3f& e2, float band_m,
                    Eigen::Vector2f& centre) {
  std::unordered_map<int, std::vector<Eigen::Vector2f>> bands;
  for (std::size_t i = 0; i < n_obs; ++i) {
    const Eigen::Vector3f d = pts[i] - c;
    bands[static_cast<int>(std::floor(n.dot(d) / band_m))].emplace_back(d.dot(e1), d.dot(e2));
  }
  struct Fit {
    Eigen::Vector2f centre;
    std::size_t count;
  };
  std::vector<Fit> fits;
  for (const auto& [band, q] : bands) {
    if (q.size() < 40) continue;
    Eigen::MatrixXd A(q.size(), 3);
    Eigen::VectorXd b(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) {
      A(static_cast<Eigen::Index>(i), 0) = q[i].x();
      A(static_cast<Eigen::Index>(i), 1) = q[i].y();
      A(static_cast<Eigen::Index>(i), 2) = 1.0;
      b(static_cast<Eigen::Index>(i)) = -(static_cast<double>(q[i].squaredNorm()));
    }
    const Eigen::Vector3d x = A.colPivHouseholderQr().solve(b);
    const Eigen::Vector2d o(-0.5 * x(0), -0.5 * x(1));
    const double r2 = o.squaredNorm() - x(2);
    if (!(r2 > 0)) continue;
    const double r = std::sqrt(r2);
    double ss = 0, mean_e1 = 0, amin = 1e9, amax = -1e9;
    for (const auto& p : q) {
      const Eigen::Vector2d d = p.cast<double>() - o;
      ss += (d.norm() - r) * (d.norm() - r);
      mean_e1 += p.x();
      const double a = std::atan2(d.y(), -d.x());  // 0 towards the camera
      amin = std::min(amin, a);
      amax = std::max(amax, a);
    }
    const double rms = std::sqrt(ss / static_cast<double>(q.size()));
    mean_e1 /= static_cast<double>(q.size());
    if (r < 0.008 || r > 0.15 || rms > 0.0015 + 0.03 * r || o.x() <= mean_e1 || amax - amin < 70.0 * M_PI / 180.0)
      continue;
    fits.push_back({o.cast<float>(), q.size()});
  }
  std::size_t counted = 0;
  for (const auto& f : fits) counted += f.count;
  if (fits.empty() || 2 * counted < n_obs) return false;
  // Weighted median of each coordinate.
  auto median = [&](int axis) {
    std::vector<Fit> s = fits;
    std::sort(s.begin(), s.end(), [&](const Fit& a, const Fit& b) { return a.centre[axis] < b.centre[axis]; });
    std::size_t acc = 0;
    for (const auto& f : s)
      if ((acc += f.count) * 2 >= counted) return f.centre[axis];
    return s.back().centre[axis];
  };
  centre = Eigen::Vector2f(median(0), median(1));
  for (const auto& f : fits)
    if ((f.centre - centre).norm() > 0.003f) return false;
  return true;
}

/// Seen from above, the hidden side is the underside: the observed points reflected through
/// the horizontal plane at the lowest height seen (its 2nd percentile), clamped to the table.
/// A lying cylinder shows its upper half down to its widest line, a box its top and sides:
/// both come out whole.
void complete_from_above(ObjectModel& m, const ReconstructionParams& prm) {
  const Eigen::Vector3f n = m.table_normal_C;
  const std::size_t n_obs = m.points_C.size();
  std::vector<float> heights;
  for (std::size_t i = 0; i < n_obs; ++i) heights.push_back(n.dot(m.points_C[i]) + m.table_d);
  std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(n_obs / 50), heights.end());
  const float low = std::max(0.f, heights[n_obs / 50]);
  const float h = static_cast<float>(prm.inferred_min_spacing_m);
  std::unordered_set<Eigen::Vector3i, CellHash, CellEq> occupied;
  for (std::size_t i = 0; i < n_obs; ++i) occupied.insert(cell_of(m.points_C[i], h));
  for (std::size_t i = 0; i < n_obs; ++i) {
    const float height = n.dot(m.points_C[i]) + m.table_d;
    Eigen::Vector3f q = m.points_C[i] - 2.f * (height - low) * n;
    const float qh = n.dot(q) + m.table_d;
    if (qh < 0) q -= n * qh;
    if (!occupied.insert(cell_of(q, h)).second) continue;
    m.points_C.push_back(q);
    m.normals_C.push_back(m.normals_C[i] - 2.f * n.dot(m.normals_C[i]) * n);
    m.observed.push_back(0);
  }
}

/// Adds mirrored points; returns the chosen axis shift (metres behind the visible centroid).
double complete_by_mirror(ObjectModel& m, const ReconstructionParams& prm) {
  const Eigen::Vector3f n = m.table_normal_C;
  const std::size_t n_obs = m.points_C.size();
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (const auto& p : m.points_C) c += p;
  c /= static_cast<float>(n_obs);
  // The line of sight to the object within `mirror_top_down_deg` of the vertical: the
  // hidden side is the underside, not the back.
  if (std::asin(std::clamp(-c.normalized().dot(n), -1.f, 1.f)) >
      static_cast<float>((90.0 - prm.mirror_top_down_deg) * M_PI / 180.0)) {
    complete_from_above(m, prm);
    m.completion = "reflected below (seen from above)";
    return 0;
  }
  m.completion = "half turn about a vertical axis";
  // Horizontal direction from the camera to the object.
  Eigen::Vector3f view = c - n * n.dot(c);
  if (view.norm() < 1e-6f) return 0;  // looking straight down: the hidden side is the bottom
  view.normalize();
  // Bin size from the point spacing: ~2 points per bin at the object's range.
  float spacing = 0.005f;
  {
    std::vector<float> d;
    for (std::size_t i = 0; i + 1 < n_obs && d.size() < 200; i += std::max<std::size_t>(1, n_obs / 200))
      d.push_back((m.points_C[i] - m.points_C[i + 1]).norm());
    if (!d.empty()) {
      std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
      spacing = std::clamp(d[d.size() / 2], 0.002f, 0.02f);
    }
  }
  const RangeMap ranges(m.points_C, 2.f * spacing / c.norm());
  const float tol = static_cast<float>(prm.mirror_visibility_tol_m);
  // The first position with at most `mirror_max_violation` of the mirrored points in front
  // of the observed surface; then, within `mirror_refine_m` behind it, the first one with at
  // most `mirror_strict_violation` (thin hidden sides: a few violating points on the top of a
  // box seen face-on are within the loose budget). Further back every position passes, so
  // the refinement is not allowed to run away.
  auto violating_share = [&](const Eigen::Vector3f& a) {
    std::size_t bad = 0;
    for (std::size_t i = 0; i < n_obs; ++i) bad += ranges.occludes_observed(rotate_half_turn(m.points_C[i], a, n), tol);
    return static_cast<double>(bad) / static_cast<double>(n_obs);
  };
  double shift = 0;
  Eigen::Vector3f a;
  const Eigen::Vector3f side = n.cross(view);
  Eigen::Vector2f round_centre = Eigen::Vector2f::Zero();
  const bool round = prm.mirror_round_fit && fit_round_axis(m.points_C, n_obs, c, n, view, side, 0.01f, round_centre);
  const Eigen::Vector3f round_axis = c + view * round_centre.x() + side * round_centre.y();
  if (round && violating_share(round_axis) <= prm.mirror_max_violation) {
    // A round object: its axis is where its visible arcs are centred (kept when the mirrored
    // points are no more in front of the observed surface than the search would allow).
    a = round_axis;
    shift = round_centre.x();
  } else {
    double strict_shift = -1;
    bool found = false;
    for (double t = 0; t <= prm.mirror_max_shift_m + 1e-9; t += prm.mirror_step_m) {
      if (found && t > shift + prm.mirror_refine_m + 1e-9) break;
      const double share = violating_share(c + view * static_cast<float>(t));
      if (!found && share <= prm.mirror_max_violation) {
        shift = t;
        found = true;
      }
      if (found && share <= prm.mirror_strict_violation) {
        strict_shift = t;
        break;
      }
    }
    if (!found) {  // no consistent axis: keep the observed points only
      m.completion = "none (no consistent axis)";
      return 0;
    }
    if (strict_shift >= 0) shift = strict_shift;
    a = c + view * static_cast<float>(shift);
  }
  const float h = static_cast<float>(prm.inferred_min_spacing_m);
  std::unordered_set<Eigen::Vector3i, CellHash, CellEq> occupied;
  for (std::size_t i = 0; i < n_obs; ++i) occupied.insert(cell_of(m.points_C[i], h));
  for (std::size_t i = 0; i < n_obs; ++i) {
    const Eigen::Vector3f p = rotate_half_turn(m.points_C[i], a, n);
    if (occupied.count(cell_of(p, h))) continue;
    // A mirrored point below the table would be inside it: clamp to the plane.
    Eigen::Vector3f q = p;
    const float height = n.dot(q) + m.table_d;
    if (height < 0) q -= n * height;
    m.points_C.push_back(q);
    m.normals_C.push_back(2.f * n * n.dot(m.normals_C[i]) - m.normals_C[i]);
    m.observed.push_back(0);
  }
  return shift;
}

void compute_frame(ObjectModel& m) {
  const Eigen::Vector3f z = m.table_normal_C;
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (const auto& p : m.points_C) c += p;
  c /= static_cast<float>(m.points_C.size());
  // Principal axes of the footprint (points projected on the table plane).
  Eigen::Vector3f a = std::abs(z.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  const Eigen::Vector3f e1 = (a - z * z.dot(a)).normalized(), e2 = z.cross(e1);
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : m.points_C) {
    const Eigen::Vector2d q((p - c).dot(e1), (p - c).dot(e2));
    cov += q * q.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const Eigen::Vector2d major = es.eigenvectors().col(1);
  Eigen::Vector3f x = (static_cast<float>(major.x()) * e1 + static_cast<float>(major.y()) * e2).normalized();
  Eigen::Vector3f view = c - z * z.dot(c);
  if (x.dot(view) < 0) x = -x;  // away from the camera: a repeatable sign
  const Eigen::Vector3f y = z.cross(x);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  for (const auto& p : m.points_C) {
    const Eigen::Vector3f q(p.dot(x), p.dot(y), z.dot(p) + m.table_d);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  // Base centre: footprint box centre, on the table plane.
  const Eigen::Vector3f centre_xy = 0.5f * (lo + hi);
  const Eigen::Vector3f on_plane = -m.table_d * z;  // the plane point nearest the camera origin
  Eigen::Vector3f origin = x * centre_xy.x() + y * centre_xy.y();
  origin += z * (z.dot(on_plane) - z.dot(origin));
  m.X_CO = Eigen::Isometry3f::Identity();
  m.X_CO.linear().col(0) = x;
  m.X_CO.linear().col(1) = y;
  m.X_CO.linear().col(2) = z;
  m.X_CO.translation() = origin;
  m.extent_O = Eigen::Vector3f(hi.x() - lo.x(), hi.y() - lo.y(), std::max(0.f, hi.z()));
  float r = 0;
  for (const auto& p : m.points_C) r = std::max(r, (p - c).norm());
  m.radius_m = r;
}

/// The vertical extent [lower, upper] of a closed convex mesh (outward triangles) at (x, y).
struct ConvexColumns {
  explicit ConvexColumns(const TriangleMesh& hull) {
    for (const auto& t : hull.triangles) {
      const Eigen::Vector3f& a = hull.vertices[static_cast<std::size_t>(t[0])];
      const Eigen::Vector3f n =
          (hull.vertices[static_cast<std::size_t>(t[1])] - a).cross(hull.vertices[static_cast<std::size_t>(t[2])] - a);
      if (n.norm() < 1e-12f) continue;
      planes.emplace_back(n.normalized(), a);
    }
  }
  /// Inside means n . (p - a) <= 0 for every plane; solved for z on the vertical line.
  std::pair<float, float> at(float x, float y) const {
    float lo = -1e9f, hi = 1e9f;
    for (const auto& [n, a] : planes) {
      if (std::abs(n.z()) < 1e-6f) continue;  // a vertical facet bounds x, y only
      const float z = a.z() - (n.x() * (x - a.x()) + n.y() * (y - a.y())) / n.z();
      if (n.z() > 0)
        hi = std::min(hi, z);
      else
        lo = std::max(lo, z);
    }
    return {lo, hi};
  }
  std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> planes;
};

/// The solid between the table (z = 0 in O) and the top of the points, over a footprint that
/// is star-shaped about O's origin: `sectors` angular sectors, each reaching as far as its
/// farthest point, and `rings` rings over each sector scaled to its reach. The top's height
/// comes from a square grid of `cell`: the highest point in each cell. With `hull` (the
/// points' convex hull in O) the solid is cut to it: its top is never above the hull and its
/// underside follows the hull's (a rim's underside slopes as the hull's does instead of
/// dropping to the table), except where the hull's underside is within `ground_band` of the
/// table: there no points can be seen (the segmentation's height band), and the solid
/// reaches down to the table. Closed, outward-oriented, in O.
TriangleMesh mesh_height_field(const std::vector<Eigen::Vector3f>& pts_O, int sectors, int rings, float cell,
                               const TriangleMesh* hull, float ground_band) {
  const int S = sectors, N = rings;
  const float two_pi = 2.f * static_cast<float>(M_PI);
  auto sector_of = [&](const Eigen::Vector3f& p) {
    const float t = std::atan2(p.y(), p.x()) + static_cast<float>(M_PI);
    return std::clamp(static_cast<int>(std::floor(t / two_pi * static_cast<float>(S))), 0, S - 1);
  };
  // Reach of each sector: its farthest point, empty sectors interpolated, then a circular
  // median of three (one stray point does not push a wall out).
  std::vector<float> reach(static_cast<std::size_t>(S), -1.f);
  for (const auto& p : pts_O) {
    float& r = reach[static_cast<std::size_t>(sector_of(p))];
    r = std::max(r, std::hypot(p.x(), p.y()));
  }
  if (std::none_of(reach.begin(), reach.end(), [](float r) { return r > 0; })) return {};
  std::vector<float> filled = reach;
  for (int j = 0; j < S; ++j) {
    if (reach[static_cast<std::size_t>(j)] > 0) continue;
    int a = 1, b = 1;  // nearest non-empty sectors before and after
    while (reach[static_cast<std::size_t>((j - a + S) % S)] <= 0) ++a;
    while (reach[static_cast<std::size_t>((j + b) % S)] <= 0) ++b;
    const float ra = reach[static_cast<std::size_t>((j - a + S) % S)],
                rb = reach[static_cast<std::size_t>((j + b) % S)];
    filled[static_cast<std::size_t>(j)] = ra + (rb - ra) * static_cast<float>(a) / static_cast<float>(a + b);
  }
  for (int j = 0; j < S; ++j) {
    float v[3] = {filled[static_cast<std::size_t>((j + S - 1) % S)], filled[static_cast<std::size_t>(j)],
                  filled[static_cast<std::size_t>((j + 1) % S)]};
    std::sort(v, v + 3);
    reach[static_cast<std::size_t>(j)] = std::max(v[1], 1e-3f);
  }
  // Heights: the highest point in each cell of a square grid (`cell` wide); empty cells take
  // the mean of their filled neighbours, repeatedly; a vertex's height is the bilinear
  // interpolation of the cells' at its place.
  Eigen::Vector2f lo2(1e9f, 1e9f);
  for (const auto& p : pts_O) lo2 = lo2.cwiseMin(p.head<2>());
  lo2 -= Eigen::Vector2f::Constant(2 * cell);
  Eigen::Vector2i dims(1, 1);
  for (const auto& p : pts_O)
    dims = dims.cwiseMax(((p.head<2>() - lo2) / cell).array().floor().cast<int>().matrix() + Eigen::Vector2i(3, 3));
  std::vector<float> h(static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y()), -1.f);
  auto cell_at = [&](int x, int y) -> float& {
    return h[static_cast<std::size_t>(std::clamp(y, 0, dims.y() - 1)) * static_cast<std::size_t>(dims.x()) +
             static_cast<std::size_t>(std::clamp(x, 0, dims.x() - 1))];
  };
  for (const auto& p : pts_O) {
    const Eigen::Vector2i c = ((p.head<2>() - lo2) / cell).array().floor().cast<int>();
    float& z = cell_at(c.x(), c.y());
    z = std::max(z, p.z());
  }
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<float> next = h;
    for (int y = 0; y < dims.y(); ++y)
      for (int x = 0; x < dims.x(); ++x) {
        if (cell_at(x, y) >= 0) continue;
        float sum = 0;
        int n = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = x + dx, yy = y + dy;
            if (xx < 0 || yy < 0 || xx >= dims.x() || yy >= dims.y() || cell_at(xx, yy) < 0) continue;
            sum += cell_at(xx, yy);
            ++n;
          }
        if (n > 0) {
          next[static_cast<std::size_t>(y) * static_cast<std::size_t>(dims.x()) + static_cast<std::size_t>(x)] =
              sum / static_cast<float>(n);
          changed = true;
        }
      }
    h.swap(next);
  }
  auto height = [&](float x, float y) {
    const float u = (x - lo2.x()) / cell - 0.5f, v = (y - lo2.y()) / cell - 0.5f;
    const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
    const float tx = u - static_cast<float>(x0), ty = v - static_cast<float>(y0);
    const float z = (cell_at(x0, y0) * (1 - tx) + cell_at(x0 + 1, y0) * tx) * (1 - ty) +
                    (cell_at(x0, y0 + 1) * (1 - tx) + cell_at(x0 + 1, y0 + 1) * tx) * ty;
    return std::max(0.f, z);
  };
  // Vertices: the top (centre, then rings 1..N), the underside (the same), each ring's
  // vertex straight above the other's.
  const ConvexColumns columns = hull ? ConvexColumns(*hull) : ConvexColumns(TriangleMesh{});
  TriangleMesh m;
  std::vector<float> under;
  auto open_column = [&](float x, float y) {
    const auto [lo, hi] = columns.at(x, y);
    return hi >= std::max(0.f, lo);
  };
  const bool cut = hull && open_column(0.f, 0.f);  // the footprint's centre inside the hull
  auto add = [&](float x, float y) {
    float lo = 0.f, cap = std::numeric_limits<float>::infinity();
    if (cut) {
      if (!open_column(x, y)) {  // outside the hull's footprint: pulled in to its edge
        float a = 0.f, b = 1.f;
        for (int it = 0; it < 12; ++it) {
          const float c = 0.5f * (a + b);
          (open_column(c * x, c * y) ? a : b) = c;
        }
        x *= a;
        y *= a;
      }
      const auto [hl, hh] = columns.at(x, y);
      lo = hl > ground_band ? hl : 0.f;
      cap = hh;
    }
    m.vertices.emplace_back(x, y, std::max(std::min(height(x, y), cap), lo));
    under.push_back(lo);
  };
  add(0.f, 0.f);  // 0: top centre
  for (int k = 1; k <= N; ++k)
    for (int j = 0; j < S; ++j) {
      const float t = (static_cast<float>(j) + 0.5f) / static_cast<float>(S) * two_pi - static_cast<float>(M_PI);
      // The rim's vertices a hair inside the reach, where the hull still has a column.
      const float r =
          reach[static_cast<std::size_t>(j)] * static_cast<float>(k) / static_cast<float>(N) * (k == N ? 0.995f : 1.f);
      add(r * std::cos(t), r * std::sin(t));
    }
  const int T = static_cast<int>(m.vertices.size());  // the underside's vertex i is T + i
  for (int i = 0; i < T; ++i) {
    const Eigen::Vector3f v = m.vertices[static_cast<std::size_t>(i)];
    m.vertices.emplace_back(v.x(), v.y(), under[static_cast<std::size_t>(i)]);
  }
  auto top = [&](int k, int j) { return k == 0 ? 0 : 1 + (k - 1) * S + ((j % S) + S) % S; };
  for (int j = 0; j < S; ++j) {
    m.triangles.push_back({0, top(1, j), top(1, j + 1)});
    m.triangles.push_back({T, T + top(1, j + 1), T + top(1, j)});
    for (int k = 1; k < N; ++k) {
      m.triangles.push_back({top(k, j), top(k + 1, j), top(k + 1, j + 1)});
      m.triangles.push_back({top(k, j), top(k + 1, j + 1), top(k, j + 1)});
      m.triangles.push_back({T + top(k, j), T + top(k + 1, j + 1), T + top(k + 1, j)});
      m.triangles.push_back({T + top(k, j), T + top(k, j + 1), T + top(k + 1, j + 1)});
    }
    m.triangles.push_back({top(N, j), T + top(N, j), T + top(N, j + 1)});
    m.triangles.push_back({top(N, j), T + top(N, j + 1), top(N, j + 1)});
  }
  return m;
}

}  // namespace

std::size_t ObjectModel::observed_count() const {
  return static_cast<std::size_t>(std::count(observed.begin(), observed.end(), std::uint8_t{1}));
}

std::vector<Eigen::Vector3f> ObjectModel::points_O() const {
  const Eigen::Isometry3f X_OC = X_CO.inverse();
  std::vector<Eigen::Vector3f> out;
  out.reserve(points_C.size());
  for (const auto& p : points_C) out.push_back(X_OC * p);
  return out;
}

ObjectModel build_object_model(const ObjectSegment& seg, const Plane& plane, const ReconstructionParams& prm,
                               const FreeSpace* free_space) {
  if (seg.points_C.size() < 4)
    throw Error(ErrorKind::kNoObject, "object " + std::to_string(seg.id) + " has " +
                                          std::to_string(seg.points_C.size()) + " points: too few to model");
  ObjectModel m;
  m.points_C = seg.points_C;
  m.normals_C = seg.normals_C;
  if (m.normals_C.size() != m.points_C.size())
    for (std::size_t i = m.normals_C.size(); i < m.points_C.size(); ++i)
      m.normals_C.push_back((-m.points_C[i]).normalized());
  m.normals_C.resize(m.points_C.size());
  m.observed.assign(m.points_C.size(), 1);
  m.table_normal_C = plane.normal_C;
  m.table_d = plane.d;
  if (prm.completion == CompletionMethod::kMirror) m.mirror_shift_m = complete_by_mirror(m, prm);
  if (free_space) {
    m.free_space = free_space->why();
    if (free_space->known()) {
      const float tol = static_cast<float>(prm.carve_tolerance_m);
      std::size_t kept = 0;
      for (std::size_t i = 0; i < m.points_C.size(); ++i) {
        if (!m.observed[i] && free_space->seen_through(m.points_C[i], tol)) continue;
        m.points_C[kept] = m.points_C[i];
        m.normals_C[kept] = m.normals_C[i];
        m.observed[kept] = m.observed[i];
        ++kept;
      }
      m.carved_count = m.points_C.size() - kept;
      m.points_C.resize(kept);
      m.normals_C.resize(kept);
      m.observed.resize(kept);
    }
  }
  compute_frame(m);
  if (prm.mesh == MeshMethod::kHeightField) {
    TriangleMesh hull = detail::mesh_points(m.points_C, m.normals_C, MeshMethod::kConvexHull, prm, nullptr);
    hull.transform(m.X_CO.inverse());
    m.mesh_C = mesh_height_field(m.points_O(), prm.height_field_sectors, prm.height_field_rings,
                                 static_cast<float>(prm.height_field_cell_m), hull.empty() ? nullptr : &hull,
                                 static_cast<float>(prm.height_field_ground_band_m));
    m.mesh_C.transform(m.X_CO);
  } else {
    m.mesh_C = detail::mesh_points(m.points_C, m.normals_C, prm.mesh, prm, nullptr);
  }
  if (m.mesh_C.empty())
    throw Error(ErrorKind::kNoObject, "object " + std::to_string(seg.id) + ": cannot build a " + to_string(prm.mesh) +
                                          " mesh (points degenerate: on a line or a plane?)");
  return m;
}

namespace {

/// O for an object without a table: the input's axes, origin at the bottom centre of the box.
void frame_without_table(ObjectModel& m) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo, c = Eigen::Vector3f::Zero();
  for (const auto& p : m.points_C) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    c += p;
  }
  c /= static_cast<float>(m.points_C.size());
  m.has_table = false;
  m.X_CO = Eigen::Isometry3f::Identity();
  m.X_CO.translation() = Eigen::Vector3f(0.5f * (lo.x() + hi.x()), 0.5f * (lo.y() + hi.y()), lo.z());
  m.extent_O = hi - lo;
  float r = 0;
  for (const auto& p : m.points_C) r = std::max(r, (p - c).norm());
  m.radius_m = r;
  // A plane well below the object stands for "no table" where a plane is needed (pictures).
  m.table_normal_C = Eigen::Vector3f::UnitZ();
  m.table_d = -(lo.z() - 1.0f);
}

}  // namespace

ObjectModel build_object_alone(const std::vector<Eigen::Vector3f>& points_C, const ReconstructionParams& prm) {
  if (points_C.size() < 4)
    throw Error(ErrorKind::kNoObject,
                "the object has " + std::to_string(points_C.size()) + " points: too few to model");
  ObjectModel m;
  m.points_C = points_C;
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (const auto& p : points_C) c += p;
  c /= static_cast<float>(points_C.size());
  for (const auto& p : points_C) {
    const Eigen::Vector3f d = p - c;
    m.normals_C.push_back(d.norm() > 1e-9f ? Eigen::Vector3f(d.normalized()) : Eigen::Vector3f::UnitZ());
  }
  m.observed.assign(points_C.size(), 1);
  frame_without_table(m);
  const MeshMethod method = prm.mesh == MeshMethod::kHeightField ? MeshMethod::kConvexHull : prm.mesh;
  m.mesh_C = detail::mesh_points(m.points_C, m.normals_C, method, prm, nullptr);
  if (m.mesh_C.empty())
    throw Error(ErrorKind::kNoObject, "cannot build a " + std::string(to_string(method)) +
                                          " mesh of the object (points degenerate: on a line or a plane?)");
  return m;
}

ObjectModel build_mesh_model(const TriangleMesh& mesh, std::size_t samples, std::uint64_t seed) {
  double area = 0;
  std::vector<double> cumulative;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3f& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    area += 0.5 * static_cast<double>((mesh.vertices[static_cast<std::size_t>(t[1])] - a)
                                          .cross(mesh.vertices[static_cast<std::size_t>(t[2])] - a)
                                          .norm());
    cumulative.push_back(area);
  }
  if (mesh.triangles.empty() || !(area > 1e-10))
    throw Error(ErrorKind::kBadInput, "the mesh has no triangle of non-zero area");
  ObjectModel m;
  m.mesh_C = mesh;
  m.mesh_C.vertex_colors.clear();
  Rng rng(seed);
  for (std::size_t i = 0; i < samples; ++i) {
    const double x = uniform01(rng) * area;
    const std::size_t k =
        static_cast<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), x) - cumulative.begin());
    const auto& t = mesh.triangles[std::min(k, mesh.triangles.size() - 1)];
    const Eigen::Vector3f& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3f& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3f& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() < 1e-12f) continue;
    double u = uniform01(rng), v = uniform01(rng);
    if (u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    m.points_C.push_back(a + static_cast<float>(u) * (b - a) + static_cast<float>(v) * (c - a));
    m.normals_C.push_back(n.normalized());
  }
  m.observed.assign(m.points_C.size(), 1);
  frame_without_table(m);
  // The mesh's own orientation may be inward (clockwise faces): outward is the sense that
  // gives a positive volume.
  if (m.mesh_C.signed_volume() < 0) {
    for (auto& t : m.mesh_C.triangles) std::swap(t[1], t[2]);
    for (auto& n : m.normals_C) n = -n;
  }
  m.free_space = "a mesh: every point is known";
  return m;
}

ObjectModel build_target_model(const Perceived& p, int id, const ReconstructionParams& params) {
  const ObjectSegment& seg = p.scene.objects.at(static_cast<std::size_t>(id));
  if (p.input.kind == InputKind::kMesh) return build_mesh_model(p.input.mesh);
  if (!p.scene.has_table) return build_object_alone(seg.points_C, params);
  return build_object_model(seg, p.scene.plane, params, &p.free_space);
}

std::vector<double> distance_to_observed_O(const ObjectModel& model, const std::vector<Eigen::Vector3d>& p_O) {
  const Eigen::Isometry3d X_OC = model.X_CO.cast<double>().inverse();
  std::vector<Eigen::Vector3d> seen;
  for (std::size_t i = 0; i < model.points_C.size(); ++i)
    if (model.observed[i]) seen.push_back(X_OC * model.points_C[i].cast<double>());
  std::vector<double> out;
  out.reserve(p_O.size());
  for (const auto& p : p_O) {  // a few contacts against a few thousand points: brute force
    double best = std::numeric_limits<double>::infinity();
    for (const auto& q : seen) best = std::min(best, (q - p).squaredNorm());
    out.push_back(std::sqrt(best));
  }
  return out;
}

ObservedSupport observed_support(const ObjectModel& model, const std::vector<Eigen::Vector3d>& p_O) {
  ObservedSupport out;
  for (double d : distance_to_observed_O(model, p_O)) {
    (d > kObservedWithinM ? out.on_inferred : out.on_observed) += 1;
    out.farthest_m = std::max(out.farthest_m, d);
  }
  return out;
}

template <>
const std::vector<std::pair<std::string, MeshMethod>>& enum_names<MeshMethod>() {
  static const std::vector<std::pair<std::string, MeshMethod>> names = {{"hull", MeshMethod::kConvexHull},
                                                                        {"heightfield", MeshMethod::kHeightField},
                                                                        {"poisson", MeshMethod::kPoisson},
                                                                        {"greedy", MeshMethod::kGreedy}};
  return names;
}

template <>
const std::vector<std::pair<std::string, CompletionMethod>>& enum_names<CompletionMethod>() {
  static const std::vector<std::pair<std::string, CompletionMethod>> names = {{"mirror", CompletionMethod::kMirror},
                                                                              {"none", CompletionMethod::kNone}};
  return names;
}

MeshMethod parse_mesh_method(const std::string& s) { return parse_enum<MeshMethod>(s, "mesh method"); }

CompletionMethod parse_completion_method(const std::string& s) {
  return parse_enum<CompletionMethod>(s, "completion method");
}

const char* to_string(MeshMethod m) {
  for (const auto& [name, v] : enum_names<MeshMethod>())
    if (v == m) return name.c_str();
  return "?";
}

const char* to_string(CompletionMethod m) {
  for (const auto& [name, v] : enum_names<CompletionMethod>())
    if (v == m) return name.c_str();
  return "?";
}

TriangleMesh mesh_by_origin_C(const ObjectModel& model, const Rgb8& observed, const Rgb8& inferred) {
  TriangleMesh m = model.mesh_C;
  // Each vertex by the origin of the model points in its 1 cm cell: inferred only when the
  // cell holds inferred points and no observed one.
  const float h = 0.01f;
  std::unordered_map<Eigen::Vector3i, std::uint8_t, CellHash, CellEq> origin;
  for (std::size_t i = 0; i < model.points_C.size(); ++i) {
    auto k = cell_of(model.points_C[i], h);
    auto it = origin.find(k);
    if (it == origin.end() || model.observed[i]) origin[k] = model.observed[i];
  }
  m.vertex_colors.resize(m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    auto it = origin.find(cell_of(m.vertices[i], h));
    const bool seen = it == origin.end() || it->second;
    m.vertex_colors[i] = seen ? observed : inferred;
  }
  return m;
}

void save_object_ply(const std::string& path, const ObjectModel& model) {
  save_ply(path, mesh_by_origin_C(model, {190, 190, 190}, {240, 150, 40}));
}

}  // namespace graspga
