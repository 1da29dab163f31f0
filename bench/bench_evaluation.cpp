// One full evaluation (genes -> FK -> Q -> collision) per iteration, on one core.
// Target (issue): Barrett against a 5,000-point object in at most 10 us; Q to the mesh's
// surface at most 1.5 times Q to the points (evaluate vs evaluate_q_to_points).
// Run: build/bin/bench_evaluation --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>

#include <map>
#include <memory>
#include <random>

#include "graspga/perception/camera.hpp"
#include "graspga/perception/segmentation.hpp"
#include "graspga/planner/problem/evaluator.hpp"
#include "graspga/planner/grasp/execution.hpp"
#include "graspga/planner/hand/kinematics.hpp"
#include "graspga/evaluation/scenegen.hpp"

namespace {
using namespace graspga;

std::string hand_path(const std::string& name) { return std::string(GRASPGA_DATA_DIR) + "/hands/" + name + ".yaml"; }

const TriangleMesh& pipeline_glass() {
  static const TriangleMesh mesh = [] {
    auto spec = scenegen::make_tabletop_scene({"glass"}, {}, 1);
    auto r = scenegen::render(spec);
    const Scene s = segment_scene(depth_to_cloud(r.depth, spec.K), {});
    const ObjectModel m = build_object_model(s.objects.at(0), s.plane, {});
    TriangleMesh out = m.mesh_C;
    out.transform(m.X_CO.inverse());
    return out;
  }();
  return mesh;
}

struct Problem {
  HandModel hand;
  ObjectGeometry object;
  SearchSpace space;
  std::unique_ptr<Evaluator> ev;
  std::vector<std::vector<double>> genes;  // pre-drawn candidates
};

/// The glass of the paper (a 72 x 120 mm tumbler) as the pipeline models it: segmented from a
/// generated depth frame, completed, meshed by the convex hull; the cloud is `points` samples
/// of that mesh (the real model has about 1,500 points).
/// `near`: candidates with the approach point within the object's box grown by the hand's
/// reach (where a converging GA spends its time); otherwise uniform over the paper's space.
/// `surface`: Q to the mesh's surface (SurfaceClosestPoint, the default), else to the points.
Problem& problem(const std::string& hand, int points, bool near, bool surface = true) {
  static std::map<std::tuple<std::string, int, bool, bool>, std::unique_ptr<Problem>> cache;
  auto& slot = cache[{hand, points, near, surface}];
  if (slot) return *slot;
  slot = std::make_unique<Problem>();
  Problem& p = *slot;
  p.hand = load_hand(hand_path(hand));
  const TriangleMesh& glass = pipeline_glass();
  p.object = make_object_geometry(sample_surface(glass, static_cast<std::size_t>(points), 3), glass);
  p.space = SearchSpace::paper(p.hand);
  QualityParams qp;
  qp.to_surface = surface;
  p.ev = std::make_unique<Evaluator>(p.hand, p.object, p.space, qp);
  std::mt19937_64 rng(42);
  const auto& b = p.space.bounds();
  const double reach = 1000 * hand_reach_m(p.hand);
  for (int k = 0; k < 4096; ++k) {
    std::vector<double> g(b.size());
    for (std::size_t i = 0; i < b.size(); ++i)
      g[i] = std::uniform_real_distribution<double>(b.lower[i], b.upper[i])(rng);
    if (near) {
      g[0] = std::uniform_real_distribution<double>(-36 - reach, 36 + reach)(rng);
      g[1] = std::uniform_real_distribution<double>(-36 - reach, 36 + reach)(rng);
      g[2] = std::uniform_real_distribution<double>(0, 120 + reach)(rng);
    }
    p.genes.push_back(g);
  }
  return p;
}

void evaluate_with(benchmark::State& state, const std::string& hand, bool near, EvalExtras extras,
                   bool surface = true) {
  Problem& p = problem(hand, static_cast<int>(state.range(0)), near, surface);
  EvalWorkspace ws = p.ev->make_workspace();
  std::size_t k = 0, colliding = 0;
  for (auto _ : state) {
    const Evaluation e = p.ev->evaluate(p.genes[k++ & 4095].data(), ws, extras);
    colliding += e.collides;
    benchmark::DoNotOptimize(e.q_mm);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.counters["colliding_fraction"] = static_cast<double>(colliding) / static_cast<double>(state.iterations());
}

void evaluate(benchmark::State& state, const std::string& hand, bool near) { evaluate_with(state, hand, near, {}); }

/// The same evaluation with Q to the object's points (the cloud-to-hand distances): what the
/// surface field costs is the ratio to `evaluate`.
void evaluate_q_to_points(benchmark::State& state, const std::string& hand, bool near) {
  evaluate_with(state, hand, near, {}, false);
}

/// Not a timing: the surface field's error against exact closest points (brute force over
/// the mesh), over the virtual contacts of the `near` candidates (where the search spends its
/// evaluations). Counters: the share answered exactly, the mean and largest error (mm), and
/// the largest within 15 mm of the surface (the field's exact band).
void surface_field_error(benchmark::State& state) {
  Problem& p = problem("barrett", 5000, true);
  const SurfaceClosestPoint& f = p.object.surface;
  EvalWorkspace ws = p.ev->make_workspace();
  double sum = 0, worst = 0, worst_band = 0;
  std::size_t n = 0, exact = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < 1024; ++k) {
      eigengrasps_to_dofs(p.hand, p.space.amplitudes(p.genes[k].data()), ws.dofs);
      forward_kinematics(p.hand, p.space.base_pose(p.hand, p.genes[k].data()), ws.dofs, ws.hand);
      for (const auto& c : ws.hand.contact_p_O) {
        const Eigen::Vector3f q = c.cast<float>();
        const double d_exact = (closest_point_on_mesh(q, p.object.mesh_O) - q).norm(), d = (f.nearest(q) - q).norm();
        const double e = 1000.0 * (d - d_exact);
        sum += e;
        worst = std::max(worst, e);
        if (d_exact < f.exact_band_m()) worst_band = std::max(worst_band, e);
        exact += e < 1e-6;
        ++n;
      }
    }
  }
  state.counters["queries"] = static_cast<double>(n);
  state.counters["exact_share"] = static_cast<double>(exact) / static_cast<double>(n);
  state.counters["mean_error_mm"] = sum / static_cast<double>(n);
  state.counters["max_error_mm"] = worst;
  state.counters["max_error_in_band_mm"] = worst_band;
  state.counters["candidates_per_band_cell"] = f.mean_candidates();
}

