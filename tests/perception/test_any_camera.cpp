// Issue 15: any camera pose without flags, the target a user would pick, completions that
// respect free space, objects alone and meshes as input. Generated scenes with ground truth,
// and the real recordings in ../shared/data where there are some.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "graspga/core/error.hpp"
#include "graspga/core/mesh.hpp"
#include "graspga/core/random.hpp"
#include "graspga/perception/free_space.hpp"
#include "graspga/perception/io.hpp"
#include "graspga/perception/perceive.hpp"
#include "graspga/reconstruction/object_model.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

using scenegen::SceneSpec;

struct Generated {
  SceneSpec spec;
  scenegen::Rendering render;
  Cloud cloud;
};

Generated render_spec(SceneSpec spec) {
  Generated g;
  g.spec = std::move(spec);
  g.render = scenegen::render(g.spec);
  g.cloud = depth_to_cloud(g.render.depth, g.spec.K, &g.render.rgb);
  return g;
}

/// The table's normal in the camera frame, from the generator's ground truth.
Eigen::Vector3f true_up_C(const SceneSpec& spec) { return spec.X_WC.inverse().linear() * Eigen::Vector3f::UnitZ(); }

using scenegen::lay_down;
using scenegen::look_straight_down;

int best_iou_object(const Scene& s, const std::vector<std::uint16_t>& truth, int truth_label, double* iou_out) {
  int best = -1;
  double best_iou = 0;
  for (const auto& o : s.objects) {
    const double v = test::iou(s.labels, o.id + 2, truth, truth_label);
    if (v > best_iou) {
      best_iou = v;
      best = o.id;
    }
  }
  if (iou_out) *iou_out = best_iou;
  return best;
}

TEST(AnyCamera, StraightDownWithoutFlags) {
  // A bottle lying on the table under a camera looking straight down: the default
  // (0,-1,0)-within-75-degrees rule could not find this table at all.
  SceneSpec spec = scenegen::make_tabletop_scene(std::vector<std::string>{"bottle"}, {}, 4);
  lay_down(spec, 0, 0.f, 0.f);
  look_straight_down(spec, 0.05f, 0.03f, 0.7f);
  const Generated g = render_spec(spec);
  const Scene s = segment_scene(g.cloud, {});
  EXPECT_GT(s.plane.normal_C.dot(true_up_C(g.spec)), std::cos(2.0 * M_PI / 180)) << s.plane_report;
  double iou = 0;
  const int found = best_iou_object(s, g.render.labels, 2, &iou);
  ASSERT_GE(found, 0);
  EXPECT_GT(iou, 0.85);
  EXPECT_EQ(choose_target(s, g.cloud, {}), found);
  EXPECT_NE(s.plane_report.find("no up direction given"), std::string::npos) << s.plane_report;
  // The old rule (a level camera's up, 75 degrees) finds no table under a camera looking down.
  SegmentationParams level;
  level.plane.up_hint_C = Eigen::Vector3f(0, -1, 0);
  EXPECT_THROW(segment_scene(g.cloud, level), Error);
}

TEST(AnyCamera, WorldFrameScanTakesTheTableNotTheFloor) {
  // The same tabletop as an unorganized cloud in the world frame (z up, the origin on the
  // table, far from the sensor): the floor 0.75 m below is larger than the table.
  SceneSpec spec = scenegen::make_tabletop_scene(std::vector<std::string>{"glass", "toothpaste"}, {}, 6);
  spec.table_size_m = Eigen::Vector2f(0.8f, 0.6f);
  const Generated g = render_spec(spec);
  Cloud world;
  std::vector<std::uint16_t> truth;
  for (std::size_t i = 0; i < g.cloud.size(); ++i)
    if (is_finite(g.cloud.points[i]) && g.cloud.points[i].norm() < 2.0f) {  // the sensor's range
      world.points.push_back(g.spec.X_WC * g.cloud.points[i]);
      truth.push_back(g.render.labels[i]);
    }
  world.width = static_cast<int>(world.size());
  const Scene s = segment_scene(world, {});
  EXPECT_GT(s.plane.normal_C.z(), std::cos(2.0 * M_PI / 180)) << s.plane_report;
  EXPECT_LT(std::abs(s.plane.d), 0.01f) << s.plane_report;  // z = 0, not the floor at -0.75
  std::string found;
  for (const auto& o : s.objects)
    found += " [" + std::to_string(o.points_C.size()) + " points, " + std::to_string(o.height_m) + " m tall at z " +
             std::to_string(o.centroid_C.z()) + " m, " + o.status() + "]";
  EXPECT_EQ(s.objects.size(), 2u) << found;
  for (int k = 0; k < 2; ++k) {
    double iou = 0;
    best_iou_object(s, truth, k + 2, &iou);
    EXPECT_GT(iou, 0.85) << "object " << k;
  }
}

