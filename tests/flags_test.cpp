#include "cli/flags.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/planning_options.h"
#include "trigrasp/error.h"

namespace trigrasp::cli {
namespace {

using app::Option;
using app::OptionGroup;
using app::OptionTable;
using app::OptionType;
using app::OptionValue;
using ::testing::ThrowsMessage;

struct Target {
  long long fingers = 4;
  double step = 0.5;
  bool fast = true;
  std::string out;
};

Option Described(const std::string& name, const std::string& flag, OptionType type,
                 const std::string& metavar, const std::string& help,
                 const std::string& section = "") {
  Option o;
  o.name = name;
  o.flag = flag;
  o.type = type;
  o.metavar = metavar;
  o.help = help;
  o.section = section;
  return o;
}

OptionTable Table(Target* t) {
  OptionGroup<Target> g;
  g.check_name = "target";
  g.is_valid = [](const Target& target, std::string* error) {
    if (target.fingers >= 2) return true;
    if (error) *error = "fingers must be at least 2, got " + std::to_string(target.fingers);
    return false;
  };
  g.options.push_back(
      {Described("fingers", "--fingers", OptionType::kInteger, "N", "contacts n (default 4)"),
       [](const OptionValue& v, Target* x) { x->fingers = std::get<long long>(v); }});
  g.options.push_back(
      {Described("step", "--step", OptionType::kNumber, "S", "first line\nsecond line"),
       [](const OptionValue& v, Target* x) { x->step = std::get<double>(v); }});
  Option slow = Described("fast", "--slow", OptionType::kSwitch, "", "");
  slow.switch_value = false;
  g.options.push_back({slow, [](const OptionValue& v, Target* x) { x->fast = std::get<bool>(v); }});
  g.options.push_back({Described("out", "--out", OptionType::kText, "FILE", "write to FILE"),
                       [](const OptionValue& v, Target* x) { x->out = std::get<std::string>(v); }});
  OptionTable table;
  table.Add(std::move(g), t);
  return table;
}

TEST(FlagTable, ParseSetsTheOptionsOfTheFlagsGiven) {
  Target t;
  OptionTable options = Table(&t);
  const Args args =
      FlagTable(&options).Parse({"mesh.off", "--fingers", "3", "--slow", "--out=x.json"});
  EXPECT_EQ(t.fingers, 3);
  EXPECT_EQ(t.step, 0.5);
  EXPECT_FALSE(t.fast);
  EXPECT_EQ(t.out, "x.json");
  EXPECT_EQ(args.positionals(), std::vector<std::string>{"mesh.off"});
}

TEST(FlagTable, SyntaxAndUnknownFlagsAreTheCommandLinesErrors) {
  Target t;
  OptionTable options = Table(&t);
  const FlagTable table(&options);
  EXPECT_THAT(
      [&] {
        table.Parse({"--fingers", "four"});
      },
      ThrowsMessage<InputError>("--fingers: expected an integer, got 'four'"));
  EXPECT_THAT(
      [&] {
        table.Parse({"--step", "inf"});
      },
      ThrowsMessage<InputError>("--step: expected a number, got 'inf'"));
  EXPECT_THAT(
      [&] {
        table.Parse({"--fingerz", "4"});
      },
      ThrowsMessage<InputError>("unknown option --fingerz (see --help)"));
  EXPECT_THAT([&] { table.Parse({"--slow=yes"}); },
              ThrowsMessage<InputError>("--slow: takes no value"));
}

// The table's checks reach the user with the flag of the option they blame.
TEST(FlagTable, ValidateNamesTheFlag) {
  Target t;
  OptionTable options = Table(&t);
  const FlagTable table(&options);
  const Args args = table.Parse({"--fingers", "1"});
  EXPECT_THAT([&] { table.Validate(args); },
              ThrowsMessage<InputError>("--fingers: fingers must be at least 2, got 1"));
  EXPECT_THAT([&] { table.Run([]() -> int { throw OptionError("step", "step must be > 0"); }); },
              ThrowsMessage<InputError>("--step: step must be > 0"));
  EXPECT_THAT([&] { table.Run([]() -> int { throw InputError("cube.off: cannot open file"); }); },
              ThrowsMessage<InputError>("cube.off: cannot open file"));
  EXPECT_EQ(table.Run([] { return 7; }), 7);
}

TEST(FlagTable, HelpListsTheListedFlagsInColumns) {
  Target t;
  OptionTable options = Table(&t);
  // The text starts two columns after the longest flag with its value ("  --fingers N").
  EXPECT_EQ(FlagTable(&options).Help(),
            "  --fingers N  contacts n (default 4)\n"
            "  --step S     first line\n"
            "               second line\n"
            "  --out FILE   write to FILE\n");
}

TEST(HelpText, GroupsTheOptionsBySectionInTableOrder) {
  const std::vector<Option> options = {
      Described("mu", "--mu", OptionType::kNumber, "X", "friction", "The model"),
      Described("effort", "--effort", OptionType::kChoice, "fast|thorough", "how hard",
                "The planner\nA note under the title."),
      Described("hidden", "--hidden", OptionType::kSwitch, "", "", "The paper"),  // not listed
      Described("cone_edges", "--cone-edges", OptionType::kInteger, "M", "edges", "The model"),
  };
  // One column for all sections, wide enough for the longest value.
  EXPECT_EQ(HelpText(options),
            "The model:\n"
            "  --mu X                  friction\n"
            "  --cone-edges M          edges\n"
            "\n"
            "The planner:\n"
            "  A note under the title.\n"
            "  --effort fast|thorough  how hard\n");
}

TEST(HelpText, WrapsTheTextToTheWidthAtWordBoundaries) {
  std::string help;
  for (int i = 0; i < 20; ++i) help += (i ? " " : "") + std::string("abcdefgh") + char('a' + i);
  const std::string long_word(120, 'x');
  const std::vector<Option> options = {
      Described("out", "--out", OptionType::kText, "FILE", help + "\nthen " + long_word)};
  // The text starts in column 14 and has 86 columns: 8 words of 9 letters and their spaces.
  const std::string indent(14, ' ');
  auto words = [](int first, int count) {
    std::string text;
    for (int i = first; i < first + count; ++i) {
      text += (i > first ? " " : "") + std::string("abcdefgh") + char('a' + i);
    }
    return text;
  };
  EXPECT_EQ(HelpText(options), "  --out FILE  " + words(0, 8) + "\n" + indent + words(8, 8) + "\n" +
                                   indent + words(16, 4) + "\n" + indent + "then\n" + indent +
                                   long_word + "\n");
  EXPECT_EQ(words(0, 8).size(), 79u);  // a ninth word would end in column 14 + 89 > 100
  EXPECT_EQ(kHelpWidth, 100u);
}

// The planning commands' flags are the tables': a library message gets the flag of the option.
TEST(PlanFlags, ThePlannersMessagesGetTheirFlags) {
  app::PlanSetup setup;
  OptionTable options = app::PlanTable(&setup);
  const FlagTable flags(&options);
  Args args = flags.Parse({"--fingers", "1"});
  EXPECT_THAT([&] { flags.Validate(args); },
              ThrowsMessage<InputError>("--fingers: fingers must be at least 2, got 1"));
  setup = app::PlanSetup();
  args = flags.Parse({"--restarts", "0"});
  EXPECT_THAT([&] { flags.Validate(args); },
              ThrowsMessage<InputError>("--restarts: restarts must be at least 1, got 0"));
  setup = app::PlanSetup();
  args = flags.Parse({"--torque-scale", "2.5"});
  EXPECT_EQ(setup.model.torque_scale.length, 2.5);
  EXPECT_NO_THROW(flags.Validate(args));
  EXPECT_THAT(
      [&] {
        flags.Parse({"--torque-scale", "big"});
      },
      ThrowsMessage<InputError>(
          "--torque-scale: expected max_radius, mean_radius, unit or a number, got 'big'"));
  setup = app::PlanSetup();
  args = flags.Parse({"--no-prune", "--polish"});
  EXPECT_FALSE(setup.planner.prune);
  EXPECT_TRUE(setup.planner.polish);
  // What the library finds where it is called is named by the option it blames.
  EXPECT_THAT(
      [&] {
        flags.Run([]() -> int { throw OptionError("torque_scale", "rho = 1 must be within"); });
      },
      ThrowsMessage<InputError>("--torque-scale: rho = 1 must be within"));
}

}  // namespace
}  // namespace trigrasp::cli