/// The closure objective's evaluation: Q, collision and the potential epsilon (the last only
/// for candidates that do not collide).
void evaluate_closure(benchmark::State& state, const std::string& hand, bool near) {
  EvalExtras x;
  x.potential = true;
  evaluate_with(state, hand, near, x);
}

/// The potential epsilon alone: `range(0)` contacts spread over a sphere (in closure).
void potential_epsilon(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<PotentialContact> c(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {  // a spiral over the sphere
    const double z = 1 - (2.0 * i + 1) / n, r = std::sqrt(1 - z * z), a = 2.4 * i;
    c[static_cast<std::size_t>(i)].r = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z);
    c[static_cast<std::size_t>(i)].f = -c[static_cast<std::size_t>(i)].r;
    c[static_cast<std::size_t>(i)].w = 0.5 + 0.5 * (i % 2);
  }
  const PotentialWrenchSpace pws(1.0);
  for (auto _ : state) benchmark::DoNotOptimize(pws.epsilon(c.data(), n));
}

/// n contacts spread over a sphere of radius 5 cm (a golden-angle spiral).
std::vector<GraspContact> sphere_contacts(int n) {
  std::vector<GraspContact> c(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2.0 * i + 1) / n, r = std::sqrt(1 - z * z), a = 2.4 * i;
    c[static_cast<std::size_t>(i)].n_O = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z);
    c[static_cast<std::size_t>(i)].p_O = 0.05 * c[static_cast<std::size_t>(i)].n_O;
  }
  return c;
}