TEST(AnyCamera, TargetCutByTheImageBorderIsNotTheDefault) {
  // A large box half out of the image at the left, a glass in full view: "largest" takes
  // the box, the default takes the glass and says why.
  scenegen::ViewParams view;
  view.distance_m = 0.6;
  SceneSpec spec = scenegen::make_tabletop_scene(std::vector<std::string>{"bottle", "glass"}, view, 8);
  // Put the bottle on the image's left border: along the camera's -x at the glass's depth.
  const Eigen::Vector3f left_W = spec.X_WC.linear() * Eigen::Vector3f(-1, 0, 0);
  const Eigen::Vector3f glass_W = spec.objects[1].X_WO.translation();
  const float half_fov_at = 0.6f * 319.5f / 525.f;  // metres from the image centre to its edge
  Eigen::Vector3f at = glass_W + left_W * half_fov_at;
  at.z() = 0;
  spec.objects[0].X_WO.translation() = at;
  spec.objects[1].X_WO.translation() = glass_W + left_W * 0.05f;
  const Generated g = render_spec(spec);
  const Scene s = segment_scene(g.cloud, {});
  double iou_bottle = 0, iou_glass = 0;
  const int bottle = best_iou_object(s, g.render.labels, 2, &iou_bottle);
  const int glass = best_iou_object(s, g.render.labels, 3, &iou_glass);
  ASSERT_GE(bottle, 0);
  ASSERT_GE(glass, 0);
  ASSERT_NE(bottle, glass);
  const auto& b = s.objects[static_cast<std::size_t>(bottle)];
  EXPECT_EQ(std::string(b.status()), "cut");
  EXPECT_NE(std::find(b.cut_by.begin(), b.cut_by.end(), "image_border"), b.cut_by.end());
  EXPECT_TRUE(s.objects[static_cast<std::size_t>(glass)].complete());
  std::vector<std::string> warnings;
  EXPECT_EQ(choose_target(s, g.cloud, {}, &warnings), glass);
  EXPECT_TRUE(warnings.empty());
  if (b.points_C.size() > s.objects[static_cast<std::size_t>(glass)].points_C.size()) {
    EXPECT_EQ(choose_target(s, g.cloud, TargetSelector::parse("largest"), &warnings), bottle);
    ASSERT_EQ(warnings.size(), 1u);  // the user asked for a cut object: said, not refused
    EXPECT_NE(warnings[0].find("image_border"), std::string::npos);
  }
}

TEST(AnyCamera, PixelOnNoObjectNamesTheNearest) {
  const auto g = test::generate({"glass"}, {}, 5);
  const Scene s = segment_scene(g.cloud, {});
  TargetSelector px;
  px.mode = TargetSelector::Mode::kPixel;
  px.pixel_u = 5;
  px.pixel_v = 5;
  try {
    choose_target(s, g.cloud, px);
    FAIL() << "a pixel on no object must be refused";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_NE(std::string(e.what()).find("nearest: object 0"), std::string::npos) << e.what();
  }
}

/// Inferred points that the ground truth says are in empty space: the exact depth of the
/// rendered scene lies more than 1 cm behind them along their pixel's ray.
std::size_t inferred_in_true_free_space(const ObjectModel& m, const Generated& g) {
  std::size_t n = 0;
  const DepthImage& ideal = g.render.ideal_depth;
  for (std::size_t i = 0; i < m.points_C.size(); ++i) {
    if (m.observed[i]) continue;
    const auto uv = project(g.spec.K, m.points_C[i]);
    if (!uv) continue;
    const int u = static_cast<int>(std::lround(uv->x())), v = static_cast<int>(std::lround(uv->y()));
    if (u < 0 || v < 0 || u >= ideal.width || v >= ideal.height) continue;
    const float z = ideal.at(u, v);
    n += z > 0 && std::isfinite(z) && z > m.points_C[i].z() + 0.01f;
  }
  return n;
}

