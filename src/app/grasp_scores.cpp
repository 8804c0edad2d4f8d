#include "app/grasp_scores.h"

#include "app/planning_options.h"

namespace trigrasp::app {
namespace {

// The threads of a batch of grasps, checked to be non-negative.
template <typename T>
OptionGroup<T> EvaluationGroup(Evaluator T::*evaluator, int T::*threads) {
  OptionGroup<T> g;
  g.check_name = "evaluation";
  g.is_valid = [threads](const T& t, std::string* error) {
    if (t.*threads >= 0) return true;
    if (error) *error = "threads must be non-negative, got " + std::to_string(t.*threads);
    return false;
  };
  Option e = EvaluatorOption();
  e.section = kEvaluationSection;
  g.options.push_back(
      {e,
       [evaluator](const OptionValue& v, T* t) {
         t->*evaluator = ParseEvaluator(std::get<std::string>(v));
       },
       [evaluator](const T& t) { return OptionValue(std::string(EvaluatorName(t.*evaluator))); }});
  Option n = ThreadsOption();
  n.section = kEvaluationSection;
  n.doc = "0 (default): all cores; the values do not depend on it";
  g.options.push_back(
      {n,
       [threads](const OptionValue& v, T* t) {
         t->*threads = static_cast<int>(std::get<long long>(v));
       },
       [threads](const T& t) { return OptionValue(static_cast<long long>(t.*threads)); }});
  return g;
}

}  // namespace

OptionTable ScoreTable(ScoreSetup* setup, bool mu, bool robust) {
  OptionTable table;
  table.Add(mu ? GraspModelGroup() : GraspModelGroup().Without({"mu"}), &setup->model);
  table.Add(EvaluationGroup(&ScoreSetup::evaluator, &ScoreSetup::threads), setup);
  if (robust) {
    table.Add(RobustGroup(), &setup->robust);
    OptionGroup<ScoreSetup> seed;
    seed.options.push_back(
        {RobustSeedOption("with robust: seed of the draws; grasp b (from 0) draws from stream b "
                          "+ 1, as line b + 1 of `trigrasp quality --robust --seed S` (default "
                          "1)"),
         [](const OptionValue& v, ScoreSetup* s) { s->seed = std::get<std::uint64_t>(v); },
         [](const ScoreSetup& s) { return OptionValue(s.seed); }});
    table.Add(std::move(seed), setup);
  }
  return table;
}

OptionTable WrenchScoreTable(WrenchScoreSetup* setup) {
  using T = WrenchScoreSetup;
  OptionGroup<T> model;
  Option metric;
  metric.name = "metric";
  metric.flag = "--metric";
  metric.type = OptionType::kChoice;
  metric.choices = {"l1", "linf"};
  metric.help =
      "l1 (default): the hull of the columns; linf: the Minkowski sum of groups of group_size "
      "consecutive columns (one group a contact)";
  metric.section = "The grasp model";
  model.options.push_back(
      {metric,
       [](const OptionValue& v, T* s) {
         s->quality.metric = ParseMetric(std::get<std::string>(v));
       },
       [](const T& s) { return OptionValue(std::string(MetricName(s.quality.metric))); }});
  Option group;
  group.name = "group_size";
  group.flag = "--group-size";
  group.type = OptionType::kInteger;
  group.help = "linf: the columns of one contact, a divisor of k (default 8)";
  group.section = "The grasp model";
  model.options.push_back(
      {group,
       [](const OptionValue& v, T* s) {
         s->quality.group_size = static_cast<int>(std::get<long long>(v));
       },
       [](const T& s) { return OptionValue(static_cast<long long>(s.quality.group_size)); }});
  OptionTable table;
  table.Add(std::move(model), setup);
  // The evaluator and the threads, bound to the setup's fields.
  OptionGroup<T> evaluation;
  evaluation.check_name = "evaluation";
  evaluation.is_valid = [](const T& s, std::string* error) {
    if (s.threads >= 0) return true;
    if (error) *error = "threads must be non-negative, got " + std::to_string(s.threads);
    return false;
  };
  Option e = EvaluatorOption();
  e.section = kEvaluationSection;
  evaluation.options.push_back(
      {e,
       [](const OptionValue& v, T* s) {
         s->quality.evaluator = ParseEvaluator(std::get<std::string>(v));
       },
       [](const T& s) { return OptionValue(std::string(EvaluatorName(s.quality.evaluator))); }});
  Option n = ThreadsOption();
  n.section = kEvaluationSection;
  n.doc = "0 (default): all cores";
  evaluation.options.push_back(
      {n, [](const OptionValue& v, T* s) { s->threads = static_cast<int>(std::get<long long>(v)); },
       [](const T& s) { return OptionValue(static_cast<long long>(s.threads)); }});
  table.Add(std::move(evaluation), setup);
  return table;
}

}  // namespace trigrasp::app
