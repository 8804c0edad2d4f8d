#include "app/options.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "app/planning_options.h"
#include "trigrasp/error.h"

namespace trigrasp::app {
namespace {

using ::testing::ThrowsMessage;

// A target with a check of its own: lo <= hi, both at least 0.
struct Range {
  long long lo = 0;
  long long hi = 10;
  bool IsValid(std::string* error) const {
    if (lo >= 0 && hi >= lo) return true;
    if (error) *error = lo < 0 ? "lo must be >= 0" : "hi must be >= lo";
    return false;
  }
};

OptionGroup<Range> RangeGroup() {
  OptionGroup<Range> g;
  g.check_name = "range";
  g.is_valid = [](const Range& r, std::string* e) { return r.IsValid(e); };
  for (const char* name : {"lo", "hi"}) {
    Option o;
    o.name = name;
    o.flag = std::string("--") + name;
    o.type = OptionType::kInteger;
    o.help = name;
    const bool lo = std::string(name) == "lo";
    g.options.push_back(
        {o, [lo](const OptionValue& v, Range* r) { (lo ? r->lo : r->hi) = std::get<long long>(v); },
         [lo](const Range& r) { return OptionValue(lo ? r.lo : r.hi); }});
  }
  return g;
}

// The error Validate throws: "OPTION: message" for an OptionError, the message alone otherwise.
std::string ValidateError(const OptionTable& table) {
  try {
    table.Validate();
  } catch (const OptionError& e) {
    return e.option() + ": " + e.what();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(OptionTable, SetsTheGivenOptionsAndTheirDefaultsShow) {
  Range r;
  OptionTable table;
  table.Add(RangeGroup(), &r);
  EXPECT_EQ(std::get<long long>(*table.Value("hi")), 10);
  table.Set({{"hi", OptionValue(4LL)}});
  EXPECT_EQ(r.hi, 4);
  EXPECT_EQ(r.lo, 0);
  EXPECT_EQ(ValidateError(table), "");
  EXPECT_THAT(
      [&] {
        table.Set({{"width", OptionValue(1LL)}});
      },
      ThrowsMessage<InputError>("no option width"));
}

// A target's check blames the option that made it fail, whichever order the options come in.
TEST(OptionTable, AFailedCheckNamesTheOptionThatBroughtIt) {
  Range r;
  OptionTable table;
  table.Add(RangeGroup(), &r);
  table.Set({{"lo", OptionValue(5LL)}, {"hi", OptionValue(3LL)}});  // lo, then hi breaks it
  EXPECT_EQ(ValidateError(table), "hi: hi must be >= lo");
  r = Range();
  table.Set({{"lo", OptionValue(12LL)}});  // lo breaks it (hi is 10)
  EXPECT_EQ(ValidateError(table), "lo: hi must be >= lo");
  r = Range();
  table.Set({{"lo", OptionValue(12LL)}, {"hi", OptionValue(20LL)}});  // hi mends it
  EXPECT_EQ(ValidateError(table), "");
  r = Range();
  table.Set({{"lo", OptionValue(-1LL)}, {"hi", OptionValue(-5LL)}});  // the first to break it
  EXPECT_EQ(ValidateError(table), "lo: lo must be >= 0");
}

TEST(OptionTable, DefaultsThatFailAreNamedByTheFirstOptionGivenOrNone) {
  Range r;
  r.lo = -1;  // the defaults fail: a required option mends them
  OptionTable table;
  table.Add(RangeGroup(), &r);
  table.Set({});
  EXPECT_EQ(ValidateError(table), "lo must be >= 0");
  table.Set({{"hi", OptionValue(3LL)}});
  EXPECT_EQ(ValidateError(table), "hi: lo must be >= 0");
  table.Set({{"lo", OptionValue(1LL)}});
  EXPECT_EQ(ValidateError(table), "");
}

TEST(OptionTable, ASettersErrorNamesItsOptionAndARefusedOptionIsRefused) {
  Range r;
  OptionGroup<Range> g = RangeGroup();
  g["hi"].set = [](const OptionValue&, Range*) { throw InputError("unknown width 'x'"); };
  OptionTable table;
  table.Add(std::move(g), &r);
  try {
    table.Set({{"hi", OptionValue(1LL)}});
    ADD_FAILURE() << "the setter's error was not thrown";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.option(), "hi");
    EXPECT_STREQ(e.what(), "unknown width 'x'");
  }
  table.Refuse({"lo"}, "does not apply here");
  EXPECT_FALSE(table.Find("lo")->listed());
  EXPECT_FALSE(table.Find("lo")->in_python());
  EXPECT_THAT(
      [&] {
        table.Set({{"lo", OptionValue(1LL)}});
      },
      ThrowsMessage<OptionError>("does not apply here"));
  table.Remove({"lo"});
  EXPECT_EQ(table.Find("lo"), nullptr);
  EXPECT_EQ(table.options().size(), 1u);
}

TEST(OptionTable, AnOptionsOwnCheckRunsWhenItIsGiven) {
  Range r;
  OptionGroup<Range> g = RangeGroup();
  g["hi"].check = [](const Range& range, std::string* error) {
    *error = "odd";
    return range.hi % 2 == 0;
  };
  OptionTable table;
  table.Add(std::move(g), &r);
  table.Set({{"hi", OptionValue(3LL)}});
  EXPECT_EQ(ValidateError(table), "hi: odd");
  table.Set({{"hi", OptionValue(4LL)}});
  EXPECT_EQ(ValidateError(table), "");
  r.hi = 3;  // not given: not checked
  table.Set({});
  EXPECT_EQ(ValidateError(table), "");
}

TEST(OptionTable, AppendKeepsTheBindingsAndSharesOneCheckPerName) {
  Range a, b;
  OptionTable first, second;
  first.Add(RangeGroup(), &a);
  OptionGroup<Range> renamed = RangeGroup();
  for (auto& spec : renamed.options) spec.option.name = "b_" + spec.option.name;
  renamed.check_name = "other range";
  second.Add(std::move(renamed), &b);
  first.Append(std::move(second));
  first.Set({{"b_lo", OptionValue(11LL)}, {"lo", OptionValue(2LL)}});
  EXPECT_EQ(a.lo, 2);
  EXPECT_EQ(b.lo, 11);
  EXPECT_EQ(ValidateError(first), "b_lo: hi must be >= lo");
}

TEST(OptionText, ChooseAndOneOf) {
  EXPECT_EQ(OneOf({"a"}), "a");
  EXPECT_EQ(OneOf({"a", "b"}), "a or b");
  EXPECT_EQ(OneOf({"a", "b", "c"}), "a, b or c");
  EXPECT_EQ(Choose(OptionValue(std::string("b")), {"a", "b"}), "b");
  EXPECT_THAT(
      [] {
        Choose(OptionValue(std::string("x")), {"a", "b"});
      },
      ThrowsMessage<InputError>("expected a or b, got 'x'"));
}

// Every option of a planning table has a name and flag of its own, and a section.
TEST(PlanningTables, EachOptionHasOneNameOneFlagAndASection) {
  PlanSetup plan;
  SampleSetup sample;
  JawSetup jaw;
  for (const OptionTable& table : {PlanTable(&plan), SampleTable(&sample), JawTable(&jaw)}) {
    std::set<std::string> names, flags;
    for (const Option& o : table.options()) {
      EXPECT_TRUE(names.insert(o.name).second) << o.name;
      EXPECT_TRUE(flags.insert(o.flag).second) << o.flag;
      EXPECT_FALSE(o.section.empty()) << o.name;
      EXPECT_EQ(o.flag.rfind("--", 0), 0u) << o.flag;
    }
  }
}

// The paper's alternative readings are apart from what a user plans with.
TEST(PlanningTables, ThePapersReadingsHaveASectionOfTheirOwn) {
  PlanSetup plan;
  SampleSetup sample;
  JawSetup jaw;
  const std::set<std::string> readings = {"convergence", "finger_order", "restart_start",
                                          "step_scope"};
  for (const auto& [table, expected] : std::vector<std::pair<OptionTable, std::set<std::string>>>{
           {PlanTable(&plan), readings}, {JawTable(&jaw), readings}, {SampleTable(&sample), {}}}) {
    std::set<std::string> paper;
    for (const Option& o : table.options()) {
      if (o.section == kPaperSection && o.listed()) paper.insert(o.name);
    }
    EXPECT_EQ(paper, expected);
  }
}

// The defaults a face shows are the library's and the set-ups'.
TEST(PlanningTables, TheDefaultsAreTheSetups) {
  PlanSetup plan;
  const OptionTable table = PlanTable(&plan);
  EXPECT_EQ(std::get<long long>(*table.Value("fingers")), PlannerOptions().fingers);
  EXPECT_EQ(std::get<double>(*table.Value("mu")), GraspModelOptions().mu);
  EXPECT_EQ(std::get<std::string>(*table.Value("torque_scale")), "max_radius");
  EXPECT_EQ(std::get<std::string>(*table.Value("finger_order")), "random");
  EXPECT_EQ(std::get<bool>(*table.Value("prune")), true);
  EXPECT_FALSE(table.Value("max_span"));  // None: no bound
  JawSetup jaw;
  const OptionTable jaw_table = JawTable(&jaw);
  EXPECT_EQ(std::get<bool>(*jaw_table.Value("polish")), true);
  EXPECT_EQ(jaw_table.Find("fingers"), nullptr);  // a jaw has two
  EXPECT_EQ(jaw_table.Find("contact"), nullptr);  // both soft
  EXPECT_TRUE(jaw_table.Find("max_width")->required);
}

// The options set what the command's records say, and the library's messages name the option.
TEST(PlanningTables, OptionsSetTheirFieldsAndTheLibraryNamesTheBadOne) {
  PlanSetup plan;
  OptionTable table = PlanTable(&plan);
  table.Set({{"step", OptionValue(0.25)},
             {"finger_order", OptionValue(std::string("2,1"))},
             {"polish_effort", OptionValue(std::string("thorough"))},
             {"torque_scale", OptionValue(std::string("0.7"))},
             {"prune", OptionValue(false)}});
  EXPECT_EQ(plan.planner.initial_step, 0.25);
  EXPECT_EQ(plan.planner.max_step, 0.25);
  EXPECT_EQ(plan.planner.paper.finger_order, (std::vector<int>{1, 0}));
  EXPECT_TRUE(plan.planner.polish);
  EXPECT_EQ(plan.planner.polish_options.hops, 3);
  EXPECT_EQ(plan.model.torque_scale.kind, TorqueScaleKind::kLength);
  EXPECT_EQ(plan.model.torque_scale.length, 0.7);
  EXPECT_FALSE(plan.planner.prune);
  EXPECT_EQ(ValidateError(table), "");

  plan = PlanSetup();
  table.Set({{"fingers", OptionValue(3LL)}, {"finger_order", OptionValue(std::string("4"))}});
  EXPECT_EQ(ValidateError(table), "finger_order: expected distinct fingers of 1..3, got '4'");
  plan = PlanSetup();
  table.Set({{"min_step", OptionValue(0.6)}});
  EXPECT_EQ(ValidateError(table),
            "min_step: min_step must be in [0, initial_step = 0.5], got 0.59999999999999998");
  plan = PlanSetup();
  table.Set({{"torsion", OptionValue(std::string("0.1"))}});
  EXPECT_EQ(ValidateError(table), "torsion: applies to soft contacts only (--contact soft)");
  plan = PlanSetup();
  EXPECT_THAT(
      [&] {
        table.Set({{"metric", OptionValue(std::string("l2"))}});
      },
      ThrowsMessage<OptionError>("unknown metric 'l2' (expected l1 or linf)"));
  plan = PlanSetup();
  table.Set({{"cone_edges", OptionValue(2LL)}});
  EXPECT_EQ(ValidateError(table), "cone_edges: cone_edges must be in [3, 256], got 2");

  SampleSetup sample;
  OptionTable sample_table = SampleTable(&sample);
  EXPECT_THAT(
      [&] {
        sample_table.Set({{"K", OptionValue(5LL)}});
      },
      ThrowsMessage<OptionError>(kNotSampleMessage));
  sample_table.Set({{"evaluations", OptionValue(0LL)}});
  EXPECT_EQ(ValidateError(sample_table), "evaluations: evaluations must be at least 1, got 0");
}

}  // namespace
}  // namespace trigrasp::app
