// Style registration into LIGGGHTS (coupler/src/style_registry.cpp).
// Oracles: LIGGGHTS' own style lookup (Modify::find_fix / thermo output of the registered fix)
// and the counts a run must produce (a fix that runs at every step of `run 25` is called 25
// times); refusals are checked by their exception text.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "liggghts_instance.h"
#include "modify.h"
#include "movbed/coupler/launcher.h"
#include "style_table.h"
#include "variable.h"

namespace movbed::testing {
namespace {

using coupler::StyleConflict;
using coupler::StyleKind;

const std::vector<std::string> kTinyBox = {
    "units si",
    "atom_style granular",
    "atom_modify map array sort 0 0",
    "neighbor 0.01 bin",
    "communicate single vel yes",
    "newton off",
    "region box block 0 1 0 1 0 1 units box",
    "create_box 1 box",
    "create_atoms 1 single 0.25 0.5 0.5 units box",
    "create_atoms 1 single 0.75 0.5 0.5 units box",
    "set atom * diameter 0.01 density 1000",
    "timestep 1e-4",
    "fix move all nve/sphere",
};

TEST(StyleRegistry, MovbedStylesAreRegistered) {
  LiggghtsInstance li;
  for (const coupler::StyleEntry& entry : app::movbed_styles())
    EXPECT_TRUE(coupler::has_style(li.lmp(), entry.kind, entry.name)) << entry.name;
  EXPECT_TRUE(coupler::has_style(li.lmp(), StyleKind::fix, "multisphere"));  // stock untouched
  EXPECT_FALSE(coupler::has_style(li.lmp(), StyleKind::fix, "test/step_counter"));
}

TEST(StyleRegistry, TestFixRunsAtEveryStep) {
  LiggghtsInstance li(test_styles());
  li.commands(kTinyBox);
  li.command("fix count all test/step_counter");
  li.command("thermo_style custom step f_count[1] f_count[2]");
  li.command("run 25");
  LAMMPS_NS::Modify& modify = *li.lmp().modify;
  const int ifix = modify.find_fix("count");
  ASSERT_GE(ifix, 0);
  EXPECT_STREQ(modify.fix[ifix]->style, "test/step_counter");
  EXPECT_DOUBLE_EQ(modify.fix[ifix]->compute_vector(0), 25.0);
  EXPECT_DOUBLE_EQ(modify.fix[ifix]->compute_vector(1), 2.0);
  li.command("run 10");
  EXPECT_DOUBLE_EQ(modify.fix[ifix]->compute_vector(0), 35.0);
  // The fix's output reaches LIGGGHTS' own reference path (f_ID[i] in an equal variable).
  char formula[] = "f_count[1]";
  EXPECT_DOUBLE_EQ(li.lmp().input->variable->compute_equal(formula), 35.0);
}

TEST(StyleRegistry, RefusesStockName) {
  LiggghtsInstance li;
  std::vector<coupler::StyleEntry> table = test_styles();
  table.push_back(test_styles().front());
  table.back().name = "gravity";
  try {
    coupler::register_styles(li.lmp(), table);
    FAIL() << "a stock style name was accepted";
  } catch (const StyleConflict& conflict) {
    EXPECT_NE(std::string(conflict.what()).find("fix style 'gravity' already exists in LIGGGHTS"),
              std::string::npos)
        << conflict.what();
  }
  // Nothing of the refused table was registered.
  EXPECT_FALSE(coupler::has_style(li.lmp(), StyleKind::fix, "test/step_counter"));
}

TEST(StyleRegistry, RefusesStockComputeName) {
  LiggghtsInstance li;
  std::vector<coupler::StyleEntry> table;
  for (const coupler::StyleEntry& entry : app::movbed_styles())
    if (entry.kind == StyleKind::compute) table.push_back(entry);
  ASSERT_FALSE(table.empty());
  table.resize(1);
  table.front().name = "ke/multisphere";
  EXPECT_THROW(coupler::register_styles(li.lmp(), table), StyleConflict);
}

TEST(StyleRegistry, RefusesNameListedTwice) {
  LiggghtsInstance li;
  std::vector<coupler::StyleEntry> table = test_styles();
  table.push_back(table.front());
  try {
    coupler::register_styles(li.lmp(), table);
    FAIL() << "a repeated style name was accepted";
  } catch (const StyleConflict& conflict) {
    EXPECT_NE(std::string(conflict.what()).find("listed twice"), std::string::npos)
        << conflict.what();
  }
}

TEST(StyleRegistry, RefusesEntryWithoutCreator) {
  LiggghtsInstance li;
  std::vector<coupler::StyleEntry> table = test_styles();
  table.front().create_fix = nullptr;
  EXPECT_THROW(coupler::register_styles(li.lmp(), table), StyleConflict);
}

TEST(StyleRegistry, HelpTableListsEveryStyle) {
  const std::string text = coupler::format_style_table(app::movbed_styles());
  for (const coupler::StyleEntry& entry : app::movbed_styles()) {
    EXPECT_NE(text.find(entry.name), std::string::npos);
    EXPECT_NE(text.find(entry.summary), std::string::npos);
  }
}

// choose_node_copy (coupler/src/launcher.cpp): Open MPI's copy through shared memory only
// where the kernel's meltdown line names PTI, and never over the user's choice.
TEST(Launcher, NodeCopyRule) {
  EXPECT_TRUE(coupler::copy_through_shared_memory("Mitigation: PTI", false));
  EXPECT_FALSE(coupler::copy_through_shared_memory("Mitigation: PTI", true));
  EXPECT_FALSE(coupler::copy_through_shared_memory("Not affected", false));
  EXPECT_FALSE(coupler::copy_through_shared_memory("Vulnerable", false));
  EXPECT_FALSE(coupler::copy_through_shared_memory("", false));
}

TEST(Launcher, NodeCopyKeepsTheUsersChoice) {
  const char* name = "OMPI_MCA_btl_vader_single_copy_mechanism";
  const char* before = std::getenv(name);
  const std::string kept = before ? before : "";
  setenv(name, "cma", 1);
  EXPECT_EQ(coupler::choose_node_copy(), "");
  EXPECT_STREQ(std::getenv(name), "cma");
  if (before)
    setenv(name, kept.c_str(), 1);
  else
    unsetenv(name);
}

}  // namespace
}  // namespace movbed::testing