TEST(FreeSpace, LyingObjectSeenFromAboveIsNotDoubled) {
  // A lying bottle seen from above and off to the side: the half-turn completion puts part
  // of a second bottle where the camera saw the table.
  SceneSpec spec = scenegen::make_tabletop_scene(std::vector<std::string>{"bottle"}, {}, 9);
  lay_down(spec, 0, 0.f, 0.f);
  look_straight_down(spec, -0.18f, 0.12f, 0.65f);
  const Generated g = render_spec(spec);
  const Scene s = segment_scene(g.cloud, {});
  ASSERT_FALSE(s.objects.empty());
  const int target = choose_target(s, g.cloud, {});
  const FreeSpace free = FreeSpace::from_input(g.cloud, g.spec.K);
  ASSERT_TRUE(free.known()) << free.why();
  // The half turn about a vertical axis (what the default did for every view before it
  // reflected objects seen from above below them): the case that needs carving.
  ReconstructionParams half_turn;
  half_turn.mirror_top_down_deg = 0;
  const ObjectModel carved = build_object_model(s.objects[static_cast<std::size_t>(target)], s.plane, half_turn, &free);
  const ObjectModel uncarved = build_object_model(s.objects[static_cast<std::size_t>(target)], s.plane, half_turn);
  const std::size_t inferred_before = uncarved.points_C.size() - uncarved.observed_count();
  const std::size_t wrong_before = inferred_in_true_free_space(uncarved, g);
  const std::size_t wrong_after = inferred_in_true_free_space(carved, g);
  // The completion did contradict the view (else this test would prove nothing) ...
  EXPECT_GT(wrong_before, inferred_before / 10) << wrong_before << " of " << inferred_before;
  // ... and after carving (on the noisy measured depth, with its dropouts at depth edges,
  // where nothing is known) a twentieth as many do, by the truth (measured: 806 -> 31).
  EXPECT_LT(20 * wrong_after, wrong_before) << "carved " << carved.carved_count << "; in true free space before "
                                            << wrong_before << ", after " << wrong_after;
  EXPECT_EQ(carved.carved_count + carved.points_C.size(), uncarved.points_C.size());
  // The default, seen from above, reflects the points below: its underside is in no free space.
  const ObjectModel below = build_object_model(s.objects[static_cast<std::size_t>(target)], s.plane, {}, &free);
  EXPECT_EQ(below.completion, "reflected below (seen from above)");
  EXPECT_LT(20 * inferred_in_true_free_space(below, g), wrong_before);
}

TEST(Stacks, EachStackedItemIsItsOwnObject) {
  // A glass standing on a lying box, and a glass on a box on a box: split at the top of each
  // lower item; measured per-object IoU against the generator's labels.
  struct StackCase {
    std::vector<std::string> names;
    std::vector<std::pair<std::size_t, std::size_t>> on;  // (upper, lower)
  };
  const std::vector<StackCase> cases = {{{"toothpaste", "glass"}, {{1, 0}}},
                                        {{"toothpaste", "toothpaste", "glass"}, {{1, 0}, {2, 1}}}};
  for (const auto& c : cases) {
    SceneSpec spec = scenegen::make_tabletop_scene(c.names, {}, 12);
    for (const auto& [upper, lower] : c.on) scenegen::stack_on(spec, upper, lower, upper == 2 ? 0.f : 90.f);
    const Generated g = render_spec(spec);
    const Scene s = segment_scene(g.cloud, {});
    EXPECT_EQ(s.objects.size(), c.names.size()) << s.plane_report;
    for (std::size_t k = 0; k < c.names.size(); ++k) {
      double iou = 0;
      best_iou_object(s, g.render.labels, static_cast<int>(k + 2), &iou);
      EXPECT_GT(iou, 0.6) << c.names.size() << " high, item " << k << " (" << c.names[k] << ")";
    }
  }
  // A bottle's shoulder is a step in width too, but sloped, and its neck narrow: the bottle
  // stays whole, here and in the bundled four-object sample (seen from 0.9 m; it was split
  // at its shoulder before the ledge had to face up).
  const auto bottle = test::generate({"bottle"}, {}, 4);
  EXPECT_EQ(segment_scene(bottle.cloud, {}).objects.size(), 1u);
  InputSpec mixed;
  mixed.path = std::string(GRASPGA_SOURCE_DIR) + "/data/samples/mixed/depth.png";
  const Perceived p = perceive(with_companion_files(mixed), {}, {});
  EXPECT_EQ(p.scene.objects.size(), 4u) << p.scene.plane_report;
}

