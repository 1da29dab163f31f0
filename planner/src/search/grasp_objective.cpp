#include "graspga/planner/search/grasp_objective.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "graspga/core/error.hpp"

namespace graspga {

/// A fixed set of worker threads that evaluate slices of a batch.
struct GraspObjective::Pool {
  const Evaluator* ev = nullptr;
  CollisionPenalty penalty;
  ObjectiveParams objective;

  EvalExtras extras() const {
    EvalExtras x;
    x.imbalance = objective.kind == ObjectiveKind::kOpposition;
    x.potential = objective.kind == ObjectiveKind::kClosure;
    return x;
  }

  void fill(const Evaluation& e, Candidate& c) const {
    c.q_mm = e.q_mm;
    c.collides = e.collides;
    c.table_collision = e.table_collision;
    c.penetration_mm = e.penetration_mm;
    double f = e.q_mm;
    if (objective.kind == ObjectiveKind::kOpposition) f += objective.opposition_weight_mm * e.imbalance;
    if (objective.kind == ObjectiveKind::kClosure)
      f -= objective.closure_weight_mm * std::max(0.0, e.potential_epsilon);
    c.fitness = e.collides ? f + penalty.offset_mm + penalty.per_mm * e.penetration_mm : f;
  }
  std::vector<EvalWorkspace> ws;  // one per thread, index 0 = the caller
  std::vector<std::thread> workers;
  std::mutex m;
  std::condition_variable start, finished;
  std::uint64_t round = 0;
  int pending = 0;
  bool quit = false;
  const double* genes = nullptr;
  std::size_t count = 0;
  Candidate* out = nullptr;

  /// Takes chunks of the batch until none is left. Which thread evaluates a candidate does
  /// not matter: an evaluation depends on its genes only (the workspace is scratch) and goes
  /// to its own slot, so the results are the same for any thread count and any timing; taken
  /// in chunks, a slice of costly (non-colliding) candidates does not keep the others waiting.
  void slice(int t) {
    const std::size_t D = ev->space().dimension();
    const EvalExtras x = extras();
    EvalWorkspace& w = ws[static_cast<std::size_t>(t)];
    for (std::size_t begin = next.fetch_add(kChunk); begin < count; begin = next.fetch_add(kChunk))
      for (std::size_t k = begin, end = std::min(count, begin + kChunk); k < end; ++k)
        fill(ev->evaluate(genes + k * D, w, x), out[k]);
  }
  static constexpr std::size_t kChunk = 4;
  std::atomic<std::size_t> next{0};

  void worker(int t) {
    std::uint64_t seen = 0;
    while (true) {
      {
        std::unique_lock<std::mutex> lock(m);
        start.wait(lock, [&] { return quit || round != seen; });
        if (quit) return;
        seen = round;
      }
      slice(t);
      std::lock_guard<std::mutex> lock(m);
      if (--pending == 0) finished.notify_one();
    }
  }

  void run(const double* g, std::size_t n, Candidate* o) {
    genes = g;
    count = n;
    out = o;
    if (workers.empty() || n < 2 * ws.size()) {  // small batches: not worth waking anyone
      const std::size_t D = ev->space().dimension();
      const EvalExtras x = extras();
      for (std::size_t k = 0; k < n; ++k) fill(ev->evaluate(g + k * D, ws[0], x), o[k]);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(m);
      pending = static_cast<int>(workers.size());
      next = 0;
      ++round;
    }
    start.notify_all();
    slice(0);
    std::unique_lock<std::mutex> lock(m);
    finished.wait(lock, [&] { return pending == 0; });
  }

  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(m);
      quit = true;
    }
    start.notify_all();
    for (auto& w : workers) w.join();
  }
};

GraspObjective::GraspObjective(const Evaluator& ev, int threads, ObjectiveParams objective, CollisionPenalty penalty)
    : evaluator_(ev), penalty_(penalty), pool_(std::make_unique<Pool>()) {
  pool_->ev = &ev;
  pool_->penalty = penalty;
  pool_->objective = objective;
  const int T = std::max(1, threads);
  for (int t = 0; t < T; ++t) pool_->ws.push_back(ev.make_workspace());
  for (int t = 1; t < T; ++t) pool_->workers.emplace_back([this, t] { pool_->worker(t); });
}

GraspObjective::~GraspObjective() = default;

const GeneBounds& GraspObjective::bounds() const { return evaluator_.space().bounds(); }

int GraspObjective::threads() const { return static_cast<int>(pool_->ws.size()); }

void GraspObjective::repair(double* g) const {
  const GeneBounds& b = bounds();
  // alpha first (it may flip the axis), then theta (it may turn phi), then wrap phi.
  double& theta = g[3];
  double& phi = g[4];
  double& alpha = g[5];
  alpha = std::fmod(alpha, 2 * M_PI);
  if (alpha < 0) alpha += 2 * M_PI;
  if (alpha > M_PI) {  // rotation by alpha about u == rotation by 2 pi - alpha about -u
    alpha = 2 * M_PI - alpha;
    theta = M_PI - theta;
    phi += M_PI;
  }
  theta = std::fmod(theta, 2 * M_PI);
  if (theta < 0) theta += 2 * M_PI;
  if (theta > M_PI) {  // the axis at (theta, phi) is the axis at (2 pi - theta, phi + pi)
    theta = 2 * M_PI - theta;
    phi += M_PI;
  }
  phi = std::remainder(phi, 2 * M_PI);  // into [-pi, pi]
  for (std::size_t i = 0; i < b.size(); ++i)
    if (i < 3 || i > 5) g[i] = std::min(std::max(g[i], b.lower[i]), b.upper[i]);
}

void GraspObjective::evaluate(const double* genes, std::size_t count, Candidate* out) { pool_->run(genes, count, out); }

double GraspObjective::distance(const double* a, const double* b) const {
  auto rotation = [](const double* g) {
    const double st = std::sin(g[3]);
    return Eigen::AngleAxisd(g[5], Eigen::Vector3d(st * std::cos(g[4]), st * std::sin(g[4]), std::cos(g[3])));
  };
  const double dt =
      std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
  const double r_mm = std::max(1.0, 1000.0 * evaluator_.object().radius_m);
  const Eigen::AngleAxisd rel(Eigen::Quaterniond(rotation(a)).inverse() * Eigen::Quaterniond(rotation(b)));
  return std::max(dt / r_mm, 0.5 * std::abs(rel.angle()) / M_PI);
}

}  // namespace graspga