/// The closed grasp's wrench-space quality (qhull, 8-edge cones, mu 1): `range(0)` contacts
/// spread over a sphere.
void grasp_wrench_quality(benchmark::State& state) {
  const std::vector<GraspContact> c = sphere_contacts(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(wrench_quality(c, Eigen::Vector3d::Zero(), 0.05));
}

/// The same contact sets as grasp_wrench_quality: the hull-free upper bound of epsilon.
void epsilon_upper_bound(benchmark::State& state) {
  const std::vector<GraspContact> c = sphere_contacts(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(graspga::epsilon_upper_bound(c, Eigen::Vector3d::Zero(), 0.05));
}

/// The hull-free proof that a grasp is not in force closure (what spares the refinement the
/// hulls of steps that cannot hold): `range(0)` contacts on a cap of the sphere, all pushing
/// down (mu 1: no closure); `proven` says whether it found the proof. Beside it the hull it
/// spares (wrench_quality_of_the_same).
std::vector<GraspContact> cap_contacts(int n) {
  std::vector<GraspContact> c = sphere_contacts(8 * n);
  c.resize(static_cast<std::size_t>(n));  // the first eighth: z above 0.75
  return c;
}

void origin_outside(benchmark::State& state) {
  const std::vector<GraspContact> c = cap_contacts(static_cast<int>(state.range(0)));
  bool proven = false;
  for (auto _ : state) benchmark::DoNotOptimize(proven = origin_outside_wrench_space(c, Eigen::Vector3d::Zero(), 0.05));
  state.counters["proven"] = proven;
}

void wrench_quality_of_the_same(benchmark::State& state) {
  const std::vector<GraspContact> c = cap_contacts(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(wrench_quality(c, Eigen::Vector3d::Zero(), 0.05, {}, false));
}

/// Executing a grasp (the refinement's and the escalation's unit of work): the Barrett's
/// guarded approach from a clear standoff (20 mm back), then closing, on the pipeline's
/// glass. The pregrasps are the first 256 of the `near` candidates whose standoff is clear.
void execute_grasp(benchmark::State& state) {
  Problem& p = problem("barrett", 1500, true);
  static const std::vector<Standoff> starts = [&p] {
    std::vector<Standoff> out;
    Eigen::VectorXd dofs;
    for (std::size_t k = 0; k < p.genes.size() && out.size() < 256; ++k) {
      const double* g = p.genes[k].data();
      eigengrasps_to_dofs(p.hand, p.space.amplitudes(g), dofs);
      const Standoff s = make_standoff(*p.ev, p.space.base_pose(p.hand, g), dofs, 0.02, 0.003);
      if (s.clear) out.push_back(s);
    }
    return out;
  }();
  std::size_t k = 0, touched = 0;
  for (auto _ : state) {
    const Standoff& s = starts[k++ % starts.size()];
    const ClosedGrasp g = graspga::execute_grasp(*p.ev, s.X_OB, s.dofs, s.approach_O, 0.15);
    touched += !g.contacts.empty();
    benchmark::DoNotOptimize(g.steps);
  }
  state.counters["with_contacts"] = static_cast<double>(touched) / static_cast<double>(state.iterations());
}

void build_grids(benchmark::State& state) {
  const TriangleMesh& glass = pipeline_glass();
  const auto pts = sample_surface(glass, static_cast<std::size_t>(state.range(0)), 3);
  for (auto _ : state) benchmark::DoNotOptimize(make_object_geometry(pts, glass));
}

/// The surface closest-point field alone (part of build_grids).
void build_surface_field(benchmark::State& state) {
  const TriangleMesh& glass = pipeline_glass();
  for (auto _ : state)
    benchmark::DoNotOptimize(SurfaceClosestPoint(glass, 0.12f, 0.003f, static_cast<float>(state.range(0)) * 1e-3f));
  state.counters["triangles"] = static_cast<double>(glass.triangles.size());
}

}  // namespace

BENCHMARK_CAPTURE(evaluate, barrett_near, std::string("barrett"), true)->Arg(5000)->Arg(1000)->Arg(10000)->Arg(100000);
BENCHMARK_CAPTURE(evaluate_q_to_points, barrett_near, std::string("barrett"), true)->Arg(5000)->Arg(1000);
BENCHMARK(surface_field_error)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(evaluate, barrett_uniform, std::string("barrett"), false)->Arg(5000);
BENCHMARK_CAPTURE(evaluate_closure, barrett_near, std::string("barrett"), true)->Arg(5000);
BENCHMARK(potential_epsilon)->Arg(4)->Arg(8)->Arg(19);
BENCHMARK(grasp_wrench_quality)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMicrosecond);
BENCHMARK(epsilon_upper_bound)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMicrosecond);
BENCHMARK(origin_outside)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMicrosecond);
BENCHMARK(wrench_quality_of_the_same)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(evaluate, human_near, std::string("human"), true)->Arg(5000);
BENCHMARK_CAPTURE(evaluate, human_uniform, std::string("human"), false)->Arg(5000);
BENCHMARK_CAPTURE(evaluate, parallel_near, std::string("parallel"), true)->Arg(5000);
BENCHMARK_CAPTURE(evaluate, parallel_uniform, std::string("parallel"), false)->Arg(5000);
BENCHMARK(execute_grasp)->Unit(benchmark::kMicrosecond);
BENCHMARK(build_grids)->Arg(5000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(build_surface_field)->Arg(0)->Arg(10)->Arg(15)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

namespace {
void parts(benchmark::State& state) {
  Problem& p = problem("barrett", 5000, true);
  EvalWorkspace ws = p.ev->make_workspace();
  std::size_t k = 0;
  const bool collision = state.range(0) == 1;
  for (auto _ : state) {
    const auto& g = p.genes[k++ & 4095];
    eigengrasps_to_dofs(p.hand, p.space.amplitudes(g.data()), ws.dofs);
    const double q = p.ev->quality(p.space.base_pose(p.hand, g.data()), ws.dofs, ws);
    benchmark::DoNotOptimize(q);
    if (collision) benchmark::DoNotOptimize(p.ev->collision(ws));
  }
}
}  // namespace
BENCHMARK(parts)->Arg(0)->Arg(1);