TEST(FreeSpace, UnorganizedViewFromItsOriginIsKnownAMergedCloudIsNot) {
  const auto g = test::generate({"glass"}, {}, 5);
  Cloud view;
  for (const auto& p : g.cloud.points)
    if (is_finite(p)) view.points.push_back(p);
  view.width = static_cast<int>(view.size());
  const FreeSpace one = FreeSpace::from_input(view, std::nullopt);
  EXPECT_TRUE(one.known()) << one.why();
  // A point halfway to the table along a measured ray was seen through.
  const Eigen::Vector3f far = view.points[view.size() / 2];
  EXPECT_TRUE(one.seen_through(0.5f * far, 0.01f));
  EXPECT_FALSE(one.seen_through(1.2f * far, 0.01f));
  // The same cloud and a copy of it shifted 0.3 m back: two surfaces along many rays.
  Cloud merged = view;
  for (const auto& p : view.points) merged.points.push_back(p * 1.4f);
  merged.width = static_cast<int>(merged.size());
  EXPECT_FALSE(FreeSpace::from_input(merged, std::nullopt).known());
}

/// `c` written as cloud.pcd in a fresh temporary folder: the input a user would give.
InputSpec saved_as_pcd(const Cloud& c, const std::string& folder) {
  InputSpec in;
  in.path = test::temp_dir(folder) + "/cloud.pcd";
  save_cloud_pcd(in.path, c);
  return in;
}

TEST(ObjectAlone, CloudWithoutTableIsTheObject) {
  // Points all round a glass and nothing else: no table, one object, no completion.
  const TriangleMesh glass = scenegen::make_sample_object("glass");
  Cloud c;
  c.points = sample_surface(glass, 4000, 3);
  c.width = static_cast<int>(c.size());
  const InputSpec in = saved_as_pcd(c, "alone");
  const Perceived p = perceive(in, {}, {});
  EXPECT_FALSE(p.scene.has_table);
  ASSERT_EQ(p.scene.objects.size(), 1u);
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_NE(p.warnings[0].find("no table found"), std::string::npos);
  const ObjectModel m = build_target_model(p, 0, {});
  EXPECT_FALSE(m.has_table);
  EXPECT_EQ(m.observed_count(), m.points_C.size());
  EXPECT_NEAR(m.extent_O.z(), 0.12f, 0.006f);
  EXPECT_NEAR((m.X_CO.translation() - Eigen::Vector3f(0, 0, 0)).norm(), 0.f, 0.006f);  // bottom centre
  // --no-table says the same without the warning.
  SegmentationParams no_table;
  no_table.no_table = true;
  EXPECT_TRUE(perceive(in, no_table, {}).warnings.empty());
}

// An object scanned alone from one side, as a carton: its front (90 x 200 mm, facing the camera
// 0.6 m away) with a cap (50 mm across, 40 mm tall) and one side (60 mm deep), joined by a fold
// rounded to 15 mm, 0.5 mm noise. The front is a plane with the cap standing on it, as on a
// table, but with the side behind it; behind the side, the front stands beside its outline.
TEST(ObjectAlone, TheSidesOfACartonSeenAloneAreNoTable) {
  Rng rng(7);
  Cloud c;
  auto add = [&](float x, float y, float z) {
    c.points.emplace_back(x + 0.0005f * static_cast<float>(normal(rng)), y + 0.0005f * static_cast<float>(normal(rng)),
                          z + 0.0005f * static_cast<float>(normal(rng)));
  };
  const float r = 0.015f, x_fold = 0.045f - r, z0 = 0.6f;
  for (float y = -0.1f; y <= 0.1f; y += 0.002f) {
    for (float x = -0.045f; x <= x_fold; x += 0.002f) add(x, y, z0);  // front
    for (float a = 0; a < 0.5f * float(M_PI); a += 0.002f / r)        // the fold
      add(x_fold + r * std::sin(a), y, z0 + r * (1 - std::cos(a)));
    for (float z = z0 + r; z <= z0 + 0.06f; z += 0.002f) add(0.045f, y, z);  // side
  }
  const float cap_r = 0.025f, cap_h = 0.04f;  // the cap: a closed cylinder on the front
  for (float z = z0 - cap_h; z < z0; z += 0.002f)
    for (float a = 0; a < 2 * float(M_PI); a += 0.002f / cap_r) add(cap_r * std::cos(a), cap_r * std::sin(a), z);
  for (float x = -cap_r; x <= cap_r; x += 0.002f)
    for (float y = -cap_r; y <= cap_r; y += 0.002f)
      if (x * x + y * y < cap_r * cap_r) add(x, y, z0 - cap_h);
  c.width = static_cast<int>(c.size());
  const Perceived p = perceive(saved_as_pcd(c, "carton_alone"), {}, {});
  EXPECT_FALSE(p.scene.has_table) << p.scene.plane_report;
  ASSERT_EQ(p.scene.objects.size(), 1u);
  const ObjectSegment& o = p.scene.objects[0];
  EXPECT_NEAR((o.bbox_max_C - o.bbox_min_C).maxCoeff(), 0.2f, 0.005f);
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_NE(p.warnings[0].find("faces of an object"), std::string::npos) << p.warnings[0];
}

