#include "trigrasp/planner/internal/polish_schedule.h"

#include <algorithm>
#include <cmath>

#include "trigrasp/check.h"
#include "trigrasp/planner/internal/polish_counts.h"
#include "trigrasp/planner/internal/polisher.h"
#include "trigrasp/planner/worker_pool.h"

namespace trigrasp::internal {

void PolishRestart(const GraspSurface& surface, const GraspModel& model,
                   const PlannerOptions& options, const GraspRules<SurfacePoint>& rules,
                   RestartResult* out, const RestartBounds& bounds, long allotment) {
  const TriangleMesh* mesh = surface.triangle_mesh();
  TRIGRASP_CHECK(mesh != nullptr, "polish on a surface without a mesh passed validation");
  TRIGRASP_CHECK(!out->contacts.empty(), "polish of a restart without a grasp");
  if (bounds.Past()) return;
  PolishOptions o = options.polish_options;
  if (allotment >= 0) {
    if (allotment < kMinPolishEvaluations) return;
    o.max_evaluations = allotment;
    out->evaluation_budget = out->evaluations + allotment;
  }
  o.metric = options.metric;
  o.record_values = options.record_curve;
  if (!rules.free()) {
    o.admissible = [&rules](const std::vector<SurfacePoint>& g) { return rules.AdmitsGrasp(g); };
  }
  // PolishGrasp, with the planner's deadline (its options were checked with the planner's, and
  // the walk's contacts are on the mesh).
  std::string error;
  TRIGRASP_CHECK(o.IsValid(&error), "the planner's polish options passed validation");
  internal::Polisher polisher(*mesh, model, o);
  polisher.set_deadline(bounds.deadline);
  PolishResult r = polisher.Run(out->contacts);
  for (const double q : r.evaluated_q) out->evaluated_q.push_back(q);
  r.evaluated_q.clear();
  out->evaluations += r.evaluations;
  out->full_evaluations += r.evaluations;
  if (r.q > out->q) {
    out->q = r.q;
    for (int i = 0; i < options.fingers; ++i) {
      SurfacePoint& p = out->contacts[i];
      if (r.contacts[i].face == p.face && r.contacts[i].alpha1 == p.alpha1 &&
          r.contacts[i].alpha2 == p.alpha2) {
        continue;
      }
      p = r.contacts[i];
      // A face this finger has not stood on before (its path holds every one it has).
      const std::vector<SurfacePoint>& path = out->paths[i];
      if (std::none_of(path.begin(), path.end(),
                       [&](const SurfacePoint& q) { return q.face == p.face; })) {
        ++out->triangles_visited[i];
      }
      out->paths[i].push_back(p);
    }
    out->accepted_q.push_back(out->q);
  }
  r.contacts.clear();
  if (out->polished) {  // a polish going on (screen_steps): both stages counted
    PolishResult& before = out->polish;
    r.start_q = before.start_q;
    AddPolishWork(before, &r);
    AddPolishMoves(before, &r);  // the continuation started at the screen's end
    if (std::isnan(r.overstated_q)) r.overstated_q = before.overstated_q;
    out->polish_continued = true;
  }
  out->polished = true;
  out->polish = std::move(r);
}

// PolishOptions::best_restarts: once every walk has ended, the polish of the best_restarts restarts
// whose walks ended highest (ties: the earlier restart), on the threads; with screen_steps, every
// restart's screen first, and the best_restarts highest after it go on (a screen whose ascent
// converged within its steps, and will not hop, has nothing to go on with). Each polish depends on
// its restart alone, so the result is the same for any number of threads.
void PolishBestWalks(const GraspSurface& surface, const GraspModel& model,
                     const PlannerOptions& options, const GraspRules<SurfacePoint>& rules,
                     const RestartBounds& bounds, long left, int threads,
                     std::vector<RestartResult>* restarts) {
  // What is left of the bound, shared equally among a stage's restarts in its order.
  auto shares = [&](const std::vector<int>& stage) {
    std::vector<long> share(stage.size(), -1);
    if (left < 0 || stage.empty()) return share;
    const long count = static_cast<long>(stage.size());
    for (long i = 0; i < count; ++i) share[i] = left / count + (i < left % count ? 1 : 0);
    return share;
  };
  auto spend = [&](const std::vector<int>& stage, const std::vector<long>& before) {
    if (left < 0) return;
    for (std::size_t i = 0; i < stage.size(); ++i) {
      left -= (*restarts)[stage[i]].evaluations - before[i];
    }
    TRIGRASP_CHECK(left >= 0, "a polish spent more than its share of max_evaluations");
  };
  auto counts = [&](const std::vector<int>& stage) {
    std::vector<long> c;
    for (const int r : stage) c.push_back((*restarts)[r].evaluations);
    return c;
  };
  std::vector<int> order;
  for (int r = 0; r < static_cast<int>(restarts->size()); ++r) {
    if (!(*restarts)[r].contacts.empty()) order.push_back(r);
  }
  const bool screen = options.polish_options.screen_steps > 0;
  if (screen) {
    PlannerOptions screening = options;
    screening.polish_options.max_iterations =
        std::min(options.polish_options.screen_steps, options.polish_options.max_iterations);
    screening.polish_options.hops = 0;
    screening.polish_options.smooth_steps = 0;
    const std::vector<long> share = shares(order), before = counts(order);
    ParallelFor(static_cast<int>(order.size()), threads, [&](int i) {
      PolishRestart(surface, model, screening, rules, &(*restarts)[order[i]], bounds, share[i]);
    });
    spend(order, before);
  }
  // After a screen, q is the screen's Q.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const RestartResult &x = (*restarts)[a], &y = (*restarts)[b];
    return screen ? x.q > y.q : x.walk_q > y.walk_q;
  });
  if (static_cast<int>(order.size()) > options.polish_options.best_restarts) {
    order.resize(options.polish_options.best_restarts);
  }
  if (screen) {
    const bool hops = options.polish_options.hops > 0;
    order.erase(std::remove_if(order.begin(), order.end(),
                               [&](int r) {
                                 const PolishResult& p = (*restarts)[r].polish;
                                 return p.termination == PolishTermination::kNoGradient ||
                                        (p.termination == PolishTermination::kConverged && !hops);
                               }),
                order.end());
  }
  const std::vector<long> share = shares(order), before = counts(order);
  ParallelFor(static_cast<int>(order.size()), threads, [&](int i) {
    PolishRestart(surface, model, options, rules, &(*restarts)[order[i]], bounds, share[i]);
  });
  spend(order, before);
}

}  // namespace trigrasp::internal
