#include "cli/flags.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "cli/plan_common.h"
#include "trigrasp/error.h"

namespace trigrasp::cli {
namespace {

using ::testing::ThrowsMessage;

struct Target {
  int fingers = 4;
  double step = 0.5;
  bool fast = true;
  std::string out;
};

FlagTable Table(Target* t) {
  return FlagTable({
      {"--fingers",
       "N",
       {"fingers"},
       "contacts n (default 4)",
       [t](const Args& a, const std::string& f) { t->fingers = a.Int(f, t->fingers); }},
      {"--step",
       "S",
       {"initial_step", "max_step"},
       "first line\nsecond line",
       [t](const Args& a, const std::string& f) { t->step = a.Double(f, t->step); }},
      {"--slow", "", {"fast"}, "", [t](const Args&, const std::string&) { t->fast = false; }},
      {"--out",
       "FILE",
       {},
       "write to FILE",
       [t](const Args& a, const std::string& f) { t->out = a.String(f, ""); }},
  });
}

TEST(FlagTable, ParseSetsTheFieldsOfTheFlagsGiven) {
  Target t;
  const Args args = Table(&t).Parse({"mesh.off", "--fingers", "3", "--slow", "--out=x.json"});
  EXPECT_EQ(t.fingers, 3);
  EXPECT_EQ(t.step, 0.5);
  EXPECT_FALSE(t.fast);
  EXPECT_EQ(t.out, "x.json");
  EXPECT_EQ(args.positionals(), std::vector<std::string>{"mesh.off"});
}

TEST(FlagTable, SyntaxAndUnknownFlagsAreTheCommandLinesErrors) {
  Target t;
  const FlagTable table = Table(&t);
  EXPECT_THAT(
      [&] {
        table.Parse({"--fingers", "four"});
      },
      ThrowsMessage<InputError>("--fingers: expected an integer, got 'four'"));
  EXPECT_THAT(
      [&] {
        table.Parse({"--fingerz", "4"});
      },
      ThrowsMessage<InputError>("unknown option --fingerz (see --help)"));
  EXPECT_THAT([&] { table.Parse({"--slow=yes"}); },
              ThrowsMessage<InputError>("--slow: takes no value"));
}

TEST(FlagTable, HelpListsTheListedFlagsInColumns) {
  Target t;
  // The text starts two columns after the longest flag with its value ("  --fingers N").
  EXPECT_EQ(Table(&t).Help(),
            "  --fingers N  contacts n (default 4)\n"
            "  --step S     first line\n"
            "               second line\n"
            "  --out FILE   write to FILE\n");
}

Flag Listed(const std::string& name, const std::string& value, const std::string& help,
            const std::string& section) {
  Flag f{name, value, {}, help, [](const Args&, const std::string&) {}};
  f.section = section;
  return f;
}

TEST(FlagTable, HelpGroupsTheFlagsBySectionInTableOrder) {
  const FlagTable table({
      Listed("--mu", "X", "friction", "The model"),
      Listed("--effort", "fast|thorough", "how hard", "The planner\nA note under the title."),
      Listed("--hidden", "", "", "The paper"),  // not listed: its section is not either
      Listed("--cone-edges", "M", "edges", "The model"),
  });
  // One column for all sections, wide enough for the longest value.
  EXPECT_EQ(table.Help(),
            "The model:\n"
            "  --mu X                  friction\n"
            "  --cone-edges M          edges\n"
            "\n"
            "The planner:\n"
            "  A note under the title.\n"
            "  --effort fast|thorough  how hard\n");
  // InSection sets the section of every flag it is given.
  const std::vector<Flag> flags =
      InSection("The jaw", {Listed("--a", "", "a", ""), Listed("--b", "", "b", "The model")});
  EXPECT_EQ(flags[0].section, "The jaw");
  EXPECT_EQ(flags[1].section, "The jaw");
}

TEST(FlagTable, HelpWrapsTheTextToTheWidthAtWordBoundaries) {
  std::string help;
  for (int i = 0; i < 20; ++i) help += (i ? " " : "") + std::string("abcdefgh") + char('a' + i);
  const std::string long_word(120, 'x');
  const FlagTable table({Listed("--out", "FILE", help + "\nthen " + long_word, "")});
  // The text starts in column 14 and has 86 columns: 8 words of 9 letters and their spaces.
  const std::string indent(14, ' ');
  auto words = [](int first, int count) {
    std::string text;
    for (int i = first; i < first + count; ++i) {
      text += (i > first ? " " : "") + std::string("abcdefgh") + char('a' + i);
    }
    return text;
  };
  EXPECT_EQ(table.Help(), "  --out FILE  " + words(0, 8) + "\n" + indent + words(8, 8) + "\n" +
                              indent + words(16, 4) + "\n" + indent + "then\n" + indent +
                              long_word + "\n");
  EXPECT_EQ(words(0, 8).size(), 79u);  // a ninth word would end in column 14 + 89 > 100
  EXPECT_EQ(kHelpWidth, 100u);
}

TEST(FlagTable, TranslateNamesTheFlagOfTheFieldAMessageStartsWith) {
  Target t;
  const FlagTable table = Table(&t);
  EXPECT_EQ(table.Translate("fingers must be at least 2, got 1"),
            "--fingers: fingers must be at least 2, got 1");
  EXPECT_EQ(table.Translate("max_step must be finite and at least initial_step, got inf"),
            "--step: max_step must be finite and at least initial_step, got inf");
  EXPECT_EQ(table.Translate("fast must be true"), "--slow: fast must be true");
  // Only a whole field at the start: not a longer word, not a word further on, not a path.
  EXPECT_EQ(table.Translate("fingersN must be set"), "fingersN must be set");
  EXPECT_EQ(table.Translate("the fingers must be at least 2"), "the fingers must be at least 2");
  EXPECT_EQ(table.Translate("fingers: cannot open file"), "fingers: cannot open file");
  EXPECT_EQ(table.Translate("fingers"), "fingers");
}

TEST(FlagTable, RequireAndRunTranslate) {
  Target t;
  const FlagTable table = Table(&t);
  EXPECT_NO_THROW(table.Require(true, "fingers must be at least 2, got 1"));
  EXPECT_THAT([&] { table.Require(false, "fingers must be at least 2, got 1"); },
              ThrowsMessage<InputError>("--fingers: fingers must be at least 2, got 1"));
  EXPECT_THAT([&] { table.Run([]() -> int { throw InputError("initial_step must be > 0"); }); },
              ThrowsMessage<InputError>("--step: initial_step must be > 0"));
  EXPECT_THAT([&] { table.Run([]() -> int { throw InputError("cube.off: cannot open file"); }); },
              ThrowsMessage<InputError>("cube.off: cannot open file"));
  EXPECT_EQ(table.Run([] { return 7; }), 7);
}

// Every library field of the planning flags is named once: a message cannot match two flags.
TEST(PlanFlags, EachFieldHasOneFlag) {
  for (PlanCommand command :
       {PlanCommand::kPlan, PlanCommand::kSample, PlanCommand::kSmooth, PlanCommand::kCloud}) {
    PlanSetup setup;
    std::map<std::string, std::string> flag_of;
    for (const Flag& f : PlanFlags(&setup, command)) {
      for (const std::string& field : f.fields) {
        EXPECT_TRUE(flag_of.emplace(field, f.name).second) << field;
      }
    }
    EXPECT_EQ(flag_of["fingers"], "--fingers");
    EXPECT_EQ(flag_of["cone_edges"], "--cone-edges");
    EXPECT_EQ(flag_of["torque_scale"], "--torque-scale");
    EXPECT_EQ(flag_of["min_step"], "--min-step");
    EXPECT_EQ(flag_of.count("evaluations"), command == PlanCommand::kSample ? 1u : 0u);
    EXPECT_EQ(flag_of.count("record_curve"), command == PlanCommand::kSmooth ? 0u : 1u);
  }
}

// The planner options' own messages reach the user with the flag that set the field.
TEST(PlanFlags, ThePlannersMessagesGetTheirFlags) {
  PlanSetup setup;
  const FlagTable flags(PlanFlags(&setup, PlanCommand::kPlan));
  flags.Parse({"--fingers", "1"});
  EXPECT_THAT([&] { ValidatePlanSetup(setup, flags); },
              ThrowsMessage<InputError>("--fingers: fingers must be at least 2, got 1"));
  setup = PlanSetup();
  flags.Parse({"--restarts", "0"});
  EXPECT_THAT([&] { ValidatePlanSetup(setup, flags); },
              ThrowsMessage<InputError>("--restarts: restarts must be at least 1, got 0"));
  setup = PlanSetup();
  flags.Parse({"--torque-scale", "2.5"});
  EXPECT_EQ(setup.torque_scale, "2.5");
  EXPECT_EQ(setup.torque_scale_number, 2.5);
  EXPECT_NO_THROW(ValidatePlanSetup(setup, flags));
  EXPECT_THAT(
      [&] {
        flags.Parse({"--torque-scale", "big"});
      },
      ThrowsMessage<InputError>(
          "--torque-scale: expected max_radius, mean_radius, unit or a number, got 'big'"));
}

// The paper's alternative readings are listed apart from what a user plans with, and every
// planning flag is in a section.
TEST(PlanFlags, ThePapersReadingsHaveASectionOfTheirOwn) {
  for (PlanCommand command : {PlanCommand::kPlan, PlanCommand::kSample, PlanCommand::kSmooth,
                              PlanCommand::kCloud, PlanCommand::kJaw}) {
    PlanSetup setup;
    std::set<std::string> paper;
    for (const Flag& f : PlanFlags(&setup, command)) {
      EXPECT_FALSE(f.section.empty()) << f.name;
      if (f.section == kPaperSection && !f.help.empty()) paper.insert(f.name);
    }
    const std::set<std::string> readings = {"--convergence", "--finger-order", "--restart-start",
                                            "--step-scope"};
    EXPECT_EQ(paper, command == PlanCommand::kSample ? std::set<std::string>() : readings);
  }
}

}  // namespace
}  // namespace trigrasp::cli