// Real: PCL's correspondence-grouping model of the milk carton (two of its sides, 211 mm
// across), an object alone. Its sides were taken for a table with a corner on it (62 mm).
TEST(ObjectAlone, RealMilkCartonCloud) {
  const std::string path = test::pcl_data() + "/milk.pcd";
  GRASPGA_REQUIRE_FILE(path);
  InputSpec in;
  in.path = path;
  const Perceived p = perceive(in, {}, {});
  EXPECT_FALSE(p.scene.has_table) << p.scene.plane_report;
  ASSERT_EQ(p.scene.objects.size(), 1u);
  const ObjectSegment& o = p.scene.objects[0];
  EXPECT_GT((o.bbox_max_C - o.bbox_min_C).maxCoeff(), 0.19f);
  EXPECT_GT(o.points_C.size(), 2000u);
}

TEST(ObjectAlone, RealSprayCanCloud) {
  const std::string path = test::shared_data() + "/object_only/krylon.pcd";
  GRASPGA_REQUIRE_FILE(path);
  InputSpec in;
  in.path = path;
  const Perceived p = perceive(in, {}, {});
  EXPECT_FALSE(p.scene.has_table);
  const ObjectModel m = build_target_model(p, 0, {});
  // About 56 mm across and 105 mm tall (shared/data/README.md), whatever its axes.
  std::vector<float> e{m.extent_O.x(), m.extent_O.y(), m.extent_O.z()};
  std::sort(e.begin(), e.end());
  EXPECT_NEAR(e[2], 0.105f, 0.015f);
  EXPECT_NEAR(e[1], 0.056f, 0.012f);
}

TEST(MeshInput, ObjStlAndPlyReadTheSameMesh) {
  const TriangleMesh glass = scenegen::make_sample_object("glass");
  const std::string dir = test::temp_dir("meshes");
  save_obj(dir + "/g.obj", glass);
  save_ply(dir + "/g.ply", glass);
  {  // binary STL
    std::ofstream f(dir + "/g.stl", std::ios::binary);
    char header[80] = {};
    f.write(header, 80);
    const std::uint32_t n = static_cast<std::uint32_t>(glass.triangles.size());
    f.write(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : glass.triangles) {
      float v[12] = {};
      for (int k = 0; k < 3; ++k)
        for (int a = 0; a < 3; ++a) v[3 + 3 * k + a] = glass.vertices[static_cast<std::size_t>(t[k])][a];
      f.write(reinterpret_cast<const char*>(v), 48);
      const std::uint16_t attr = 0;
      f.write(reinterpret_cast<const char*>(&attr), 2);
    }
  }
  EXPECT_EQ(input_kind(dir + "/g.ply"), InputKind::kMesh);
  for (const char* name : {"g.obj", "g.ply", "g.stl"}) {
    const TriangleMesh m = load_mesh(dir + "/" + name);
    EXPECT_EQ(m.triangles.size(), glass.triangles.size()) << name;
    EXPECT_NEAR(m.signed_volume(), glass.signed_volume(), 1e-7) << name;
  }
  const ObjectModel model = build_mesh_model(load_mesh(dir + "/g.stl"));
  EXPECT_FALSE(model.has_table);
  EXPECT_EQ(model.mesh_C.open_edge_count(), 0u);
}

TEST(MeshInput, MalformedMeshesAreRefusedClearly) {
  const std::string dir = test::temp_dir("badmesh");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name, std::ios::binary) << text;
    return dir + "/" + name;
  };
  const std::vector<std::string> bad = {
      write("count.ply",
            "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
            "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
            "end_header\n\x01\x02"),
      write("index.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
            "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
      write("short.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0"),
      write("nan.stl",
            "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\nvertex 0 1 0\n"
            "endloop\nendfacet\nendsolid x\n"),
      write("junk.stl",
            "this is not a mesh at all, but it is long enough to look like a header of a binary STL "
            "file whose triangle count does not match its size"),
      write("empty.obj", ""),
  };
  for (const auto& path : bad) {
    try {
      load_mesh(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kBadInput) << path;
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace graspga
